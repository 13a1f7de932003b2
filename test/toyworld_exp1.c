#include "toyworld_exp1.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nao_kinematics.h"

static const uint8_t WHITE[3] = {255, 255, 255};
static const uint8_t GREY[3] = {TOY_WALL_GREY, TOY_WALL_GREY, TOY_WALL_GREY};

/* config/scenes/exp1.ini, board coordinates in metres (from the board centre). */
typedef struct spec {
  sim_shape_kind kind;
  double x, y, rotation;
  uint8_t rgb[3];
} spec;
static const spec BOARD_A[] = {
  {SIM_SHAPE_CIRCLE, -2.05, 0.45, 0, {0, 0, 0}},   {SIM_SHAPE_SQUARE, -0.95, -0.35, 0, {0, 0, 0}},
  {SIM_SHAPE_STAR, 0.15, 0.35, 0, {0, 0, 0}},      {SIM_SHAPE_TRIANGLE, 1.15, -0.40, 0, {0, 0, 0}},
  {SIM_SHAPE_CROSS, 2.15, 0.40, 0, {0, 0, 0}},
};
static const spec BOARD_B[] = {
  {SIM_SHAPE_STAR, -1.6, 0.30, 0, {255, 0, 0}},
  {SIM_SHAPE_STAR, 0.10, -0.35, 15, {0, 200, 0}},
  {SIM_SHAPE_STAR, 1.7, 0.35, -10, {0, 0, 255}},
};

int toy_world_init(toy_world *w, toy_board_kind kind) {
  memset(w, 0, sizeof *w);
  w->kind = kind;
  sim_camera_model cam = sim_camera_nao(TOY_VIEW_W, TOY_VIEW_H);
  w->f = sim_camera_fx(&cam);
  w->px_per_m = w->f / TOY_WALL_DISTANCE;
  const spec *sp = kind == TOY_BOARD_A ? BOARD_A : BOARD_B;
  int n = kind == TOY_BOARD_A ? (int)(sizeof BOARD_A / sizeof *BOARD_A) : (int)(sizeof BOARD_B / sizeof *BOARD_B);
  for (int k = 0; k < n; k++) {
    sim_shape s = {sp[k].kind, sp[k].x * w->px_per_m, sp[k].y * w->px_per_m, TOY_SHAPE_M * w->px_per_m,
                   sp[k].rotation, {sp[k].rgb[0], sp[k].rgb[1], sp[k].rgb[2]}};
    w->shapes[w->count++] = s;
  }
  w->canvas_w = (int)lround(TOY_BOARD_W_M * w->px_per_m);
  w->canvas_h = (int)lround(TOY_BOARD_H_M * w->px_per_m);
  w->canvas = malloc((size_t)w->canvas_w * (size_t)w->canvas_h * 3);
  if (!w->canvas) return -1;
  sim_image img = {w->canvas, w->canvas_w, w->canvas_h};
  sim_image_fill(&img, WHITE);
  /* Canvas pixel (i, j) covers board x in [-canvas_w/2 + i, +1), y down from canvas_h/2. */
  sim_raster_view view = {-w->canvas_w / 2.0, w->canvas_h / 2.0, 1.0, 4};
  for (int k = 0; k < w->count; k++) sim_raster_shape(&img, &view, &w->shapes[k]);
  return 0;
}

void toy_world_free(toy_world *w) {
  free(w->canvas);
  w->canvas = NULL;
}

/* Wall point (m, x to the right, y up) to board px, and back. */
static void wall_to_board(const toy_world *w, const double wall[2], double *bx, double *by) {
  *bx = wall[0] * w->px_per_m;
  *by = (wall[1] - TOY_BOARD_CY_M) * w->px_per_m;
}

void toy_world_view_centre(const toy_world *w, double yaw, double pitch, double *bx, double *by) {
  sim_pose cam;
  sim_nao_camera_pose(yaw, pitch, &cam);
  double wall[2] = {0, 0};
  (void)sim_gaze_on_wall(&cam, TOY_WALL_DISTANCE, wall); /* always hits inside the gaze box */
  wall_to_board(w, wall, bx, by);
}

void toy_world_look_at(const toy_world *w, double bx, double by, double *yaw, double *pitch) {
  double y = atan2(-bx / w->px_per_m, TOY_WALL_DISTANCE);
  double p = atan2(-by / w->px_per_m, TOY_WALL_DISTANCE);
  for (int it = 0; it < 20; it++) {
    const double h = 1e-6;
    double x0, y0, xa, ya, xb, yb;
    toy_world_view_centre(w, y, p, &x0, &y0);
    toy_world_view_centre(w, y + h, p, &xa, &ya);
    toy_world_view_centre(w, y, p + h, &xb, &yb);
    double j11 = (xa - x0) / h, j21 = (ya - y0) / h, j12 = (xb - x0) / h, j22 = (yb - y0) / h;
    double ex = bx - x0, ey = by - y0, det = j11 * j22 - j12 * j21;
    if (fabs(ex) + fabs(ey) < 1e-9 || det == 0) break;
    y += (j22 * ex - j12 * ey) / det;
    p += (j11 * ey - j21 * ex) / det;
  }
  *yaw = y;
  *pitch = p;
}

void toy_world_render(const toy_world *w, double yaw, double pitch, uint8_t *rgb) {
  sim_camera_model cm = sim_camera_nao(TOY_VIEW_W, TOY_VIEW_H);
  double fx = sim_camera_fx(&cm), fy = sim_camera_fy(&cm);
  sim_pose cam;
  sim_nao_camera_pose(yaw, pitch, &cam);
  /* Pixel centre (u, v) has the camera-frame ray (1, -(u - W/2)/fx, -(v - H/2)/fy)
   * (sim_camera_ray); in the torso frame d = R c, linear in u and v. It meets
   * the wall x = D at t = (D - o_x) / d_x: wall x = -(o_y + t d_y), y = o_z + t d_z. */
  const double *o = cam.p;
  double k = w->px_per_m, half_w = w->canvas_w / 2.0, half_h = w->canvas_h / 2.0;
  double du = -1.0 / fx; /* camera-frame ray change per pixel to the right */
  for (int j = 0; j < TOY_VIEW_H; j++) {
    double cz = -((j + 0.5) - 0.5 * TOY_VIEW_H) / fy, cy = -(0.5 - 0.5 * TOY_VIEW_W) / fx;
    double d0 = cam.r[0][0] + cam.r[0][1] * cy + cam.r[0][2] * cz, s0 = cam.r[0][1] * du;
    double d1 = cam.r[1][0] + cam.r[1][1] * cy + cam.r[1][2] * cz, s1 = cam.r[1][1] * du;
    double d2 = cam.r[2][0] + cam.r[2][1] * cy + cam.r[2][2] * cz, s2 = cam.r[2][1] * du;
    uint8_t *px = rgb + (size_t)j * TOY_VIEW_W * 3;
    for (int i = 0; i < TOY_VIEW_W; i++, d0 += s0, d1 += s1, d2 += s2, px += 3) {
      const uint8_t *c = GREY;
      if (d0 > 1e-9) {
        double t = (TOY_WALL_DISTANCE - o[0]) / d0;
        double ci = half_w - (o[1] + t * d1) * k;                  /* canvas column */
        double cj = half_h - (o[2] + t * d2 - TOY_BOARD_CY_M) * k; /* canvas row */
        if (ci >= 0 && cj >= 0 && ci < w->canvas_w && cj < w->canvas_h)
          c = w->canvas + ((size_t)(int)cj * (size_t)w->canvas_w + (size_t)(int)ci) * 3;
      }
      px[0] = c[0], px[1] = c[1], px[2] = c[2];
    }
  }
}

int toy_world_fovea_shape(const toy_world *w, double yaw, double pitch) {
  sim_camera_model cm = sim_camera_nao(TOY_VIEW_W, TOY_VIEW_H);
  sim_pose cam;
  sim_nao_camera_pose(yaw, pitch, &cam);
  /* As idra-report's fovea_of: the image centre at ((W - 1) / 2, (H - 1) / 2). */
  double cu = (TOY_VIEW_W - 1) / 2.0, cv = (TOY_VIEW_H - 1) / 2.0;
  for (int k = 0; k < w->count; k++) {
    double p[3], uv[2];
    sim_wall_to_torso(TOY_WALL_DISTANCE, w->shapes[k].cx / w->px_per_m, w->shapes[k].cy / w->px_per_m + TOY_BOARD_CY_M,
                      p);
    if (!sim_camera_project(&cm, &cam, p, uv, NULL)) continue;
    if (hypot(uv[0] - cu, uv[1] - cv) < TOY_FOVEA_RADIUS) return k;
  }
  return -1;
}

#include "toyworld_exp1.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nao_kinematics.h"

static const uint8_t WHITE[3] = {255, 255, 255};

/* Shape centres (board px): a dice-five layout, each shape at least 1.4 view
 * widths from the others, inside the region the view centre can reach. */
static const double SPOTS[5][2] = {{-200, 110}, {200, 110}, {0, 0}, {-200, -110}, {200, -110}};

static void place(toy_world *w, sim_shape_kind kind, int spot, uint8_t r, uint8_t g, uint8_t b) {
  sim_shape s = {kind, SPOTS[spot][0], SPOTS[spot][1], TOY_SHAPE_SIZE, 0.0, {r, g, b}};
  w->shapes[w->count++] = s;
}

int toy_world_init(toy_world *w, toy_board_kind kind) {
  memset(w, 0, sizeof *w);
  w->kind = kind;
  sim_camera_model cam = sim_camera_nao(TOY_VIEW_W, TOY_VIEW_H);
  w->f = sim_camera_fx(&cam);
  if (kind == TOY_BOARD_A) {
    place(w, SIM_SHAPE_CIRCLE, 0, 0, 0, 0);
    place(w, SIM_SHAPE_SQUARE, 1, 0, 0, 0);
    place(w, SIM_SHAPE_CROSS, 2, 0, 0, 0);
    place(w, SIM_SHAPE_TRIANGLE, 3, 0, 0, 0);
    place(w, SIM_SHAPE_STAR, 4, 0, 0, 0);
  } else {
    place(w, SIM_SHAPE_STAR, 0, 230, 25, 25);
    place(w, SIM_SHAPE_STAR, 1, 25, 200, 25);
    place(w, SIM_SHAPE_STAR, 3, 25, 25, 230);
  }
  w->canvas_w = TOY_BOARD_W + TOY_VIEW_W;
  w->canvas_h = TOY_BOARD_H + TOY_VIEW_H;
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

void toy_world_gaze_limits(const toy_world *w, double *yaw_max, double *pitch_max) {
  *yaw_max = (TOY_BOARD_W / 2.0) / w->f;
  *pitch_max = (TOY_BOARD_H / 2.0) / w->f;
}

void toy_world_view_centre(const toy_world *w, double yaw, double pitch, double *bx, double *by) {
  *bx = -w->f * yaw;
  *by = -w->f * pitch;
}

void toy_world_look_at(const toy_world *w, double bx, double by, double *yaw, double *pitch) {
  *yaw = -bx / w->f;
  *pitch = -by / w->f;
}

void toy_world_render(const toy_world *w, double yaw, double pitch, uint8_t *rgb) {
  double bx, by;
  toy_world_view_centre(w, yaw, pitch, &bx, &by);
  /* Top-left canvas pixel of the view, at the nearest whole pixel. */
  long i0 = lround(bx + w->canvas_w / 2.0 - TOY_VIEW_W / 2.0);
  long j0 = lround(w->canvas_h / 2.0 - by - TOY_VIEW_H / 2.0);
  if (i0 < 0) i0 = 0;
  if (j0 < 0) j0 = 0;
  if (i0 > w->canvas_w - TOY_VIEW_W) i0 = w->canvas_w - TOY_VIEW_W;
  if (j0 > w->canvas_h - TOY_VIEW_H) j0 = w->canvas_h - TOY_VIEW_H;
  for (int j = 0; j < TOY_VIEW_H; j++)
    memcpy(rgb + (size_t)j * TOY_VIEW_W * 3, w->canvas + (((size_t)(j0 + j) * (size_t)w->canvas_w) + (size_t)i0) * 3,
           TOY_VIEW_W * 3);
}

int toy_world_fovea_shape(const toy_world *w, double yaw, double pitch) {
  double bx, by;
  toy_world_view_centre(w, yaw, pitch, &bx, &by);
  for (int k = 0; k < w->count; k++) {
    double dx = w->shapes[k].cx - bx, dy = w->shapes[k].cy - by;
    if (dx * dx + dy * dy < TOY_FOVEA_RADIUS * TOY_FOVEA_RADIUS) return k;
  }
  return -1;
}

#include "toyworld_exp1.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "nao_kinematics.h"

/* config/scenes/exp1.ini's boards and wall (the scene test of
 * test_experiment1_variants checks that they stay equal). */
#define THESIS_BOARD(label, count, ...) \
  {.name = label, .width = 7.06, .height = 4.90, .cx = 0, .cy = 0.19, .rgb = {255, 255, 255}, .n_shapes = count, \
   .shapes = {__VA_ARGS__}}
static const sim_board THESIS_BOARDS[2] = {
  THESIS_BOARD("A", 5, {SIM_SHAPE_CIRCLE, -2.05, 0.45, 0.44, 0, {0, 0, 0}},
               {SIM_SHAPE_SQUARE, -0.95, -0.35, 0.44, 0, {0, 0, 0}}, {SIM_SHAPE_STAR, 0.15, 0.35, 0.44, 0, {0, 0, 0}},
               {SIM_SHAPE_TRIANGLE, 1.15, -0.40, 0.44, 0, {0, 0, 0}}, {SIM_SHAPE_CROSS, 2.15, 0.40, 0.44, 0, {0, 0, 0}}),
  THESIS_BOARD("B", 3, {SIM_SHAPE_STAR, -1.6, 0.30, 0.44, 0, {255, 0, 0}},
               {SIM_SHAPE_STAR, 0.10, -0.35, 0.44, 15, {0, 200, 0}}, {SIM_SHAPE_STAR, 1.7, 0.35, 0.44, -10, {0, 0, 255}}),
};
static const uint8_t THESIS_WALL[3] = {TOY_WALL_GREY, TOY_WALL_GREY, TOY_WALL_GREY};
#define THESIS_WALL_DISTANCE 1.5

/* A view is rendered in blocks of BLOCK x BLOCK pixels. A block whose
 * corners all look at the wall maps into the convex quadrilateral of their
 * wall points (a plane-to-plane homography keeps segments straight), so when
 * the bounding box of the corners' canvas positions, widened by
 * CORNER_MARGIN px (far more than the rounding between the closed form used
 * for corners and the per-pixel arithmetic, with t <= D / CORNER_MIN_D0), lies
 * off the board or inside canvas tiles of one colour, every pixel of the block
 * takes that colour, exactly as the per-pixel path would give it. Other
 * blocks (board edges, shape outlines, rays nearly parallel to the wall) go
 * pixel by pixel. */
enum { BLOCK = 8, GRID_W = TOY_VIEW_W / BLOCK + 1, GRID_H = TOY_VIEW_H / BLOCK + 1 };
_Static_assert(TOY_VIEW_W % BLOCK == 0 && TOY_VIEW_H % BLOCK == 0, "the view is whole blocks");
#define CORNER_MIN_D0 0.05
#define CORNER_MARGIN 1e-6
enum { SHOWS_PIXELS = -2, SHOWS_BACKGROUND = -1 }; /* what a block shows, else a packed colour */

static int32_t pack(const uint8_t *c) { return (int32_t)c[0] << 16 | (int32_t)c[1] << 8 | c[2]; }

/* The canvas in TOY_TILE x TOY_TILE tiles: a tile's packed colour when it
 * has one colour, else -1. Returns -1 if out of memory. */
static int build_tiles(toy_world *w) {
  w->tiles_w = (w->canvas_w + TOY_TILE - 1) / TOY_TILE, w->tiles_h = (w->canvas_h + TOY_TILE - 1) / TOY_TILE;
  w->tiles = malloc((size_t)w->tiles_w * (size_t)w->tiles_h * sizeof *w->tiles);
  if (!w->tiles) return -1;
  for (int ty = 0; ty < w->tiles_h; ty++)
    for (int tx = 0; tx < w->tiles_w; tx++) {
      const uint8_t *first = w->canvas + ((size_t)(ty * TOY_TILE) * (size_t)w->canvas_w + (size_t)(tx * TOY_TILE)) * 3;
      int32_t colour = pack(first);
      for (int y = ty * TOY_TILE; y < ty * TOY_TILE + TOY_TILE && y < w->canvas_h; y++)
        for (int x = tx * TOY_TILE; x < tx * TOY_TILE + TOY_TILE && x < w->canvas_w; x++)
          if (pack(w->canvas + ((size_t)y * (size_t)w->canvas_w + (size_t)x) * 3) != colour) colour = -1;
      w->tiles[ty * w->tiles_w + tx] = colour;
    }
  return 0;
}

/* Lays out board b (metres) in board px and renders it into the canvas. */
static int build(toy_world *w, const sim_board *b, const uint8_t background[3], double wall_distance) {
  memset(w, 0, sizeof *w);
  if (b->image_path[0] || b->image || b->n_shapes > TOY_MAX_SHAPES || !(wall_distance > 0)) return -1;
  w->wall_distance = wall_distance;
  w->board_cx = b->cx, w->board_cy = b->cy;
  memcpy(w->background, background, 3);
  sim_camera_model cam = sim_camera_nao(TOY_VIEW_W, TOY_VIEW_H);
  w->f = sim_camera_fx(&cam);
  w->px_per_m = w->f / wall_distance;
  for (int k = 0; k < b->n_shapes; k++) {
    const sim_shape *s = &b->shapes[k];
    sim_shape px = {s->kind, s->cx * w->px_per_m, s->cy * w->px_per_m, s->size * w->px_per_m, s->rotation,
                    {s->rgb[0], s->rgb[1], s->rgb[2]}};
    w->shapes[w->count++] = px;
  }
  w->canvas_w = (int)lround(b->width * w->px_per_m);
  w->canvas_h = (int)lround(b->height * w->px_per_m);
  w->canvas = malloc((size_t)w->canvas_w * (size_t)w->canvas_h * 3);
  if (!w->canvas) return -1;
  sim_image img = {w->canvas, w->canvas_w, w->canvas_h};
  sim_image_fill(&img, b->rgb);
  /* Canvas pixel (i, j) covers board x in [-canvas_w/2 + i, +1), y down from canvas_h/2. */
  sim_raster_view view = {-w->canvas_w / 2.0, w->canvas_h / 2.0, 1.0, 4};
  for (int k = 0; k < w->count; k++) sim_raster_shape(&img, &view, &w->shapes[k]);
  return build_tiles(w);
}

int toy_world_init(toy_world *w, toy_board_kind kind) {
  return build(w, &THESIS_BOARDS[kind == TOY_BOARD_A ? 0 : 1], THESIS_WALL, THESIS_WALL_DISTANCE);
}

int toy_world_from_scene(toy_world *w, const sim_scene *scene, int board) {
  memset(w, 0, sizeof *w);
  if (board < 0 || board >= scene->n_boards) return -1;
  if (scene->camera_width != TOY_VIEW_W || scene->camera_height != TOY_VIEW_H) return -1;
  return build(w, &scene->boards[board], scene->background, scene->wall_distance);
}

void toy_world_free(toy_world *w) {
  free(w->canvas);
  free(w->tiles);
  w->canvas = NULL;
  w->tiles = NULL;
}

int toy_world_equal(const toy_world *x, const toy_world *y) {
  if (x->count != y->count || x->wall_distance != y->wall_distance || x->board_cx != y->board_cx ||
      x->board_cy != y->board_cy || memcmp(x->background, y->background, 3) != 0 || x->px_per_m != y->px_per_m ||
      x->canvas_w != y->canvas_w || x->canvas_h != y->canvas_h)
    return 0;
  for (int k = 0; k < x->count; k++) {
    const sim_shape *p = &x->shapes[k], *q = &y->shapes[k];
    if (p->kind != q->kind || p->cx != q->cx || p->cy != q->cy || p->size != q->size || p->rotation != q->rotation ||
        memcmp(p->rgb, q->rgb, 3) != 0)
      return 0;
  }
  return memcmp(x->canvas, y->canvas, (size_t)x->canvas_w * (size_t)x->canvas_h * 3) == 0;
}

/* Wall point (m, x to the right, y up) to board px, and back. */
static void wall_to_board(const toy_world *w, const double wall[2], double *bx, double *by) {
  *bx = (wall[0] - w->board_cx) * w->px_per_m;
  *by = (wall[1] - w->board_cy) * w->px_per_m;
}

void toy_world_view_centre(const toy_world *w, double yaw, double pitch, double *bx, double *by) {
  sim_pose cam;
  sim_nao_camera_pose(yaw, pitch, &cam);
  double wall[2] = {0, 0};
  (void)sim_gaze_on_wall(&cam, w->wall_distance, wall); /* always hits inside the gaze box */
  wall_to_board(w, wall, bx, by);
}

void toy_world_look_at(const toy_world *w, double bx, double by, double *yaw, double *pitch) {
  double y = atan2(-bx / w->px_per_m, w->wall_distance); /* a start; Newton does the rest */
  double p = atan2(-by / w->px_per_m, w->wall_distance);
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

/* One view's camera in the terms of the per-pixel arithmetic. */
typedef struct view_rays {
  double fx, fy;
  sim_pose cam;
  double k, half_w, half_h, reach, bcx, bcy, cw, ch;
} view_rays;

/* Where a block corner's ray meets the canvas (ahead = 0: too close to parallel to the wall). */
typedef struct corner {
  int ahead;
  double ci, cj;
} corner;

static corner corner_at(const view_rays *vr, double u, double v) {
  double cy = -(u - 0.5 * TOY_VIEW_W) / vr->fx, cz = -(v - 0.5 * TOY_VIEW_H) / vr->fy;
  const double(*r)[3] = vr->cam.r;
  double d0 = r[0][0] + r[0][1] * cy + r[0][2] * cz;
  double d1 = r[1][0] + r[1][1] * cy + r[1][2] * cz;
  double d2 = r[2][0] + r[2][1] * cy + r[2][2] * cz;
  corner c = {d0 > CORNER_MIN_D0, 0, 0};
  if (c.ahead) {
    double t = vr->reach / d0;
    c.ci = vr->half_w - (vr->cam.p[1] + t * d1 + vr->bcx) * vr->k;
    c.cj = vr->half_h - (vr->cam.p[2] + t * d2 - vr->bcy) * vr->k;
  }
  return c;
}

/* What the block with these corners shows (see BLOCK). */
static int32_t block_shows(const toy_world *w, const view_rays *vr, const corner *c[4]) {
  double i0 = INFINITY, i1 = -INFINITY, j0 = INFINITY, j1 = -INFINITY;
  for (int n = 0; n < 4; n++) {
    if (!c[n]->ahead) return SHOWS_PIXELS;
    double ci = c[n]->ci, cj = c[n]->cj; /* finite: plain comparisons (fmin would be a libm call) */
    i0 = ci < i0 ? ci : i0, i1 = ci > i1 ? ci : i1, j0 = cj < j0 ? cj : j0, j1 = cj > j1 ? cj : j1;
  }
  i0 -= CORNER_MARGIN, i1 += CORNER_MARGIN, j0 -= CORNER_MARGIN, j1 += CORNER_MARGIN;
  if (i1 < 0 || j1 < 0 || i0 >= vr->cw || j0 >= vr->ch) return SHOWS_BACKGROUND;
  if (i0 < 0 || j0 < 0 || i1 >= vr->cw || j1 >= vr->ch) return SHOWS_PIXELS;
  int tx0 = (int)i0 / TOY_TILE, tx1 = (int)i1 / TOY_TILE, ty0 = (int)j0 / TOY_TILE, ty1 = (int)j1 / TOY_TILE;
  int32_t colour = w->tiles[ty0 * w->tiles_w + tx0];
  for (int ty = ty0; ty <= ty1 && colour >= 0; ty++)
    for (int tx = tx0; tx <= tx1; tx++)
      if (w->tiles[ty * w->tiles_w + tx] != colour) return SHOWS_PIXELS;
  return colour < 0 ? SHOWS_PIXELS : colour;
}

/* Canvas pixel index of each of n rays (-1 = off the board): no loop-carried
 * dependency, so the compiler vectorises it. */
static void canvas_index(const toy_world *w, const view_rays *vr, const double *d0, const double *d1, const double *d2,
                         int n, int32_t *at) {
  const double k = vr->k, half_w = vr->half_w, half_h = vr->half_h, reach = vr->reach, bcx = vr->bcx, bcy = vr->bcy;
  const double ox = vr->cam.p[1], oz = vr->cam.p[2], cw = vr->cw, ch = vr->ch;
  const int32_t stride = w->canvas_w;
  for (int i = 0; i < n; i++) {
    double t = reach / d0[i];
    double ci = half_w - (ox + t * d1[i] + bcx) * k; /* canvas column */
    double cj = half_h - (oz + t * d2[i] - bcy) * k; /* canvas row */
    int on = (d0[i] > 1e-9) & (ci >= 0) & (cj >= 0) & (ci < cw) & (cj < ch);
    /* Only in-range values are converted (an out-of-range conversion is undefined). */
    int32_t col = (int32_t)(on ? ci : 0), row = (int32_t)(on ? cj : 0);
    at[i] = on ? row * stride + col : -1;
  }
}

/* The view; blocks: 0 = every pixel by the per-pixel path. */
static void render(const toy_world *w, double yaw, double pitch, uint8_t *rgb, int blocks) {
  sim_camera_model cm = sim_camera_nao(TOY_VIEW_W, TOY_VIEW_H);
  view_rays vr;
  vr.fx = sim_camera_fx(&cm), vr.fy = sim_camera_fy(&cm);
  sim_nao_camera_pose(yaw, pitch, &vr.cam);
  vr.k = w->px_per_m, vr.half_w = w->canvas_w / 2.0, vr.half_h = w->canvas_h / 2.0;
  vr.reach = w->wall_distance - vr.cam.p[0], vr.bcx = w->board_cx, vr.bcy = w->board_cy;
  vr.cw = w->canvas_w, vr.ch = w->canvas_h;
  /* Pixel centre (u, v) has the camera-frame ray (1, -(u - W/2)/fx, -(v - H/2)/fy)
   * (sim_camera_ray); in the torso frame d = R c, linear in u and v: each
   * row starts at its own ray and adds the same step per pixel to the
   * right. The ray meets the wall x = D at t = (D - o_x) / d_x: wall
   * x = -(o_y + t d_y), y = o_z + t d_z, less the board centre for board
   * coordinates. */
  corner grid[GRID_H][GRID_W]; /* block corners: pixel edges every BLOCK px */
  for (int y = 0; y < GRID_H; y++)
    for (int x = 0; x < GRID_W; x++) grid[y][x] = corner_at(&vr, x * BLOCK, y * BLOCK);
  double(*r)[3] = vr.cam.r;
  double du = -1.0 / vr.fx; /* camera-frame ray change per pixel to the right */
  double s0 = r[0][1] * du, s1 = r[1][1] * du, s2 = r[2][1] * du;
  /* Rays of one row of blocks, column-major: element i * BLOCK + b is row b, column i. */
  double d0[TOY_VIEW_W * BLOCK], d1[TOY_VIEW_W * BLOCK], d2[TOY_VIEW_W * BLOCK];
  int32_t at[TOY_VIEW_W * BLOCK];
  uint8_t fill[BLOCK * 3];
  for (int by = 0; by < GRID_H - 1; by++) {
    int j0 = by * BLOCK;
    int32_t shows[GRID_W - 1];
    int pixels_end = 0; /* columns the per-pixel path needs */
    for (int bx = 0; bx < GRID_W - 1; bx++) {
      const corner *c[4] = {&grid[by][bx], &grid[by][bx + 1], &grid[by + 1][bx], &grid[by + 1][bx + 1]};
      shows[bx] = blocks ? block_shows(w, &vr, c) : SHOWS_PIXELS;
      if (shows[bx] == SHOWS_PIXELS) pixels_end = (bx + 1) * BLOCK;
    }
    if (pixels_end) {
      double r0[BLOCK], r1[BLOCK], r2[BLOCK];
      for (int b = 0; b < BLOCK; b++) {
        double cz = -((j0 + b + 0.5) - 0.5 * TOY_VIEW_H) / vr.fy, cy = -(0.5 - 0.5 * TOY_VIEW_W) / vr.fx;
        r0[b] = r[0][0] + r[0][1] * cy + r[0][2] * cz;
        r1[b] = r[1][0] + r[1][1] * cy + r[1][2] * cz;
        r2[b] = r[2][0] + r[2][1] * cy + r[2][2] * cz;
      }
      /* Each row's rays by repeated addition, pixel after pixel (the rows advance side by side),
       * kept where the per-pixel path needs them. */
      for (int bx = 0; bx < pixels_end / BLOCK; bx++) {
        int e = bx * BLOCK * BLOCK;
        if (shows[bx] != SHOWS_PIXELS) {
          for (int i = 0; i < BLOCK; i++)
            for (int b = 0; b < BLOCK; b++) r0[b] += s0, r1[b] += s1, r2[b] += s2;
          continue;
        }
        for (int i = 0; i < BLOCK * BLOCK; i += BLOCK)
          for (int b = 0; b < BLOCK; b++) {
            d0[e + i + b] = r0[b], d1[e + i + b] = r1[b], d2[e + i + b] = r2[b];
            r0[b] += s0, r1[b] += s1, r2[b] += s2;
          }
        canvas_index(w, &vr, d0 + e, d1 + e, d2 + e, BLOCK * BLOCK, at + e);
      }
    }
    for (int bx = 0; bx < GRID_W - 1; bx++) {
      if (shows[bx] == SHOWS_PIXELS) {
        for (int b = 0; b < BLOCK; b++) {
          uint8_t *px = rgb + ((size_t)(j0 + b) * TOY_VIEW_W + (size_t)(bx * BLOCK)) * 3;
          for (int i = bx * BLOCK; i < bx * BLOCK + BLOCK; i++, px += 3) {
            int32_t a = at[i * BLOCK + b];
            const uint8_t *c = a < 0 ? w->background : w->canvas + (size_t)a * 3;
            px[0] = c[0], px[1] = c[1], px[2] = c[2];
          }
        }
        continue;
      }
      int32_t colour = shows[bx] == SHOWS_BACKGROUND ? pack(w->background) : shows[bx];
      for (int i = 0; i < BLOCK; i++)
        fill[3 * i] = (uint8_t)(colour >> 16), fill[3 * i + 1] = (uint8_t)(colour >> 8), fill[3 * i + 2] = (uint8_t)colour;
      for (int b = 0; b < BLOCK; b++)
        memcpy(rgb + ((size_t)(j0 + b) * TOY_VIEW_W + (size_t)(bx * BLOCK)) * 3, fill, sizeof fill);
    }
  }
}

void toy_world_render(const toy_world *w, double yaw, double pitch, uint8_t *rgb) { render(w, yaw, pitch, rgb, 1); }

void toy_world_render_per_pixel(const toy_world *w, double yaw, double pitch, uint8_t *rgb) {
  render(w, yaw, pitch, rgb, 0);
}

int toy_world_fovea_shape(const toy_world *w, double yaw, double pitch) {
  sim_camera_model cm = sim_camera_nao(TOY_VIEW_W, TOY_VIEW_H);
  sim_pose cam;
  sim_nao_camera_pose(yaw, pitch, &cam);
  /* As idra-report's fovea_of: the image centre at ((W - 1) / 2, (H - 1) / 2). */
  double cu = (TOY_VIEW_W - 1) / 2.0, cv = (TOY_VIEW_H - 1) / 2.0;
  for (int k = 0; k < w->count; k++) {
    double p[3], uv[2];
    sim_wall_to_torso(w->wall_distance, w->board_cx + w->shapes[k].cx / w->px_per_m,
                      w->board_cy + w->shapes[k].cy / w->px_per_m, p);
    if (!sim_camera_project(&cm, &cam, p, uv, NULL)) continue;
    if (hypot(uv[0] - cu, uv[1] - cv) < TOY_FOVEA_RADIUS) return k;
  }
  return -1;
}

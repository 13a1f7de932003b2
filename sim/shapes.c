#include "shapes.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *const kind_names[SIM_SHAPE_KIND_COUNT] = {
    [SIM_SHAPE_STAR] = "star",     [SIM_SHAPE_TRIANGLE] = "triangle", [SIM_SHAPE_SQUARE] = "square",
    [SIM_SHAPE_CIRCLE] = "circle", [SIM_SHAPE_CROSS] = "cross",       [SIM_SHAPE_HEXAGON] = "hexagon",
};

const char *sim_shape_kind_name(sim_shape_kind kind) {
  return (unsigned)kind < SIM_SHAPE_KIND_COUNT ? kind_names[kind] : NULL;
}

bool sim_shape_kind_from_name(const char *name, sim_shape_kind *kind) {
  if (!name) return false;
  for (int k = 0; k < SIM_SHAPE_KIND_COUNT; k++) {
    if (strcmp(name, kind_names[k]) == 0) {
      if (kind) *kind = (sim_shape_kind)k;
      return true;
    }
  }
  return false;
}

static bool shape_valid(const sim_shape *s) {
  return s && (unsigned)s->kind < SIM_SHAPE_KIND_COUNT && s->size > 0 && isfinite(s->size) &&
         isfinite(s->cx) && isfinite(s->cy) && isfinite(s->rotation);
}

/* Vertices of the unrotated shape around the origin, outer radius r. */
static size_t local_polygon(sim_shape_kind kind, double r, double *xy) {
  size_t n = 0;
  switch (kind) {
  case SIM_SHAPE_STAR:
    for (int i = 0; i < 10; i++) {
      double a = M_PI / 2 + i * M_PI / 5, rr = (i % 2) ? r * SIM_STAR_INNER_RATIO : r;
      xy[2 * n] = rr * cos(a), xy[2 * n + 1] = rr * sin(a), n++;
    }
    break;
  case SIM_SHAPE_TRIANGLE:
    for (int i = 0; i < 3; i++) {
      double a = M_PI / 2 + i * 2 * M_PI / 3;
      xy[2 * n] = r * cos(a), xy[2 * n + 1] = r * sin(a), n++;
    }
    break;
  case SIM_SHAPE_HEXAGON:
    for (int i = 0; i < 6; i++) {
      double a = i * M_PI / 3;
      xy[2 * n] = r * cos(a), xy[2 * n + 1] = r * sin(a), n++;
    }
    break;
  case SIM_SHAPE_SQUARE: {
    static const double sq[8] = {1, -1, 1, 1, -1, 1, -1, -1};
    for (int i = 0; i < 4; i++) xy[2 * n] = r * sq[2 * i], xy[2 * n + 1] = r * sq[2 * i + 1], n++;
    break;
  }
  case SIM_SHAPE_CIRCLE:
    for (int i = 0; i < SIM_SHAPE_CIRCLE_VERTICES; i++) {
      double a = i * 2 * M_PI / SIM_SHAPE_CIRCLE_VERTICES;
      xy[2 * n] = r * cos(a), xy[2 * n + 1] = r * sin(a), n++;
    }
    break;
  case SIM_SHAPE_CROSS: {
    /* Plus sign: half-size r, arm half-thickness r/3, counter-clockwise
     * starting at the right arm's lower corner. */
    const double t = r / 3.0;
    const double cr[24] = {r, -t, r, t, t, t, t, r, -t, r, -t, t, -r, t, -r, -t, -t, -t, -t, -r, t, -r, t, -t};
    for (int i = 0; i < 12; i++) xy[2 * n] = cr[2 * i], xy[2 * n + 1] = cr[2 * i + 1], n++;
    break;
  }
  default:
    break;
  }
  return n;
}

static size_t kind_vertices(sim_shape_kind kind) {
  static const size_t counts[SIM_SHAPE_KIND_COUNT] = {
      [SIM_SHAPE_STAR] = 10, [SIM_SHAPE_TRIANGLE] = 3, [SIM_SHAPE_SQUARE] = 4,
      [SIM_SHAPE_CIRCLE] = SIM_SHAPE_CIRCLE_VERTICES, [SIM_SHAPE_CROSS] = 12, [SIM_SHAPE_HEXAGON] = 6,
  };
  return counts[kind];
}

/* The radius local_polygon() is called with: half the size for the kinds
 * measured by width, the circumradius for the others. */
static double local_radius(const sim_shape *s) { return s->size / 2.0; }

double sim_shape_radius(const sim_shape *shape) {
  if (!shape_valid(shape)) return 0.0;
  double r = local_radius(shape);
  if (shape->kind == SIM_SHAPE_SQUARE) return r * sqrt(2.0);
  if (shape->kind == SIM_SHAPE_CROSS) return r * sqrt(1.0 + 1.0 / 9.0);
  return r;
}

size_t sim_shape_polygon(const sim_shape *shape, double *xy, size_t max_vertices) {
  if (!shape_valid(shape) || !xy) return 0;
  size_t n = kind_vertices(shape->kind);
  if (max_vertices < n) return 0;
  double local[2 * SIM_SHAPE_MAX_VERTICES];
  local_polygon(shape->kind, local_radius(shape), local);
  double a = shape->rotation * M_PI / 180.0, c = cos(a), s = sin(a);
  for (size_t i = 0; i < n; i++) {
    double x = local[2 * i], y = local[2 * i + 1];
    xy[2 * i] = shape->cx + c * x - s * y;
    xy[2 * i + 1] = shape->cy + s * x + c * y;
  }
  return n;
}

/* Even-odd crossing test against a closed polygon. */
static bool polygon_contains(const double *xy, size_t n, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    double xi = xy[2 * i], yi = xy[2 * i + 1], xj = xy[2 * j], yj = xy[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

/* Point test in the shape's own unrotated frame (local_polygon's). */
static bool local_contains(const sim_shape *s, const double *local, size_t n, double x, double y) {
  double r = local_radius(s);
  if (s->kind == SIM_SHAPE_CIRCLE) return x * x + y * y < r * r;
  if (s->kind == SIM_SHAPE_SQUARE) return fabs(x) < r && fabs(y) < r;
  if (s->kind == SIM_SHAPE_CROSS) {
    double t = r / 3.0, ax = fabs(x), ay = fabs(y);
    return (ax < r && ay < t) || (ax < t && ay < r);
  }
  return polygon_contains(local, n, x, y);
}

bool sim_shape_contains(const sim_shape *shape, double x, double y) {
  if (!shape_valid(shape)) return false;
  double local[2 * SIM_SHAPE_MAX_VERTICES];
  size_t n = local_polygon(shape->kind, local_radius(shape), local);
  double a = -shape->rotation * M_PI / 180.0, c = cos(a), s = sin(a);
  double dx = x - shape->cx, dy = y - shape->cy;
  return local_contains(shape, local, n, c * dx - s * dy, s * dx + c * dy);
}

void sim_image_fill(sim_image *image, const uint8_t rgb[3]) {
  if (!image || !image->rgb || image->width <= 0 || image->height <= 0) return;
  size_t n = (size_t)image->width * (size_t)image->height;
  for (size_t i = 0; i < n; i++) memcpy(image->rgb + 3 * i, rgb, 3);
}

typedef bool (*inside_fn)(const void *ctx, double x, double y);

/* Shared sampler: for every pixel whose footprint meets the board box
 * [bx0, bx1] x [by0, by1], blends rgb by the share of samples inside. */
static void raster_region(sim_image *image, const sim_raster_view *view, double bx0, double by0,
                          double bx1, double by1, const uint8_t rgb[3], inside_fn inside, const void *ctx) {
  if (!image || !image->rgb || !view || image->width <= 0 || image->height <= 0) return;
  if (!(view->pixel_size > 0) || view->supersample < 1 || view->supersample > 8) return;
  const double ps = view->pixel_size;
  const int ss = view->supersample;
  double fi0 = floor((bx0 - view->x0) / ps), fi1 = floor((bx1 - view->x0) / ps);
  double fj0 = floor((view->y0 - by1) / ps), fj1 = floor((view->y0 - by0) / ps);
  if (fi1 < 0 || fj1 < 0 || fi0 >= image->width || fj0 >= image->height) return;
  int i0 = fi0 < 0 ? 0 : (int)fi0, j0 = fj0 < 0 ? 0 : (int)fj0;
  int i1 = fi1 >= image->width ? image->width - 1 : (int)fi1;
  int j1 = fj1 >= image->height ? image->height - 1 : (int)fj1;
  const int total = ss * ss;
  for (int j = j0; j <= j1; j++) {
    for (int i = i0; i <= i1; i++) {
      int hits = 0;
      for (int sj = 0; sj < ss; sj++) {
        double y = view->y0 - (j + (sj + 0.5) / ss) * ps;
        for (int si = 0; si < ss; si++) {
          double x = view->x0 + (i + (si + 0.5) / ss) * ps;
          hits += inside(ctx, x, y);
        }
      }
      if (!hits) continue;
      uint8_t *p = image->rgb + 3 * ((size_t)j * (size_t)image->width + (size_t)i);
      for (int c = 0; c < 3; c++) p[c] = (uint8_t)((p[c] * (total - hits) + rgb[c] * hits + total / 2) / total);
    }
  }
}

typedef struct shape_ctx {
  const sim_shape *shape;
  double local[2 * SIM_SHAPE_MAX_VERTICES];
  size_t n;
  double c, s;
} shape_ctx;

static bool inside_shape(const void *ctx_, double x, double y) {
  const shape_ctx *ctx = ctx_;
  double dx = x - ctx->shape->cx, dy = y - ctx->shape->cy;
  return local_contains(ctx->shape, ctx->local, ctx->n, ctx->c * dx - ctx->s * dy, ctx->s * dx + ctx->c * dy);
}

void sim_raster_shape(sim_image *image, const sim_raster_view *view, const sim_shape *shape) {
  if (!shape_valid(shape)) return;
  shape_ctx ctx = {.shape = shape};
  ctx.n = local_polygon(shape->kind, local_radius(shape), ctx.local);
  double a = -shape->rotation * M_PI / 180.0;
  ctx.c = cos(a), ctx.s = sin(a);
  double r = sim_shape_radius(shape);
  raster_region(image, view, shape->cx - r, shape->cy - r, shape->cx + r, shape->cy + r, shape->rgb,
                inside_shape, &ctx);
}

typedef struct rect_ctx {
  double x0, y0, x1, y1;
} rect_ctx;

static bool inside_rect(const void *ctx_, double x, double y) {
  const rect_ctx *r = ctx_;
  return x >= r->x0 && x <= r->x1 && y >= r->y0 && y <= r->y1;
}

void sim_raster_rect(sim_image *image, const sim_raster_view *view, double x_min, double y_min,
                     double x_max, double y_max, const uint8_t rgb[3]) {
  if (!(x_max >= x_min) || !(y_max >= y_min)) return;
  rect_ctx r = {x_min, y_min, x_max, y_max};
  raster_region(image, view, x_min, y_min, x_max, y_max, rgb, inside_rect, &r);
}

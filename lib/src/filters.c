#include "idra/filters.h"

#include <stddef.h>
#include <string.h>

#include "div_round.h"

/* Per-pixel values are Q16 integers (1.0 = 65536). Luma: BT.601 weights
 * scaled by 2^30 / 255 so that (k . rgb) / 2^14 is Y / 255 in Q16 (white
 * gives exactly 65536; the largest sum, 255 * 4210752, fits 32 bits). */
#define LUMA_KR 1259015
#define LUMA_KG 2471712
#define LUMA_KSUM 4210752
#define LUMA_KB (LUMA_KSUM - LUMA_KR - LUMA_KG)

#define BILINEAR_ONE 4096 /* Q12 */
#define BILINEAR_BITS 12
#define BLUR_ONE 4096 /* Q12 */
#define DFT_ONE 16384 /* Q14 */
#define BLUR_PHASES 256


/* Luma is linear, so the bilinear taps are summed per channel first and
 * converted once per cell. The three channels travel packed in one 64-bit
 * word, 21 bits apart: a sum of weight x byte stays below 255 * 2^12 < 2^20
 * per field, so no field carries into the next (unsigned arithmetic, fully
 * defined). That is 4 multiplies per cell instead of 16. */
#define PACK_SHIFT 21
#define PACK_MASK ((UINT64_C(1) << PACK_SHIFT) - 1)
static inline uint64_t pack_rgb(const uint8_t *p) {
  return (uint64_t)p[0] | (uint64_t)p[1] << PACK_SHIFT | (uint64_t)p[2] << (2 * PACK_SHIFT);
}
/* A luma sum (channels times LUMA_K*, then 2^scale of weights) in Q16, rounded. */
static inline int32_t luma_round(uint64_t y, int scale) {
  return (int32_t)((y + (UINT64_C(1) << (13 + scale))) >> (14 + scale));
}
/* Luma in Q16 of packed channel sums carrying `scale` bits of weight. */
static inline int32_t luma_packed(uint64_t acc, int scale) {
  uint64_t y = (acc & PACK_MASK) * LUMA_KR + ((acc >> PACK_SHIFT) & PACK_MASK) * LUMA_KG +
               (acc >> (2 * PACK_SHIFT)) * LUMA_KB;
  return luma_round(y, scale);
}

/* HSV S = (max - min) / max in Q16, with recip[v] = round(2^24 / v): the
 * product is at most max * recip[max] <= 2^24 + 2^7, and a fully saturated
 * pixel gives exactly 65536. */
static inline int32_t saturation_rgb(const uint8_t *p, const uint32_t *recip) {
  uint32_t r = p[0], g = p[1], b = p[2];
  uint32_t mx = r > g ? r : g, mn = r < g ? r : g;
  if (b > mx) mx = b;
  if (b < mn) mn = b;
  return (int32_t)(((mx - mn) * recip[mx] + 128u) >> 8);
}

/* BT.601 luma of one RGB pixel on the scale of the packed sums: the
 * bilinear sum of these over a cell's taps equals luma_packed's sum (the
 * weights are applied before or after the channel weights, exactly). */
static inline uint32_t luma_sum(const uint8_t *p) {
  return (uint32_t)p[0] * LUMA_KR + (uint32_t)p[1] * LUMA_KG + (uint32_t)p[2] * LUMA_KB;
}

/* An RGB565 pixel (little-endian word: R bits 15-11, G 10-5, B 4-0) widened
 * to 8-bit channels by repeating the top bits (0 -> 0, 31 -> 255, 63 ->
 * 255), so that every filter gives on a 565 frame exactly what it gives on
 * the RGB8 frame that widening makes (test_filters pins that). */
static inline void rgb565_widen(const uint8_t *p, uint8_t *c) {
  const uint32_t v = (uint32_t)p[0] | (uint32_t)p[1] << 8;
  const uint32_t r = v >> 11, g = (v >> 5) & 63u, b = v & 31u;
  c[0] = (uint8_t)(r << 3 | r >> 2);
  c[1] = (uint8_t)(g << 2 | g >> 4);
  c[2] = (uint8_t)(b << 3 | b >> 2);
}

/* The RGB helpers above on a colour pixel of either format: is565 is a
 * constant at every call, so each pass compiles into one loop per format
 * and the RGB8 loop stays as it was. */
static inline uint64_t pack_px(const uint8_t *p, int is565) {
  uint8_t c[3];
  if (!is565) return pack_rgb(p);
  rgb565_widen(p, c);
  return pack_rgb(c);
}
static inline int32_t saturation_px(const uint8_t *p, const uint32_t *recip, int is565) {
  uint8_t c[3];
  if (!is565) return saturation_rgb(p, recip);
  rgb565_widen(p, c);
  return saturation_rgb(c, recip);
}
static inline uint32_t luma_sum_px(const uint8_t *p, int is565) {
  uint8_t c[3];
  if (!is565) return luma_sum(p);
  rgb565_widen(p, c);
  return luma_sum(c);
}

/* v / 2^s rounded to nearest, ties away from zero, for either sign. */
static inline int64_t rshift_round(int64_t v, int s) {
  uint64_t u = v >= 0 ? (uint64_t)v : -(uint64_t)v;
  u = (u + ((uint64_t)1 << (s - 1))) >> s;
  return v >= 0 ? (int64_t)u : -(int64_t)u;
}

/* A Q16 integer as idra_s: the identity in the fixed build, one multiply in
 * the float build (idra_from_q's generic ldexpf was a third of the cost of
 * a log-polar pass there). */
static inline idra_s from_q16(int32_t q) {
#if IDRA_SCALAR_FIXED
  return q;
#else
  return (float)q * (1.0f / 65536.0f);
#endif
}

/* Bytes per pixel of a format, 0 for an unknown one. */
static int channels_of(idra_pixel_format f) {
  return f == IDRA_PIXEL_RGB8 ? 3 : f == IDRA_PIXEL_GRAY8 ? 1 : f == IDRA_PIXEL_RGB565 ? 2 : 0;
}

idra_image idra_image_packed(const uint8_t *data, uint16_t width, uint16_t height, idra_pixel_format format) {
  idra_image img = {data, width, height, (size_t)width * (size_t)(channels_of(format) ? channels_of(format) : 1),
                    format};
  return img;
}

/* A frame the map can read: known format, room for its rows, right size. */
static int check_image(const idra_image *img, uint16_t width, uint16_t height) {
  if (!img || !img->data) return IDRA_EINVAL;
  int ch = channels_of(img->format);
  if (!ch || img->width == 0 || img->height == 0 || img->stride < (size_t)img->width * (size_t)ch) return IDRA_EINVAL;
  if (img->width != width || img->height != height) return IDRA_EMISMATCH;
  return IDRA_OK;
}

/* ---- log-polar geometry ------------------------------------------------ */

static int geometry_valid(const idra_logpolar_params *p) {
  if (!p) return 0;
  if (p->width < 2 || p->height < 2 || p->width > IDRA_IMAGE_MAX_SIDE || p->height > IDRA_IMAGE_MAX_SIDE) return 0;
  if (p->rings < 1 || p->wedges < 1 || (uint32_t)p->rings * p->wedges > IDRA_LOGPOLAR_MAX_CELLS) return 0;
  if (!(p->r_inner > 0) || !(p->r_outer >= p->r_inner) || p->r_outer > idra_from_int(IDRA_IMAGE_MAX_SIDE)) return 0;
  if (p->rings == 1 && p->r_outer != p->r_inner) return 0;
  return 1;
}

static int logpolar_params_valid(const idra_logpolar_params *p) {
  if (!geometry_valid(p)) return 0;
  if (p->contrast != IDRA_CONTRAST_NONE && p->contrast != IDRA_CONTRAST_MINMAX) return 0;
  if (p->contrast == IDRA_CONTRAST_MINMAX && !(p->contrast_floor > 0 && p->contrast_floor <= IDRA_ONE)) return 0;
  return 1;
}

idra_logpolar_params idra_logpolar_default_params(uint16_t width, uint16_t height) {
  idra_logpolar_params p = {width, height, IDRA_LOGPOLAR_DEFAULT_RINGS, IDRA_LOGPOLAR_DEFAULT_WEDGES,
                            IDRA_ONE, idra_div_int(idra_from_int(height), 2), IDRA_CONTRAST_NONE, IDRA_C(0.1)};
  return p;
}

idra_s idra_logpolar_ring_radius(const idra_logpolar_params *p, uint16_t ring) {
  if (p->rings <= 1 || ring == 0) return p->r_inner;
  if (ring >= p->rings - 1) return p->r_outer;
  /* exp(log r_in + (log r_out - log r_in) i / (R-1)): logs of each radius
   * separately, so a large ratio cannot saturate. */
  idra_s lin = idra_log(p->r_inner), lout = idra_log(p->r_outer);
  idra_s t = idra_div_int(idra_from_int(ring), (int32_t)(p->rings - 1));
  return idra_exp(idra_add(lin, idra_mul(idra_sub(lout, lin), t)));
}

/* The sample point of cell (ring, wedge), px (see the header's convention). */
/* The frame centre, px (pixel centres at integers). */
static void frame_centre(const idra_logpolar_params *p, idra_s *cx, idra_s *cy) {
  *cx = idra_div_int(idra_from_int(p->width - 1), 2);
  *cy = idra_div_int(idra_from_int(p->height - 1), 2);
}

/* The offset of cell (ring, wedge)'s sample point from the frame centre, px. */
static void cell_offset(const idra_logpolar_params *p, uint16_t ring, uint16_t wedge, idra_s *dx, idra_s *dy) {
  idra_s r = idra_logpolar_ring_radius(p, ring);
  idra_s theta = idra_mul(IDRA_TWO_PI, idra_div_int(idra_from_int(wedge), (int32_t)p->wedges));
  *dx = idra_mul(r, idra_cos(theta));
  *dy = idra_mul(r, idra_sin(theta));
}

static void cell_point(const idra_logpolar_params *p, uint16_t ring, uint16_t wedge, idra_s *x, idra_s *y) {
  idra_s cx, cy, dx, dy;
  frame_centre(p, &cx, &cy);
  cell_offset(p, ring, wedge, &dx, &dy);
  *x = idra_add(cx, dx);
  *y = idra_add(cy, dy);
}

/* floor(v) for v >= -2^14 as an integer, with frac = v - floor(v) in [0, 1]. */
static int32_t split_floor(idra_s v, idra_s *frac) {
  /* round(v - 1/2) is floor(v), or floor(v) - 1 when v is an integer <= 0
   * (ties go away from zero): the fraction then comes out as exactly 1. */
  int32_t i = idra_to_int(idra_sub(v, IDRA_HALF));
  *frac = idra_sub(v, idra_from_int(i));
  return i;
}

/* Bilinear tap of point (x, y) with the frame edge replicated: clamping the
 * point into [0, W-1] x [0, H-1] is exactly that for bilinear weights. */
static void bilinear_tap(idra_s x, idra_s y, uint16_t width, uint16_t height, idra_logpolar_tap *t) {
  x = idra_clamp(x, 0, idra_from_int(width - 1));
  y = idra_clamp(y, 0, idra_from_int(height - 1));
  idra_s fx_s, fy_s;
  int32_t x0 = split_floor(x, &fx_s), y0 = split_floor(y, &fy_s);
  /* x = 0 can come back as floor -1 with fraction 1; x = W-1 has no right
   * neighbour: both move to the inner cell with the weight on the edge tap. */
  if (x0 < 0 || x0 > width - 2) {
    x0 = x0 < 0 ? 0 : width - 2;
    fx_s = idra_sub(x, idra_from_int(x0));
  }
  if (y0 < 0 || y0 > height - 2) {
    y0 = y0 < 0 ? 0 : height - 2;
    fy_s = idra_sub(y, idra_from_int(y0));
  }
  int32_t fx = idra_to_int(idra_mul_int(fx_s, BILINEAR_ONE)), fy = idra_to_int(idra_mul_int(fy_s, BILINEAR_ONE));
  if (fx < 0) fx = 0;
  if (fx > BILINEAR_ONE) fx = BILINEAR_ONE;
  if (fy < 0) fy = 0;
  if (fy > BILINEAR_ONE) fy = BILINEAR_ONE;
  /* Weights that sum to exactly 2^12 and are never negative. */
  int32_t w11 = (fx * fy + BILINEAR_ONE / 2) >> BILINEAR_BITS;
  t->x0 = (uint16_t)x0;
  t->y0 = (uint16_t)y0;
  t->w[0] = (uint16_t)(BILINEAR_ONE - fx - fy + w11);
  t->w[1] = (uint16_t)(fx - w11);
  t->w[2] = (uint16_t)(fy - w11);
  t->w[3] = (uint16_t)w11;
}

/* The pixel box of the inner rings (see idra_logpolar): rings 0..rings-1
 * read through a box_w x box_h box at (box_x, box_y). Depends on the
 * parameters only, so idra_logpolar_bytes sizes it exactly. */
typedef struct box_layout {
  uint16_t rings;
  int32_t x, y, w, h;
} box_layout;

/* The box around the taps of rings 0..k-1 (k >= 1): ring k-1's disk, with
 * a pixel of margin for the rounding of the sample points and one for the
 * right and lower taps, clamped to the frame (as the taps are). */
static void box_of_rings(const idra_logpolar_params *p, uint16_t k, box_layout *b) {
  idra_s r = idra_logpolar_ring_radius(p, (uint16_t)(k - 1)), frac;
  idra_s cx = idra_div_int(idra_from_int(p->width - 1), 2), cy = idra_div_int(idra_from_int(p->height - 1), 2);
  int32_t x0 = split_floor(idra_sub(cx, r), &frac) - 1, x1 = split_floor(idra_add(cx, r), &frac) + 2;
  int32_t y0 = split_floor(idra_sub(cy, r), &frac) - 1, y1 = split_floor(idra_add(cy, r), &frac) + 2;
  x0 = x0 < 0 ? 0 : x0;
  y0 = y0 < 0 ? 0 : y0;
  x1 = x1 > p->width - 1 ? p->width - 1 : x1;
  y1 = y1 > p->height - 1 ? p->height - 1 : y1;
  b->rings = k;
  b->x = x0;
  b->y = y0;
  b->w = x1 - x0 + 1;
  b->h = y1 - y0 + 1;
}

/* Rings join the box from the centre while each adds no more pixels to it
 * than it has taps (converting a box pixel costs about what reading one tap
 * directly does; the box's cells then cost a quarter of that per tap). */
static void box_layout_of(const idra_logpolar_params *p, box_layout *b) {
  memset(b, 0, sizeof *b);
  uint32_t area = 0, ring_taps = 4u * p->wedges;
  for (uint16_t k = 1; k <= p->rings; k++) {
    box_layout t;
    box_of_rings(p, k, &t);
    uint32_t a = (uint32_t)t.w * (uint32_t)t.h;
    if (a - area > ring_taps) break; /* boxes grow with k: a >= area */
    *b = t;
    area = a;
  }
}

size_t idra_logpolar_bytes(const idra_logpolar_params *params) {
  if (!logpolar_params_valid(params)) return 0;
  size_t total = 0, cells = (size_t)params->rings * params->wedges;
  box_layout b;
  box_layout_of(params, &b);
  if (idra_arena_size_add(&total, cells * sizeof(idra_logpolar_tap), 4) != IDRA_OK ||
      idra_arena_size_add(&total, 256 * sizeof(uint32_t), 4) != IDRA_OK ||
      (b.rings && idra_arena_size_add(&total, (size_t)b.w * (size_t)b.h * 2 * sizeof(uint32_t), 4) != IDRA_OK))
    return 0;
  return total;
}

/* 1 if every tap of the first n cells lies inside the box. */
static int taps_in_box(const idra_logpolar_tap *taps, size_t n, const box_layout *b) {
  for (size_t c = 0; c < n; c++)
    if (taps[c].x0 < b->x || taps[c].x0 + 1 >= b->x + b->w || taps[c].y0 < b->y || taps[c].y0 + 1 >= b->y + b->h)
      return 0;
  return 1;
}

int idra_logpolar_init(idra_logpolar *lp, const idra_logpolar_params *params, idra_arena *arena) {
  if (!lp || !arena || !logpolar_params_valid(params)) return IDRA_EINVAL;
  idra_arena_mark_t mark = idra_arena_mark(arena);
  size_t cells = (size_t)params->rings * params->wedges;
  box_layout b;
  box_layout_of(params, &b);
  idra_logpolar_tap *taps = idra_arena_alloc(arena, cells * sizeof *taps, 4);
  uint32_t *recip = idra_arena_alloc(arena, 256 * sizeof *recip, 4);
  uint32_t *box = b.rings ? idra_arena_zalloc(arena, (size_t)b.w * (size_t)b.h * 2 * sizeof *box, 4) : NULL;
  if (!taps || !recip || (b.rings && !box)) {
    idra_arena_reset(arena, mark);
    return IDRA_ENOMEM;
  }
  for (uint16_t i = 0; i < params->rings; i++)
    for (uint16_t j = 0; j < params->wedges; j++) {
      idra_s x, y;
      cell_point(params, i, j, &x, &y);
      bilinear_tap(x, y, params->width, params->height, &taps[(size_t)i * params->wedges + j]);
    }
  recip[0] = 0;
  for (uint32_t v = 1; v < 256; v++) recip[v] = ((1u << 24) + v / 2) / v;
  lp->params = *params;
  lp->taps = taps;
  lp->sat_recip = recip;
  /* The margin keeps every inner tap inside the box; should one not be,
   * every cell reads its pixels directly (same values, slower). */
  size_t inner = (size_t)b.rings * params->wedges;
  lp->box_cells = taps_in_box(taps, inner, &b) ? (uint32_t)inner : 0;
  lp->box_x = (uint16_t)b.x;
  lp->box_y = (uint16_t)b.y;
  lp->box_w = (uint16_t)b.w;
  lp->box_h = (uint16_t)b.h;
  lp->box = box;
  return IDRA_OK;
}

size_t idra_logpolar_len(const idra_logpolar *lp) { return lp ? (size_t)lp->params.rings * lp->params.wedges : 0; }

static void contrast_minmax(idra_s *out, size_t n, idra_s floor) {
  idra_s mn = out[0], mx = out[0];
  for (size_t c = 1; c < n; c++) {
    mn = idra_min(mn, out[c]);
    mx = idra_max(mx, out[c]);
  }
  idra_s scale = idra_div(IDRA_ONE, idra_max(idra_sub(mx, mn), floor));
  for (size_t c = 0; c < n; c++) out[c] = idra_clamp(idra_mul(idra_sub(out[c], mn), scale), 0, IDRA_ONE);
}

/* The first tap of cell c and the row stride, for the passes below. */
#define TAP_PIXEL(t, step) (img->data + (size_t)(t)->y0 * st + (size_t)(t)->x0 * (step))

/* Interpolated luma of one cell of an RGB frame, Q16. */
static inline int32_t gray_cell(const idra_logpolar_tap *t, const uint8_t *p, size_t st) {
  uint64_t acc = t->w[0] * pack_rgb(p) + t->w[1] * pack_rgb(p + 3) + t->w[2] * pack_rgb(p + st) +
                 t->w[3] * pack_rgb(p + st + 3);
  return luma_packed(acc, BILINEAR_BITS);
}

static void gray_pass_gray(const idra_logpolar *lp, const idra_image *img, idra_s *out) {
  const size_t cells = idra_logpolar_len(lp), st = img->stride;
  for (size_t c = 0; c < cells; c++) {
    const idra_logpolar_tap *t = &lp->taps[c];
    const uint8_t *p = TAP_PIXEL(t, 1);
    uint64_t acc = (uint64_t)(t->w[0] * p[0] + t->w[1] * p[1] + t->w[2] * p[st] + t->w[3] * p[st + 1]);
    out[c] = from_q16((int32_t)((acc * LUMA_KSUM + (UINT64_C(1) << 25)) >> 26));
  }
}

/* Saturation is not linear: per tap, then interpolated (as OpenCV's
 * cvtColor followed by warpPolar). Sums below 2^12 * 2^16. */
static inline int32_t sat_cell(const idra_logpolar_tap *t, const uint8_t *p, size_t st, const uint32_t *recip) {
  int32_t acc = t->w[0] * saturation_rgb(p, recip) + t->w[1] * saturation_rgb(p + 3, recip) +
                t->w[2] * saturation_rgb(p + st, recip) + t->w[3] * saturation_rgb(p + st + 3, recip);
  return (acc + BILINEAR_ONE / 2) >> BILINEAR_BITS;
}

/* Luma sum and saturation of every box pixel (saturation only if asked). */
static void box_fill(const idra_logpolar *lp, const idra_image *img, int want_sat) {
  const uint32_t *recip = lp->sat_recip;
  const size_t w = lp->box_w, h = lp->box_h, st = img->stride;
  const uint8_t *row = img->data + (size_t)lp->box_y * st + (size_t)lp->box_x * 3;
  uint32_t *v = lp->box;
  for (size_t y = 0; y < h; y++, row += st, v += 2 * w) {
    if (want_sat)
      for (size_t x = 0; x < w; x++) {
        v[2 * x] = luma_sum(row + 3 * x);
        v[2 * x + 1] = (uint32_t)saturation_rgb(row + 3 * x, recip);
      }
    else
      for (size_t x = 0; x < w; x++) v[2 * x] = luma_sum(row + 3 * x);
  }
}

/* The box's cells (the first `inner` taps) from the converted box pixels,
 * whatever the frame's pixel format: returns inner. */
static size_t box_taps(const idra_logpolar_tap *taps, const uint32_t *box, size_t bw, size_t origin, size_t inner,
                       idra_s *gray, idra_s *sat) {
  const size_t row = 2 * bw;
  for (size_t c = 0; c < inner; c++) {
    const idra_logpolar_tap t = taps[c];
    const uint32_t *a = box + 2 * ((size_t)t.y0 * bw + t.x0 - origin), *b = a + row;
    if (gray) {
      uint64_t y = (uint64_t)t.w[0] * a[0] + (uint64_t)t.w[1] * a[2] + (uint64_t)t.w[2] * b[0] + (uint64_t)t.w[3] * b[2];
      gray[c] = from_q16(luma_round(y, BILINEAR_BITS));
    }
    if (sat) {
      uint32_t q = t.w[0] * a[1] + t.w[1] * a[3] + t.w[2] * b[1] + t.w[3] * b[3];
      sat[c] = from_q16((int32_t)((q + BILINEAR_ONE / 2) >> BILINEAR_BITS));
    }
  }
  return inner;
}

/* Gray and/or saturation (either may be NULL) of an RGB frame: the box's
 * cells from the converted box pixels, the rest from their own taps. Both
 * give exactly the values of the per-tap formulas above. The map's fields
 * are read into locals first: the output stores could alias them. */
static void rgb8_pass(idra_logpolar *lp, const idra_image *img, idra_s *gray, idra_s *sat) {
  const size_t cells = idra_logpolar_len(lp), st = img->stride, inner = lp->box_cells;
  const idra_logpolar_tap *taps = lp->taps;
  const uint32_t *recip = lp->sat_recip;
  const uint8_t *data = img->data;
  size_t c = 0;
  if (inner) {
    box_fill(lp, img, sat != NULL);
    c = box_taps(taps, lp->box, lp->box_w, (size_t)lp->box_y * lp->box_w + lp->box_x, inner, gray, sat);
  }
  for (; c < cells; c++) {
    const idra_logpolar_tap t = taps[c];
    const uint8_t *p = data + (size_t)t.y0 * st + (size_t)t.x0 * 3;
    if (gray) gray[c] = from_q16(gray_cell(&t, p, st));
    if (sat) sat[c] = from_q16(sat_cell(&t, p, st, recip));
  }
}

/* The same passes on an RGB565 frame, each pixel widened (rgb565_widen):
 * one generic copy whose is565 is a constant at every call. The RGB8 pass
 * keeps its own plain functions above: at -O0 (debug and sanitizer
 * builds) the generic copy ran the RGB8 pass at half speed. */
/* Interpolated luma of one cell, Q16. */
static inline int32_t gray_cell_px(const idra_logpolar_tap *t, const uint8_t *p, size_t st, int is565) {
  const size_t px = is565 ? 2 : 3;
  uint64_t acc = t->w[0] * pack_px(p, is565) + t->w[1] * pack_px(p + px, is565) + t->w[2] * pack_px(p + st, is565) +
                 t->w[3] * pack_px(p + st + px, is565);
  return luma_packed(acc, BILINEAR_BITS);
}

/* Saturation is not linear: per tap, then interpolated (as OpenCV's
 * cvtColor followed by warpPolar). Sums below 2^12 * 2^16. */
static inline int32_t sat_cell_px(const idra_logpolar_tap *t, const uint8_t *p, size_t st, const uint32_t *recip,
                               int is565) {
  const size_t px = is565 ? 2 : 3;
  int32_t acc = t->w[0] * saturation_px(p, recip, is565) + t->w[1] * saturation_px(p + px, recip, is565) +
                t->w[2] * saturation_px(p + st, recip, is565) + t->w[3] * saturation_px(p + st + px, recip, is565);
  return (acc + BILINEAR_ONE / 2) >> BILINEAR_BITS;
}

/* Luma sum and saturation of every box pixel (saturation only if asked). */
static inline void box_fill_px(const idra_logpolar *lp, const idra_image *img, int want_sat, int is565) {
  const uint32_t *recip = lp->sat_recip;
  const size_t w = lp->box_w, h = lp->box_h, st = img->stride, px = is565 ? 2 : 3;
  const uint8_t *row = img->data + (size_t)lp->box_y * st + (size_t)lp->box_x * px;
  uint32_t *v = lp->box;
  for (size_t y = 0; y < h; y++, row += st, v += 2 * w) {
    if (want_sat)
      for (size_t x = 0; x < w; x++) {
        v[2 * x] = luma_sum_px(row + px * x, is565);
        v[2 * x + 1] = (uint32_t)saturation_px(row + px * x, recip, is565);
      }
    else
      for (size_t x = 0; x < w; x++) v[2 * x] = luma_sum_px(row + px * x, is565);
  }
}

/* Gray and/or saturation (either may be NULL) of an RGB frame: the box's
 * cells from the converted box pixels, the rest from their own taps. Both
 * give exactly the values of the per-tap formulas above. The map's fields
 * are read into locals first: the output stores could alias them. */
static inline __attribute__((always_inline)) void rgb_pass_of(idra_logpolar *lp, const idra_image *img, idra_s *gray,
                                                               idra_s *sat, const int is565) {
  const size_t cells = idra_logpolar_len(lp), st = img->stride, inner = lp->box_cells, px = is565 ? 2 : 3;
  const idra_logpolar_tap *taps = lp->taps;
  const uint32_t *recip = lp->sat_recip;
  const uint8_t *data = img->data;
  size_t c = 0;
  if (inner) {
    box_fill_px(lp, img, sat != NULL, is565);
    c = box_taps(taps, lp->box, lp->box_w, (size_t)lp->box_y * lp->box_w + lp->box_x, inner, gray, sat);
  }
  for (; c < cells; c++) {
    const idra_logpolar_tap t = taps[c];
    const uint8_t *p = data + (size_t)t.y0 * st + (size_t)t.x0 * px;
    /* both from the pixels before either store: a store through an output
     * could alias the frame's bytes, and the pixels would be widened again
     * (172k against 166k M4 instructions a frame; RGB8 runs faster in the
     * other order) */
    const int32_t g = gray ? gray_cell_px(&t, p, st, is565) : 0, v = sat ? sat_cell_px(&t, p, st, recip, is565) : 0;
    if (gray) gray[c] = from_q16(g);
    if (sat) sat[c] = from_q16(v);
  }
}

/* The pass of an RGB8 or RGB565 frame. */
static void rgb_pass(idra_logpolar *lp, const idra_image *img, idra_s *gray, idra_s *sat) {
  if (img->format == IDRA_PIXEL_RGB565)
    rgb_pass_of(lp, img, gray, sat, 1);
  else
    rgb8_pass(lp, img, gray, sat);
}

int idra_logpolar_gray(idra_logpolar *lp, const idra_image *img, idra_s *out) {
  if (!lp || !out || !lp->taps) return IDRA_EINVAL;
  int rc = check_image(img, lp->params.width, lp->params.height);
  if (rc != IDRA_OK) return rc;
  const size_t cells = idra_logpolar_len(lp);
  if (img->format == IDRA_PIXEL_GRAY8)
    gray_pass_gray(lp, img, out);
  else
    rgb_pass(lp, img, out, NULL);
  if (lp->params.contrast == IDRA_CONTRAST_MINMAX) contrast_minmax(out, cells, lp->params.contrast_floor);
  return IDRA_OK;
}

int idra_logpolar_saturation(idra_logpolar *lp, const idra_image *img, idra_s *out) {
  if (!lp || !out || !lp->taps) return IDRA_EINVAL;
  int rc = check_image(img, lp->params.width, lp->params.height);
  if (rc != IDRA_OK) return rc;
  const size_t cells = idra_logpolar_len(lp);
  if (img->format == IDRA_PIXEL_GRAY8) { /* no colour, no saturation */
    for (size_t c = 0; c < cells; c++) out[c] = 0;
    return IDRA_OK;
  }
  rgb_pass(lp, img, NULL, out);
  return IDRA_OK;
}

int idra_logpolar_gray_saturation(idra_logpolar *lp, const idra_image *img, idra_s *gray, idra_s *sat) {
  if (!lp || !gray || !sat || !lp->taps) return IDRA_EINVAL;
  int rc = check_image(img, lp->params.width, lp->params.height);
  if (rc != IDRA_OK) return rc;
  if (img->format == IDRA_PIXEL_GRAY8) {
    rc = idra_logpolar_gray(lp, img, gray);
    return rc == IDRA_OK ? idra_logpolar_saturation(lp, img, sat) : rc;
  }
  const size_t cells = idra_logpolar_len(lp);
  rgb_pass(lp, img, gray, sat);
  if (lp->params.contrast == IDRA_CONTRAST_MINMAX) contrast_minmax(gray, cells, lp->params.contrast_floor);
  return IDRA_OK;
}

/* ---- angular spectrum --------------------------------------------------- */

/* Anti-alias filter of the 2x decimation: the binomial [1 5 10 10 5 1] / 32,
 * centred between its middle taps, variance 5/4 px^2 per axis. */
#define DECIM_TAPS 6
#define DECIM_SHIFT 5
#define DECIM_VAR IDRA_C(1.25)
#define DECIM_SLOTS 8 /* ring of filtered rows, a power of two >= DECIM_TAPS */

static int spectrum_params_valid(const idra_lpspectrum_params *p) {
  if (!p || !geometry_valid(&p->geometry)) return 0;
  if (!(p->sigma >= IDRA_C(1.5) && p->sigma <= IDRA_C(6.0))) return 0;
  uint32_t max_h = p->geometry.wedges / 2u + 1u;
  if (max_h > IDRA_SPECTRUM_MAX_HARMONICS) max_h = IDRA_SPECTRUM_MAX_HARMONICS;
  if (p->harmonics < 1 || p->harmonics > max_h) return 0;
  if (p->channel != IDRA_SPECTRUM_LUMA && p->channel != IDRA_SPECTRUM_MIN_RGB) return 0;
  if (p->skip_low + 1u >= p->harmonics && p->skip_low > 0) return 0;
  if (!(p->recentre >= 0 && p->recentre <= p->geometry.r_outer)) return 0;
  if (p->size_rings > p->geometry.rings || (p->size_rings > 0 && p->size_inside >= p->size_rings)) return 0;
  if (p->size_rings == 0 && p->size_inside != 0) return 0;
  if (p->affine_max != 0 && !(p->affine_max >= IDRA_ONE && p->affine_max <= IDRA_C(2.0) && p->recentre > 0)) return 0;
  return p->gain > 0;
}

/* Half-resolution sigma: the decimation filter has variance DECIM_VAR px^2
 * per axis, the Gaussian on the half-res grid supplies the rest. */
static idra_s half_sigma(idra_s sigma) { return idra_div_int(idra_sqrt(idra_sub(idra_sq(sigma), DECIM_VAR)), 2); }

/* Window half-width h: the K = 2h + 1 taps centred on the nearest half-res
 * pixel reach at least h - 1/2 >= BLUR_REACH sigma_h on either side. The
 * window is symmetric about the sample, so truncation cannot shift it. */
#ifndef BLUR_REACH
#define BLUR_REACH IDRA_C(2.3)
#endif
static int32_t window_half(idra_s sigma_h) {
  idra_s span = idra_add(idra_mul(BLUR_REACH, sigma_h), IDRA_HALF);
  int32_t h = idra_to_int(span);
  if (idra_from_int(h) < span) h++;
  return h;
}

/* Nearest half-res pixel of full-res coordinate v and the phase of v from
 * it in 1/256 half-res px, in [-128, 128). (1/32 px phases left a
 * wedge-periodic position error of up to 1/32 px, a few 1e-3 on a shape's
 * blurred edge, which the log compression made visible.) Half-res pixel u averages full-res
 * pixels 2u and 2u+1 and sits at 2u + 1/2. */
static int32_t nearest_half(idra_s v, int32_t *phase) {
  idra_s f;
  idra_s hv = idra_div_int(idra_sub(v, IDRA_HALF), 2);
  int32_t i = split_floor(idra_add(hv, IDRA_HALF), &f); /* floor(hv + 1/2) */
  int32_t ph = idra_to_int(idra_mul_int(idra_sub(f, IDRA_HALF), BLUR_PHASES));
  if (ph >= BLUR_PHASES / 2) {
    ph -= BLUR_PHASES;
    i++;
  }
  if (ph < -BLUR_PHASES / 2) {
    ph += BLUR_PHASES;
    i--;
  }
  *phase = ph;
  return i;
}

/* The K x K window of one sample point: origin (u0, v0) on the half-res
 * grid and phase indices 0..255 (phase + 128). */
static void blur_window(idra_s x, idra_s y, int32_t h, int32_t *u0, int32_t *v0, uint8_t *px, uint8_t *py) {
  int32_t ph;
  *u0 = nearest_half(x, &ph) - h;
  *px = (uint8_t)(ph + BLUR_PHASES / 2);
  *v0 = nearest_half(y, &ph) - h;
  *py = (uint8_t)(ph + BLUR_PHASES / 2);
}

typedef struct spectrum_layout {
  int32_t h, u_min, v_min, u_max, v_max;
  int32_t reach, u_c, v_c; /* recentre radius (half-res px) and the half-res pixel nearest the frame centre */
} spectrum_layout;

/* The sample point of cell (ring, wedge) pushed out from the frame centre by
 * affine_max (a window through the moments lies at most that far out). */
static void reach_point(const idra_lpspectrum_params *p, uint16_t ring, uint16_t wedge, idra_s *x, idra_s *y) {
  const idra_s out = p->affine_max == 0 ? IDRA_ONE : p->affine_max; /* 0 or 1 .. 2 (params check) */
  idra_s cx, cy, dx, dy;
  frame_centre(&p->geometry, &cx, &cy);
  cell_offset(&p->geometry, ring, wedge, &dx, &dy);
  *x = idra_add(cx, idra_mul(out, dx));
  *y = idra_add(cy, idra_mul(out, dy));
}

/* The sampling matrix back to the identity (no moments, or round ones). */
static void warp_identity(idra_lpspectrum *sp) {
  sp->warp[0] = sp->warp[3] = IDRA_ONE;
  sp->warp[1] = sp->warp[2] = 0;
}

/* Bounding box of every window on the half-res grid, widened by the
 * recentring reach on every side (the windows move by up to that much)
 * and, through the moments (affine_max), by the stretch and a pixel. */
static void spectrum_layout_of(const idra_lpspectrum_params *p, spectrum_layout *l) {
  int32_t ph;
  l->h = window_half(half_sigma(p->sigma));
  l->reach = idra_to_int(idra_div_int(p->recentre, 2)); /* rounded: 2 px per half-res px */
  l->u_c = nearest_half(idra_div_int(idra_from_int(p->geometry.width - 1), 2), &ph);
  l->v_c = nearest_half(idra_div_int(idra_from_int(p->geometry.height - 1), 2), &ph);
  l->u_min = l->v_min = INT32_MAX;
  l->u_max = l->v_max = INT32_MIN;
  for (uint16_t i = 0; i < p->geometry.rings; i++)
    for (uint16_t j = 0; j < p->geometry.wedges; j++) {
      idra_s x, y;
      int32_t u0, v0;
      uint8_t px, py;
      reach_point(p, i, j, &x, &y);
      blur_window(x, y, l->h, &u0, &v0, &px, &py);
      if (u0 < l->u_min) l->u_min = u0;
      if (v0 < l->v_min) l->v_min = v0;
      if (u0 + 2 * l->h > l->u_max) l->u_max = u0 + 2 * l->h;
      if (v0 + 2 * l->h > l->v_max) l->v_max = v0 + 2 * l->h;
    }
  const int32_t margin = l->reach + (p->affine_max != 0);
  l->u_min -= margin, l->v_min -= margin, l->u_max += margin, l->v_max += margin;
}

static int spectrum_sizes(const idra_lpspectrum_params *p, const spectrum_layout *l, size_t *total) {
  size_t cells = (size_t)p->geometry.rings * p->geometry.wedges;
  size_t taps = (size_t)(2 * l->h + 1), su = (size_t)(l->u_max - l->u_min + 1), sv = (size_t)(l->v_max - l->v_min + 1);
  size_t scratch;
  if (taps > IDRA_SPECTRUM_MAX_TAPS) return IDRA_EINVAL;
  if (idra_size_mul(&scratch, su, sv) != IDRA_OK || idra_size_mul(&scratch, scratch, sizeof(int32_t)) != IDRA_OK)
    return IDRA_ERANGE;
  *total = 0;
  if (idra_arena_size_add(total, cells * sizeof(uint32_t), 4) != IDRA_OK ||
      idra_arena_size_add(total, cells * 2, 1) != IDRA_OK ||
      idra_arena_size_add(total, BLUR_PHASES * taps * sizeof(uint16_t), 2) != IDRA_OK ||
      idra_arena_size_add(total, 2 * (size_t)p->harmonics * p->geometry.wedges * sizeof(int16_t), 2) != IDRA_OK ||
      idra_arena_size_add(total, scratch, 4) != IDRA_OK ||
      idra_arena_size_add(total, (size_t)p->geometry.wedges * sizeof(int32_t), 4) != IDRA_OK ||
      (p->size_rings > 0 && idra_arena_size_add(total, cells * sizeof(int32_t), 4) != IDRA_OK) ||
      (p->affine_max != 0 && (idra_arena_size_add(total, 2 * cells * sizeof(idra_s), 4) != IDRA_OK ||
                              idra_arena_size_add(total, cells * sizeof(uint32_t), 4) != IDRA_OK ||
                              idra_arena_size_add(total, cells * 2, 1) != IDRA_OK)) ||
      idra_arena_size_add(total, (2 * su + DECIM_TAPS - 2) * sizeof(uint64_t), 8) != IDRA_OK ||
      idra_arena_size_add(total, DECIM_SLOTS * su * sizeof(uint64_t), 8) != IDRA_OK)
    return IDRA_ERANGE;
  return IDRA_OK;
}

idra_lpspectrum_params idra_lpspectrum_default_params(uint16_t width, uint16_t height) {
  idra_lpspectrum_params p = {idra_logpolar_default_params(width, height), IDRA_SPECTRUM_DEFAULT_SIGMA,
                              IDRA_SPECTRUM_DEFAULT_HARMONICS, IDRA_SPECTRUM_DEFAULT_GAIN, IDRA_SPECTRUM_LUMA, 0, 0, 0, 0, 0};
  return p;
}

size_t idra_lpspectrum_bytes(const idra_lpspectrum_params *params) {
  if (!spectrum_params_valid(params)) return 0;
  spectrum_layout l;
  spectrum_layout_of(params, &l);
  size_t total;
  return spectrum_sizes(params, &l, &total) == IDRA_OK ? total : 0;
}

/* Gaussian window weights for one phase index (sample at phase/256 - 1/2
 * half-res px from the window's centre tap), Q12, summing to exactly 4096
 * (the rounding residue goes to the largest tap). */
static void blur_weights(idra_s sigma_h, int32_t h, uint32_t phase, uint16_t *w) {
  int32_t taps = 2 * h + 1;
  idra_s g[IDRA_SPECTRUM_MAX_TAPS], sum = 0;
  idra_s f = idra_div_int(idra_from_int((int32_t)phase - BLUR_PHASES / 2), BLUR_PHASES);
  for (int32_t a = 0; a < taps; a++) {
    idra_s z = idra_div(idra_sub(idra_from_int(a - h), f), sigma_h);
    g[a] = idra_exp(idra_neg(idra_mul(idra_sq(z), IDRA_HALF)));
    sum = idra_add(sum, g[a]);
  }
  int32_t total = 0, big = 0;
  for (int32_t a = 0; a < taps; a++) {
    int32_t v = idra_to_int(idra_mul_int(idra_div(g[a], sum), BLUR_ONE));
    w[a] = (uint16_t)(v < 0 ? 0 : v);
    total += w[a];
    if (w[a] > w[big]) big = a;
  }
  w[big] = (uint16_t)(w[big] + (BLUR_ONE - total));
}

int idra_lpspectrum_init(idra_lpspectrum *sp, const idra_lpspectrum_params *params, idra_arena *arena) {
  if (!sp || !arena || !spectrum_params_valid(params)) return IDRA_EINVAL;
  spectrum_layout l;
  spectrum_layout_of(params, &l);
  size_t total;
  int rc = spectrum_sizes(params, &l, &total);
  if (rc != IDRA_OK) return rc;
  const idra_logpolar_params *g = &params->geometry;
  size_t cells = (size_t)g->rings * g->wedges, taps = (size_t)(2 * l.h + 1);
  size_t su = (size_t)(l.u_max - l.u_min + 1), sv = (size_t)(l.v_max - l.v_min + 1);
  idra_arena_mark_t mark = idra_arena_mark(arena);
  uint32_t *origin = idra_arena_alloc(arena, cells * sizeof(uint32_t), 4);
  uint8_t *phase = idra_arena_alloc(arena, cells * 2, 1);
  uint16_t *weights = idra_arena_alloc(arena, BLUR_PHASES * taps * sizeof(uint16_t), 2);
  int16_t *dft = idra_arena_alloc(arena, 2 * (size_t)params->harmonics * g->wedges * sizeof(int16_t), 2);
  int32_t *scratch = idra_arena_alloc(arena, su * sv * sizeof(int32_t), 4);
  int32_t *ring = idra_arena_alloc(arena, (size_t)g->wedges * sizeof(int32_t), 4);
  int32_t *map = params->size_rings > 0 ? idra_arena_alloc(arena, cells * sizeof(int32_t), 4) : NULL;
  const int affine = params->affine_max != 0;
  idra_s *base = affine ? idra_arena_alloc(arena, 2 * cells * sizeof(idra_s), 4) : NULL;
  uint32_t *w_origin = affine ? idra_arena_alloc(arena, cells * sizeof(uint32_t), 4) : NULL;
  uint8_t *w_phase = affine ? idra_arena_alloc(arena, cells * 2, 1) : NULL;
  uint64_t *luma_row = idra_arena_alloc(arena, (2 * su + DECIM_TAPS - 2) * sizeof(uint64_t), 8);
  uint64_t *binom_rows = idra_arena_alloc(arena, DECIM_SLOTS * su * sizeof(uint64_t), 8);
  if (!origin || !phase || !weights || !dft || !scratch || !ring || !luma_row || !binom_rows ||
      (params->size_rings > 0 && !map) || (affine && (!base || !w_origin || !w_phase))) {
    idra_arena_reset(arena, mark);
    return IDRA_ENOMEM;
  }
  for (uint16_t i = 0; i < g->rings; i++)
    for (uint16_t j = 0; j < g->wedges; j++) {
      size_t c = (size_t)i * g->wedges + j;
      idra_s x, y;
      int32_t u0, v0;
      cell_point(g, i, j, &x, &y);
      blur_window(x, y, l.h, &u0, &v0, &phase[2 * c], &phase[2 * c + 1]);
      origin[c] = (uint32_t)((size_t)(v0 - l.v_min) * su + (size_t)(u0 - l.u_min));
      if (affine) cell_offset(g, i, j, &base[2 * c], &base[2 * c + 1]);
    }
  idra_s sigma_h = half_sigma(params->sigma);
  for (uint32_t ph = 0; ph < BLUR_PHASES; ph++) blur_weights(sigma_h, l.h, ph, weights + ph * taps);
  /* cos and sin of 2 pi k j / N, from the exact residue k j mod N. */
  size_t hn = (size_t)params->harmonics * g->wedges;
  for (uint32_t k = 0; k < params->harmonics; k++)
    for (uint32_t j = 0; j < g->wedges; j++) {
      uint32_t m = (k * j) % g->wedges;
      idra_s theta = idra_mul(IDRA_TWO_PI, idra_div_int(idra_from_int((int32_t)m), (int32_t)g->wedges));
      dft[k * g->wedges + j] = (int16_t)idra_to_int(idra_mul_int(idra_cos(theta), DFT_ONE));
      dft[hn + k * g->wedges + j] = (int16_t)idra_to_int(idra_mul_int(idra_sin(theta), DFT_ONE));
    }
  sp->params = *params;
  sp->taps = (uint16_t)taps;
  sp->u_min = l.u_min;
  sp->v_min = l.v_min;
  sp->su = (uint16_t)su;
  sp->sv = (uint16_t)sv;
  sp->origin = origin;
  sp->phase = phase;
  sp->weights = weights;
  sp->dft = dft;
  sp->scratch = scratch;
  sp->reach = l.reach;
  sp->cu = l.u_c - l.u_min;
  sp->cv = l.v_c - l.v_min;
  sp->shift_u = sp->shift_v = 0;
  sp->ring = ring;
  sp->map = map;
  sp->edge = 0;
  sp->base = base;
  sp->w_origin = w_origin;
  sp->w_phase = w_phase;
  warp_identity(sp);
  frame_centre(g, &sp->at[0], &sp->at[1]);
  sp->luma_row = luma_row;
  sp->binom_rows = binom_rows;
  return IDRA_OK;
}

size_t idra_lpspectrum_params_len(const idra_lpspectrum_params *params) {
  if (!spectrum_params_valid(params)) return 0;
  size_t rings = params->size_rings > 0 ? params->size_rings : params->geometry.rings;
  return rings * (size_t)(params->harmonics - params->skip_low);
}

size_t idra_lpspectrum_len(const idra_lpspectrum *sp) { return sp ? idra_lpspectrum_params_len(&sp->params) : 0; }

static inline int32_t clamp_i32(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : v > hi ? hi : v; }

/* Single-channel input (a GRAY8 frame, or min(R, G, B) of an RGB one):
 * the three packed fields would hold the same value F, so one 32-bit field
 * carries the sums instead (F <= 255 * 2^10 after both passes) and
 * luma_packed's result is luma_round(F * LUMA_KSUM): the same values as
 * the packed path, in 32-bit arithmetic (a Cortex-M4 adds 64 bits in two
 * instructions). */
static inline uint32_t min_rgb(const uint8_t *p) {
  uint8_t m = p[0] < p[1] ? p[0] : p[1];
  return m < p[2] ? m : p[2];
}
static inline uint32_t min_px(const uint8_t *p, int is565) {
  uint8_t c[3];
  if (!is565) return min_rgb(p);
  rgb565_widen(p, c);
  return min_rgb(c);
}

static int single_channel(const idra_lpspectrum *sp, const idra_image *img) {
  return img->format == IDRA_PIXEL_GRAY8 || sp->params.channel == IDRA_SPECTRUM_MIN_RGB;
}

/* The binomial 1 5 10 10 5 1 over a widened row, every other column: su
 * outputs from 2 su + 4 inputs. One-channel rows sum in 32 bits, packed
 * channel rows in 64. */
static void decimate_taps32(const uint32_t *l, int32_t su, uint32_t *d) {
  for (int32_t u = 0; u < su; u++) {
    const uint32_t *q = l + 2 * u;
    d[u] = q[0] + q[5] + 5 * (q[1] + q[4]) + 10 * (q[2] + q[3]);
  }
}

static void decimate_taps64(const uint64_t *l, int32_t su, uint64_t *d) {
  for (int32_t u = 0; u < su; u++) {
    const uint64_t *q = l + 2 * u;
    d[u] = q[0] + q[5] + 5 * (q[1] + q[4]) + 10 * (q[2] + q[3]);
  }
}

/* Full-res row y (clamped into the frame) at the columns the decimation
 * needs (clamped), filtered horizontally at stride 2 into dst[0..su):
 * dst[u] is centred on x = 2u + 1/2. The filter is linear, so it runs on
 * packed RGB and luma is taken once per half-res pixel; fields stay below
 * 255 * 2^10 < 2^21. Single-channel input: one uint32_t per pixel in dst. */
static inline __attribute__((always_inline)) void decimate_row_of(const idra_lpspectrum *sp, const idra_image *img,
                                                                   int32_t y, uint64_t *dst, const int is565) {
  const int32_t w1 = sp->params.geometry.width - 1, h1 = sp->params.geometry.height - 1;
  const int rgb = img->format != IDRA_PIXEL_GRAY8;
  const size_t px = is565 ? 2 : 3;
  const uint8_t *row = img->data + (size_t)clamp_i32(y, 0, h1) * img->stride;
  const int32_t x_first = 2 * sp->u_min - (DECIM_TAPS / 2 - 1), n = 2 * (int32_t)sp->su + DECIM_TAPS - 2;
  /* Columns left of, inside and right of the frame: only the edges clamp. */
  const int32_t t_in = clamp_i32(-x_first, 0, n), t_out = clamp_i32(w1 + 1 - x_first, t_in, n);
  if (single_channel(sp, img)) {
    uint32_t *l = (uint32_t *)sp->luma_row, *d = (uint32_t *)dst;
    for (int32_t t = 0; t < n; t++) {
      if (t == t_in && rgb) { /* the interior in one straight run; min(R, G, B) is not linear: per pixel */
        const uint8_t *p = row + (size_t)(x_first + t) * px;
        for (; t < t_out; t++, p += px) l[t] = min_px(p, is565);
        if (t == n) break;
      }
      int32_t x = clamp_i32(x_first + t, 0, w1);
      l[t] = rgb ? min_px(row + (size_t)x * px, is565) : row[x];
    }
    decimate_taps32(l, (int32_t)sp->su, d);
    return;
  }
  uint64_t *l = sp->luma_row;
  for (int32_t t = 0; t < n; t++) {
    if (t == t_in) { /* the interior in one straight run */
      const uint8_t *p = row + (size_t)(x_first + t) * px;
      for (; t < t_out; t++, p += px) l[t] = pack_px(p, is565);
      if (t == n) break;
    }
    l[t] = pack_px(row + (size_t)clamp_i32(x_first + t, 0, w1) * px, is565);
  }
  decimate_taps64(l, (int32_t)sp->su, dst);
}

static void decimate_row_rgb8(const idra_lpspectrum *sp, const idra_image *img, int32_t y, uint64_t *dst) {
  const int32_t w1 = sp->params.geometry.width - 1, h1 = sp->params.geometry.height - 1;
  const int rgb = img->format == IDRA_PIXEL_RGB8;
  const uint8_t *row = img->data + (size_t)clamp_i32(y, 0, h1) * img->stride;
  const int32_t x_first = 2 * sp->u_min - (DECIM_TAPS / 2 - 1), n = 2 * (int32_t)sp->su + DECIM_TAPS - 2;
  /* Columns left of, inside and right of the frame: only the edges clamp. */
  const int32_t t_in = clamp_i32(-x_first, 0, n), t_out = clamp_i32(w1 + 1 - x_first, t_in, n);
  if (single_channel(sp, img)) {
    uint32_t *l = (uint32_t *)sp->luma_row, *d = (uint32_t *)dst;
    for (int32_t t = 0; t < n; t++) {
      if (t == t_in && rgb) { /* the interior in one straight run; min(R, G, B) is not linear: per pixel */
        const uint8_t *p = row + (size_t)(x_first + t) * 3;
        for (; t < t_out; t++, p += 3) l[t] = min_rgb(p);
        if (t == n) break;
      }
      int32_t x = clamp_i32(x_first + t, 0, w1);
      l[t] = rgb ? min_rgb(row + (size_t)x * 3) : row[x];
    }
    decimate_taps32(l, (int32_t)sp->su, d);
    return;
  }
  uint64_t *l = sp->luma_row;
  for (int32_t t = 0; t < n; t++) {
    if (t == t_in) { /* the interior in one straight run */
      const uint8_t *p = row + (size_t)(x_first + t) * 3;
      for (; t < t_out; t++, p += 3) l[t] = pack_rgb(p);
      if (t == n) break;
    }
    l[t] = pack_rgb(row + (size_t)clamp_i32(x_first + t, 0, w1) * 3);
  }
  decimate_taps64(l, (int32_t)sp->su, dst);
}

/* One decimated row of an RGB8, GRAY8 or RGB565 frame (RGB8 and GRAY8 in
 * their own plain function, as the log-polar pass). */
static void decimate_row(const idra_lpspectrum *sp, const idra_image *img, int32_t y, uint64_t *dst) {
  if (img->format == IDRA_PIXEL_RGB565)
    decimate_row_of(sp, img, y, dst, 1);
  else
    decimate_row_rgb8(sp, img, y, dst);
}

/* The half-res luma image over the windows' bounding box (the edge
 * replicated outside the frame), by the separable binomial at stride 2.
 * A plain 2x2 average (or a 4-tap binomial) aliases a shape's edges into a
 * grid-locked error of a few 1e-3, which the log compression of the
 * spectrum turned into false harmonics 4 and 8 on a circle. Q16 luma. */
static void build_half_res(idra_lpspectrum *sp, const idra_image *img) {
  const size_t su = sp->su;
  const int single = single_channel(sp, img);
  const size_t row_bytes = su * (single ? sizeof(uint32_t) : sizeof(uint64_t));
  uint64_t *rows = sp->binom_rows; /* slot = (y - y_first) & (DECIM_SLOTS - 1); row_bytes used of each */
  const int32_t y_first = 2 * sp->v_min - (DECIM_TAPS / 2 - 1);
  const int32_t h1 = sp->params.geometry.height - 1;
  int32_t last_y = INT32_MIN; /* frame row of the slot filled last */
  uint64_t *last = NULL;
  /* Rows above or below the frame repeat its edge row: copied, not refiltered. */
#define FILL_ROW(rel)                                                          \
  do {                                                                         \
    uint64_t *dst_ = rows + (size_t)((rel) & (DECIM_SLOTS - 1)) * su;          \
    int32_t y_ = clamp_i32(y_first + (rel), 0, h1);                            \
    if (y_ == last_y)                                                          \
      memcpy(dst_, last, row_bytes);                                           \
    else                                                                       \
      decimate_row(sp, img, y_, dst_);                                         \
    last_y = y_;                                                               \
    last = dst_;                                                               \
  } while (0)
  for (int32_t t = 0; t < DECIM_TAPS - 2; t++) FILL_ROW(t);
  int32_t *s = sp->scratch;
  for (int32_t v = 0; v < sp->sv; v++) {
    int32_t base = 2 * v; /* rows base .. base + 5, relative to y_first */
    for (int32_t t = DECIM_TAPS - 2; t < DECIM_TAPS; t++) FILL_ROW(base + t);
    /* A row whose taps all read the frame's top (or bottom) row, after
     * another such: the same values, copied (the recentring reach widens
     * the box by up to 15 rows on each side). */
    if (v > 0 && (y_first + base + DECIM_TAPS - 1 <= 0 || y_first + base - 2 >= h1)) {
      memcpy(s, s - su, su * sizeof *s);
      s += su;
      continue;
    }
    const uint64_t *r[DECIM_TAPS];
    for (int32_t t = 0; t < DECIM_TAPS; t++) r[t] = rows + (size_t)((base + t) & (DECIM_SLOTS - 1)) * su;
    if (single) {
      const uint32_t *r0 = (const uint32_t *)r[0], *r1 = (const uint32_t *)r[1], *r2 = (const uint32_t *)r[2],
                     *r3 = (const uint32_t *)r[3], *r4 = (const uint32_t *)r[4], *r5 = (const uint32_t *)r[5];
      for (size_t u = 0; u < su; u++) {
        uint32_t acc = r0[u] + r5[u] + 5 * (r1[u] + r4[u]) + 10 * (r2[u] + r3[u]);
        *s++ = luma_round((uint64_t)acc * LUMA_KSUM, 2 * DECIM_SHIFT);
      }
    } else {
      for (size_t u = 0; u < su; u++) {
        uint64_t acc = r[0][u] + r[5][u] + 5 * (r[1][u] + r[4][u]) + 10 * (r[2][u] + r[3][u]);
        *s++ = luma_packed(acc, 2 * DECIM_SHIFT);
      }
    }
  }
#undef FILL_ROW
}


/* The sampling matrix of a shape whose ink has central second moments
 * (a, b, c) (any common positive scale): A = S^(1/2) / det(S)^(1/4), the
 * map through which the shape's ellipse of inertia is a circle of the same
 * area, its stretch e = (l1 / l2)^(1/4) along the major axis (and 1 / e
 * along the minor) cut to affine_max. In the eigenbasis at angle phi,
 * A = e cos^2 + sin^2 / e, (e - 1 / e) sin cos, e sin^2 + cos^2 / e. */
static void moments_warp(idra_lpspectrum *sp, int64_t a, int64_t b, int64_t c) {
  int64_t tr = a + c; /* sp->warp is the identity (find_centre): the early returns keep it */
  if (tr <= 0) return;
  while (tr > ((int64_t)1 << 40)) a >>= 1, b >>= 1, c >>= 1, tr = a + c; /* << 16 below stays in int64 */
  if (tr <= 0) return;
  const idra_s an = from_q16((int32_t)((a << 16) / tr)), bn = from_q16((int32_t)((b * 65536) / tr)),
               cn = from_q16((int32_t)((c << 16) / tr));
  const idra_s diff = idra_sub(an, cn);
  const idra_s d = idra_sqrt(idra_add(idra_sq(diff), idra_mul_int(idra_sq(bn), 4))); /* l1 - l2, of l1 + l2 = 1 */
  if (d < IDRA_C(0.01)) return; /* round moments: the map as it is */
  const idra_s l1 = idra_div_int(idra_add(IDRA_ONE, d), 2), l2 = idra_div_int(idra_sub(IDRA_ONE, d), 2);
  const idra_s emax = sp->params.affine_max, emax2 = idra_sq(emax);
  idra_s e = emax;
  if (idra_mul(idra_sq(emax2), l2) > l1) e = idra_sqrt(idra_sqrt(idra_div(l1, l2)));
  const idra_s cos2 = idra_div(diff, d), sin2 = idra_div(idra_mul_int(bn, 2), d);
  const idra_s cc = idra_div_int(idra_add(IDRA_ONE, cos2), 2), ss = idra_div_int(idra_sub(IDRA_ONE, cos2), 2);
  const idra_s sc = idra_div_int(sin2, 2), inv = idra_div(IDRA_ONE, e);
  sp->warp[0] = idra_add(idra_mul(e, cc), idra_mul(inv, ss));
  sp->warp[1] = sp->warp[2] = idra_mul(idra_sub(e, inv), sc);
  sp->warp[3] = idra_add(idra_mul(e, ss), idra_mul(inv, cc));
}

/* This frame's windows through sp->warp (affine_max > 0) about sp->at (the
 * ink's centroid to the sub-pixel, not the whole half-res pixel of the
 * plain recentring: blur_ring adds no shift), kept inside the scratch. */
static void warp_windows(idra_lpspectrum *sp) {
  const idra_logpolar_params *g = &sp->params.geometry;
  const size_t cells = (size_t)g->rings * g->wedges, su = sp->su;
  const int32_t h = (sp->taps - 1) / 2, r = sp->reach;
  const idra_s cx = sp->at[0], cy = sp->at[1];
  for (size_t c = 0; c < cells; c++) {
    const idra_s bx = sp->base[2 * c], by = sp->base[2 * c + 1];
    idra_s x = idra_add(cx, idra_add(idra_mul(sp->warp[0], bx), idra_mul(sp->warp[1], by)));
    idra_s y = idra_add(cy, idra_add(idra_mul(sp->warp[2], bx), idra_mul(sp->warp[3], by)));
    int32_t u0, v0;
    blur_window(x, y, h, &u0, &v0, &sp->w_phase[2 * c], &sp->w_phase[2 * c + 1]);
    u0 = clamp_i32(u0 - sp->u_min, r, (int32_t)su - 1 - 2 * h - r);
    v0 = clamp_i32(v0 - sp->v_min, r, (int32_t)sp->sv - 1 - 2 * h - r);
    sp->w_origin[c] = (uint32_t)((size_t)v0 * su + (size_t)u0);
  }
}

/* The recentring shift of this frame (sp->shift_u, shift_v): the centroid of
 * the ink over the half-res pixels within reach of the centre pixel, where a
 * pixel's ink is the disk's brightest value minus its own (a dark shape on a
 * light board, or a light one on a dark board seen as its surround). A
 * uniform disk keeps the centre. With affine_max, the ink's second moments
 * about that centroid give this frame's windows (moments_warp). Integer
 * sums: the same in both builds. */
static void find_centre(idra_lpspectrum *sp) {
  sp->shift_u = sp->shift_v = 0;
  const int32_t r = sp->reach, su = sp->su;
  const int affine = sp->params.affine_max != 0;
  if (r <= 0) return;
  /* One pass: with B the brightest value, the ink sums are B * count - sum(v)
   * and B * sum(d) - sum(v d), so B need not be known before the sums. */
  int32_t bright = INT32_MIN;
  int64_t count = 0, sum = 0, sum_u = 0, sum_v = 0, vu = 0, vv = 0;
  int64_t suu = 0, suv = 0, svv = 0, vuu = 0, vuv = 0, vvv = 0;
  for (int32_t dv = -r; dv <= r; dv++)
    for (int32_t du = -r; du <= r; du++) {
      if (du * du + dv * dv > r * r) continue;
      int32_t v = sp->scratch[(size_t)(sp->cv + dv) * su + (size_t)(sp->cu + du)];
      if (v > bright) bright = v;
      count++, sum += v, sum_u += du, sum_v += dv, vu += (int64_t)v * du, vv += (int64_t)v * dv;
      if (affine) {
        suu += du * du, suv += du * dv, svv += dv * dv;
        vuu += (int64_t)v * (du * du), vuv += (int64_t)v * (du * dv), vvv += (int64_t)v * (dv * dv);
      }
    }
  int64_t ink = bright * count - sum;
  if (affine) warp_identity(sp);
  int64_t mu = 0, mv = 0;
  if (ink > 0) {
    mu = bright * sum_u - vu, mv = bright * sum_v - vv;
    sp->shift_u = (int32_t)idra_div_round64(mu, ink);
    sp->shift_v = (int32_t)idra_div_round64(mv, ink);
    if (affine) /* central moments times ink^2: ink (sum w d d') - (sum w d)(sum w d') */
      moments_warp(sp, ink * (bright * suu - vuu) - mu * mu, ink * (bright * suv - vuv) - mu * mv,
                   ink * (bright * svv - vvv) - mv * mv);
  }
  if (!affine) return;
  /* the centroid in full-res px: half-res pixel u sits at 2 u + 1/2 */
  const int32_t u_abs = sp->cu + sp->u_min, v_abs = sp->cv + sp->v_min;
  const idra_s fu = ink > 0 ? from_q16((int32_t)((mu * 65536) / ink)) : 0, fv = ink > 0 ? from_q16((int32_t)((mv * 65536) / ink)) : 0;
  sp->at[0] = idra_add(idra_mul_int(idra_add(idra_from_int(u_abs), fu), 2), IDRA_HALF);
  sp->at[1] = idra_add(idra_mul_int(idra_add(idra_from_int(v_abs), fv), 2), IDRA_HALF);
  sp->shift_u = sp->shift_v = 0;
  warp_windows(sp);
}

/* Blurred samples of one ring into sp->ring (Q16), about the recentred
 * centre. Row sums are below 4096 * 65536 = 2^28 and rounded back to Q16
 * before the vertical pass. */
static void blur_ring(idra_lpspectrum *sp, uint16_t ring, int32_t *dst) {
  const size_t taps = sp->taps, su = sp->su, n = sp->params.geometry.wedges;
  const ptrdiff_t shift = (ptrdiff_t)sp->shift_v * (ptrdiff_t)su + sp->shift_u;
  const uint32_t *origin = sp->w_origin ? sp->w_origin : sp->origin;
  const uint8_t *phase = sp->w_phase ? sp->w_phase : sp->phase;
  for (size_t j = 0; j < n; j++) {
    size_t c = (size_t)ring * n + j;
    const int32_t *s = sp->scratch + (ptrdiff_t)origin[c] + shift;
    const uint16_t *wx = sp->weights + (size_t)phase[2 * c] * taps;
    const uint16_t *wy = sp->weights + (size_t)phase[2 * c + 1] * taps;
    int32_t acc = 0;
    if (taps == 9) { /* the default window, written out: -O2 does not unroll */
#if defined(__SSE4_1__) && defined(__GNUC__) && !defined(__clang__)
      /* x86 with SSE4.1's pmulld: eight taps of a row in one vectorised
       * loop (kept a loop: unrolled, it is scalar code), a quarter off the
       * spectrum; on a Cortex-M4 the written-out row is faster. */
      for (size_t b = 0; b < 9; b++, s += su) {
        int32_t row = wx[8] * s[8];
#pragma GCC unroll 1
        for (size_t a = 0; a < 8; a++) row += (int32_t)wx[a] * s[a];
        acc += (int32_t)wy[b] * ((row + BLUR_ONE / 2) >> 12);
      }
#else
#define ROW9(r)                                                                                                   \
  ((wx[0] * (r)[0] + wx[1] * (r)[1] + wx[2] * (r)[2] + wx[3] * (r)[3] + wx[4] * (r)[4] + wx[5] * (r)[5] +          \
    wx[6] * (r)[6] + wx[7] * (r)[7] + wx[8] * (r)[8] + BLUR_ONE / 2) >>                                           \
   12)
      for (size_t b = 0; b < 9; b++, s += su) acc += (int32_t)wy[b] * ROW9(s);
#undef ROW9
#endif
    } else {
      for (size_t b = 0; b < taps; b++, s += su) {
        int32_t row = 0;
        for (size_t a = 0; a < taps; a++) row += (int32_t)wx[a] * s[a];
        acc += (int32_t)wy[b] * ((row + BLUR_ONE / 2) >> 12);
      }
    }
    dst[j] = (acc + BLUR_ONE / 2) >> 12;
  }
}

int idra_logpolar_blurred(idra_lpspectrum *sp, const idra_image *img, idra_s *out) {
  if (!sp || !out || !sp->scratch) return IDRA_EINVAL;
  int rc = check_image(img, sp->params.geometry.width, sp->params.geometry.height);
  if (rc != IDRA_OK) return rc;
  build_half_res(sp, img);
  find_centre(sp);
  const uint16_t n = sp->params.geometry.wedges;
  for (uint16_t i = 0; i < sp->params.geometry.rings; i++) {
    blur_ring(sp, i, sp->ring);
    for (uint16_t j = 0; j < n; j++) out[(size_t)i * n + j] = from_q16(sp->ring[j]);
  }
  return IDRA_OK;
}

/* The kept harmonics of one ring of blurred samples into o. */
static void ring_spectrum(const idra_lpspectrum *sp, const int32_t *ring, idra_s *o) {
  const size_t n = sp->params.geometry.wedges, nh = sp->params.harmonics, hn = nh * n, skip = sp->params.skip_low;
  for (size_t k = 0; k < nh; k++) {
    if (k >= 1 && k <= skip) continue;
    const int16_t *cs = sp->dft + k * n, *sn = sp->dft + hn + k * n;
    int64_t re = 0, im = 0;
    for (size_t j = 0; j < n; j++) {
      re += (int64_t)ring[j] * cs[j];
      im += (int64_t)ring[j] * sn[j];
    }
    /* Q30 -> Q16; |F| <= N, so both fit int32 for N <= 16384. */
    idra_s re_s = from_q16((int32_t)rshift_round(re, 14));
    idra_s im_s = from_q16((int32_t)rshift_round(im, 14));
    idra_s mag = idra_acc_sqrt(idra_acc_mac(idra_acc_mac(idra_acc_zero(), re_s, re_s), im_s, im_s));
    *o++ = idra_log(idra_add(IDRA_ONE, idra_mul(sp->params.gain, mag)));
  }
}

/* The shape's edge in sp->map as a fractional ring, Q16 (see size_rings):
 * ink of a ring = wedges x the map's brightest sample - the ring's sum. No
 * shape at the centre (its ink below a quarter of the brightest) puts the
 * edge at size_inside, so that the cut starts at ring 0. Integer sums: the
 * same in both builds. */
static int32_t shape_edge(const idra_lpspectrum *sp) {
  const size_t n = sp->params.geometry.wedges, rings = sp->params.geometry.rings;
  const int32_t fallback = (int32_t)sp->params.size_inside << 16;
  int32_t bright = INT32_MIN;
  for (size_t c = 0; c < rings * n; c++)
    if (sp->map[c] > bright) bright = sp->map[c];
  int64_t half = 0, prev = 0;
  for (size_t i = 0; i < rings; i++) {
    int64_t sum = 0;
    for (size_t j = 0; j < n; j++) sum += sp->map[i * n + j];
    int64_t ink = (int64_t)n * bright - sum;
    if (i == 0) {
      if (bright <= 0 || 4 * ink < (int64_t)n * bright) return fallback;
      half = ink / 2, prev = ink;
      continue;
    }
    if (ink < half) /* crossed between rings i - 1 and i: interpolate */
      return (int32_t)(((int64_t)(i - 1) << 16) + ((prev - half) << 16) / (prev - ink));
    prev = ink;
  }
  return (int32_t)((rings - 1) << 16); /* inked out to the last ring: a shape too big for the map */
}

int idra_logpolar_spectrum(idra_lpspectrum *sp, const idra_image *img, idra_s *out) {
  if (!sp || !out || !sp->scratch) return IDRA_EINVAL;
  int rc = check_image(img, sp->params.geometry.width, sp->params.geometry.height);
  if (rc != IDRA_OK) return rc;
  build_half_res(sp, img);
  find_centre(sp);
  const size_t n = sp->params.geometry.wedges, rings = sp->params.geometry.rings;
  const size_t kept = (size_t)sp->params.harmonics - sp->params.skip_low;
  if (sp->params.size_rings == 0) {
    for (uint16_t i = 0; i < rings; i++) {
      blur_ring(sp, i, sp->ring);
      ring_spectrum(sp, sp->ring, out + (size_t)i * kept);
    }
    return IDRA_OK;
  }
  for (uint16_t i = 0; i < rings; i++) blur_ring(sp, i, sp->map + (size_t)i * n);
  int32_t edge = shape_edge(sp);
  sp->edge = from_q16(edge);
  const int64_t last = (int64_t)(rings - 1) << 16;
  for (size_t m = 0; m < sp->params.size_rings; m++) {
    int64_t q = (int64_t)edge - ((int64_t)sp->params.size_inside << 16) + ((int64_t)m << 16);
    q = q < 0 ? 0 : q > last ? last : q;
    size_t a = (size_t)(q >> 16), b = a + 1 < rings ? a + 1 : a;
    int64_t t = q & 0xFFFF;
    for (size_t j = 0; j < n; j++)
      sp->ring[j] = (int32_t)((sp->map[a * n + j] * (65536 - t) + sp->map[b * n + j] * t + 32768) >> 16);
    ring_spectrum(sp, sp->ring, out + m * kept);
  }
  return IDRA_OK;
}

/* ---- cartesian_rgb and joint_vector ------------------------------------- */

int idra_cartesian_rgb(const idra_image *img, uint8_t *out, size_t out_size) {
  if (!img || !out) return IDRA_EINVAL;
  int rc = check_image(img, img->width, img->height);
  if (rc != IDRA_OK) return rc;
  size_t row = (size_t)img->width * 3;
  if (out_size / row < img->height) return IDRA_ENOMEM;
  for (uint16_t y = 0; y < img->height; y++) {
    const uint8_t *src = img->data + (size_t)y * img->stride;
    uint8_t *dst = out + (size_t)y * row;
    if (img->format == IDRA_PIXEL_RGB8) {
      memcpy(dst, src, row);
    } else if (img->format == IDRA_PIXEL_RGB565) {
      for (uint16_t x = 0; x < img->width; x++) rgb565_widen(src + 2 * x, dst + 3 * x);
    } else {
      for (uint16_t x = 0; x < img->width; x++) dst[3 * x] = dst[3 * x + 1] = dst[3 * x + 2] = src[x];
    }
  }
  return IDRA_OK;
}

int idra_jointvec_init(idra_jointvec *jv, uint32_t count, const idra_s *lo, const idra_s *hi) {
  if (!jv || !lo || !hi || count < 1 || count > IDRA_JOINTS_MAX) return IDRA_EINVAL;
  for (uint32_t i = 0; i < count; i++)
    if (!(lo[i] < hi[i])) return IDRA_EINVAL;
  jv->count = count;
  for (uint32_t i = 0; i < count; i++) {
    jv->lo[i] = lo[i];
    jv->scale[i] = idra_div(IDRA_ONE, idra_sub(hi[i], lo[i]));
  }
  return IDRA_OK;
}

int idra_joint_vector(const idra_jointvec *jv, const idra_s *angles, idra_s *out) {
  if (!jv || !angles || !out || jv->count < 1 || jv->count > IDRA_JOINTS_MAX) return IDRA_EINVAL;
  for (uint32_t i = 0; i < jv->count; i++)
    out[i] = idra_clamp(idra_mul(idra_sub(angles[i], jv->lo[i]), jv->scale[i]), 0, IDRA_ONE);
  return IDRA_OK;
}

#include "checksums.h"

#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/phylogenetic.h"
#include "idra/primitives.h"
#include "idra/profile.h"
#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/vec.h"

#define FNV_INIT 2166136261u

static uint32_t fnv(uint32_t h, int32_t v) {
  uint32_t u = (uint32_t)v;
  for (int i = 0; i < 4; i++) {
    h ^= (u >> (8 * i)) & 0xffu;
    h *= 16777619u;
  }
  return h;
}

/* Deterministic operands spread over the whole Q16.16 range. */
static int32_t operand(idra_rng *r) {
  uint32_t u = idra_rng_u32(r);
  int shift = (int)(u & 31u); /* vary the magnitude, not just the bits */
  int64_t v = ((int64_t)idra_rng_u32(r) - 2147483648LL) / ((int64_t)1 << shift);
  return v < -INT32_MAX ? -INT32_MAX : (int32_t)v;
}

typedef idra_s (*unary_fn)(idra_s);

static uint32_t sweep_unary(unary_fn f, int32_t lo, int32_t hi, int32_t step) {
  uint32_t h = FNV_INIT;
  for (int64_t x = lo; x <= hi; x += step) h = fnv(h, f((idra_s)x));
  return h;
}

int compute_checksums(checksum_entry *out, int max) {
  int n = 0;
  idra_rng r;
#define PUT(label, v)                 \
  do {                                \
    if (n < max) {                    \
      out[n].name = (label);          \
      out[n].value = (v);             \
    }                                 \
    n++;                              \
  } while (0)

  idra_rng_seed(&r, 12345, 1);
  uint32_t h_mul = FNV_INIT, h_div = FNV_INIT, h_atan2 = FNV_INIT, h_add = FNV_INIT;
  for (int i = 0; i < 20000; i++) {
    idra_s a = operand(&r), b = operand(&r);
    h_mul = fnv(h_mul, idra_mul(a, b));
    h_div = fnv(h_div, idra_div(a, b));
    h_atan2 = fnv(h_atan2, idra_atan2(a, b));
    h_add = fnv(fnv(h_add, idra_add(a, b)), idra_sub(a, b));
  }
  PUT("mul", h_mul);
  PUT("div", h_div);
  PUT("atan2", h_atan2);
  PUT("add_sub", h_add);
  PUT("sqrt", sweep_unary(idra_sqrt, 0, INT32_MAX - 4999, 4999));
  PUT("exp", sweep_unary(idra_exp, -13 * 65536, 11 * 65536, 7));
  PUT("log", sweep_unary(idra_log, 1, INT32_MAX - 3001, 3001));
  PUT("tanh", sweep_unary(idra_tanh, -8 * 65536, 8 * 65536, 5));
  PUT("sin", sweep_unary(idra_sin, -INT32_MAX, INT32_MAX - 30011, 30011));
  PUT("cos", sweep_unary(idra_cos, -40 * 65536, 40 * 65536, 11));

  idra_rng_seed(&r, 42, 7);
  uint32_t h_u = FNV_INIT, h_g = FNV_INIT, h_b = FNV_INIT;
  for (int i = 0; i < 10000; i++) {
    h_u = fnv(h_u, (int32_t)idra_rng_u32(&r));
    h_g = fnv(h_g, idra_rng_gauss(&r));
    h_b = fnv(h_b, (int32_t)idra_rng_below(&r, 1000u + (uint32_t)i));
  }
  PUT("rng_u32", h_u);
  PUT("rng_gauss", h_g);
  PUT("rng_below", h_b);

  /* Kernels over a 37 x 29 matrix (odd sizes exercise every tail). */
  enum { M = 37, N = 29 };
  static idra_s A[M * N], x[N], y[M], t[N];
  idra_rng_seed(&r, 9, 3);
  for (int i = 0; i < M * N; i++) A[i] = idra_rng_uniform(&r, IDRA_C(-2.0), IDRA_C(2.0));
  for (int i = 0; i < N; i++) x[i] = idra_rng_gauss(&r);
  for (int i = 0; i < M; i++) y[i] = idra_rng_gauss(&r);
  uint32_t h_k = FNV_INIT;
  idra_s mv[M], tv[N];
  idra_mat_vec(mv, A, x, M, N);
  idra_mat_tvec(tv, A, y, M, N);
  for (int i = 0; i < M; i++) h_k = fnv(h_k, mv[i]);
  for (int i = 0; i < N; i++) h_k = fnv(h_k, tv[i]);
  for (int i = 0; i + 1 < M; i++) {
    h_k = fnv(h_k, idra_vec_dist2(A + i * N, A + (i + 1) * N, N));
    h_k = fnv(h_k, idra_vec_rms_dist(A + i * N, A + (i + 1) * N, N));
    h_k = fnv(h_k, idra_vec_norm(A + i * N, N));
  }
  (void)idra_vec_normalize(t, x, N);
  for (int i = 0; i < N; i++) h_k = fnv(h_k, t[i]);
  PUT("kernels", h_k);

  /* Primitive bank, synthesis and profile integration (exp. 2 settings). */
  static _Alignas(16) uint8_t buf[8192];
  idra_arena arena;
  idra_primitives bank;
  idra_primitives_params pp = idra_primitives_default_params(100);
  uint32_t h_p = FNV_INIT;
  if (idra_arena_init(&arena, buf, sizeof buf) == IDRA_OK && idra_primitives_init(&bank, &pp, &arena) == IDRA_OK) {
    idra_s w[5], prof[100], traj[100];
    for (int trial = 0; trial < 50; trial++) {
      idra_profile_random_weights(&r, w, 5);
      idra_primitives_synthesize(&bank, w, prof);
      if (idra_profile_integrate(prof, 100, IDRA_ONE, 0, IDRA_C(-1.3), IDRA_C(0.3), traj) != IDRA_OK) h_p = 0;
      for (int k = 0; k < 100; k++) h_p = fnv(fnv(h_p, prof[k]), traj[k]);
    }
  } else {
    h_p = 0;
  }
  PUT("motor", h_p);

  /* Filters on a 160 x 120 frame: smooth gradients, a dark disc, a red
   * square and pixel noise; then the instinct and 500 gaze steps driven by
   * its signal. */
  enum { FW = 160, FH = 120 };
  static uint8_t frame[FW * FH * 3];
  static _Alignas(16) uint8_t fbuf[80 * 1024];
  static idra_s gray[1024], sat[1024], spec[288], blur[1024];
  idra_rng_seed(&r, 2024, 5);
  for (int row = 0; row < FH; row++)
    for (int col = 0; col < FW; col++) {
      uint8_t *px = frame + 3 * (row * FW + col);
      int dx = col - 70, dy = row - 62, disc = dx * dx + dy * dy < 30 * 30;
      int square = col > 95 && col < 130 && row > 20 && row < 55;
      px[0] = (uint8_t)(square ? 210 : disc ? 20 : 100 + col);
      px[1] = (uint8_t)(square ? 30 : disc ? 25 : 60 + row);
      px[2] = (uint8_t)((disc ? 30 : 128) + (int)idra_rng_below(&r, 16));
    }
  uint32_t h_lp = FNV_INIT, h_sp = FNV_INIT, h_ph = FNV_INIT;
  idra_logpolar lp;
  idra_lpspectrum sp;
  idra_logpolar_params lpp = idra_logpolar_default_params(FW, FH);
  idra_lpspectrum_params spp = idra_lpspectrum_default_params(FW, FH);
  idra_image img = idra_image_packed(frame, FW, FH, IDRA_PIXEL_RGB8);
  if (idra_arena_init(&arena, fbuf, sizeof fbuf) == IDRA_OK && idra_logpolar_init(&lp, &lpp, &arena) == IDRA_OK &&
      idra_lpspectrum_init(&sp, &spp, &arena) == IDRA_OK && idra_logpolar_gray_saturation(&lp, &img, gray, sat) == IDRA_OK &&
      idra_logpolar_spectrum(&sp, &img, spec) == IDRA_OK && idra_logpolar_blurred(&sp, &img, blur) == IDRA_OK) {
    for (int i = 0; i < 1024; i++) h_lp = fnv(fnv(h_lp, gray[i]), sat[i]);
    lp.params.contrast = IDRA_CONTRAST_MINMAX;
    if (idra_logpolar_gray(&lp, &img, gray) != IDRA_OK) h_lp = 0;
    for (int i = 0; i < 1024; i++) h_lp = fnv(h_lp, gray[i]);
    for (int i = 0; i < 288; i++) h_sp = fnv(h_sp, spec[i]);
    for (int i = 0; i < 1024; i++) h_sp = fnv(h_sp, blur[i]);
    idra_phylogenetic_params php = idra_phylogenetic_default_params();
    idra_phylogenetic ph;
    idra_gaze_params gp = idra_gaze_default_params();
    idra_gaze gz;
    idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0, 0}};
    views[IDRA_FILTER_LOGPOLAR_SATURATION].data = sat;
    views[IDRA_FILTER_LOGPOLAR_SATURATION].len = 1024;
    idra_s signal = 0, yaw, pitch;
    if (idra_phylogenetic_init(&ph, &php) != IDRA_OK || idra_phylogenetic_step(&ph, views, &signal) != IDRA_OK ||
        idra_gaze_init(&gz, &gp, 17) != IDRA_OK)
      h_ph = 0;
    h_ph = fnv(h_ph, signal);
    for (int step = 0; step < 500; step++) {
      if (idra_gaze_step(&gz, (step / 50) % 2 ? signal : 0, &yaw, &pitch) != IDRA_OK) h_ph = 0;
      h_ph = fnv(fnv(h_ph, yaw), pitch);
    }
  } else {
    h_lp = h_sp = h_ph = 0;
  }
  PUT("logpolar", h_lp);
  PUT("spectrum", h_sp);
  PUT("phylo_gaze", h_ph);
#undef PUT
  return n;
}

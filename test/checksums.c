#include "checksums.h"

#include "idra/behavior.h"
#include "idra/kmeans.h"
#include "idra/ontogenetic.h"
#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/net.h"
#include "idra/persist.h"
#include "idra/phylogenetic.h"
#include "idra/primitives.h"
#include "idra/profile.h"
#include "idra/ica.h"
#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/vec.h"
#include <string.h>

#include "fnv.h"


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

/* FastICA on data made with Q16.16 operations only (so the input itself is
 * the same on every platform): the 4 Appendix B sources plus 2 uniform ones,
 * mixed into 12 values (rank 6), trained symmetric and by deflation. */
enum { ICA_N = 1000, ICA_DIM = 12, ICA_SRC = 6 };
static idra_s ica_data[ICA_N * ICA_DIM];
static uint8_t ica_model_buf[8192], ica_ws_buf[1u << 20];

static uint32_t ica_checksum(idra_ica_method method) {
  idra_rng r;
  idra_rng_seed(&r, 2024, 5);
  idra_s mix[ICA_DIM * ICA_SRC];
  for (int i = 0; i < ICA_DIM * ICA_SRC; i++) mix[i] = idra_rng_uniform(&r, IDRA_C(-1.0), IDRA_C(1.0));
  for (int t = 0; t < ICA_N; t++) {
    idra_s src[ICA_SRC];
    src[0] = idra_sin(idra_from_int(t) / 2);
    idra_s f = idra_div_int(idra_from_int(t % 23 - 11), 9);
    src[1] = idra_mul(idra_mul(idra_mul(f, f), idra_mul(f, f)), f);
    src[2] = idra_div_int(idra_from_int(t % 27 - 13), 9);
    idra_s mag = idra_neg(idra_log(idra_sub(IDRA_ONE, idra_rng_uniform01(&r))));
    src[3] = (idra_rng_u32(&r) & 1u) ? mag : idra_neg(mag);
    src[4] = idra_rng_uniform(&r, IDRA_C(-1.0), IDRA_C(1.0));
    src[5] = idra_rng_uniform(&r, IDRA_C(-1.0), IDRA_C(1.0));
    for (int i = 0; i < ICA_DIM; i++) {
      idra_s v = 0;
      for (int j = 0; j < ICA_SRC; j++) v = idra_add(v, idra_mul(mix[i * ICA_SRC + j], src[j]));
      ica_data[t * ICA_DIM + i] = v;
    }
  }
  idra_ica_params p;
  idra_ica_params_default(&p, ICA_DIM, ICA_N);
  p.max_components = 8;
  p.method = method;
  idra_arena ma, wa;
  idra_ica_model m;
  idra_ica_report rep;
  if (idra_arena_init(&ma, ica_model_buf, sizeof ica_model_buf) != IDRA_OK ||
      idra_arena_init(&wa, ica_ws_buf, sizeof ica_ws_buf) != IDRA_OK || idra_ica_model_init(&m, &p, &ma) != IDRA_OK)
    return 0;
  int rc = idra_ica_train(&m, &p, ica_data, ICA_N, &wa, &rep);
  uint32_t h = fnv(FNV_INIT, rc);
  h = fnv(fnv(fnv(h, (int32_t)rep.components), (int32_t)rep.iterations), (int32_t)rep.subspace_iterations);
  h = fnv(fnv(h, (int32_t)rep.final_change), (int32_t)rep.eig_ratio_min);
  for (int j = 0; j < ICA_DIM; j++) h = fnv(h, m.mean[j]);
  for (uint32_t c = 0; c < m.n_components; c++) {
    h = fnv(h, m.ic_shift[c]);
    h = fnv(fnv(h, (int32_t)(uint32_t)m.offset[c]), (int32_t)(uint32_t)((uint64_t)m.offset[c] >> 32));
    for (int j = 0; j < ICA_DIM; j++) h = fnv(h, m.ic[c * ICA_DIM + j]);
  }
  idra_s w[8];
  for (int t = 0; t < 20; t++)
    if (idra_ica_project(&m, ica_data + t * ICA_DIM, w) == IDRA_OK)
      for (uint32_t c = 0; c < m.n_components; c++) h = fnv(h, w[c]);
  return h;
}

/* Online k-means (every outcome), activations, batch k-means. */
static uint32_t kmeans_checksum(void) {
  static _Alignas(16) uint8_t buf[1 << 16], work[1 << 14];
  enum { DIM = 8, N = 600 };
  static idra_s pts[N * DIM];
  idra_arena a, ws;
  idra_kmeans km;
  idra_kmeans_params p = idra_kmeans_default_params(DIM, 16);
  p.metric = IDRA_KMEANS_RMS;
  p.max_points = 40;
  p.min_centroid_distance = IDRA_C(0.2);
  if (idra_arena_init(&a, buf, sizeof buf) || idra_kmeans_init(&km, &p, &a) ||
      idra_arena_init(&ws, work, sizeof work))
    return 0;
  idra_rng r;
  idra_rng_seed(&r, 31, 4);
  idra_s centres[12 * DIM];
  for (int i = 0; i < 12 * DIM; i++) centres[i] = idra_rng_uniform(&r, IDRA_C(-1.0), IDRA_C(1.0));
  uint32_t h = FNV_INIT;
  for (int t = 0; t < N; t++) {
    idra_s *x = pts + t * DIM;
    const idra_s *c = centres + idra_rng_below(&r, 12) * DIM;
    for (int j = 0; j < DIM; j++) x[j] = idra_add(c[j], idra_mul(IDRA_C(0.2), idra_rng_gauss(&r)));
    uint32_t at;
    idra_kmeans_outcome what;
    if (idra_kmeans_update(&km, x, &at, &what) != IDRA_OK) return 0;
    h = fnv(fnv(h, (int32_t)at), (int32_t)what);
  }
  idra_s y[16];
  for (int t = 0; t < 20; t++) {
    idra_kmeans_activations(&km, pts + t * DIM, y);
    for (int i = 0; i < 16; i++) h = fnv(h, y[i]);
  }
  for (uint32_t i = 0; i < km.count * DIM; i++) h = fnv(fnv(h, km.centroids[i]), (int32_t)km.sums[i]);
  for (uint32_t i = 0; i < km.count; i++) h = fnv(h, (int32_t)km.counts[i]);
  idra_kmeans_batch_params bp = {10, 50, NULL};
  idra_kmeans_batch_report rep;
  static uint32_t labels[N];
  int st = idra_kmeans_batch(&km, pts, N, &bp, &r, &ws, labels, &rep);
  if (st != IDRA_OK && st != IDRA_ENOCONV) return 0;
  for (int i = 0; i < N; i++) h = fnv(h, (int32_t)labels[i]);
  for (uint32_t i = 0; i < 10 * DIM; i++) h = fnv(h, km.centroids[i]);
  return fnv(fnv(h, (int32_t)rep.iterations), (int32_t)(rep.inertia >> 16));
}

/* Hebbian learning (eq. 3.4) and the ontogenetic signal (eq. 3.3). */
static uint32_t ontogenetic_checksum(void) {
  static _Alignas(16) uint8_t buf[256];
  idra_arena a;
  idra_ontogenetic o;
  idra_ontogenetic_params p = idra_ontogenetic_default_params(8);
  if (idra_arena_init(&a, buf, sizeof buf) || idra_ontogenetic_init(&o, &p, &a)) return 0;
  idra_rng r;
  idra_rng_seed(&r, 77, 2);
  uint32_t h = FNV_INIT;
  for (int t = 0; t < 300; t++) {
    if (t % 40 == 0 && idra_ontogenetic_grow(&o, o.count < 8 ? o.count + 1 : 8) != IDRA_OK) return 0;
    idra_s y[8];
    for (int i = 0; i < 8; i++) y[i] = idra_rng_uniform01(&r);
    idra_ontogenetic_learn(&o, y, idra_rng_uniform01(&r));
    h = fnv(h, idra_ontogenetic_signal(&o, y));
  }
  for (int i = 0; i < 8; i++) h = fnv(h, o.weights[i]);
  return h;
}

/* A two-layer network trained and run on seeded integer data: every IM step
 * (projection, activations, gated k-means, Hebbian learning) and the saved
 * blob of its learned state. */
static _Alignas(16) uint8_t net_arena_buf[1u << 20], net_blob[16384];
static uint32_t net_checksum(void) {
  enum { ND = 16, NC = 6 };
  idra_im_params p = idra_im_default_params(ND);
  p.train_samples = 100;
  p.ica.max_components = 4;
  p.ica.max_iter = 50;
  p.kmeans.max_clusters = NC;
  idra_net_module_desc m[2];
  memset(m, 0, sizeof m);
  m[0].name = "IM.1", m[0].layer = 1, m[0].n_inputs = 1, m[0].params = p;
  m[0].inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_LOGPOLAR_GRAY, ND, 0};
  m[1] = m[0];
  m[1].name = "IM.2", m[1].layer = 2;
  m[1].inputs[0] = (idra_net_input){IDRA_NET_FROM_MODULE, 0, NC, 0};
  m[1].params = p;
  m[1].params.input_dim = NC;
  idra_net_desc d = {2, m, {0}, IDRA_NET_NONE};
  d.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = ND;
  static idra_net net;
  idra_arena a, ws;
  if (idra_arena_init(&a, net_arena_buf, sizeof net_arena_buf / 2) ||
      idra_arena_init(&ws, net_arena_buf + sizeof net_arena_buf / 2, sizeof net_arena_buf / 2) ||
      idra_net_init(&net, &d, IDRA_IM_STORAGE_TRAINING, &a, NULL))
    return 0;
  idra_rng r;
  idra_rng_seed(&r, 99, 7);
  static idra_s protos[3][ND], x[ND];
  for (int q = 0; q < 3; q++)
    for (int j = 0; j < ND; j++) protos[q][j] = idra_rng_uniform01(&r);
  idra_filter_view v[IDRA_FILTER_KIND_COUNT] = {{0, 0}};
  v[IDRA_FILTER_LOGPOLAR_GRAY].data = x;
  v[IDRA_FILTER_LOGPOLAR_GRAY].len = ND;
  uint32_t h = FNV_INIT;
  for (int t = 0; t < 600; t++) {
    int q = (int)idra_rng_below(&r, 3);
    for (int j = 0; j < ND; j++) x[j] = idra_add(protos[q][j], idra_mul(IDRA_C(0.05), idra_rng_gauss(&r)));
    uint32_t trained;
    if (idra_net_step(&net, v, q == 0 ? IDRA_C(0.9) : IDRA_C(0.1)) || idra_net_train(&net, &ws, &trained)) return 0;
    for (uint32_t i = 0; i < 2; i++) {
      h = fnv(fnv(h, net.modules[i].relevant), net.modules[i].ontogenetic_signal);
      for (uint32_t c = 0; c < NC; c++) h = fnv(h, net.modules[i].activations[c]);
    }
  }
  size_t len;
  if (!idra_net_trained(&net) || idra_net_save_blob(&net, net_blob, sizeof net_blob, &len)) return 0;
  for (size_t i = 0; i < len; i++) h = fnv(h, net_blob[i]);
  return h;
}

/* The spectrum of single-channel input, which takes its own path: min(R, G,
 * B) with nao_sim.ini's recentring and size cut on the RGB frame, and luma of
 * a gray frame (its green channel). */
static uint32_t spectrum_single_checksum(const uint8_t *rgb, int w, int h) {
  static uint8_t gray_frame[160 * 120];
  static _Alignas(16) uint8_t buf[80 * 1024];
  static idra_s spec[288], blur[1024];
  uint32_t hash = FNV_INIT;
  for (int i = 0; i < w * h && i < 160 * 120; i++) gray_frame[i] = rgb[3 * i + 1];
  for (int gray = 0; gray < 2; gray++) {
    idra_arena a;
    idra_lpspectrum sp;
    idra_lpspectrum_params p = idra_lpspectrum_default_params((uint16_t)w, (uint16_t)h);
    if (!gray) {
      p.channel = IDRA_SPECTRUM_MIN_RGB;
      p.recentre = IDRA_C(30);
      p.size_rings = 24;
      p.size_inside = 18;
      p.affine_max = IDRA_ONE; /* the sub-pixel centroid */
    }
    idra_image img = gray ? idra_image_packed(gray_frame, (uint16_t)w, (uint16_t)h, IDRA_PIXEL_GRAY8)
                          : idra_image_packed(rgb, (uint16_t)w, (uint16_t)h, IDRA_PIXEL_RGB8);
    if (idra_arena_init(&a, buf, sizeof buf) != IDRA_OK || idra_lpspectrum_init(&sp, &p, &a) != IDRA_OK ||
        idra_logpolar_spectrum(&sp, &img, spec) != IDRA_OK || idra_logpolar_blurred(&sp, &img, blur) != IDRA_OK)
      return 0;
    for (size_t i = 0; i < idra_lpspectrum_len(&sp); i++) hash = fnv(hash, spec[i]);
    for (int i = 0; i < 1024; i++) hash = fnv(hash, blur[i]);
    hash = fnv(fnv(fnv(hash, sp.shift_u), sp.shift_v), sp.edge);
  }
  return hash;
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

  /* A Dynamic Behavior driven by a deterministic reward stream: the choices,
   * the new movements' weights and the cells all feed the checksum. */
  static _Alignas(16) uint8_t bbuf[1 << 16];
  uint32_t h_b2 = FNV_INIT;
  idra_behavior beh;
  idra_behavior_params bp = idra_behavior_default_params(4, 5, 25, 64);
  idra_behavior_apply_preset(&bp, idra_motor_preset_get(IDRA_PRESET_BEST));
  if (idra_arena_init(&arena, bbuf, sizeof bbuf) == IDRA_OK && idra_behavior_init(&beh, &bp, &arena) == IDRA_OK) {
    idra_rng_seed(&r, 5, 5);
    for (int i = 0; i < 2000; i++) {
      idra_behavior_choice c;
      uint32_t state = idra_rng_below(&r, 25);
      idra_s reward = idra_mul(idra_rng_uniform01(&r), idra_rng_uniform01(&r));
      if (idra_behavior_step(&beh, state, reward, &r, &c) != IDRA_OK) break;
      h_b2 = fnv(fnv(h_b2, (int32_t)c.movement), (int32_t)c.kind);
    }
    for (uint32_t i = 0; i < beh.n_movements * 4 * 5; i++) h_b2 = fnv(h_b2, beh.weights[i]);
    for (uint32_t i = 0; i < 25 * 64; i++) h_b2 = fnv(fnv(h_b2, beh.cell_value[i]), (int32_t)beh.cell_visits[i]);
  } else {
    h_b2 = 0;
  }
  PUT("behavior", h_b2);
  PUT("ica_sym", ica_checksum(IDRA_ICA_SYMMETRIC));
  PUT("ica_defl", ica_checksum(IDRA_ICA_DEFLATION));
  PUT("kmeans", kmeans_checksum());
  PUT("ontogenetic", ontogenetic_checksum());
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
  uint32_t h_sp1 = spectrum_single_checksum(frame, FW, FH);
  PUT("logpolar", h_lp);
  PUT("spectrum", h_sp);
  PUT("phylo_gaze", h_ph);
  PUT("net_persist", net_checksum());
  PUT("spectrum_1ch", h_sp1);
#undef PUT
  return n;
}

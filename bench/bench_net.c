#define _POSIX_C_SOURCE 200809L
/* Per-step time of the Intentional Architecture in the build it is linked
 * with, and the arena sizes of the experiment networks:
 *   exp1: 160 x 120 frame -> logpolar gray + saturation (1,024 each) ->
 *         saturation instinct -> one IM (1,024 -> 32 components -> 128
 *         categories, all 128 in use);
 *   exp2: the same frame filters + a 4-joint vector -> IM1 (gray), IM2
 *         (joints), IM3 (layer 2, fed by both: 256 -> 32 -> 128);
 *   proj+act: the IM's projection (1,024 -> 32), L2 normalisation and the
 *         activations of 128 categories, alone (issue 3's kernel target).
 * Each time is the best of 250 short runs (per call), so a loaded machine
 * mostly shows in the spread, not the figures; the load average is printed.
 * The reference measured in the same run is a plain float32 32 x 1,024
 * matrix-vector product in C; bench/net_vs_numpy.py adds numpy's. Models
 * are trained on synthetic frames (a dark disc or square of random gray at
 * a random place on a noisy white background). Not a test.
 *
 *   bench_net_BUILD [--proj-only]   (--proj-only prints one line: proj_act_ns=...) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"

#include "idra/filters.h"
#include "idra/net.h"
#include "idra/phylogenetic.h"
#include "idra/rng.h"
#include "idra/vec.h"

enum { W = 160, H = 120, FRAMES = 64, CELLS = 1024 };

static uint8_t frames[FRAMES][W * H * 3];
static idra_s gray[CELLS], sat[CELLS], joints_in[4], joints[4];
static volatile float fsink;
static volatile idra_s sink;

/* Best of 250 short runs of n / 50 calls (5 n calls in all), ns per call:
 * short runs let the best one miss the preemptions of a shared machine. */
#define BEST_NS(out, n, stmt)                                    \
  do {                                                           \
    const int per_ = (n) / 50 > 0 ? (n) / 50 : 1;                \
    double best_ = 1e30;                                         \
    for (int run_ = 0; run_ < 250; run_++) {                     \
      double t0_ = bench_seconds();                              \
      for (int it = run_ * per_; it < (run_ + 1) * per_; it++) { \
        stmt;                                                    \
      }                                                          \
      double dt_ = (bench_seconds() - t0_) * 1e9 / per_;         \
      if (dt_ < best_) best_ = dt_;                              \
    }                                                            \
    (out) = best_;                                               \
  } while (0)

static void draw(uint8_t *f, idra_rng *r) {
  int cx = 20 + (int)idra_rng_below(r, W - 40), cy = 20 + (int)idra_rng_below(r, H - 40);
  int rad = 10 + (int)idra_rng_below(r, 15), level = (int)idra_rng_below(r, 120), square = (int)idra_rng_below(r, 2);
  int red = idra_rng_below(r, 4) == 0;
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      int dx = x - cx, dy = y - cy;
      int in = square ? (abs(dx) < rad && abs(dy) < rad) : dx * dx + dy * dy < rad * rad;
      for (int c = 0; c < 3; c++) {
        int v = in ? (red && c == 0 ? 220 : level) : 235 + (int)idra_rng_below(r, 15);
        f[3 * (y * W + x) + c] = (uint8_t)v;
      }
    }
}

typedef struct front {
  idra_logpolar lp;
  idra_phylogenetic phylo;
  idra_jointvec jv;
} front;

static idra_s front_step(front *fe, const uint8_t *frame, idra_filter_view v[IDRA_FILTER_KIND_COUNT], int with_joints) {
  idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  if (idra_logpolar_gray_saturation(&fe->lp, &img, gray, sat) != IDRA_OK) abort();
  v[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){gray, CELLS};
  v[IDRA_FILTER_LOGPOLAR_SATURATION] = (idra_filter_view){sat, CELLS};
  if (with_joints) {
    if (idra_joint_vector(&fe->jv, joints_in, joints) != IDRA_OK) abort();
    v[IDRA_FILTER_JOINT_VECTOR] = (idra_filter_view){joints, 4};
  }
  idra_s s;
  if (idra_phylogenetic_step(&fe->phylo, v, &s) != IDRA_OK) abort();
  return s;
}

static idra_net_module_desc filter_module(const char *name, uint32_t layer, uint32_t filter, uint32_t len) {
  idra_net_module_desc m;
  memset(&m, 0, sizeof m);
  m.name = name;
  m.layer = layer;
  m.n_inputs = 1;
  m.inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, filter, len, 0};
  m.params = idra_im_default_params(len);
  return m;
}

typedef struct built {
  idra_net net;
  size_t run_bytes, train_bytes;
} built;

/* Builds d in training storage, trains it layer by layer on random frames
 * (joints random too), then lets it found categories under phylogenetic 1. */
static void build_and_train(built *b, const idra_net_desc *d, front *fe, idra_rng *r, int with_joints) {
  if (idra_net_bytes(d, IDRA_IM_STORAGE_RUN, &b->run_bytes) || idra_net_bytes(d, IDRA_IM_STORAGE_TRAINING, &b->train_bytes))
    abort();
  size_t wsb;
  if (idra_net_train_workspace_bytes(d, &wsb)) abort();
  uint8_t *abuf = malloc(b->train_bytes), *wbuf = malloc(wsb);
  idra_arena a, ws;
  if (!abuf || !wbuf || idra_arena_init(&a, abuf, b->train_bytes) || idra_arena_init(&ws, wbuf, wsb) ||
      idra_net_init(&b->net, d, IDRA_IM_STORAGE_TRAINING, &a, NULL))
    abort();
  static uint8_t f[W * H * 3];
  idra_filter_view v[IDRA_FILTER_KIND_COUNT] = {{0}};
  for (int t = 0; !idra_net_trained(&b->net) && t < 20000; t++) {
    draw(f, r);
    for (int j = 0; j < 4; j++) joints_in[j] = idra_rng_uniform(r, IDRA_C(-1.0), IDRA_C(1.0));
    idra_s phylo = front_step(fe, f, v, with_joints); /* red shapes are relevant: layer 1 categorises them */
    if (idra_net_step(&b->net, v, phylo) != IDRA_OK) abort();
    uint32_t n;
    if (idra_net_train(&b->net, &ws, &n) != IDRA_OK) abort();
  }
  for (int t = 0; t < 20000 && idra_im_categories(&b->net.modules[b->net.output]) < 128; t++) {
    draw(f, r);
    for (int j = 0; j < 4; j++) joints_in[j] = idra_rng_uniform(r, IDRA_C(-1.0), IDRA_C(1.0));
    (void)front_step(fe, f, v, with_joints);
    if (idra_net_step(&b->net, v, IDRA_ONE) != IDRA_OK) abort();
  }
  free(wbuf); /* abuf stays: the net lives in it */
}

/* The C reference: float32 32 x 1024 matrix times a vector. */
static float ref_m[32 * CELLS], ref_x[CELLS], ref_y[32];
static void ref_matvec(void) {
  for (int r = 0; r < 32; r++) {
    float acc = 0;
    for (int j = 0; j < CELLS; j++) acc += ref_m[r * CELLS + j] * ref_x[j];
    ref_y[r] = acc;
  }
  fsink = ref_y[7];
}

int main(int argc, char **argv) {
  int proj_only = argc > 1 && strcmp(argv[1], "--proj-only") == 0;
  idra_rng r;
  idra_rng_seed(&r, 7, 1);
  for (int i = 0; i < FRAMES; i++) draw(frames[i], &r);
  static _Alignas(16) uint8_t fbuf[64 * 1024];
  idra_arena fa;
  front fe;
  idra_logpolar_params lpp = idra_logpolar_default_params(W, H);
  idra_phylogenetic_params pp = idra_phylogenetic_default_params();
  idra_s lo[4] = {IDRA_C(-2.0857), IDRA_C(-1.3265), IDRA_C(-2.0857), IDRA_C(0.0349)};
  idra_s hi[4] = {IDRA_C(2.0857), IDRA_C(0.3142), IDRA_C(2.0857), IDRA_C(1.5446)};
  if (idra_arena_init(&fa, fbuf, sizeof fbuf) || idra_logpolar_init(&fe.lp, &lpp, &fa) ||
      idra_phylogenetic_init(&fe.phylo, &pp) || idra_jointvec_init(&fe.jv, 4, lo, hi))
    abort();
  size_t filter_bytes = idra_logpolar_bytes(&lpp);

  /* exp1 */
  idra_net_module_desc m1 = filter_module("IM.1", 1, IDRA_FILTER_LOGPOLAR_GRAY, CELLS);
  idra_net_desc d1 = {1, &m1, {0}, IDRA_NET_NONE};
  d1.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = d1.filter_len[IDRA_FILTER_LOGPOLAR_SATURATION] = CELLS;
  built *e1 = malloc(sizeof *e1);
  if (!e1) abort();
  build_and_train(e1, &d1, &fe, &r, 0);
  idra_im *im = &e1->net.modules[0];

  /* proj + act alone */
  idra_s w[32], y[128];
  double proj_ns;
  BEST_NS(proj_ns, 20000, {
    if (idra_ica_project(&im->ica, gray, w)) abort();
    (void)idra_vec_normalize(w, w, im->ica.n_components);
    idra_kmeans_activations(&im->kmeans, w, y);
    sink = y[it & 127];
  });
  for (int i = 0; i < 32 * CELLS; i++) ref_m[i] = (float)((i * 2654435761u) % 1000) / 1000.0f;
  for (int i = 0; i < CELLS; i++) ref_x[i] = (float)(i % 17) / 17.0f;
  double ref_ns;
  BEST_NS(ref_ns, 20000, ref_matvec());
  if (proj_only) {
    printf("proj_act_ns=%.1f c_matvec_ns=%.1f components=%u categories=%u build=%s\n", proj_ns, ref_ns,
           im->ica.n_components, im->kmeans.count, IDRA_SCALAR_NAME);
    return 0;
  }

  idra_filter_view v[IDRA_FILTER_KIND_COUNT] = {{0}};
  double filt_ns, net1_ns;
  BEST_NS(filt_ns, 2000, sink = front_step(&fe, frames[it % FRAMES], v, 0));
  static idra_filter_view pre[FRAMES][IDRA_FILTER_KIND_COUNT];
  static idra_s pre_gray[FRAMES][CELLS];
  for (int i = 0; i < FRAMES; i++) {
    (void)front_step(&fe, frames[i], v, 0);
    memcpy(pre_gray[i], gray, sizeof gray);
    memset(pre[i], 0, sizeof pre[i]);
    pre[i][IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){pre_gray[i], CELLS};
  }
  BEST_NS(net1_ns, 2000, if (idra_net_step(&e1->net, pre[it % FRAMES], 0)) abort());
  uint32_t cats1 = idra_im_categories(im), comps1 = im->ica.n_components;

  /* exp2 */
  idra_net_module_desc m2[3];
  m2[0] = filter_module("IM.1", 1, IDRA_FILTER_LOGPOLAR_GRAY, CELLS);
  m2[1] = filter_module("IM.2", 1, IDRA_FILTER_JOINT_VECTOR, 4);
  memset(&m2[2], 0, sizeof m2[2]);
  m2[2].name = "IM.3";
  m2[2].layer = 2;
  m2[2].n_inputs = 2;
  m2[2].inputs[0] = (idra_net_input){IDRA_NET_FROM_MODULE, 0, 128, 0};
  m2[2].inputs[1] = (idra_net_input){IDRA_NET_FROM_MODULE, 1, 128, 0};
  m2[2].params = idra_im_default_params(256);
  idra_net_desc d2 = {3, m2, {0}, IDRA_NET_NONE};
  d2.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = d2.filter_len[IDRA_FILTER_LOGPOLAR_SATURATION] = CELLS;
  d2.filter_len[IDRA_FILTER_JOINT_VECTOR] = 4;
  built *e2 = malloc(sizeof *e2);
  if (!e2) abort();
  build_and_train(e2, &d2, &fe, &r, 1);
  double filt2_ns, net2_ns;
  BEST_NS(filt2_ns, 2000, sink = front_step(&fe, frames[it % FRAMES], v, 1));
  for (int i = 0; i < FRAMES; i++) pre[i][IDRA_FILTER_JOINT_VECTOR] = (idra_filter_view){joints, 4};
  BEST_NS(net2_ns, 2000, if (idra_net_step(&e2->net, pre[it % FRAMES], 0)) abort());

  printf("IA step, %s build (reference: float32 32x1024 mat-vec in C, %.0f ns); best of 250 short runs, load "
         "average %.2f\n",
         IDRA_SCALAR_NAME, ref_ns, bench_load_average());
  printf("  %-52s %9s %8s\n", "", "us", "x ref");
  printf("  %-52s %9.2f %8.1f\n", "proj+act (1024 -> 32, L2, 128 categories)", proj_ns / 1e3, proj_ns / ref_ns);
  printf("  %-52s %9.2f %8.1f\n", "exp1 filters + instinct (gray+sat 1024)", filt_ns / 1e3, filt_ns / ref_ns);
  printf("  %-52s %9.2f %8.1f\n", "exp1 idra_net_step", net1_ns / 1e3, net1_ns / ref_ns);
  printf("  %-52s %9.2f %8.1f\n", "exp1 filters + step (target <= 20 us fixed)", (filt_ns + net1_ns) / 1e3,
         (filt_ns + net1_ns) / ref_ns);
  printf("  %-52s %9.2f %8.1f\n", "exp2 filters + instinct (gray+sat, 4 joints)", filt2_ns / 1e3, filt2_ns / ref_ns);
  printf("  %-52s %9.2f %8.1f\n", "exp2 idra_net_step (3 IMs)", net2_ns / 1e3, net2_ns / ref_ns);
  printf("  %-52s %9.2f %8.1f\n", "exp2 filters + step (target <= 30 us fixed)", (filt2_ns + net2_ns) / 1e3,
         (filt2_ns + net2_ns) / ref_ns);
  printf("  exp1 model: %u components, %u categories; exp2 IM3: %u categories\n", comps1, cats1,
         idra_im_categories(&e2->net.modules[2]));
  printf("arena bytes (net; the log-polar table adds %zu)\n", filter_bytes);
  printf("  exp1 run %zu (%.1f KiB, target <= 256 KiB with filters: %.1f KiB), training %zu (%.1f MiB)\n", e1->run_bytes,
         e1->run_bytes / 1024.0, (e1->run_bytes + filter_bytes) / 1024.0, e1->train_bytes,
         e1->train_bytes / 1048576.0);
  printf("  exp2 run %zu (%.1f KiB), training %zu (%.1f MiB)\n", e2->run_bytes, e2->run_bytes / 1024.0,
         e2->train_bytes, e2->train_bytes / 1048576.0);
  size_t ws1, ws2;
  if (idra_net_train_workspace_bytes(&d1, &ws1) || idra_net_train_workspace_bytes(&d2, &ws2)) abort();
  printf("  training workspace (ICA scratch): exp1 %.1f MiB, exp2 %.1f MiB\n", ws1 / 1048576.0, ws2 / 1048576.0);
  return 0;
}

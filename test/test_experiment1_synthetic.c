/* Experiment 1 without the simulator (thesis §5.1, DESIGN.md §6): the
 * toy world of test/toyworld_exp1 seen through the real core, a one-module
 * network on logpolar_gray (the thesis) or on logpolar_spectrum (beyond the
 * thesis), the saturation instinct on logpolar_saturation, and the random
 * gaze walk of eq. 5.1 driven by the module's relevant signal (each step's
 * relevant signal sets the next gaze move).
 *
 * Per seed: the ICA is trained on 2,000 views of board A at uniformly random
 * gazes (collected by the network in training storage), then three phases
 * of 1,000 steps: board A (black shapes incl. a black star), board B (red,
 * green, blue stars), board A again. The metrics of DESIGN.md §6 come from
 * tools/common/exp1_metrics (the same code idra-report uses for simulator
 * logs); R2's denominator is a 100,000-step walk with relevant = 0, geometry
 * only. Targets (issue 4): no categories in phase 1; phylogenetic ~ 0 in
 * phases 1 and 3; gray: median R1 >= 3 (every seed >= 2), median R2 >= 2,
 * median R3 >= 1.5; spectrum: median R1 >= 10, R2 >= 2, R3 >= 4.
 *
 * The toy world follows the simulator's geometry (test/toyworld_exp1.h:
 * exp1.ini's layout on a flat wall at 1.5 m, the NAO camera chain, the
 * gaze box of nao_sim.ini), and the relevant = 0 walk finds the star at the
 * fovea in 3.5 % of steps, as on the simulator. Asserted, every seed: no
 * categories in phase 1, phylogenetic ~ 0 in phases 1 and 3, categories in
 * phase 2, R1 >= 2; over the seeds: the median targets of issue 4.
 *
 * The spectrum feed's IM uses a Gaussian activation width of 0.4 instead of
 * the 0.5 the prototype chose for gray (config/nets/exp1_spectrum.ini
 * carries the same value; the thesis gives no activation function). The
 * spectrum's star views lie closer to their categories (phase 3: mean
 * distance to the nearest centroid 0.37 on the L2-normalised projections,
 * vs 0.55-0.63 for gray; no-shape views ~1.15 for both), and at width 0.5
 * the Gaussian's tail still gave no-shape views a mean signal of ~0.08,
 * which held median R1 at 8.4 (fixed) / 9.0 (float). That signal came from
 * categories founded on colour stars at the fovea (none from off-fovea
 * views or from phase 3), about half of it on views 2-4 fovea radii from
 * any shape. At width 0.4 it is ~0.02; narrower (0.35, 0.3) costs dwell
 * (R2 median 3.8, 1.7 fixed).
 *
 * IDRA_EXP1_SEEDS=n runs seeds 0..n-1 only (default 5; the sanitizer run of
 * scripts/test.sh uses fewer): the median targets then apply to those seeds. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "exp1_metrics.h"
#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/net.h"
#include "idra/phylogenetic.h"
#include "toyworld_exp1.h"

enum { PHASE_STEPS = 1000, TRAIN_VIEWS = 2000, BASELINE_STEPS = 100000, MAX_SEEDS = 5 };

typedef enum feed { FEED_GRAY = 0, FEED_SPECTRUM = 1 } feed;

/* Activation width of the spectrum feed's IM, as in config/nets/exp1_spectrum.ini
 * (the gray feed keeps idra_im_default_params' 0.5; see the file comment). */
#define SPECTRUM_WIDTH IDRA_C(0.4)

/* The experiment's core: filters, instinct, a one-module network. */
typedef struct rig {
  idra_logpolar lp;
  idra_lpspectrum sp;
  idra_phylogenetic phylo;
  idra_net net;
  uint8_t *arena_buf, *ws_buf;
  idra_arena arena, ws;
  idra_s gray[1024], sat[1024], spec[IDRA_LOGPOLAR_MAX_CELLS];
  uint8_t view[TOY_VIEW_W * TOY_VIEW_H * 3];
} rig;

static idra_net_module_desc module_desc(feed f, uint32_t len, uint64_t seed) {
  idra_net_module_desc m;
  memset(&m, 0, sizeof m);
  m.name = "IM.1";
  m.layer = 1;
  m.n_inputs = 1;
  m.inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER,
                                 f == FEED_GRAY ? IDRA_FILTER_LOGPOLAR_GRAY : IDRA_FILTER_LOGPOLAR_SPECTRUM, len, 0};
  m.params = idra_im_default_params(len);
  m.params.ica.seed = seed + 1;
  if (getenv("IDRA_EXP1_HEBB_PHYLO")) m.params.hebbian = IDRA_SIGNAL_PHYLOGENETIC;
  if (f == FEED_SPECTRUM) m.params.kmeans.width = SPECTRUM_WIDTH;
  return m;
}

static void rig_init(rig *r, feed f, uint64_t seed) {
  memset(r, 0, sizeof *r);
  static _Alignas(16) uint8_t filt_buf[1 << 20];
  idra_arena fa;
  assert_int_equal(idra_arena_init(&fa, filt_buf, sizeof filt_buf), IDRA_OK);
  idra_logpolar_params lpp = idra_logpolar_default_params(TOY_VIEW_W, TOY_VIEW_H);
  assert_int_equal(idra_logpolar_init(&r->lp, &lpp, &fa), IDRA_OK);
  idra_lpspectrum_params spp = idra_lpspectrum_default_params(TOY_VIEW_W, TOY_VIEW_H);
  assert_int_equal(idra_lpspectrum_init(&r->sp, &spp, &fa), IDRA_OK);
  idra_phylogenetic_params pp = idra_phylogenetic_default_params();
  assert_int_equal(idra_phylogenetic_init(&r->phylo, &pp), IDRA_OK);

  uint32_t len = f == FEED_GRAY ? (uint32_t)idra_logpolar_len(&r->lp) : (uint32_t)idra_lpspectrum_len(&r->sp);
  idra_net_module_desc m = module_desc(f, len, seed);
  idra_net_desc d = {1, &m, {0}, IDRA_NET_NONE};
  d.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = 1024;
  d.filter_len[IDRA_FILTER_LOGPOLAR_SATURATION] = 1024;
  d.filter_len[IDRA_FILTER_LOGPOLAR_SPECTRUM] = (uint32_t)idra_lpspectrum_len(&r->sp);
  size_t nb = 0, wb = 0;
  assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_TRAINING, &nb), IDRA_OK);
  assert_int_equal(idra_net_train_workspace_bytes(&d, &wb), IDRA_OK);
  r->arena_buf = malloc(nb);
  r->ws_buf = malloc(wb);
  assert_non_null(r->arena_buf);
  assert_non_null(r->ws_buf);
  assert_int_equal(idra_arena_init(&r->arena, r->arena_buf, nb), IDRA_OK);
  assert_int_equal(idra_arena_init(&r->ws, r->ws_buf, wb), IDRA_OK);
  idra_net_error err;
  assert_int_equal(idra_net_init(&r->net, &d, IDRA_IM_STORAGE_TRAINING, &r->arena, &err), IDRA_OK);
}

static void rig_free(rig *r) {
  free(r->arena_buf);
  free(r->ws_buf);
}

/* Filters, instinct and one network step on the view at (yaw, pitch). */
static idra_s rig_step(rig *r, feed f, const toy_world *w, double yaw, double pitch) {
  toy_world_render(w, yaw, pitch, r->view);
  idra_image img = idra_image_packed(r->view, TOY_VIEW_W, TOY_VIEW_H, IDRA_PIXEL_RGB8);
  idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0}};
  assert_int_equal(idra_logpolar_gray_saturation(&r->lp, &img, r->gray, r->sat), IDRA_OK);
  views[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){r->gray, 1024};
  views[IDRA_FILTER_LOGPOLAR_SATURATION] = (idra_filter_view){r->sat, 1024};
  if (f == FEED_SPECTRUM) {
    assert_int_equal(idra_logpolar_spectrum(&r->sp, &img, r->spec), IDRA_OK);
    views[IDRA_FILTER_LOGPOLAR_SPECTRUM] = (idra_filter_view){r->spec, idra_lpspectrum_len(&r->sp)};
  }
  idra_s phylo;
  assert_int_equal(idra_phylogenetic_step(&r->phylo, views, &phylo), IDRA_OK);
  assert_int_equal(idra_net_step(&r->net, views, phylo), IDRA_OK);
  return phylo;
}

/* The walk of eq. 5.1 in nao_sim.ini's gaze box. */
static idra_gaze_params toy_gaze_params(void) {
  idra_gaze_params p = idra_gaze_default_params();
  p.yaw_min = S(TOY_YAW_MIN), p.yaw_max = S(TOY_YAW_MAX), p.pitch_min = S(TOY_PITCH_MIN), p.pitch_max = S(TOY_PITCH_MAX);
  return p;
}

static int star_index(const toy_world *w) {
  for (int k = 0; k < w->count; k++)
    if (w->shapes[k].kind == SIM_SHAPE_STAR) return k;
  return -1;
}

static exp1_fovea fovea_of(const toy_world *w, double yaw, double pitch) {
  int k = toy_world_fovea_shape(w, yaw, pitch);
  return k < 0 ? EXP1_FOVEA_NONE : w->shapes[k].kind == SIM_SHAPE_STAR ? EXP1_FOVEA_STAR : EXP1_FOVEA_OTHER;
}

/* R2's denominator: share of steps with board A's star at the fovea over a
 * relevant = 0 walk, geometry only. */
static double baseline_star_share(const toy_world *a, uint64_t seed) {
  idra_gaze g;
  idra_gaze_params gp = toy_gaze_params();
  assert_int_equal(idra_gaze_init(&g, &gp, seed), IDRA_OK);
  int star = star_index(a), hits = 0;
  for (int t = 0; t < BASELINE_STEPS; t++) {
    idra_s yaw, pitch;
    assert_int_equal(idra_gaze_step(&g, 0, &yaw, &pitch), IDRA_OK);
    hits += toy_world_fovea_shape(a, D(yaw), D(pitch)) == star;
  }
  return (double)hits / BASELINE_STEPS;
}

static exp1_metrics run_seed(feed f, uint64_t seed, const toy_world *a, const toy_world *b, double *p13_max_phylo) {
  rig *r = malloc(sizeof *r);
  assert_non_null(r);
  rig_init(r, f, seed);

  /* ICA training: 2,000 views of board A at uniformly random gazes in the gaze box. */
  idra_rng rng;
  idra_rng_seed(&rng, seed, 11);
  idra_net_progress pr;
  for (int i = 0; i < TRAIN_VIEWS; i++) {
    double yaw = TOY_YAW_MIN + (TOY_YAW_MAX - TOY_YAW_MIN) * D(idra_rng_uniform01(&rng));
    double pitch = TOY_PITCH_MIN + (TOY_PITCH_MAX - TOY_PITCH_MIN) * D(idra_rng_uniform01(&rng));
    (void)rig_step(r, f, a, yaw, pitch);
  }
  idra_net_progress_get(&r->net, &pr);
  assert_int_equal(pr.phase, IDRA_IM_READY);
  assert_int_equal(pr.collected, TRAIN_VIEWS);
  uint32_t trained = 0;
  assert_int_equal(idra_net_train(&r->net, &r->ws, &trained), IDRA_OK);
  assert_int_equal(trained, 1);
  assert_true(idra_net_trained(&r->net));

  /* Three phases; the gaze walk is driven by the previous step's relevant signal. */
  idra_gaze g;
  idra_gaze_params gp = toy_gaze_params();
  assert_int_equal(idra_gaze_init(&g, &gp, seed), IDRA_OK);
  exp1_step *steps = calloc(3 * PHASE_STEPS, sizeof *steps);
  assert_non_null(steps);
  idra_s relevant = 0;
  *p13_max_phylo = 0;
  for (int t = 0; t < 3 * PHASE_STEPS; t++) {
    int phase = 1 + t / PHASE_STEPS;
    const toy_world *w = phase == 2 ? b : a;
    idra_s yaw, pitch;
    assert_int_equal(idra_gaze_step(&g, relevant, &yaw, &pitch), IDRA_OK);
    idra_s phylo = rig_step(r, f, w, D(yaw), D(pitch));
    idra_net_telemetry tm;
    assert_int_equal(idra_net_telemetry_get(&r->net, 0, &tm), IDRA_OK);
    idra_net_output(&r->net, NULL, NULL, &relevant);
    assert_true(relevant == tm.relevant && tm.relevant == idra_max(phylo, tm.ontogenetic));
    steps[t] = (exp1_step){phase, fovea_of(w, D(yaw), D(pitch)), D(phylo), D(tm.ontogenetic), tm.categories};
    if (phase != 2) *p13_max_phylo = fmax(*p13_max_phylo, D(phylo));
  }
  exp1_metrics m;
  exp1_metrics_compute(steps, 3 * PHASE_STEPS, baseline_star_share(a, seed + 1000), &m);
  free(steps);
  rig_free(r);
  free(r);
  return m;
}

/* Runs seeds 0..n-1 and checks the targets. */
static void run_experiment(feed f, double r1_med_min, double r1_each_min, double r2_med_min, double r3_med_min) {
  int n = MAX_SEEDS;
  const char *env = getenv("IDRA_EXP1_SEEDS");
  if (env && atoi(env) >= 1 && atoi(env) <= MAX_SEEDS) n = atoi(env);
  toy_world a, b;
  assert_int_equal(toy_world_init(&a, TOY_BOARD_A), 0);
  assert_int_equal(toy_world_init(&b, TOY_BOARD_B), 0);
  double r1[MAX_SEEDS], r2[MAX_SEEDS], r3[MAX_SEEDS];
  int ok_p1 = 1, ok_phylo = 1, ok_p2 = 1, ok_each = 1;
  print_message("  %s feeding the IM (%s build), seeds 0-%d:\n", f == FEED_GRAY ? "logpolar_gray" : "logpolar_spectrum",
                IDRA_SCALAR_NAME, n - 1);
  print_message("  seed | categories p1 p2 p3 | phylo p1 p2 p3      | onto p3 star/other/none (n)          | "
                "star share / base | R1     R2     R3\n");
  for (int s = 0; s < n; s++) {
    double max_phylo;
    exp1_metrics m = run_seed(f, (uint64_t)s, &a, &b, &max_phylo);
    print_message("  %4d | %9u %3u %3u | %.3f %.3f %.3f | %.3f/%.3f/%.3f (%u/%u/%u) | %.4f / %.4f | %6.2f %6.2f %6.2f\n", s,
                  m.categories_created[0], m.categories_created[1], m.categories_created[2], m.mean_phylogenetic[0],
                  m.mean_phylogenetic[1], m.mean_phylogenetic[2], m.p3_onto_star, m.p3_onto_other, m.p3_onto_none,
                  m.p3_star, m.p3_other, m.p3_none, m.star_share, m.baseline_share, m.r1, m.r2, m.r3);
    ok_p1 &= m.categories_created[0] == 0; /* nothing is relevant on the black board */
    ok_phylo &= max_phylo < 0.01;          /* phylogenetic ~ 0 in phases 1 and 3 */
    ok_p2 &= m.categories_created[1] > 0;  /* the colour stars make categories */
    ok_each &= m.r1 >= r1_each_min;
    r1[s] = m.r1, r2[s] = m.r2, r3[s] = m.r3;
  }
  double m1 = exp1_median(r1, (size_t)n), m2 = exp1_median(r2, (size_t)n), m3 = exp1_median(r3, (size_t)n);
  int met = m1 >= r1_med_min && m2 >= r2_med_min && m3 >= r3_med_min && ok_each;
  print_message("  median, %d seeds | R1 %6.2f (target >= %.1f) | R2 %6.2f (>= %.1f) | R3 %6.2f (>= %.1f): %s\n", n, m1,
                r1_med_min, m2, r2_med_min, m3, r3_med_min, met ? "targets met" : "TARGETS MISSED");
  assert_true(ok_p1);
  assert_true(ok_phylo);
  assert_true(ok_p2);
  assert_true(ok_each);
  assert_true(m1 >= r1_med_min);
  assert_true(m2 >= r2_med_min);
  assert_true(m3 >= r3_med_min);
  toy_world_free(&a);
  toy_world_free(&b);
}

static void experiment1_gray(void **state) {
  (void)state;
  run_experiment(FEED_GRAY, 3.0, 2.0, 2.0, 1.5);
}

static void experiment1_spectrum(void **state) {
  (void)state;
  run_experiment(FEED_SPECTRUM, 10.0, 2.0, 2.0, 4.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(experiment1_gray),
    cmocka_unit_test(experiment1_spectrum),
  };
  return cmocka_run_group_tests_name("experiment1_synthetic_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

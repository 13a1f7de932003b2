/* Experiment 1 without the simulator (thesis §5.1, DESIGN.md §6): the
 * toy world of test/toyworld_exp1 seen through the real core, a one-module
 * network on logpolar_gray (the thesis) or on logpolar_spectrum (beyond the
 * thesis), the saturation instinct on logpolar_saturation, and the random
 * gaze walk of eq. 5.1 driven by the module's relevant signal (each step's
 * relevant signal sets the next gaze move). One seed is test/exp1_rig's,
 * shared with test_experiment1_variants (the same on the variant scenes).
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

#include "exp1_rig.h"
#include "idra/filters.h"
#include "idra/im.h"

enum { MAX_SEEDS = 5 };

typedef enum feed { FEED_GRAY = 0, FEED_SPECTRUM = 1 } feed;

/* Activation width of the spectrum feed's IM, as in config/nets/exp1_spectrum.ini
 * (the gray feed keeps idra_im_default_params' 0.5; see the file comment). */
#define SPECTRUM_WIDTH IDRA_C(0.4)

/* The two feeds: the core's default filter and module parameters, but for
 * the spectrum's activation width. */
static exp1_feed feed_of(feed f) {
  exp1_feed x;
  memset(&x, 0, sizeof x);
  x.filter = f == FEED_GRAY ? IDRA_FILTER_LOGPOLAR_GRAY : IDRA_FILTER_LOGPOLAR_SPECTRUM;
  x.spectrum = idra_lpspectrum_default_params(TOY_VIEW_W, TOY_VIEW_H);
  x.im = idra_im_default_params(0); /* the rig sets the input length */
  if (getenv("IDRA_EXP1_HEBB_PHYLO")) x.im.hebbian = IDRA_SIGNAL_PHYLOGENETIC;
  if (f == FEED_SPECTRUM) x.im.kmeans.width = SPECTRUM_WIDTH;
  return x;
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
  exp1_feed x = feed_of(f);
  print_message("  %s feeding the IM (%s build), seeds 0-%d:\n", f == FEED_GRAY ? "logpolar_gray" : "logpolar_spectrum",
                IDRA_SCALAR_NAME, n - 1);
  print_message("  seed | categories p1 p2 p3 | phylo p1 p2 p3      | onto p3 star/other/none (n)          | "
                "star share / base | R1     R2     R3\n");
  for (int s = 0; s < n; s++) {
    exp1_seed_result res = exp1_run_seed(&x, (uint64_t)s, &a, &b, SIM_SHAPE_STAR);
    const exp1_metrics m = res.m;
    print_message("  %4d | %9u %3u %3u | %.3f %.3f %.3f | %.3f/%.3f/%.3f (%u/%u/%u) | %.4f / %.4f | %6.2f %6.2f %6.2f\n", s,
                  m.categories_created[0], m.categories_created[1], m.categories_created[2], m.mean_phylogenetic[0],
                  m.mean_phylogenetic[1], m.mean_phylogenetic[2], m.p3_onto_star, m.p3_onto_other, m.p3_onto_none,
                  m.p3_star, m.p3_other, m.p3_none, m.star_share, m.baseline_share, m.r1, m.r2, m.r3);
    ok_p1 &= m.categories_created[0] == 0; /* nothing is relevant on the black board */
    ok_phylo &= res.max_phylogenetic_a < 0.01; /* phylogenetic ~ 0 in phases 1 and 3 */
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

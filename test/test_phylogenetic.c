/* Phylogenetic Module: the instinct functions on crafted vectors (exact
 * expectations), saturation_fraction on crafted frames through the real
 * log-polar filter, the combinations, "each instinct reads only its filter",
 * telemetry, and every error path. */
#include "test_util.h"

#include "idra/filters.h"
#include "idra/phylogenetic.h"

enum { W = 160, H = 120, CELLS = 1024 };

static _Alignas(16) uint8_t arena_buf[64 * 1024];
static uint8_t frame[W * H * 3];
static idra_s sat[CELLS], gray[CELLS];

static void fill(const uint8_t rgb[3]) {
  for (int i = 0; i < W * H; i++) memcpy(frame + 3 * i, rgb, 3);
}

static void disc(double cx, double cy, double r, const uint8_t rgb[3]) {
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) memcpy(frame + 3 * (y * W + x), rgb, 3);
}

static idra_filter_view *views_with(idra_filter_view *v, const idra_s *s, const idra_s *g) {
  memset(v, 0, sizeof(idra_filter_view) * IDRA_FILTER_KIND_COUNT);
  if (s) v[IDRA_FILTER_LOGPOLAR_SATURATION] = (idra_filter_view){s, CELLS};
  if (g) v[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){g, CELLS};
  return v;
}

static void fraction_and_mean_on_vectors(void **state) {
  (void)state;
  idra_instinct_params p = idra_instinct_saturation_fraction();
  assert_int_equal(p.filter, IDRA_FILTER_LOGPOLAR_SATURATION);
  assert_close(D(p.threshold), 0.5, 0);
  assert_close(D(p.gain), 16, 0);
  idra_s v[CELLS], out;
  const size_t counts[] = {0, 1, 17, 64, 65, 500, 1024};
  for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
    for (size_t i = 0; i < CELLS; i++) v[i] = i < counts[k] ? S(0.75) : S(0.25);
    v[CELLS - 1] = counts[k] == CELLS ? S(0.75) : S(0.5); /* at the threshold: not counted */
    assert_int_equal(idra_instinct_eval(&p, v, CELLS, &out), IDRA_OK);
    double want = fmin(1.0, 16.0 * (double)counts[k] / CELLS);
    assert_close(D(out), want, PER_BUILD(2 * 16 * FIXED_LSB, 1e-6));
  }
  /* A gain of 1 gives the plain share; 64 of 1024 cells reach 1 at gain 16. */
  for (size_t i = 0; i < CELLS; i++) v[i] = i < 64 ? S(1) : 0;
  assert_int_equal(idra_instinct_eval(&p, v, CELLS, &out), IDRA_OK);
  assert_true(out == IDRA_ONE);
  p.gain = S(1);
  assert_int_equal(idra_instinct_eval(&p, v, CELLS, &out), IDRA_OK);
  assert_close(D(out), 64.0 / 1024, PER_BUILD(FIXED_LSB, 1e-7));
  /* Mean, clipped. */
  idra_instinct_params m = {IDRA_INSTINCT_MEAN, IDRA_FILTER_JOINT_VECTOR, 0, S(2), 4};
  idra_s j[4] = {S(0.1), S(0.2), S(0.3), S(0.2)};
  assert_int_equal(idra_instinct_eval(&m, j, 4, &out), IDRA_OK);
  assert_close(D(out), 2 * 0.2, PER_BUILD(4 * FIXED_LSB, 1e-6));
  m.gain = S(10);
  assert_int_equal(idra_instinct_eval(&m, j, 4, &out), IDRA_OK);
  assert_true(out == IDRA_ONE);
  /* Errors: length, NULL data, bad params; *out is 0 after a failure. */
  assert_int_equal(idra_instinct_eval(&m, j, 3, &out), IDRA_EMISMATCH);
  assert_true(out == 0);
  assert_int_equal(idra_instinct_eval(&m, NULL, 4, &out), IDRA_EINVAL);
  assert_int_equal(idra_instinct_eval(&m, j, 0, &out), IDRA_EINVAL);
  assert_int_equal(idra_instinct_eval(&m, j, 4, NULL), IDRA_EINVAL);
  m.gain = S(-1);
  assert_int_equal(idra_instinct_eval(&m, j, 4, &out), IDRA_EINVAL);
}

static void saturation_instinct_on_frames(void **state) {
  (void)state;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_logpolar_params lpp = idra_logpolar_default_params(W, H);
  idra_logpolar lp;
  assert_int_equal(idra_logpolar_init(&lp, &lpp, &a), IDRA_OK);
  idra_phylogenetic_params pp = idra_phylogenetic_default_params();
  idra_phylogenetic m;
  assert_int_equal(idra_phylogenetic_init(&m, &pp), IDRA_OK);
  idra_filter_view views[IDRA_FILTER_KIND_COUNT];
  idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  const uint8_t white[3] = {255, 255, 255}, black[3] = {0, 0, 0}, red[3] = {220, 20, 20}, pale[3] = {255, 180, 180};
  const double cx = (W - 1) / 2.0, cy = (H - 1) / 2.0;
  struct {
    const char *what;
    double lo, hi;
  } cases[] = {
    {"white view", 0, 0},
    {"black disc at the fovea", 0, 0},
    {"red disc r=20 at the fovea", 1, 1},
    {"red disc r=20 off the fovea (40 px)", 0, 0.8},
    {"small red disc r=3 at the fovea", 0.9, 1},
    {"pale (S=0.29) disc at the fovea", 0, 0},
    {"red everywhere", 1, 1},
  };
  idra_s signal, values[7];
  for (int k = 0; k < 7; k++) {
    fill(k == 6 ? red : white);
    if (k == 1) disc(cx, cy, 20, black);
    if (k == 2) disc(cx, cy, 20, red);
    if (k == 3) disc(cx + 40, cy, 20, red);
    if (k == 4) disc(cx, cy, 3, red);
    if (k == 5) disc(cx, cy, 20, pale);
    assert_int_equal(idra_logpolar_gray_saturation(&lp, &img, gray, sat), IDRA_OK);
    assert_int_equal(idra_phylogenetic_step(&m, views_with(views, sat, gray), &signal), IDRA_OK);
    values[k] = signal;
    print_message("  %-38s phylogenetic %.4f\n", cases[k].what, D(signal));
    assert_true(D(signal) >= cases[k].lo - 1e-9 && D(signal) <= cases[k].hi + 1e-9);
    assert_true(m.signal == signal && m.values[0] == signal);
  }
  /* The fovea weighs most: the same disc counts for less off-centre. */
  assert_true(values[3] < values[2]);
  /* A gray frame has no saturation at all. */
  static uint8_t g8[W * H];
  memset(g8, 90, sizeof g8);
  idra_image gi = idra_image_packed(g8, W, H, IDRA_PIXEL_GRAY8);
  assert_int_equal(idra_logpolar_saturation(&lp, &gi, sat), IDRA_OK);
  assert_int_equal(idra_phylogenetic_step(&m, views_with(views, sat, NULL), &signal), IDRA_OK);
  assert_true(signal == 0);
}

static void combinations_and_own_filter_only(void **state) {
  (void)state;
  static idra_s s_vec[CELLS], g_vec[CELLS];
  for (int i = 0; i < CELLS; i++) {
    s_vec[i] = i < 16 ? S(0.9) : 0; /* saturation_fraction: 16 * 16/1024 = 0.25 */
    g_vec[i] = S(0.3);              /* mean 0.3 * gain 2 = 0.6 */
  }
  idra_phylogenetic_params pp = idra_phylogenetic_default_params();
  pp.count = 2;
  pp.instincts[1] = (idra_instinct_params){IDRA_INSTINCT_MEAN, IDRA_FILTER_LOGPOLAR_GRAY, 0, S(2), CELLS};
  const idra_phylo_combine modes[3] = {IDRA_PHYLO_MAX, IDRA_PHYLO_MEAN, IDRA_PHYLO_PROBSUM};
  const double want[3] = {0.6, (0.25 + 0.6) / 2, 1 - 0.75 * 0.4};
  idra_filter_view views[IDRA_FILTER_KIND_COUNT];
  for (int k = 0; k < 3; k++) {
    pp.combine = modes[k];
    idra_phylogenetic m;
    assert_int_equal(idra_phylogenetic_init(&m, &pp), IDRA_OK);
    idra_s signal;
    assert_int_equal(idra_phylogenetic_step(&m, views_with(views, s_vec, g_vec), &signal), IDRA_OK);
    assert_close(D(signal), want[k], PER_BUILD(8 * FIXED_LSB, 1e-6));
    assert_close(D(m.values[0]), 0.25, PER_BUILD(4 * FIXED_LSB, 1e-6));
    assert_close(D(m.values[1]), 0.6, PER_BUILD(4 * FIXED_LSB, 1e-6));
    /* Other filters' contents do not matter: fill the unread ones with junk. */
    static idra_s junk[CELLS];
    for (int i = 0; i < CELLS; i++) junk[i] = S(7);
    views[IDRA_FILTER_LOGPOLAR_SPECTRUM] = (idra_filter_view){junk, CELLS};
    views[IDRA_FILTER_JOINT_VECTOR] = (idra_filter_view){junk, 4};
    idra_s again;
    assert_int_equal(idra_phylogenetic_step(&m, views, &again), IDRA_OK);
    assert_true(again == signal);
    /* A filter an instinct needs is missing: refused, signal 0. */
    views[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){NULL, 0};
    assert_int_equal(idra_phylogenetic_step(&m, views, &again), IDRA_EINVAL);
    assert_true(again == 0 && m.signal == 0);
    /* The wrong length for the second instinct. */
    views[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){g_vec, CELLS - 1};
    assert_int_equal(idra_phylogenetic_step(&m, views, &again), IDRA_EMISMATCH);
    assert_true(again == 0);
  }
  /* No instincts: the signal is 0. */
  idra_phylogenetic_params none = {0};
  idra_phylogenetic m;
  assert_int_equal(idra_phylogenetic_init(&m, &none), IDRA_OK);
  idra_s signal = S(1);
  assert_int_equal(idra_phylogenetic_step(&m, views_with(views, s_vec, g_vec), &signal), IDRA_OK);
  assert_true(signal == 0);
}

static void bad_parameters_are_refused(void **state) {
  (void)state;
  idra_phylogenetic m;
  idra_phylogenetic_params good = idra_phylogenetic_default_params(), bad[6];
  for (int i = 0; i < 6; i++) bad[i] = good;
  bad[0].count = IDRA_PHYLO_MAX_INSTINCTS + 1;
  bad[1].instincts[0].kind = IDRA_INSTINCT_KIND_COUNT;
  bad[2].instincts[0].filter = IDRA_FILTER_LOGPOLAR_GRAY; /* saturation_fraction reads saturation only */
  bad[3].instincts[0].kind = IDRA_INSTINCT_MEAN, bad[3].instincts[0].filter = IDRA_FILTER_CARTESIAN_RGB;
  bad[4].instincts[0].gain = S(-0.5);
  bad[5].combine = (idra_phylo_combine)9;
  for (int i = 0; i < 6; i++) assert_int_equal(idra_phylogenetic_init(&m, &bad[i]), IDRA_EINVAL);
  assert_int_equal(idra_phylogenetic_init(NULL, &good), IDRA_EINVAL);
  assert_int_equal(idra_phylogenetic_init(&m, NULL), IDRA_EINVAL);
  assert_int_equal(idra_phylogenetic_init(&m, &good), IDRA_OK);
  idra_s signal;
  idra_filter_view views[IDRA_FILTER_KIND_COUNT];
  assert_int_equal(idra_phylogenetic_step(&m, NULL, &signal), IDRA_EINVAL);
  assert_int_equal(idra_phylogenetic_step(&m, views_with(views, sat, NULL), NULL), IDRA_EINVAL);
  assert_int_equal(idra_phylogenetic_step(NULL, views, &signal), IDRA_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(fraction_and_mean_on_vectors),
    cmocka_unit_test(saturation_instinct_on_frames),
    cmocka_unit_test(combinations_and_own_filter_only),
    cmocka_unit_test(bad_parameters_are_refused),
  };
  return cmocka_run_group_tests_name("phylogenetic_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

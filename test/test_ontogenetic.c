/* Ontogenetic Module: eq. 3.4 against its closed form, the fixing rule,
 * eq. 3.3 against a naive maximum, growth, clamping, a naive double
 * simulation of mixed sequences, save/restore and every error code. */
#include "test_util.h"

#include "idra/ontogenetic.h"
#include "idra/rng.h"

static _Alignas(16) uint8_t arena_buf[1 << 16];

static void init_o(idra_ontogenetic *o, uint32_t capacity, double eta, double fix) {
  idra_arena a;
  idra_ontogenetic_params p = {capacity, S(eta), S(fix)};
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  assert_int_equal(idra_ontogenetic_init(o, &p, &a), IDRA_OK);
}

/* With constant y and h, eq. 3.4 is w_t = w* + (w_0 - w*) (1 - eta y^2)^t,
 * w* = h / y, as long as w stays in [0, 1] and below the fix threshold. */
static void constant_inputs_follow_the_closed_form(void **state) {
  (void)state;
  const double cases[][4] = {
    /* eta, y, h, w0 */
    {0.1, 1.0, 0.5, 0.0}, {0.1, 0.5, 0.2, 0.0}, {0.05, 0.8, 0.3, 0.7}, {0.2, 0.9, 0.0, 0.75}, {0.1, 0.3, 0.1, 0.5},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    idra_ontogenetic o;
    init_o(&o, 4, cases[c][0], 0.8);
    assert_int_equal(idra_ontogenetic_grow(&o, 1), IDRA_OK);
    idra_s w0 = S(cases[c][3]);
    assert_int_equal(idra_ontogenetic_restore(&o, 1, &w0), IDRA_OK);
    /* The quantised values are what the module sees. */
    double eta = D(S(cases[c][0])), y = D(S(cases[c][1])), h = D(S(cases[c][2]));
    double rate = eta * y * y, wstar = h / y;
    /* Fixed: under 2 LSB of rounding per step, damped by (1 - eta y^2). */
    double tol = PER_BUILD(2 * FIXED_LSB / rate + 2 * FIXED_LSB, 1e-5);
    idra_s ys = S(cases[c][1]);
    for (int t = 1; t <= 300; t++) {
      idra_ontogenetic_learn(&o, &ys, S(cases[c][2]));
      double want = wstar + (D(w0) - wstar) * pow(1 - rate, t);
      assert_close(D(o.weights[0]), want, tol);
    }
    assert_false(idra_ontogenetic_is_fixed(&o, 0));
  }
}

static void weights_fix_at_the_threshold_and_stay(void **state) {
  (void)state;
  idra_ontogenetic o;
  init_o(&o, 3, 0.1, 0.8);
  assert_int_equal(idra_ontogenetic_grow(&o, 2), IDRA_OK);
  const idra_s y[2] = {IDRA_ONE, IDRA_ONE};
  /* h = y = 1: w_t = 1 - 0.9^t crosses 0.8 at t = 16 (0.7941 -> 0.8147). */
  for (int t = 1; t <= 16; t++) {
    idra_ontogenetic_learn(&o, y, IDRA_ONE);
    double want = 1 - pow(1 - D(S(0.1)), t);
    if (t < 16) {
      assert_close(D(o.weights[0]), want, PER_BUILD(8 * FIXED_LSB, 1e-5));
      assert_false(idra_ontogenetic_is_fixed(&o, 0));
    }
  }
  assert_true(o.weights[0] == IDRA_ONE && o.weights[1] == IDRA_ONE);
  assert_true(idra_ontogenetic_is_fixed(&o, 0));
  /* A fixed weight ignores learning; a fresh one decays under h = 0. */
  assert_int_equal(idra_ontogenetic_grow(&o, 3), IDRA_OK);
  assert_true(o.weights[2] == 0);
  idra_s w3[3] = {IDRA_ONE, IDRA_ONE, S(0.5)};
  assert_int_equal(idra_ontogenetic_restore(&o, 3, w3), IDRA_OK);
  const idra_s y3[3] = {IDRA_ONE, S(0.25), IDRA_ONE};
  for (int t = 1; t <= 20; t++) {
    idra_ontogenetic_learn(&o, y3, 0);
    assert_true(o.weights[0] == IDRA_ONE && o.weights[1] == IDRA_ONE);
    assert_close(D(o.weights[2]), 0.5 * pow(1 - D(S(0.1)), t), PER_BUILD(12 * FIXED_LSB, 1e-6));
  }
  assert_false(idra_ontogenetic_is_fixed(&o, 2));
  assert_false(idra_ontogenetic_is_fixed(&o, 7)); /* past count */
}

static void signal_is_the_largest_product(void **state) {
  (void)state;
  idra_ontogenetic o;
  init_o(&o, 16, 0.1, 0.8);
  idra_s y[16];
  assert_int_equal(idra_ontogenetic_grow(&o, 0), IDRA_OK);
  for (int i = 0; i < 16; i++) y[i] = IDRA_ONE;
  assert_true(idra_ontogenetic_signal(&o, y) == 0); /* no categories */
  idra_rng r;
  idra_rng_seed(&r, 2, 2);
  for (int trial = 0; trial < 200; trial++) {
    uint32_t n = 1 + idra_rng_below(&r, 12);
    idra_s w[16];
    for (uint32_t i = 0; i < n; i++) {
      w[i] = idra_rng_uniform(&r, 0, S(0.79));
      if (idra_rng_below(&r, 5) == 0) w[i] = IDRA_ONE;
    }
    assert_int_equal(idra_ontogenetic_restore(&o, n, w), IDRA_OK);
    double best = 0;
    for (int i = 0; i < 16; i++) y[i] = idra_rng_uniform01(&r);
    for (uint32_t i = 0; i < n; i++) best = fmax(best, D(y[i]) * D(w[i]));
    assert_close(D(idra_ontogenetic_signal(&o, y)), best, PER_BUILD(0.5 * FIXED_LSB, 1e-7));
  }
  /* y outside [0, 1] is clamped. */
  idra_s w1 = S(0.5);
  assert_int_equal(idra_ontogenetic_restore(&o, 1, &w1), IDRA_OK);
  y[0] = S(3);
  assert_true(idra_ontogenetic_signal(&o, y) == S(0.5));
  y[0] = S(-1);
  assert_true(idra_ontogenetic_signal(&o, y) == 0);
}

/* Eq. 3.4 with clamping and the fixing rule, in double. */
static void ref_learn(double *w, uint32_t n, const double *y, double h, double eta, double fix, double *margin) {
  h = fmin(fmax(h, 0), 1);
  for (uint32_t i = 0; i < n; i++) {
    if (w[i] >= fix) {
      w[i] = 1;
      continue;
    }
    double yi = fmin(fmax(y[i], 0), 1);
    double v = fmin(fmax(w[i] + eta * (h * yi - w[i] * yi * yi), 0), 1);
    *margin = fmin(*margin, fabs(v - fix));
    w[i] = v >= fix ? 1 : v;
  }
}

static void mixed_sequences_match_a_double_simulation(void **state) {
  (void)state;
  idra_ontogenetic o;
  init_o(&o, 8, 0.1, 0.8);
  idra_rng r;
  idra_rng_seed(&r, 4, 4);
  double w[8] = {0}, margin = 1;
  uint32_t n = 2;
  assert_int_equal(idra_ontogenetic_grow(&o, n), IDRA_OK);
  int fixed_seen = 0;
  for (int t = 0; t < 400; t++) {
    if (t % 50 == 49 && n < 8) {
      n++; /* a category is born, at weight 0 */
      assert_int_equal(idra_ontogenetic_grow(&o, n), IDRA_OK);
    }
    idra_s ys[8];
    double yd[8];
    for (uint32_t i = 0; i < 8; i++) {
      ys[i] = idra_rng_uniform(&r, S(-0.1), S(1.1));
      yd[i] = D(ys[i]);
    }
    idra_s h = idra_rng_uniform(&r, S(-0.2), S(1.2));
    idra_ontogenetic_learn(&o, ys, h);
    ref_learn(w, n, yd, D(h), D(S(0.1)), D(S(0.8)), &margin);
    for (uint32_t i = 0; i < n; i++) assert_close(D(o.weights[i]), w[i], PER_BUILD(8 * FIXED_LSB, 1e-5));
    for (uint32_t i = n; i < 8; i++) assert_true(o.weights[i] == 0);
    fixed_seen |= idra_ontogenetic_is_fixed(&o, 0);
  }
  /* No weight came near enough to 0.8 for rounding to flip the rule. */
  if (!(margin > PER_BUILD(16 * FIXED_LSB, 1e-5))) fail_msg("margin %.3g", margin);
  assert_true(fixed_seen);
}

static void weights_stay_in_the_unit_interval(void **state) {
  (void)state;
  idra_ontogenetic o;
  init_o(&o, 2, 1.0, 2.0); /* eta 1, fixing disabled */
  assert_int_equal(idra_ontogenetic_grow(&o, 2), IDRA_OK);
  const idra_s y[2] = {S(0.5), S(0.25)};
  for (int t = 0; t < 50; t++) {
    idra_ontogenetic_learn(&o, y, S(5)); /* h clamped to 1; w* = 1/y > 1 */
    assert_true(o.weights[0] >= 0 && o.weights[0] <= IDRA_ONE);
  }
  assert_true(o.weights[0] == IDRA_ONE && o.weights[1] == IDRA_ONE);
  assert_false(idra_ontogenetic_is_fixed(&o, 0));
  for (int t = 0; t < 50; t++) idra_ontogenetic_learn(&o, y, 0);
  assert_true(o.weights[0] < S(0.01) && o.weights[0] >= 0); /* fixing off: it decays */
}

static void growth_restore_and_errors(void **state) {
  (void)state;
  idra_ontogenetic o;
  idra_arena a;
  const idra_ontogenetic_params bad[] = {
    {0, S(0.1), S(0.8)},
    {IDRA_ONTOGENETIC_MAX_CATEGORIES + 1, S(0.1), S(0.8)},
    {4, 0, S(0.8)},
    {4, S(1.5), S(0.8)},
    {4, S(0.1), 0},
  };
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(idra_ontogenetic_bytes(&bad[i]), 0);
    assert_int_equal(idra_ontogenetic_init(&o, &bad[i], &a), IDRA_EINVAL);
  }
  idra_ontogenetic_params p = idra_ontogenetic_default_params(128);
  assert_true(p.learning_rate == S(0.1) && p.fix_threshold == S(0.8));
  assert_int_equal(idra_ontogenetic_init(NULL, &p, &a), IDRA_EINVAL);
  assert_int_equal(idra_arena_init(&a, arena_buf, 128 * sizeof(idra_s) - 1), IDRA_OK);
  assert_int_equal(idra_ontogenetic_init(&o, &p, &a), IDRA_ENOMEM);
  assert_int_equal(idra_arena_init(&a, arena_buf + 2, idra_ontogenetic_bytes(&p)), IDRA_OK);
  assert_int_equal(idra_ontogenetic_init(&o, &p, &a), IDRA_OK);

  assert_int_equal(idra_ontogenetic_grow(&o, 3), IDRA_OK);
  assert_int_equal(idra_ontogenetic_grow(&o, 2), IDRA_EINVAL);
  assert_int_equal(idra_ontogenetic_grow(&o, 129), IDRA_ERANGE);
  assert_int_equal(idra_ontogenetic_grow(NULL, 4), IDRA_EINVAL);
  assert_int_equal(o.count, 3);
  const idra_s w[3] = {S(0.25), IDRA_ONE, S(0.5)};
  assert_int_equal(idra_ontogenetic_restore(&o, 3, w), IDRA_OK);
  const idra_s bad_w[3][2] = {{S(-0.1), 0}, {S(1.1), 0}, {S(0.9), 0}};
  for (int i = 0; i < 3; i++) assert_int_equal(idra_ontogenetic_restore(&o, 2, bad_w[i]), IDRA_ECORRUPT);
  assert_int_equal(idra_ontogenetic_restore(&o, 129, w), IDRA_ECORRUPT);
  assert_int_equal(idra_ontogenetic_restore(&o, 3, NULL), IDRA_EINVAL);
  assert_memory_equal(o.weights, w, sizeof w); /* unchanged by the refusals */
  assert_int_equal(idra_ontogenetic_restore(&o, 1, w), IDRA_OK);
  assert_true(o.count == 1 && o.weights[1] == 0 && o.weights[2] == 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(constant_inputs_follow_the_closed_form),
    cmocka_unit_test(weights_fix_at_the_threshold_and_stay),
    cmocka_unit_test(signal_is_the_largest_product),
    cmocka_unit_test(mixed_sequences_match_a_double_simulation),
    cmocka_unit_test(weights_stay_in_the_unit_interval),
    cmocka_unit_test(growth_restore_and_errors),
  };
  return cmocka_run_group_tests_name("ontogenetic_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

/* Motor profiles: integration against a numerical integral, joint limits,
 * random weights. */
#include "test_util.h"

#include "idra/primitives.h"
#include "idra/profile.h"

static _Alignas(16) uint8_t arena_buf[1 << 16];

static void a_unit_profile_moves_exactly_one_stroke(void **state) {
  (void)state;
  idra_s ones[100], traj[100];
  for (int k = 0; k < 100; k++) ones[k] = IDRA_ONE;
  assert_int_equal(idra_profile_integrate(ones, 100, IDRA_PROFILE_DEFAULT_STROKE, S(0.25), S(-2), S(2), traj), IDRA_OK);
  for (int k = 0; k < 100; k++) assert_close(D(traj[k]), 0.25 + (k + 1) / 100.0, PER_BUILD(FIXED_LSB, 1e-5));
}

/* The end position is q0 + stroke * (1/S) sum_k a(t_k): the midpoint rule of
 * stroke * (1/100) * integral of a over 0..100, which we also compute in
 * double from eq. 3.5 directly. */
static void displacement_is_the_integral_of_the_profile(void **state) {
  (void)state;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_primitives_params p = idra_primitives_default_params(100);
  idra_primitives bank;
  assert_int_equal(idra_primitives_init(&bank, &p, &a), IDRA_OK);
  idra_rng r;
  idra_rng_seed(&r, 3, 0);
  for (int trial = 0; trial < 20; trial++) {
    idra_s w[5], prof[100], traj[100];
    idra_profile_random_weights(&r, w, 5);
    idra_primitives_synthesize(&bank, w, prof);
    idra_s stroke = S(0.5 + 0.05 * trial);
    assert_int_equal(idra_profile_integrate(prof, 100, stroke, 0, S(-10), S(10), traj), IDRA_OK);
    /* fine numerical integral of sum w_i p_i over [0, 100] */
    double integral = 0;
    const int fine = 20000;
    for (int j = 0; j < fine; j++) {
      double t = 100.0 * (j + 0.5) / fine, v = 0;
      for (int i = 0; i < 5; i++) v += D(w[i]) * exp(-pow(t - (20.0 * i + 10), 2) / (2 * 6.7 * 6.7));
      integral += v * 100.0 / fine;
    }
    double want = D(stroke) * integral / 100.0;
    /* 100 midpoints of sigma-6.7 bells: the rule itself is good to ~1e-5. */
    assert_close(D(traj[99]), want, 1e-4);
  }
}

static void joint_limits_are_respected_at_every_sub_step(void **state) {
  (void)state;
  idra_s prof[50], traj[50];
  for (int k = 0; k < 50; k++) prof[k] = k < 25 ? S(1) : S(-1);
  assert_int_equal(idra_profile_integrate(prof, 50, S(2), S(0.1), S(-0.2), S(0.5), traj), IDRA_OK);
  int hit_hi = 0, hit_lo = 0;
  for (int k = 0; k < 50; k++) {
    assert_true(traj[k] >= S(-0.2) && traj[k] <= S(0.5));
    hit_hi += traj[k] == S(0.5);
    hit_lo += traj[k] == S(-0.2);
  }
  assert_true(hit_hi > 0 && hit_lo > 0);
  /* Going back down from the limit, not from where it would have been. */
  assert_int_equal(idra_profile_integrate(prof, 50, S(2), S(0.1), S(-1), S(0.5), traj), IDRA_OK);
  assert_close(D(traj[49]), 0.5 - 25 * 2.0 / 50, PER_BUILD(4 * FIXED_LSB, 1e-5));
  /* A start outside the limits is clamped first. */
  idra_s zero[3] = {0, 0, 0};
  assert_int_equal(idra_profile_integrate(zero, 3, S(1), S(3), S(-1), S(1), traj), IDRA_OK);
  assert_close(D(traj[2]), 1, 0);
}

static void random_weights_are_uniform_in_minus_one_one(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 4, 0);
  idra_s w[10000];
  idra_profile_random_weights(&r, w, 10000);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < 10000; i++) {
    assert_true(w[i] >= S(-1) && w[i] <= S(1));
    sum += D(w[i]);
    sum2 += D(w[i]) * D(w[i]);
  }
  assert_close(sum / 10000, 0, 0.02);
  assert_close(sum2 / 10000, 1.0 / 3, 0.02);
}

static void bad_arguments_are_refused(void **state) {
  (void)state;
  idra_s p[2] = {0, 0}, out[2];
  assert_int_equal(idra_profile_integrate(p, 0, S(1), 0, S(-1), S(1), out), IDRA_EINVAL);
  assert_int_equal(idra_profile_integrate(p, 2, S(1), 0, S(1), S(-1), out), IDRA_EINVAL);
  assert_int_equal(idra_profile_integrate(NULL, 2, S(1), 0, S(-1), S(1), out), IDRA_EINVAL);
  assert_int_equal(idra_profile_integrate(p, 2, S(1), 0, S(-1), S(1), NULL), IDRA_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(a_unit_profile_moves_exactly_one_stroke),
    cmocka_unit_test(displacement_is_the_integral_of_the_profile),
    cmocka_unit_test(joint_limits_are_respected_at_every_sub_step),
    cmocka_unit_test(random_weights_are_uniform_in_minus_one_one),
    cmocka_unit_test(bad_arguments_are_refused),
  };
  return cmocka_run_group_tests_name("profile_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

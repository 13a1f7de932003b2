/* The seeded generator: reproducible streams, ranges, and sane moments. */
#include "test_util.h"

#include "idra/rng.h"

static void same_seed_same_stream_other_seed_other_stream(void **state) {
  (void)state;
  idra_rng a, b, c;
  idra_rng_seed(&a, 7, 1);
  idra_rng_seed(&b, 7, 1);
  idra_rng_seed(&c, 8, 1);
  int differ = 0;
  for (int i = 0; i < 1000; i++) {
    uint32_t va = idra_rng_u32(&a);
    assert_int_equal(va, idra_rng_u32(&b));
    differ += va != idra_rng_u32(&c);
  }
  assert_true(differ > 990);
}

/* The PCG32 reference sequence (pcg32_srandom(42, 54)) pins the integer stream. */
static void matches_the_pcg32_reference(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 42u, 54u);
  const uint32_t want[6] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (int i = 0; i < 6; i++) assert_int_equal(idra_rng_u32(&r), want[i]);
}

static void bounded_draws_stay_in_range_and_cover_it(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 1, 1);
  int seen[7] = {0};
  for (int i = 0; i < 7000; i++) {
    uint32_t v = idra_rng_below(&r, 7);
    assert_true(v < 7);
    seen[v]++;
  }
  for (int i = 0; i < 7; i++) assert_true(seen[i] > 850 && seen[i] < 1150);
  assert_int_equal(idra_rng_below(&r, 0), 0);
  assert_int_equal(idra_rng_below(&r, 1), 0);
  for (int i = 0; i < 1000; i++) {
    idra_s u = idra_rng_uniform01(&r);
    assert_true(u >= 0 && u < IDRA_ONE);
    idra_s v = idra_rng_uniform(&r, S(-1), S(1));
    assert_true(v >= S(-1) && v <= S(1));
  }
}

static void uniform_and_gauss_have_the_right_moments(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 99, 3);
  const int n = 200000;
  double su = 0, sg = 0, sg2 = 0, sg4 = 0;
  for (int i = 0; i < n; i++) {
    su += D(idra_rng_uniform01(&r));
    double g = D(idra_rng_gauss(&r));
    sg += g;
    sg2 += g * g;
    sg4 += g * g * g * g;
  }
  assert_close(su / n, 0.5, 0.005);
  assert_close(sg / n, 0.0, 0.01);
  assert_close(sg2 / n, 1.0, 0.02);
  assert_close(sg4 / n, 3.0, 0.1); /* kurtosis of a normal */
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(same_seed_same_stream_other_seed_other_stream),
    cmocka_unit_test(matches_the_pcg32_reference),
    cmocka_unit_test(bounded_draws_stay_in_range_and_cover_it),
    cmocka_unit_test(uniform_and_gauss_have_the_right_moments),
  };
  return cmocka_run_group_tests_name("rng_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

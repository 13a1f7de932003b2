/* Motor primitives: eq. 3.5 against double precision, the cosine bank,
 * synthesis (eq. 3.6) against a naive sum, and parameter checks. */
#include "test_util.h"

#include "idra/primitives.h"
#include "idra/rng.h"

static _Alignas(16) uint8_t arena_buf[1 << 20];

static double ref_gauss(double t, double c, double sigma) { return exp(-(t - c) * (t - c) / (2 * sigma * sigma)); }
static double ref_cos(double t, double c, double h) { return fabs(t - c) < h ? 0.5 * (1 + cos(M_PI * (t - c) / h)) : 0; }

static void gaussian_bank_matches_eq_3_5(void **state) {
  (void)state;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_primitives_params p = idra_primitives_default_params(100);
  assert_int_equal(p.count, 5);
  assert_true(idra_primitives_bytes(&p) >= 5 * 100 * sizeof(idra_s));
  idra_primitives bank;
  assert_int_equal(idra_primitives_init(&bank, &p, &a), IDRA_OK);
  const double centres[5] = {10, 30, 50, 70, 90};
  for (uint32_t i = 0; i < 5; i++) {
    assert_close(D(idra_primitives_centre(&p, i)), centres[i], PER_BUILD(FIXED_LSB, 1e-5));
    for (uint32_t k = 0; k < 100; k++) {
      double t = 100.0 * (k + 0.5) / 100;
      assert_close(D(idra_primitives_time(&p, k)), t, PER_BUILD(FIXED_LSB, 1e-5));
      assert_close(D(bank.table[i * 100 + k]), ref_gauss(t, centres[i], 6.7), PER_BUILD(4 * FIXED_LSB, 1e-5));
    }
  }
}

static void cosine_bank_is_a_partition_of_unity_inside(void **state) {
  (void)state;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_primitives_params p = {IDRA_PRIMITIVE_COSINE, 4, 200, 0};
  idra_primitives bank;
  assert_int_equal(idra_primitives_init(&bank, &p, &a), IDRA_OK);
  for (uint32_t k = 0; k < 200; k++) {
    double t = 100.0 * (k + 0.5) / 200, sum = 0;
    for (uint32_t i = 0; i < 4; i++) {
      double want = ref_cos(t, 25.0 * i + 12.5, 25.0);
      assert_close(D(bank.table[i * 200 + k]), want, PER_BUILD(4 * FIXED_LSB, 1e-5));
      sum += D(bank.table[i * 200 + k]);
    }
    if (t >= 12.5 && t <= 87.5) assert_close(sum, 1.0, PER_BUILD(8 * FIXED_LSB, 1e-5));
  }
}

static void synthesis_is_the_weighted_sum(void **state) {
  (void)state;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_rng r;
  idra_rng_seed(&r, 11, 0);
  const uint32_t counts[] = {1, 5, 7};
  const uint32_t samples[] = {1, 33, 100};
  for (int c = 0; c < 3; c++)
    for (int s = 0; s < 3; s++) {
      idra_primitives_params p = {IDRA_PRIMITIVE_GAUSSIAN, counts[c], samples[s], S(6.7)};
      idra_primitives bank;
      assert_int_equal(idra_primitives_init(&bank, &p, &a), IDRA_OK);
      idra_s w[7], out[101];
      for (uint32_t i = 0; i < counts[c]; i++) w[i] = idra_rng_uniform(&r, S(-1), S(1));
      out[samples[s]] = S(77);
      idra_primitives_synthesize(&bank, w, out);
      for (uint32_t k = 0; k < samples[s]; k++) {
        double want = 0;
        for (uint32_t i = 0; i < counts[c]; i++) want += D(w[i]) * D(bank.table[i * samples[s] + k]);
        assert_close(D(out[k]), want, PER_BUILD(FIXED_LSB, 1e-5));
      }
      assert_int_equal(out[samples[s]], S(77)); /* nothing written past S */
    }
}

static void bad_parameters_and_small_arenas_are_refused(void **state) {
  (void)state;
  idra_arena a;
  idra_primitives bank;
  idra_primitives_params bad[] = {
    {IDRA_PRIMITIVE_GAUSSIAN, 0, 10, S(1)},
    {IDRA_PRIMITIVE_GAUSSIAN, 5, 0, S(1)},
    {IDRA_PRIMITIVE_GAUSSIAN, 5, 10, 0},
    {IDRA_PRIMITIVE_GAUSSIAN, IDRA_PRIMITIVES_MAX_COUNT + 1, 10, S(1)},
    {IDRA_PRIMITIVE_GAUSSIAN, 5, IDRA_PRIMITIVES_MAX_SAMPLES + 1, S(1)},
    {(idra_primitive_shape)7, 5, 10, S(1)},
  };
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(idra_primitives_bytes(&bad[i]), 0);
    assert_int_equal(idra_primitives_init(&bank, &bad[i], &a), IDRA_EINVAL);
  }
  idra_primitives_params p = idra_primitives_default_params(100);
  assert_int_equal(idra_arena_init(&a, arena_buf, 5 * 100 * sizeof(idra_s) - 1), IDRA_OK);
  assert_int_equal(idra_primitives_init(&bank, &p, &a), IDRA_ENOMEM);
  assert_int_equal(idra_primitives_init(NULL, &p, &a), IDRA_EINVAL);
  /* Exactly the advertised size is enough, whatever the buffer alignment. */
  assert_int_equal(idra_arena_init(&a, arena_buf + 4, idra_primitives_bytes(&p)), IDRA_OK);
  assert_int_equal(idra_primitives_init(&bank, &p, &a), IDRA_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(gaussian_bank_matches_eq_3_5),
    cmocka_unit_test(cosine_bank_is_a_partition_of_unity_inside),
    cmocka_unit_test(synthesis_is_the_weighted_sum),
    cmocka_unit_test(bad_parameters_and_small_arenas_are_refused),
  };
  return cmocka_run_group_tests_name("primitives_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

/* Experiment-1 metrics on crafted runs whose R1, R2, R3 and category counts
 * are known by construction. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "exp1_metrics.h"

static void known_run_gives_known_ratios(void **state) {
  (void)state;
  static exp1_step s[300];
  int n = 0;
  /* phase 1: 100 steps, nothing learned */
  for (int i = 0; i < 100; i++) s[n++] = (exp1_step){1, i % 10 == 0 ? EXP1_FOVEA_STAR : EXP1_FOVEA_NONE, 0, 0, 0};
  /* phase 2: 100 steps, 7 categories appear */
  for (int i = 0; i < 100; i++) s[n++] = (exp1_step){2, EXP1_FOVEA_STAR, 0.9, 0.5, (uint32_t)(i < 70 ? i / 10 : 7)};
  /* phase 3: 20 star steps at 0.8, 30 other-shape steps at 0.2, 50 empty at 0.1; one more category */
  for (int i = 0; i < 100; i++) {
    exp1_fovea f = i < 20 ? EXP1_FOVEA_STAR : i < 50 ? EXP1_FOVEA_OTHER : EXP1_FOVEA_NONE;
    double o = f == EXP1_FOVEA_STAR ? 0.8 : f == EXP1_FOVEA_OTHER ? 0.2 : 0.1;
    s[n++] = (exp1_step){3, f, 0, o, i < 50 ? 7u : 8u};
  }
  exp1_metrics m;
  exp1_metrics_compute(s, (size_t)n, 0.05, &m);
  assert_int_equal(m.steps[0], 100);
  assert_int_equal(m.categories_created[0], 0);
  assert_int_equal(m.categories_created[1], 7);
  assert_int_equal(m.categories_created[2], 1);
  assert_true(m.mean_phylogenetic[1] > 0.899 && m.mean_phylogenetic[1] < 0.901);
  assert_int_equal(m.p3_star, 20);
  assert_int_equal(m.p3_other, 30);
  assert_int_equal(m.p3_none, 50);
  assert_true(m.r1 > 7.999 && m.r1 < 8.001); /* 0.8 / 0.1 */
  assert_true(m.r3 > 3.999 && m.r3 < 4.001); /* 0.8 / 0.2 */
  assert_true(m.r2 > 3.999 && m.r2 < 4.001); /* 0.2 / 0.05 */
}

static void denominators_are_floored_and_empty_phases_are_zero(void **state) {
  (void)state;
  exp1_step s[4] = {{3, EXP1_FOVEA_STAR, 0, 0.5, 0}, {3, EXP1_FOVEA_NONE, 0, 0, 0},
                    {3, EXP1_FOVEA_NONE, 0, 0, 0}, {7, EXP1_FOVEA_STAR, 1, 1, 9}};
  exp1_metrics m;
  exp1_metrics_compute(s, 4, 0, &m);
  assert_true(m.r1 > 49.99 && m.r1 < 50.01); /* 0.5 / 0.01 */
  assert_true(m.r3 > 49.99 && m.r3 < 50.01); /* no other shape seen: 0.5 / 0.01 */
  assert_true(m.r2 == 0);                    /* no baseline */
  assert_int_equal(m.steps[0], 0);
  assert_true(m.mean_ontogenetic[0] == 0);
  assert_int_equal(m.steps[2], 3); /* the phase-7 record is ignored */
}

static void median_of_odd_even_and_empty(void **state) {
  (void)state;
  const double odd[5] = {5, 1, 4, 2, 3}, even[4] = {4, 1, 3, 2};
  assert_true(exp1_median(odd, 5) == 3);
  assert_true(exp1_median(even, 4) == 2.5);
  assert_true(exp1_median(odd, 0) == 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(known_run_gives_known_ratios),
    cmocka_unit_test(denominators_are_floored_and_empty_phases_are_zero),
    cmocka_unit_test(median_of_odd_even_and_empty),
  };
  return cmocka_run_group_tests_name("exp1_metrics", tests, NULL, NULL);
}

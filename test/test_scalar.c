/* Scalar arithmetic against double-precision libm. The fixed build must meet
 * the LSB bounds documented in idra/scalar.h; the float build must be within
 * a few float ulps. Each sweep prints its measured worst error. */
#include "test_util.h"

#include "idra/rng.h"

typedef idra_s (*unary_fn)(idra_s);
typedef double (*ref_fn)(double);

/* Worst |f(x) - ref(x)| over x = lo, lo+step, ..., with the error bound
 * abs_tol + rel_tol * |ref|. Returns the worst error in units of the bound. */
static double sweep(const char *name, unary_fn f, ref_fn ref, double lo, double hi, double step,
                    double abs_tol, double rel_tol) {
  double worst = 0, worst_x = lo, worst_err = 0;
  for (double xd = lo; xd <= hi; xd += step) {
    idra_s x = S(xd);
    double want = ref(D(x)); /* the reference of the value actually passed */
    double got = D(f(x));
    double err = fabs(got - want);
    double ratio = err / (abs_tol + rel_tol * fabs(want));
    if (ratio > worst) {
      worst = ratio;
      worst_x = D(x);
      worst_err = err;
    }
  }
  print_message("  %-6s worst error %.3g (%.2f LSB) at x = %.6g: %.2f of the bound\n", name, worst_err,
                worst_err / FIXED_LSB, worst_x, worst);
  assert_true(worst <= 1.0);
  return worst;
}

static double ref_exp(double x) { return exp(x); }
static double ref_log(double x) { return log(x); }
static double ref_tanh(double x) { return tanh(x); }
static double ref_sin(double x) { return sin(x); }
static double ref_cos(double x) { return cos(x); }
static double ref_sqrt(double x) { return sqrt(x); }
static double ref_recip(double x) { return 1.0 / x; }

/* Float builds: a few ulps relative, with an absolute floor near zero. */
#define FLOAT_REL 4e-7
#define FLOAT_ABS 1e-7

static void conversions_round_to_nearest_and_saturate(void **state) {
  (void)state;
  assert_close(D(S(1.25)), 1.25, 0);
  assert_close(D(IDRA_C(-0.5)), -0.5, 0);
  assert_int_equal(idra_to_int(S(2.5)), 3);
  assert_int_equal(idra_to_int(S(-2.5)), -3);
  assert_int_equal(idra_to_int(S(-2.4)), -2);
  assert_close(idra_to_float(idra_from_float(0.75f)), 0.75, 0);
  assert_close(D(idra_from_q(3, 2)), 0.75, 0);
#if IDRA_SCALAR_FIXED
  assert_int_equal(S(1.0 / 65536 * 0.5), 1);  /* half an LSB rounds away from zero */
  assert_int_equal(S(-1.0 / 65536 * 0.5), -1);
  assert_int_equal(S(1e9), IDRA_S_MAX);
  assert_int_equal(S(-1e9), IDRA_S_MIN);
  assert_int_equal(S(NAN), 0);
  assert_int_equal(idra_from_int(40000), IDRA_S_MAX);
  assert_int_equal(idra_from_int(-40000), IDRA_S_MIN);
  assert_int_equal(idra_from_float(1e9f), IDRA_S_MAX);
  assert_int_equal(idra_from_q(1 << 20, 30), 1 << 6);
  assert_int_equal(idra_from_q(INT32_MAX, 0), IDRA_S_MAX);
#endif
}

static void add_sub_neg_abs_saturate(void **state) {
  (void)state;
  assert_close(D(idra_add(S(1.5), S(2.25))), 3.75, 0);
  assert_close(D(idra_sub(S(1.5), S(2.25))), -0.75, 0);
  assert_close(D(idra_abs(S(-3))), 3, 0);
  assert_close(D(idra_neg(S(3))), -3, 0);
  assert_close(D(idra_clamp(S(5), S(-1), S(2))), 2, 0);
  assert_close(D(idra_clamp(S(-5), S(-1), S(2))), -1, 0);
  assert_close(D(idra_min(S(-5), S(2))), -5, 0);
  assert_close(D(idra_max(S(-5), S(2))), 2, 0);
#if IDRA_SCALAR_FIXED
  assert_int_equal(idra_add(IDRA_S_MAX, 1), IDRA_S_MAX);
  assert_int_equal(idra_sub(IDRA_S_MIN, 1), IDRA_S_MIN);
  assert_int_equal(idra_add(INT32_MIN, INT32_MIN), IDRA_S_MIN);
  assert_int_equal(idra_neg(INT32_MIN), IDRA_S_MAX);
  assert_int_equal(idra_abs(INT32_MIN), IDRA_S_MAX);
  assert_int_equal(idra_neg(IDRA_S_MIN), IDRA_S_MAX);
#endif
}

/* mul and div are correctly rounded in the fixed build: exact comparison
 * with the rounded double result over random operands of every magnitude. */
static void mul_div_are_correctly_rounded(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 1, 2);
  double worst_mul = 0, worst_div = 0;
  for (int i = 0; i < 200000; i++) {
    double a = D(S(ldexp((double)idra_rng_u32(&r) / 4294967296.0 - 0.5, (int)idra_rng_below(&r, 30) - 14)));
    double b = D(S(ldexp((double)idra_rng_u32(&r) / 4294967296.0 - 0.5, (int)idra_rng_below(&r, 30) - 14)));
    double pm = a * b, pd = b != 0 ? a / b : 0;
    double tol_m = PER_BUILD(0.5 * FIXED_LSB, FLOAT_REL * fabs(pm) + 1e-30);
    double tol_d = PER_BUILD(0.5 * FIXED_LSB, FLOAT_REL * fabs(pd) + 1e-30);
#if IDRA_SCALAR_FIXED
    if (fabs(pm) < 32767) {
      double e = fabs(D(idra_mul(S(a), S(b))) - pm);
      if (e > worst_mul) worst_mul = e;
      assert_close(D(idra_mul(S(a), S(b))), pm, tol_m);
    }
    if (b != 0 && fabs(pd) < 32767) {
      double e = fabs(D(idra_div(S(a), S(b))) - pd);
      if (e > worst_div) worst_div = e;
      assert_close(D(idra_div(S(a), S(b))), pd, tol_d);
    }
#else
    assert_close(D(idra_mul(S(a), S(b))), pm, tol_m);
    if (b != 0) assert_close(D(idra_div(S(a), S(b))), pd, tol_d);
#endif
  }
  print_message("  mul worst %.2f LSB, div worst %.2f LSB\n", worst_mul / FIXED_LSB, worst_div / FIXED_LSB);
  /* Odd symmetry from ties-away-from-zero rounding. */
  assert_true(idra_mul(S(-0.3), S(0.7)) == idra_neg(idra_mul(S(0.3), S(0.7))));
  assert_close(D(idra_mul_int(S(1.5), 3)), 4.5, 0);
  assert_close(D(idra_div_int(S(4.5), 3)), 1.5, PER_BUILD(FIXED_LSB, 1e-6));
  assert_close(D(idra_div_int(S(-4.5), 2)), -2.25, PER_BUILD(FIXED_LSB, 1e-6));
}

static void mul_div_saturate_at_the_extremes(void **state) {
  (void)state;
#if IDRA_SCALAR_FIXED
  assert_int_equal(idra_mul(IDRA_S_MAX, IDRA_S_MAX), IDRA_S_MAX);
  assert_int_equal(idra_mul(IDRA_S_MIN, IDRA_S_MAX), IDRA_S_MIN);
  assert_int_equal(idra_mul(INT32_MIN, INT32_MIN), IDRA_S_MAX);
  assert_int_equal(idra_mul(S(300), S(300)), IDRA_S_MAX);
  assert_int_equal(idra_mul(S(-300), S(300)), IDRA_S_MIN);
  assert_int_equal(idra_div(S(1), 0), IDRA_S_MAX);
  assert_int_equal(idra_div(S(-1), 0), IDRA_S_MIN);
  assert_int_equal(idra_div(0, 0), 0);
  assert_int_equal(idra_div(IDRA_S_MAX, 1), IDRA_S_MAX);
  assert_int_equal(idra_div(INT32_MIN, 1), IDRA_S_MIN);
  assert_int_equal(idra_div(S(20000), S(0.01)), IDRA_S_MAX);
  assert_int_equal(idra_recip(0), IDRA_S_MAX);
  assert_int_equal(idra_mul_int(S(20000), 2), IDRA_S_MAX);
  assert_int_equal(idra_div_int(S(5), 0), IDRA_S_MAX);
  assert_int_equal(idra_acc_to_s(INT64_MAX), IDRA_S_MAX);
  assert_int_equal(idra_acc_to_s(-INT64_MAX), IDRA_S_MIN);
  assert_int_equal(idra_acc_mean(idra_acc_from(S(10)), 4), S(2.5));
  assert_int_equal(idra_acc_mean(idra_acc_from(S(-10)), 4), S(-2.5));
  assert_int_equal(idra_acc_mean(idra_acc_from(S(10)), 0), 0);
#else
  assert_true(isinf(idra_div(1.0f, 0.0f)));
  assert_close(idra_acc_mean(idra_acc_from(10.0f), 4), 2.5, 0);
#endif
}

static void sqrt_and_recip_match_libm(void **state) {
  (void)state;
  sweep("sqrt", idra_sqrt, ref_sqrt, 0, 32767, 0.37, PER_BUILD(0.5 * FIXED_LSB, FLOAT_ABS), PER_BUILD(0, FLOAT_REL));
  sweep("sqrt", idra_sqrt, ref_sqrt, 0, 2, 1.0 / 65536 * 3, PER_BUILD(0.5 * FIXED_LSB, FLOAT_ABS), PER_BUILD(0, FLOAT_REL));
  sweep("recip", idra_recip, ref_recip, 0.001, 1000, 0.0173, PER_BUILD(0.5 * FIXED_LSB, FLOAT_ABS), PER_BUILD(0, FLOAT_REL));
  assert_close(D(idra_sqrt(S(-4))), 0, 0);
#if IDRA_SCALAR_FIXED
  assert_int_equal(idra_sqrt(IDRA_S_MAX), 11863283); /* sqrt(32768) * 2^16, rounded */
  assert_int_equal(idra_sqrt(1), 256);
#endif
}

static void exp_log_match_libm(void **state) {
  (void)state;
  sweep("exp", idra_exp, ref_exp, -11.8, 10.39, 0.000731, PER_BUILD(FIXED_LSB, FLOAT_ABS),
        PER_BUILD(ldexp(1, -26), FLOAT_REL));
  sweep("log", idra_log, ref_log, 1.0 / 65536, 1, 1.0 / 65536 * 7, PER_BUILD(FIXED_LSB, FLOAT_ABS), PER_BUILD(0, FLOAT_REL));
  sweep("log", idra_log, ref_log, 1, 32767, 0.0713, PER_BUILD(FIXED_LSB, FLOAT_ABS), PER_BUILD(0, FLOAT_REL));
  assert_close(D(idra_exp(0)), 1, 0);
  assert_close(D(idra_log(IDRA_ONE)), 0, 0);
#if IDRA_SCALAR_FIXED
  assert_int_equal(idra_exp(S(11)), IDRA_S_MAX);
  assert_int_equal(idra_exp(IDRA_S_MAX), IDRA_S_MAX);
  assert_int_equal(idra_exp(S(-12.5)), 0);
  assert_int_equal(idra_exp(IDRA_S_MIN), 0);
  assert_int_equal(idra_log(0), IDRA_S_MIN);
  assert_int_equal(idra_log(S(-1)), IDRA_S_MIN);
#endif
}

#if IDRA_SCALAR_FIXED
/* The fixed exp as first written (before its table fast path): 2^(a log2 e)
 * by the degree-11 polynomial in Q31 alone. The library must return exactly
 * this on every argument (its fast path defers to the polynomial near a
 * rounding boundary). */
static idra_s exp_polynomial_only(idra_s a) {
  static const uint64_t c[12] = {2147483648u, 1488522236u, 515882496u, 119194166u, 20654775u, 2863360u,
                                 330788u,     32755u,      2838u,      219u,       15u,      1u};
  if (a >= IDRA_C(10.5)) return IDRA_S_MAX;
  if (a <= IDRA_C(-12.0)) return 0;
  int64_t biased = (int64_t)a * 1586259972792LL + ((int64_t)32 << 56);
  int k = (int)(biased >> 56) - 32;
  uint64_t f = (((uint64_t)(biased & (((int64_t)1 << 56) - 1))) + ((uint64_t)1 << 24)) >> 25;
  uint64_t m = c[11];
  for (int i = 10; i >= 0; i--) m = c[i] + ((m * f + ((uint64_t)1 << 30)) >> 31);
  if (k >= 15) return idra_sat64((int64_t)(m << (k - 15)));
  int s = 15 - k;
  return idra_sat64((int64_t)((m + ((uint64_t)1 << (s - 1))) >> s));
}

static void exp_is_the_polynomial_on_every_argument(void **state) {
  (void)state;
  /* every Q16 argument where exp is neither 0 nor saturated, and a margin */
  uint32_t differ = 0;
  for (int32_t a = IDRA_C(-12.5); a <= IDRA_C(11.0); a++) differ += idra_exp(a) != exp_polynomial_only(a);
  assert_int_equal(differ, 0);
}
#endif

static void tanh_matches_libm(void **state) {
  (void)state;
  sweep("tanh", idra_tanh, ref_tanh, -8, 8, 0.000317, PER_BUILD(FIXED_LSB, FLOAT_ABS), PER_BUILD(0, FLOAT_REL));
  assert_close(D(idra_tanh(0)), 0, 0);
  assert_close(D(idra_tanh(S(30000))), 1, 0);
  assert_close(D(idra_tanh(S(-30000))), -1, 0);
#if IDRA_SCALAR_FIXED
  assert_int_equal(idra_tanh(IDRA_S_MIN), -IDRA_ONE);
  assert_int_equal(idra_tanh(-S(0.3)), -idra_tanh(S(0.3)));
#endif
}

static void sin_cos_match_libm(void **state) {
  (void)state;
  double tol = PER_BUILD(FIXED_LSB, 2e-7);
  sweep("sin", idra_sin, ref_sin, -10, 10, 0.000293, tol, 0);
  sweep("cos", idra_cos, ref_cos, -10, 10, 0.000293, tol, 0);
  /* Large arguments: the reduction stays exact (float's own argument
   * quantisation makes its error grow with |x|, so it is given more room). */
  double tol_big = PER_BUILD(FIXED_LSB, 4e-3);
  sweep("sin", idra_sin, ref_sin, -32767, 32767, 0.7919, tol_big, 0);
  sweep("cos", idra_cos, ref_cos, -32767, 32767, 0.7919, tol_big, 0);
}

static void atan2_matches_libm(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 3, 4);
  double worst = 0;
  double tol = PER_BUILD(FIXED_LSB, 4e-7);
  for (int i = 0; i < 200000; i++) {
    double y = D(S(ldexp((double)idra_rng_u32(&r) / 4294967296.0 - 0.5, (int)idra_rng_below(&r, 24) - 8)));
    double x = D(S(ldexp((double)idra_rng_u32(&r) / 4294967296.0 - 0.5, (int)idra_rng_below(&r, 24) - 8)));
    if (x == 0 && y == 0) continue;
    double e = fabs(D(idra_atan2(S(y), S(x))) - atan2(y, x));
    if (e > worst) worst = e;
  }
  print_message("  atan2  worst error %.3g (%.2f LSB)\n", worst, worst / FIXED_LSB);
  assert_true(worst <= tol);
  assert_close(D(idra_atan2(0, 0)), 0, 0);
  assert_close(D(idra_atan2(S(1), 0)), M_PI / 2, tol);
  assert_close(D(idra_atan2(S(-1), 0)), -M_PI / 2, tol);
  assert_close(D(idra_atan2(0, S(-1))), M_PI, tol);
  assert_close(D(idra_atan2(S(1), S(1))), M_PI / 4, tol);
}

static void accumulator_sums_products_exactly(void **state) {
  (void)state;
  idra_acc acc = idra_acc_zero();
  for (int i = 0; i < 1000; i++) acc = idra_acc_mac(acc, S(0.001), S(0.001));
  acc = idra_acc_add(acc, S(2));
  /* 1000 products of two 0.001s (each exact in Q32), plus 2. */
  double want = 2 + 1000 * D(S(0.001)) * D(S(0.001));
  assert_close(idra_acc_to_double(acc), want, PER_BUILD(1e-12, 1e-12));
  assert_close(D(idra_acc_to_s(acc)), 2.001, PER_BUILD(FIXED_LSB, 1e-6));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(conversions_round_to_nearest_and_saturate),
    cmocka_unit_test(add_sub_neg_abs_saturate),
    cmocka_unit_test(mul_div_are_correctly_rounded),
    cmocka_unit_test(mul_div_saturate_at_the_extremes),
    cmocka_unit_test(sqrt_and_recip_match_libm),
    cmocka_unit_test(exp_log_match_libm),
#if IDRA_SCALAR_FIXED /* the float exp is libm's */
    cmocka_unit_test(exp_is_the_polynomial_on_every_argument),
#endif
    cmocka_unit_test(tanh_matches_libm),
    cmocka_unit_test(sin_cos_match_libm),
    cmocka_unit_test(atan2_matches_libm),
    cmocka_unit_test(accumulator_sums_products_exactly),
  };
  return cmocka_run_group_tests_name("scalar_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

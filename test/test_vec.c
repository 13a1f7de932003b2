/* Kernels against naive double references, at lengths that are not
 * multiples of any vector width, with guard values past every output. */
#include "test_util.h"

#include "idra/rng.h"
#include "idra/vec.h"

#define GUARD IDRA_C(123.25)
#define MAXN 67

static const size_t lengths[] = {0, 1, 3, 7, 8, 9, 15, 16, 17, 31, 33, 64, 67};
#define N_LENGTHS (sizeof lengths / sizeof lengths[0])

static void fill_random(idra_rng *r, idra_s *v, size_t n, double scale) {
  for (size_t i = 0; i < n; i++) v[i] = S(scale * (D(idra_rng_uniform01(r)) * 2 - 1));
}

/* Tolerance of a sum of n products of values up to 'mag'. */
static double sum_tol(size_t n, double mag) {
  (void)n;
  (void)mag;
  return PER_BUILD(0.5 * FIXED_LSB, 1e-6 * (double)(n + 1) * mag * mag);
}

static void dot_sum_dist_norm_match_references(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 5, 5);
  idra_s a[MAXN], b[MAXN];
  for (size_t li = 0; li < N_LENGTHS; li++) {
    size_t n = lengths[li];
    fill_random(&r, a, n, 3);
    fill_random(&r, b, n, 3);
    double dot = 0, sum = 0, d2 = 0, nn = 0;
    for (size_t i = 0; i < n; i++) {
      dot += D(a[i]) * D(b[i]);
      sum += D(a[i]);
      d2 += (D(a[i]) - D(b[i])) * (D(a[i]) - D(b[i]));
      nn += D(a[i]) * D(a[i]);
    }
    assert_close(D(idra_vec_dot(a, b, n)), dot, sum_tol(n, 3));
    assert_close(idra_acc_to_double(idra_vec_dot_acc(a, b, n)), dot, PER_BUILD(1e-9, 1e-6 * (n + 1) * 9));
    assert_close(D(idra_vec_sum(a, n)), sum, PER_BUILD(0, 1e-6 * (n + 1) * 3));
    assert_close(D(idra_vec_dist2(a, b, n)), d2, sum_tol(n, 6));
    assert_close(D(idra_vec_norm(a, n)), sqrt(nn), PER_BUILD(FIXED_LSB, 1e-5));
    double rms = n ? sqrt(d2 / (double)n) : 0;
    assert_close(D(idra_vec_rms_dist(a, b, n)), rms, PER_BUILD(FIXED_LSB, 1e-5));
  }
}

static void elementwise_kernels_leave_tails_untouched(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 6, 6);
  idra_s a[MAXN + 1], b[MAXN + 1], out[MAXN + 1];
  for (size_t li = 0; li < N_LENGTHS; li++) {
    size_t n = lengths[li];
    fill_random(&r, a, n, 2);
    fill_random(&r, b, n, 2);
    idra_s alpha = S(-0.75);

    idra_vec_fill(out, GUARD, MAXN + 1);
    for (size_t i = 0; i < n; i++) out[i] = b[i];
    idra_vec_axpy(out, alpha, a, n);
    for (size_t i = 0; i < n; i++) assert_close(D(out[i]), D(b[i]) - 0.75 * D(a[i]), PER_BUILD(0.5 * FIXED_LSB, 1e-6));
    assert_int_equal(out[n], GUARD);

    idra_vec_fill(out, GUARD, MAXN + 1);
    idra_vec_scale(out, a, alpha, n);
    for (size_t i = 0; i < n; i++) assert_close(D(out[i]), -0.75 * D(a[i]), PER_BUILD(0.5 * FIXED_LSB, 1e-6));
    assert_int_equal(out[n], GUARD);

    idra_vec_fill(out, GUARD, MAXN + 1);
    idra_vec_sub(out, a, b, n);
    for (size_t i = 0; i < n; i++) assert_close(D(out[i]), D(a[i]) - D(b[i]), PER_BUILD(0, 1e-6));
    assert_int_equal(out[n], GUARD);

    idra_vec_fill(out, GUARD, MAXN + 1);
    idra_vec_add(out, a, b, n);
    for (size_t i = 0; i < n; i++) assert_close(D(out[i]), D(a[i]) + D(b[i]), PER_BUILD(0, 1e-6));
    assert_int_equal(out[n], GUARD);

    /* In place, as documented. */
    for (size_t i = 0; i < n; i++) out[i] = a[i];
    idra_vec_scale(out, out, S(2), n);
    for (size_t i = 0; i < n; i++) assert_close(D(out[i]), 2 * D(a[i]), PER_BUILD(0, 1e-6));
  }
}

static void matrix_products_match_references(void **state) {
  (void)state;
  idra_rng r;
  idra_rng_seed(&r, 7, 7);
  static idra_s A[MAXN * MAXN];
  idra_s x[MAXN], y[MAXN + 1], t[MAXN + 1];
  const size_t shapes[][2] = {{1, 1}, {3, 17}, {17, 3}, {33, 67}, {64, 8}, {0, 5}, {5, 0}};
  for (size_t s = 0; s < sizeof shapes / sizeof shapes[0]; s++) {
    size_t m = shapes[s][0], n = shapes[s][1];
    fill_random(&r, A, m * n, 1);
    fill_random(&r, x, m > n ? m : n, 1);
    idra_vec_fill(y, GUARD, MAXN + 1);
    idra_vec_fill(t, GUARD, MAXN + 1);
    idra_mat_vec(y, A, x, m, n);
    idra_mat_tvec(t, A, x, m, n);
    for (size_t i = 0; i < m; i++) {
      double want = 0;
      for (size_t j = 0; j < n; j++) want += D(A[i * n + j]) * D(x[j]);
      assert_close(D(y[i]), want, sum_tol(n, 1));
    }
    for (size_t j = 0; j < n; j++) {
      double want = 0;
      for (size_t i = 0; i < m; i++) want += D(A[i * n + j]) * D(x[i]);
      assert_close(D(t[j]), want, sum_tol(m, 1));
    }
    assert_int_equal(y[m], GUARD);
    assert_int_equal(t[n], GUARD);
  }
}

static void normalize_argmax_argmin_max(void **state) {
  (void)state;
  idra_s v[5] = {S(3), S(-4), 0, S(4), S(-4)};
  idra_s out[6];
  idra_vec_fill(out, GUARD, 6);
  assert_int_equal(idra_vec_normalize(out, v, 5), IDRA_OK);
  double nrm = sqrt(9 + 16 + 16 + 16);
  for (int i = 0; i < 5; i++) assert_close(D(out[i]), D(v[i]) / nrm, PER_BUILD(FIXED_LSB, 1e-6));
  assert_int_equal(out[5], GUARD);
  assert_int_equal(idra_vec_argmax(v, 5), 3); /* first of the largest */
  assert_int_equal(idra_vec_argmin(v, 5), 1);
  assert_int_equal(idra_vec_max(v, 5), S(4));
  assert_int_equal(idra_vec_argmax(v, 0), -1);
  assert_int_equal(idra_vec_argmin(v, 0), -1);
  assert_true(idra_vec_max(v, 0) == IDRA_S_MIN);
  /* Tiny vectors keep their direction. */
  idra_s small[2] = {S(0.003), S(0.004)};
  assert_int_equal(idra_vec_normalize(out, small, 2), IDRA_OK);
  assert_close(D(out[0]), 0.6, PER_BUILD(0.01, 1e-6));
  assert_close(D(out[1]), 0.8, PER_BUILD(0.01, 1e-6));
  idra_s zero[3] = {0, 0, 0};
  assert_int_equal(idra_vec_normalize(out, zero, 3), IDRA_ERANGE);
  assert_true(out[0] == 0 && out[1] == 0 && out[2] == 0);
}

/* Sums far beyond the idra_s range saturate with the right sign instead of
 * wrapping (UBSan would also flag a signed overflow here). */
static void huge_sums_saturate(void **state) {
  (void)state;
  static idra_s big[4096], neg[4096];
  for (int i = 0; i < 4096; i++) {
    big[i] = IDRA_S_MAX;
    neg[i] = IDRA_S_MIN;
  }
#if IDRA_SCALAR_FIXED
  assert_int_equal(idra_vec_dot(big, big, 4096), IDRA_S_MAX);
  assert_int_equal(idra_vec_dot(big, neg, 4096), IDRA_S_MIN);
  assert_int_equal(idra_vec_dist2(big, neg, 4096), IDRA_S_MAX);
  assert_int_equal(idra_vec_dot_acc(big, big, 4096), INT64_MAX);
  assert_int_equal(idra_vec_sum(big, 4096), IDRA_S_MAX);
  assert_int_equal(idra_vec_sum(neg, 4096), IDRA_S_MIN);
  idra_s t[2];
  idra_mat_tvec(t, big, neg, 2048, 2);
  assert_int_equal(t[0], IDRA_S_MIN);
#else
  (void)neg;
  assert_true(idra_vec_dot(big, big, 4096) > 1e38f || isinf(idra_vec_dot(big, big, 4096)));
#endif
}

/* idra_mat_tvec's column sums equal the exact (wide) dot product of each
 * column with x, rounded and saturated, on both sides of its plain-int64
 * bound m * max|x| < 2^32 (fixed build), with A at its extremes or random. */
static void transposed_product_is_exact_at_its_bound(void **state) {
  (void)state;
#if IDRA_SCALAR_FIXED
  enum { M = 7, N = 70 };
  static idra_s A[M * N];
  idra_s x[M], col[M], t[N];
  idra_rng r;
  idra_rng_seed(&r, 5, 9);
  /* |x| just inside the bound, just outside, and far outside (where plain
   * int64 sums of S_MAX * x would overflow) */
  const idra_s mags[3] = {(idra_s)((UINT64_C(1) << 32) / M - 1), (idra_s)((UINT64_C(1) << 32) / M), IDRA_S_MAX};
  for (int pattern = 0; pattern < 2; pattern++)
    for (int side = 0; side < 3; side++) {
      /* pattern 0: every column all S_MAX (even j) or all S_MIN (odd j), x of one sign: the largest sums */
      for (size_t i = 0; i < M * N; i++)
        A[i] = pattern == 0 ? (i % 2 ? IDRA_S_MIN : IDRA_S_MAX) : (idra_s)idra_rng_u32(&r) / 256;
      for (size_t i = 0; i < M; i++) x[i] = pattern == 0 ? mags[side] : (i % 3 == 1 ? -1 : 1) * mags[side] / (idra_s)(i + 1);
      idra_mat_tvec(t, A, x, M, N);
      for (size_t j = 0; j < N; j++) {
        for (size_t i = 0; i < M; i++) col[i] = A[i * N + j];
        assert_int_equal(t[j], idra_acc_to_s(idra_vec_dot_acc(col, x, M)));
      }
    }
#else
  /* float: column sums in order, as idra_vec_dot's lanes do not apply */
  idra_s A[6] = {1.5f, -2.0f, 0.25f, 4.0f, 3.0f, -1.0f}, x[2] = {2.0f, 0.5f}, t[3];
  idra_mat_tvec(t, A, x, 2, 3);
  assert_true(t[0] == 5.0f && t[1] == -2.5f && t[2] == 0.0f);
#endif
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(dot_sum_dist_norm_match_references),
    cmocka_unit_test(elementwise_kernels_leave_tails_untouched),
    cmocka_unit_test(matrix_products_match_references),
    cmocka_unit_test(normalize_argmax_argmin_max),
    cmocka_unit_test(huge_sums_saturate),
    cmocka_unit_test(transposed_product_is_exact_at_its_bound),
  };
  return cmocka_run_group_tests_name("vec_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

#include "idra/vec.h"

#if IDRA_SCALAR_FIXED
/* Exact sum of int64 products without signed overflow: the low word wraps
 * (unsigned arithmetic is defined to), and a coarse copy of the high part
 * tells whether the true sum left the int64 range. Both loops vectorise. */
typedef struct wide_sum {
  uint64_t lo; /* the exact sum modulo 2^64 */
  int64_t hi;  /* sum of products / 2^32 (truncated): error < one per term */
} wide_sum;

static inline void wide_add(wide_sum *w, int64_t p) {
  w->lo += (uint64_t)p;
  w->hi += p / 4294967296LL;
}

/* Products of idra_s are below 2^62 in magnitude; a true sum under 2^61 has
 * |hi| < 2^29 + n, so beyond 2^29 we saturate (the idra_s result would have
 * saturated long before: that needs only |sum| >= 2^47). */
static inline int64_t wide_result(wide_sum w) {
  const int64_t limit = (int64_t)1 << 29;
  if (w.hi > limit) return INT64_MAX;
  if (w.hi < -limit) return -INT64_MAX;
  return w.lo > (uint64_t)INT64_MAX ? -(int64_t)(~w.lo) - 1 : (int64_t)w.lo;
}

static inline int64_t sat_diff(idra_s a, idra_s b) { return idra_sub(a, b); }
#endif

idra_acc idra_vec_dot_acc(const idra_s *a, const idra_s *b, size_t n) {
#if IDRA_SCALAR_FIXED
  wide_sum w = {0, 0};
  for (size_t i = 0; i < n; i++) wide_add(&w, (int64_t)a[i] * b[i]);
  return wide_result(w);
#else
  float lane[8] = {0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (size_t k = 0; k < 8; k++) lane[k] += a[i + k] * b[i + k];
  for (; i < n; i++) lane[0] += a[i] * b[i];
  return (double)(((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7])));
#endif
}

idra_s idra_vec_dot(const idra_s *a, const idra_s *b, size_t n) {
  return idra_acc_to_s(idra_vec_dot_acc(a, b, n));
}

idra_s idra_vec_sum(const idra_s *a, size_t n) {
#if IDRA_SCALAR_FIXED
  int64_t s = 0; /* n < 2^32 terms below 2^31 cannot overflow */
  for (size_t i = 0; i < n; i++) s += a[i];
  return idra_sat64(s);
#else
  float lane[8] = {0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (size_t k = 0; k < 8; k++) lane[k] += a[i + k];
  for (; i < n; i++) lane[0] += a[i];
  return ((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7]));
#endif
}

void idra_vec_axpy(idra_s *y, idra_s alpha, const idra_s *x, size_t n) {
  for (size_t i = 0; i < n; i++) y[i] = idra_add(y[i], idra_mul(alpha, x[i]));
}

void idra_vec_scale(idra_s *out, const idra_s *x, idra_s alpha, size_t n) {
  for (size_t i = 0; i < n; i++) out[i] = idra_mul(x[i], alpha);
}

void idra_vec_sub(idra_s *out, const idra_s *a, const idra_s *b, size_t n) {
  for (size_t i = 0; i < n; i++) out[i] = idra_sub(a[i], b[i]);
}

void idra_vec_add(idra_s *out, const idra_s *a, const idra_s *b, size_t n) {
  for (size_t i = 0; i < n; i++) out[i] = idra_add(a[i], b[i]);
}

void idra_vec_fill(idra_s *out, idra_s v, size_t n) {
  for (size_t i = 0; i < n; i++) out[i] = v;
}

void idra_mat_vec(idra_s *out, const idra_s *A, const idra_s *x, size_t m, size_t n) {
  for (size_t i = 0; i < m; i++) out[i] = idra_vec_dot(A + i * n, x, n);
}

void idra_mat_tvec(idra_s *out, const idra_s *A, const idra_s *x, size_t m, size_t n) {
#if IDRA_SCALAR_FIXED
  /* When m * max|x| < 2^32, no partial column sum can leave int64 (|A| <
   * 2^31): plain sums are exact, taken for a chunk of columns at a time with
   * the rows outer (A read in order; e.g. a primitive bank times movement
   * weights in [0, 1]). */
  uint64_t xmax = 0;
  for (size_t i = 0; i < m; i++) {
    uint64_t u = x[i] < 0 ? 0u - (uint64_t)x[i] : (uint64_t)x[i];
    if (u > xmax) xmax = u;
  }
  if (m <= UINT32_MAX && (m == 0 || xmax < (UINT64_C(1) << 32) / m)) {
    enum { CHUNK = 64 };
    for (size_t j0 = 0; j0 < n; j0 += CHUNK) {
      const size_t len = n - j0 < CHUNK ? n - j0 : CHUNK;
      int64_t acc[CHUNK];
      for (size_t k = 0; k < len; k++) acc[k] = 0;
      for (size_t i = 0; i < m; i++) {
        const int64_t xi = x[i];
        const idra_s *row = A + i * n + j0;
        for (size_t k = 0; k < len; k++) acc[k] += row[k] * xi;
      }
      for (size_t k = 0; k < len; k++) out[j0 + k] = idra_acc_to_s(acc[k]);
    }
    return;
  }
  /* Otherwise column sums need their own exact accumulators: one pass per
   * column keeps the code free of a scratch buffer, at the price of strided
   * reads. */
  for (size_t j = 0; j < n; j++) {
    wide_sum w = {0, 0};
    for (size_t i = 0; i < m; i++) wide_add(&w, (int64_t)A[i * n + j] * x[i]);
    out[j] = idra_acc_to_s(wide_result(w));
  }
#else
  for (size_t j = 0; j < n; j++) out[j] = 0.0f;
  for (size_t i = 0; i < m; i++) {
    const idra_s xi = x[i];
    const idra_s *row = A + i * n;
    for (size_t j = 0; j < n; j++) out[j] += row[j] * xi;
  }
#endif
}

idra_acc idra_vec_dist2_acc(const idra_s *a, const idra_s *b, size_t n) {
#if IDRA_SCALAR_FIXED
  wide_sum w = {0, 0};
  for (size_t i = 0; i < n; i++) {
    int64_t d = sat_diff(a[i], b[i]);
    wide_add(&w, d * d);
  }
  return wide_result(w);
#else
  float lane[8] = {0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (size_t k = 0; k < 8; k++) {
      float d = a[i + k] - b[i + k];
      lane[k] += d * d;
    }
  for (; i < n; i++) {
    float d = a[i] - b[i];
    lane[0] += d * d;
  }
  return (double)(((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7])));
#endif
}

idra_s idra_vec_dist2(const idra_s *a, const idra_s *b, size_t n) {
  return idra_acc_to_s(idra_vec_dist2_acc(a, b, n));
}

idra_s idra_vec_rms_dist(const idra_s *a, const idra_s *b, size_t n) {
  if (n == 0) return 0;
  /* Divide the wide sum before rounding so small per-element distances keep
   * their precision. */
#if IDRA_SCALAR_FIXED
  return idra_acc_sqrt(idra_vec_dist2_acc(a, b, n) / (int64_t)n);
#else
  return idra_acc_sqrt(idra_vec_dist2_acc(a, b, n) / (double)n);
#endif
}

idra_s idra_vec_norm(const idra_s *a, size_t n) {
  return idra_acc_sqrt(idra_vec_dot_acc(a, a, n));
}

int idra_vec_normalize(idra_s *out, const idra_s *x, size_t n) {
  idra_s norm = idra_vec_norm(x, n);
  if (norm == 0) {
    for (size_t i = 0; i < n; i++) out[i] = x[i];
    return IDRA_ERANGE;
  }
  idra_s inv = idra_recip(norm);
#if IDRA_SCALAR_FIXED
  /* 1/norm loses precision when the norm is large: divide instead then. */
  if (norm > IDRA_ONE) {
    for (size_t i = 0; i < n; i++) out[i] = idra_div(x[i], norm);
    return IDRA_OK;
  }
#endif
  idra_vec_scale(out, x, inv, n);
  return IDRA_OK;
}

int32_t idra_vec_argmax(const idra_s *a, size_t n) {
  if (n == 0) return -1;
  size_t best = 0;
  for (size_t i = 1; i < n; i++)
    if (a[i] > a[best]) best = i;
  return (int32_t)best;
}

int32_t idra_vec_argmin(const idra_s *a, size_t n) {
  if (n == 0) return -1;
  size_t best = 0;
  for (size_t i = 1; i < n; i++)
    if (a[i] < a[best]) best = i;
  return (int32_t)best;
}

idra_s idra_vec_max(const idra_s *a, size_t n) {
  idra_s m = IDRA_S_MIN;
  for (size_t i = 0; i < n; i++) m = idra_max(m, a[i]);
  return m;
}

/* FastICA trainer and projector (see idra/ica.h for the method and formats).
 *
 * The code reads the same in both builds through three private types:
 *   ks    kernel scalar of the big matrices: int32 mantissa (fixed) / float
 *   kacc  accumulator of the matrix kernel:  int64 (exact)       / float
 *   wr    small dense algebra:               int64 Q30           / double
 * Fixed-point bounds are argued where the products are formed; every right
 * shift of a signed value goes through idra_round_shift64 or floor_shift, so
 * nothing depends on implementation-defined behaviour. */
#include "idra/ica.h"

#include <string.h>

#include "idra/rng.h"

#include "div_round.h"
#include "ica_tanh_table.h"

#if IDRA_SCALAR_FIXED
typedef int32_t ks;
typedef int64_t kacc;
typedef int64_t wr;
#define WR_ONE ((int64_t)1 << 30)
#else
typedef float ks;
typedef float kacc;
typedef double wr;
#define WR_ONE 1.0
#endif

/* Column block of the matrix kernel; matrix widths are padded to it. */
#define CB 16
static size_t pad_cb(size_t n) { return (n + (CB - 1)) / CB * CB; }

/* 2^-32 as a double, for the Q0.32 parameters in the float build. */
#define Q32_TO_REAL (1.0 / 4294967296.0)

/* ------------------------------------------------------------------ */
/* Integer helpers (the float build uses few of them).                 */

static int bitlen_u64(uint64_t v) {
  int n = 0;
  while (v) {
    n++;
    v >>= 1;
  }
  return n;
}

/* ceil(log2(v)) for v >= 1. */
static int ceil_log2(uint64_t v) { return v <= 1 ? 0 : bitlen_u64(v - 1); }

#if IDRA_SCALAR_FIXED
/* round(v / 2^s) for s >= 0, ties away from zero. */
static inline int64_t rshift(int64_t v, int s) { return s <= 0 ? v : idra_round_shift64(v, s); }

/* floor(v / 2^s), s in 1..62, without a signed right shift. */
static inline int64_t floor_shift(int64_t v, int s) {
  return (int64_t)(((uint64_t)v ^ 0x8000000000000000u) >> s) - ((int64_t)1 << (63 - s));
}

/* v * 2^s for s >= 0 (callers keep the result in range). */
static inline int64_t lshift(int64_t v, int s) { return v * ((int64_t)1 << s); }

/* v * 2^s for either sign of s, rounding when s < 0. */
static inline int64_t scale_pow2(int64_t v, int s) { return s >= 0 ? lshift(v, s) : rshift(v, -s); }

static inline int32_t sat32(int64_t v) { return v > INT32_MAX ? INT32_MAX : v < -INT32_MAX ? -INT32_MAX : (int32_t)v; }


/* round(sqrt(v)) for any v < 2^64 (Newton from above, then rounding). */
static uint64_t isqrt_round(uint64_t v) {
  if (v < 2) return v;
  uint64_t x = (uint64_t)1 << ((bitlen_u64(v) + 1) / 2); /* >= sqrt(v) */
  for (;;) {
    uint64_t y = (x + v / x) / 2;
    if (y >= x) break;
    x = y;
  }
  /* x = floor(sqrt(v)); round up when v - x^2 > x. */
  if (v - x * x > x) x++;
  return x;
}

static inline wr wr_mul(wr a, wr b) { return idra_round_shift64(a * b, 30); }
static inline wr wr_div(wr a, wr b) { return idra_div_round64(lshift(a, 30), b); } /* |a| < 2^33 */
static inline wr wr_sqrt(wr a) { return a <= 0 ? 0 : (wr)isqrt_round((uint64_t)a << 30); } /* a < 2^33 */
static inline wr wr_abs(wr a) { return a < 0 ? -a : a; }
/* Q30 unit value to kernel scalar (Q30 in int32). */
static inline ks wr_to_ks(wr a) { return sat32(a); }
/* An integer in [-32768, 32767] as a Q30 value a/32768 (the random starts). */
static inline wr wr_from_unit16(int32_t v) { return lshift(v, 15); }
static inline ks ks_from_unit16(int32_t v) { return v; }
#else
static inline wr wr_mul(wr a, wr b) { return a * b; }
static inline wr wr_div(wr a, wr b) { return a / b; }
static inline wr wr_sqrt(wr a) { return a <= 0 ? 0.0 : IDRA_SQRT(a); }
static inline wr wr_abs(wr a) { return a < 0 ? -a : a; }
static inline ks wr_to_ks(wr a) { return (float)a; }
static inline wr wr_from_unit16(int32_t v) { return (double)v / 32768.0; }
static inline ks ks_from_unit16(int32_t v) { return (float)v / 32768.0f; }
#endif

/* A uniform integer in [-32768, 32767]: identical in both builds. */
static int32_t rand16(idra_rng *r) { return (int32_t)(idra_rng_u32(r) >> 16) - 32768; }

/* ------------------------------------------------------------------ */
/* The matrix kernel: C (m x pp) = A (m x L) . B (L x pp), pp a multiple of
 * CB. Register-blocked 4 rows x CB columns; the inner loop runs over the CB
 * columns, so it vectorises without reassociating any sum. Fixed build: the
 * sums are exact in int64; each caller bounds them below 2^62. */
#if !IDRA_SCALAR_FIXED && (defined(__GNUC__) || defined(__clang__))
/* Float build with GCC/Clang: the same kernel on explicit 16-lane vectors, so
 * the optimiser cannot re-vectorise it along the reduction (at -O3 GCC 12
 * did, with shuffles, at half the speed). Lowered to scalar code on targets
 * without SIMD. */
typedef float vf16 __attribute__((vector_size(64)));

static void gemm(kacc *C, size_t ldc, const ks *A, size_t lda, const ks *B, size_t ldb, size_t m, size_t L,
                 size_t pp) {
  size_t i = 0;
  for (; i + 4 <= m; i += 4) {
    const ks *a0 = A + i * lda, *a1 = a0 + lda, *a2 = a1 + lda, *a3 = a2 + lda;
    for (size_t c0 = 0; c0 < pp; c0 += CB) {
      vf16 r0 = {0}, r1 = {0}, r2 = {0}, r3 = {0};
      const ks *b = B + c0;
      for (size_t l = 0; l < L; l++, b += ldb) {
        vf16 bv;
        memcpy(&bv, b, sizeof bv); /* unaligned-safe load; vectors are never passed by value (psABI) */
        r0 += a0[l] * bv;
        r1 += a1[l] * bv;
        r2 += a2[l] * bv;
        r3 += a3[l] * bv;
      }
      kacc *out = C + i * ldc + c0;
      memcpy(out, &r0, sizeof r0);
      memcpy(out + ldc, &r1, sizeof r1);
      memcpy(out + 2 * ldc, &r2, sizeof r2);
      memcpy(out + 3 * ldc, &r3, sizeof r3);
    }
  }
  for (; i < m; i++) {
    const ks *a0 = A + i * lda;
    for (size_t c0 = 0; c0 < pp; c0 += CB) {
      vf16 r0 = {0};
      const ks *b = B + c0;
      for (size_t l = 0; l < L; l++, b += ldb) {
        vf16 bv;
        memcpy(&bv, b, sizeof bv);
        r0 += a0[l] * bv;
      }
      memcpy(C + i * ldc + c0, &r0, sizeof r0);
    }
  }
}
#else
/* Fixed build on x86-64 Linux: an AVX2 clone too, chosen when the library is
 * loaded (GCC's target_clones, a glibc ifunc). The sums are exact int64, so
 * every clone gives the same bits; AVX2's 32x32->64 multiplies make ICA
 * training about twice as fast on the machines that have them. */
#if IDRA_SCALAR_FIXED && defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
static void gemm(kacc *C, size_t ldc, const ks *A, size_t lda, const ks *B, size_t ldb, size_t m, size_t L,
                 size_t pp) {
  size_t i = 0;
  for (; i + 4 <= m; i += 4) {
    const ks *a0 = A + i * lda, *a1 = a0 + lda, *a2 = a1 + lda, *a3 = a2 + lda;
    for (size_t c0 = 0; c0 < pp; c0 += CB) {
      kacc r0[CB] = {0}, r1[CB] = {0}, r2[CB] = {0}, r3[CB] = {0};
      const ks *b = B + c0;
      for (size_t l = 0; l < L; l++, b += ldb) {
        const kacc x0 = a0[l], x1 = a1[l], x2 = a2[l], x3 = a3[l];
        for (int c = 0; c < CB; c++) {
          const kacc bc = b[c];
          r0[c] += x0 * bc;
          r1[c] += x1 * bc;
          r2[c] += x2 * bc;
          r3[c] += x3 * bc;
        }
      }
      kacc *out = C + i * ldc + c0;
      for (int c = 0; c < CB; c++) {
        out[c] = r0[c];
        out[ldc + c] = r1[c];
        out[2 * ldc + c] = r2[c];
        out[3 * ldc + c] = r3[c];
      }
    }
  }
  for (; i < m; i++) {
    const ks *a0 = A + i * lda;
    for (size_t c0 = 0; c0 < pp; c0 += CB) {
      kacc r0[CB] = {0};
      const ks *b = B + c0;
      for (size_t l = 0; l < L; l++, b += ldb) {
        const kacc x0 = a0[l];
        for (int c = 0; c < CB; c++) r0[c] += x0 * (kacc)b[c];
      }
      for (int c = 0; c < CB; c++) C[i * ldc + c0 + c] = r0[c];
    }
  }
}
#endif

/* dst (rows x cols, ldd) = src accumulators >> shift, rounded (fixed build). */
static void narrow(ks *dst, size_t ldd, const kacc *src, size_t lds, size_t rows, size_t cols, int shift) {
  for (size_t i = 0; i < rows; i++)
    for (size_t c = 0; c < cols; c++) {
#if IDRA_SCALAR_FIXED
      dst[i * ldd + c] = sat32(rshift(src[i * lds + c], shift));
#else
      (void)shift;
      dst[i * ldd + c] = src[i * lds + c];
#endif
    }
}

/* out (cols x rows) = in^T (in is rows x cols with leading dimension ldi). */
static void transpose(ks *out, size_t ldo, const ks *in, size_t ldi, size_t rows, size_t cols) {
  const size_t T = 32;
  for (size_t r0 = 0; r0 < rows; r0 += T)
    for (size_t c0 = 0; c0 < cols; c0 += T) {
      size_t r1 = r0 + T < rows ? r0 + T : rows, c1 = c0 + T < cols ? c0 + T : cols;
      for (size_t r = r0; r < r1; r++)
        for (size_t c = c0; c < c1; c++) out[c * ldo + r] = in[r * ldi + c];
    }
}

/* ------------------------------------------------------------------ */
/* Column operations on an L x ld matrix of ks (columns are vectors).    */

/* Scales column c to unit norm (Q30 in the fixed build) and returns its norm
 * before scaling, reading the entries as Q30 (fixed) / plain (float): 0 for a
 * zero column, which is left as it is. */
static wr col_normalize(ks *M, size_t ld, size_t L, size_t c) {
#if IDRA_SCALAR_FIXED
  uint32_t maxabs = 0;
  for (size_t l = 0; l < L; l++) {
    int32_t v = M[l * ld + c];
    uint32_t a = v < 0 ? (uint32_t)0 - (uint32_t)v : (uint32_t)v;
    if (a > maxabs) maxabs = a;
  }
  if (maxabs == 0) return 0;
  /* Bring max |x| into [2^(29-h), 2^(30-h)] with h = ceil(log2 L)/2 so the
   * sum of squares stays below 2^60. */
  int h = (ceil_log2(L) + 1) / 2;
  int t = (29 - h) - (bitlen_u64(maxabs) - 1);
  uint64_t ssq = 0;
  for (size_t l = 0; l < L; l++) {
    int64_t x = scale_pow2(M[l * ld + c], t);
    ssq += (uint64_t)(x * x);
  }
  uint64_t norm = isqrt_round(ssq); /* >= 2^(29-h) */
  uint64_t inv = (((uint64_t)1 << 61) + norm / 2) / norm;
  for (size_t l = 0; l < L; l++) {
    int64_t x = scale_pow2(M[l * ld + c], t);
    M[l * ld + c] = sat32(idra_round_shift64(x * (int64_t)inv, 31));
  }
  return scale_pow2((int64_t)norm, -t);
#else
  double ssq = 0;
  for (size_t l = 0; l < L; l++) ssq += (double)M[l * ld + c] * (double)M[l * ld + c];
  if (ssq == 0) return 0;
  double norm = IDRA_SQRT(ssq), inv = 1.0 / norm;
  for (size_t l = 0; l < L; l++) M[l * ld + c] = (float)((double)M[l * ld + c] * inv);
  return norm;
#endif
}

/* <column a of Ma, column b of Mb> for unit columns (Q30 result in the fixed build). */
static wr col_dot(const ks *Ma, size_t lda, size_t a, const ks *Mb, size_t ldb, size_t b, size_t L) {
#if IDRA_SCALAR_FIXED
  int64_t s = 0; /* |s| <= |a| |b| <= 2^60 */
  for (size_t l = 0; l < L; l++) s += (int64_t)Ma[l * lda + a] * Mb[l * ldb + b];
  return idra_round_shift64(s, 30);
#else
  double s = 0;
  for (size_t l = 0; l < L; l++) s += (double)Ma[l * lda + a] * (double)Mb[l * ldb + b];
  return s;
#endif
}

/* column dst -= r * column src (both in M; r a Q30 coefficient, |r| <= 1). */
static void col_sub(ks *M, size_t ld, size_t L, size_t dst, size_t src, wr r) {
  for (size_t l = 0; l < L; l++) {
#if IDRA_SCALAR_FIXED
    M[l * ld + dst] = sat32((int64_t)M[l * ld + dst] - idra_round_shift64(r * M[l * ld + src], 30));
#else
    M[l * ld + dst] = (float)((double)M[l * ld + dst] - r * (double)M[l * ld + src]);
#endif
  }
}

static void col_random(ks *M, size_t ld, size_t L, size_t c, idra_rng *rng) {
  for (size_t l = 0; l < L; l++) M[l * ld + c] = ks_from_unit16(rand16(rng));
}

/* Norm below which a column left after projection counts as dependent: 2^-20. */
#if IDRA_SCALAR_FIXED
#define DEPENDENT_NORM ((wr)1 << 10)
#else
#define DEPENDENT_NORM (1.0 / 1048576.0)
#endif

/* Orthonormalises columns 0..p-1 by Gram-Schmidt, repeating the projection
 * until a pass keeps at least half of the (unit) column ("twice is enough"
 * in exact arithmetic; in fixed point a nearly dependent column magnifies
 * the absolute rounding of Q30 when renormalised, so it needs more passes).
 * A column (numerically) in the span of the earlier ones is replaced by a
 * fresh random one: the result always has p orthonormal columns (p <= L). */
static void orthonormalize(ks *M, size_t ld, size_t L, size_t p, idra_rng *rng) {
  for (size_t c = 0; c < p; c++) {
    int attempts = 0;
    if (col_normalize(M, ld, L, c) == 0) col_random(M, ld, L, c, rng);
    while (attempts++ < 16) {
      (void)col_normalize(M, ld, L, c);
      for (size_t j = 0; j < c; j++) col_sub(M, ld, L, c, j, col_dot(M, ld, j, M, ld, c, L));
      wr kept = col_normalize(M, ld, L, c);
      if (kept > WR_ONE / 2) break;
      if (kept <= DEPENDENT_NORM) col_random(M, ld, L, c, rng);
    }
  }
}

/* ------------------------------------------------------------------ */
/* Small symmetric eigenproblems (cyclic Jacobi) on wr matrices.         */

/* Scales the symmetric positive semi-definite n x n matrix A so that its trace
 * is in (1/4, 1/2]: then every entry and eigenvalue is at most 1/2 and the
 * Jacobi arithmetic below cannot overflow. Returns 0 if the trace is <= 0. */
static int normalize_psd(wr *A, size_t n) {
  wr tr = 0;
  for (size_t i = 0; i < n; i++) tr += A[i * n + i];
  if (tr <= 0) return 0;
#if IDRA_SCALAR_FIXED
  int s = 29 - (bitlen_u64((uint64_t)tr) - 1); /* trace -> [2^28, 2^29] */
  for (size_t i = 0; i < n * n; i++) A[i] = scale_pow2(A[i], s);
#else
  double f = 0.5 / tr;
  for (size_t i = 0; i < n * n; i++) A[i] *= f;
#endif
  return 1;
}

/* Eigen-decomposition of the normalised symmetric A (destroyed): lam[i] the
 * eigenvalues in decreasing order, column i of U (U[r*n + i]) the unit
 * eigenvector of lam[i]. */
static void sym_eig(wr *A, wr *U, wr *lam, size_t n) {
  for (size_t i = 0; i < n * n; i++) U[i] = 0;
  for (size_t i = 0; i < n; i++) U[i * n + i] = WR_ONE;
  for (int sweep = 0; sweep < 30; sweep++) {
    int rotated = 0;
    for (size_t p = 0; p + 1 < n; p++)
      for (size_t q = p + 1; q < n; q++) {
        wr apq = A[p * n + q], app = A[p * n + p], aqq = A[q * n + q];
#if IDRA_SCALAR_FIXED
        if (wr_abs(apq) <= 4) continue; /* rounding noise: rotating it only stirs more */
#else
        if (wr_abs(apq) <= 1e-300 || wr_abs(apq) <= 1e-17 * (wr_abs(app) + wr_abs(aqq))) continue;
#endif
        /* t = tan(theta) = sgn(d) 2 apq / (|d| + sqrt(d^2 + 4 apq^2)), d = aqq - app:
         * the smaller rotation angle, |t| <= 1. */
        wr d = aqq - app;
#if IDRA_SCALAR_FIXED
        /* Scale d and 2 apq together to ~2^29 and take the root of the exact
         * sum of squares: squaring them in Q30 would lose the low bits of
         * small entries, and t would then leave a residual where apq is set
         * to 0 below. */
        int64_t dd = d, aa = 2 * apq;
        uint64_t big = (uint64_t)(dd < 0 ? -dd : dd) > (uint64_t)(aa < 0 ? -aa : aa) ? (uint64_t)(dd < 0 ? -dd : dd)
                                                                                  : (uint64_t)(aa < 0 ? -aa : aa);
        int sh = 29 - (bitlen_u64(big) - 1);
        dd = scale_pow2(dd, sh);
        aa = scale_pow2(aa, sh);
        int64_t root = (int64_t)isqrt_round((uint64_t)(dd * dd) + (uint64_t)(aa * aa));
        wr t = idra_div_round64(lshift(aa, 30), (dd < 0 ? -dd : dd) + root);
#else
        wr root = wr_sqrt(wr_mul(d, d) + 4 * wr_mul(apq, apq));
        wr t = wr_div(2 * apq, wr_abs(d) + root);
#endif
        if (d < 0) t = -t;
        wr c = wr_div(WR_ONE, wr_sqrt(WR_ONE + wr_mul(t, t)));
        wr s = wr_mul(t, c);
        if (s == 0) continue;
        rotated = 1;
        wr tapq = wr_mul(t, apq);
        A[p * n + p] = app - tapq;
        A[q * n + q] = aqq + tapq;
        A[p * n + q] = A[q * n + p] = 0;
        for (size_t r = 0; r < n; r++) {
          if (r != p && r != q) {
            wr arp = A[r * n + p], arq = A[r * n + q];
            wr nrp = wr_mul(c, arp) - wr_mul(s, arq), nrq = wr_mul(s, arp) + wr_mul(c, arq);
            A[r * n + p] = A[p * n + r] = nrp;
            A[r * n + q] = A[q * n + r] = nrq;
          }
          wr urp = U[r * n + p], urq = U[r * n + q];
          U[r * n + p] = wr_mul(c, urp) - wr_mul(s, urq);
          U[r * n + q] = wr_mul(s, urp) + wr_mul(c, urq);
        }
      }
    if (!rotated) break;
  }
  for (size_t i = 0; i < n; i++) lam[i] = A[i * n + i];
  /* Selection sort, decreasing; ties keep their order (deterministic). */
  for (size_t i = 0; i < n; i++) {
    size_t best = i;
    for (size_t j = i + 1; j < n; j++)
      if (lam[j] > lam[best]) best = j;
    if (best != i) {
      wr tl = lam[i];
      lam[i] = lam[best];
      lam[best] = tl;
      for (size_t r = 0; r < n; r++) {
        wr tu = U[r * n + i];
        U[r * n + i] = U[r * n + best];
        U[r * n + best] = tu;
      }
    }
  }
}

/* ------------------------------------------------------------------ */
/* Small dense helpers on k x k wr matrices (rows are vectors).          */

/* <a, b> over n entries; fixed: each product rounded to Q30 first, so any
 * entries up to 2^33 in magnitude are safe for n <= 256. */
static wr vdot(const wr *a, const wr *b, size_t n) {
  wr s = 0;
  for (size_t i = 0; i < n; i++) s += wr_mul(a[i], b[i]);
  return s;
}

/* Scales v to unit norm; returns 0 if v is zero. */
static int vnormalize(wr *v, size_t n) {
#if IDRA_SCALAR_FIXED
  /* Bring the entries to at most 2^27 first, so the sum of squares of up to
   * 256 of them stays below the 2^33 wr_sqrt accepts. */
  uint64_t maxabs = 0;
  for (size_t i = 0; i < n; i++) {
    uint64_t a = (uint64_t)wr_abs(v[i]);
    if (a > maxabs) maxabs = a;
  }
  if (maxabs == 0) return 0;
  int t = 27 - (bitlen_u64(maxabs) - 1);
  for (size_t i = 0; i < n; i++) v[i] = scale_pow2(v[i], t);
#endif
  wr nrm = wr_sqrt(vdot(v, v, n));
  if (nrm <= 0) return 0;
  for (size_t i = 0; i < n; i++) v[i] = wr_div(v[i], nrm);
  return 1;
}

/* W <- (W W^T)^(-1/2) W, rows then normalised (k x k). Scratch: M, E (k x k),
 * T (k x k), lam (k). Returns 0 when W is singular. */
static int sym_decorrelate(wr *W, size_t k, wr *M, wr *E, wr *T, wr *lam) {
#if IDRA_SCALAR_FIXED
  uint64_t maxabs = 0;
  for (size_t i = 0; i < k * k; i++) {
    uint64_t a = (uint64_t)wr_abs(W[i]);
    if (a > maxabs) maxabs = a;
  }
  if (maxabs == 0) return 0;
  int t = 28 - (bitlen_u64(maxabs) - 1);
  for (size_t i = 0; i < k * k; i++) W[i] = scale_pow2(W[i], t);
#endif
  for (size_t r = 0; r < k; r++)
    for (size_t s = r; s < k; s++) M[r * k + s] = M[s * k + r] = vdot(W + r * k, W + s * k, k);
  if (!normalize_psd(M, k)) return 0;
  /* Entries of W scaled like sqrt of M's scale do not matter: rows are
   * normalised at the end, and (cM)^-1/2 W = c^-1/2 M^-1/2 W. */
  sym_eig(M, E, lam, k);
  wr dmin = lam[k - 1];
#if IDRA_SCALAR_FIXED
  if (dmin < 1) dmin = 1;
#else
  if (dmin < 1e-300) dmin = 1e-300;
#endif
  /* T = diag(sqrt(dmin / lam)) E^T W; W = E T. All factors <= 1. */
  for (size_t i = 0; i < k; i++) {
    wr f = wr_sqrt(wr_div(dmin, lam[i] > dmin ? lam[i] : dmin));
    for (size_t j = 0; j < k; j++) {
      wr s = 0;
      for (size_t r = 0; r < k; r++) s += wr_mul(E[r * k + i], W[r * k + j]);
      T[i * k + j] = wr_mul(f, s);
    }
  }
  for (size_t r = 0; r < k; r++)
    for (size_t j = 0; j < k; j++) {
      wr s = 0;
      for (size_t i = 0; i < k; i++) s += wr_mul(E[r * k + i], T[i * k + j]);
      W[r * k + j] = s;
    }
  for (size_t r = 0; r < k; r++)
    if (!vnormalize(W + r * k, k)) return 0;
  return 1;
}

/* ------------------------------------------------------------------ */
/* Parameters, sizes, model storage.                                    */

void idra_ica_params_default(idra_ica_params *p, uint32_t dim, uint32_t max_samples) {
  if (!p) return;
  memset(p, 0, sizeof *p);
  p->dim = dim;
  p->max_samples = max_samples;
  p->max_components = 32;
  p->max_iter = 200;
  p->tol = IDRA_ICA_FRAC(1e-5);
  p->eig_threshold = IDRA_ICA_FRAC(1e-4);
  p->method = IDRA_ICA_SYMMETRIC;
  p->seed = 1;
  p->oversample = 10;
  p->subspace_max_iter = 100;
  p->subspace_tol = IDRA_ICA_FRAC(1e-4);
}

int idra_ica_params_check(const idra_ica_params *p) {
  if (!p) return IDRA_EINVAL;
  if (p->dim == 0 || p->max_samples < 2 || p->max_components == 0) return IDRA_EINVAL;
  if (p->dim > IDRA_ICA_MAX_DIM || p->max_samples > IDRA_ICA_MAX_SAMPLES ||
      p->max_components > IDRA_ICA_MAX_COMPONENTS)
    return IDRA_ERANGE;
  if (p->max_iter == 0 || p->subspace_max_iter == 0 || p->oversample > 64) return IDRA_EINVAL;
  if (p->tol == 0 || p->subspace_tol == 0) return IDRA_EINVAL;
  if (p->method != IDRA_ICA_SYMMETRIC && p->method != IDRA_ICA_DEFLATION) return IDRA_EINVAL;
  return IDRA_OK;
}

/* Storage requests, counted (a == NULL) or served from an arena. */
typedef struct take_ctx {
  idra_arena *a;
  size_t total;
  int err;
} take_ctx;

static void *take(take_ctx *t, size_t count, size_t elem) {
  size_t bytes;
  if (t->err) return NULL;
  if (idra_size_mul(&bytes, count, elem) != IDRA_OK) {
    t->err = IDRA_ERANGE;
    return NULL;
  }
  if (!t->a) {
    if (idra_arena_size_add(&t->total, bytes, 0) != IDRA_OK) t->err = IDRA_ERANGE;
    return NULL;
  }
  void *ptr = idra_arena_alloc(t->a, bytes, 0);
  if (!ptr) t->err = IDRA_ENOMEM;
  return ptr;
}

/* The model's arrays, from t (the IC rows unless they live elsewhere). */
static void model_layout(idra_ica_model *m, const idra_ica_params *p, int in_place, take_ctx *t) {
  m->mean = take(t, p->dim, sizeof(idra_s));
  m->ic = in_place ? NULL : take(t, (size_t)p->max_components * p->dim, sizeof(idra_s));
  m->ic_shift = take(t, p->max_components, sizeof(int32_t));
  m->offset = take(t, p->max_components, sizeof(idra_acc));
}

int idra_ica_model_bytes(const idra_ica_params *p, size_t *bytes) { return idra_ica_model_bytes_in_place(p, 0, bytes); }

int idra_ica_model_bytes_in_place(const idra_ica_params *p, int in_place, size_t *bytes) {
  int rc = idra_ica_params_check(p);
  if (rc != IDRA_OK) return rc;
  if (!bytes) return IDRA_EINVAL;
  take_ctx t = {NULL, 0, 0};
  idra_ica_model m;
  model_layout(&m, p, in_place, &t);
  if (t.err) return t.err;
  *bytes = t.total;
  return IDRA_OK;
}

int idra_ica_model_init(idra_ica_model *m, const idra_ica_params *p, idra_arena *a) {
  return idra_ica_model_init_in_place(m, p, 0, a);
}

int idra_ica_model_init_in_place(idra_ica_model *m, const idra_ica_params *p, int in_place, idra_arena *a) {
  int rc = idra_ica_params_check(p);
  if (rc != IDRA_OK) return rc;
  if (!m || !a) return IDRA_EINVAL;
  idra_arena_mark_t mark = idra_arena_mark(a);
  take_ctx t = {a, 0, 0};
  idra_ica_model tmp;
  model_layout(&tmp, p, in_place, &t);
  if (t.err) {
    idra_arena_reset(a, mark);
    return t.err;
  }
  tmp.dim = p->dim;
  tmp.capacity = p->max_components;
  tmp.n_components = 0;
  memset(tmp.mean, 0, (size_t)p->dim * sizeof(idra_s));
  *m = tmp;
  return IDRA_OK;
}

/* Problem sizes of one training call. */
typedef struct dims {
  size_t n, d;  /* samples, values per sample */
  size_t kmax;  /* most components possible: min(max_components, d, n - 1) */
  size_t p, pp; /* subspace vectors, padded to CB */
  size_t kp;    /* kmax padded to CB */
} dims;

static dims make_dims(const idra_ica_params *p, size_t n) {
  dims z;
  z.n = n;
  z.d = p->dim;
  z.kmax = p->max_components;
  if (z.kmax > z.d) z.kmax = z.d;
  if (z.kmax > n - 1) z.kmax = n - 1;
  z.p = z.kmax + p->oversample;
  if (z.p > z.d) z.p = z.d;
  z.pp = pad_cb(z.p);
  z.kp = pad_cb(z.kmax);
  return z;
}

/* Scratch of one training call. */
typedef struct work {
  wr *colacc;       /* [d] column sums, then floor of the mean (float: the mean) */
  wr *colrem;       /* [d] fixed: remainder of the mean, then its scaled correction */
  ks *xs, *xst;     /* [n*d] centred scaled data and [d*n] its transpose */
  ks *v, *v2;       /* [d*pp] subspace basis and scratch */
  ks *y, *y2;       /* [n*pp] X V and scratch */
  kacc *acc;        /* [max(n,d)*pp] kernel output */
  wr *h, *u, *lam;  /* [p*p], [p*p], [p] Ritz problem */
  ks *uk;           /* [p*pp] Ritz rotation as a kernel matrix */
  wr *ynorm;        /* [p] norms of the columns of X V */
  ks *z, *zt, *s;   /* [n*kp] whitened data, [kmax*n] its transpose, [n*kp] projections / g */
  ks *wt;           /* [kmax*kp] W^T as a kernel matrix */
  wr *w, *w_old;    /* [kmax*kmax] unmixing in the whitened space */
  wr *m, *e, *t;    /* [kmax*kmax] decorrelation scratch */
  wr *dl;           /* [kmax] eigenvalues scratch / per-row values */
  wr *gsum;         /* [kmax] sums of g' */
  idra_s *ic;       /* [kmax*d] staged model rows */
  int32_t *ic_shift;
  idra_acc *offset; /* [kmax] */
  idra_s *mean;     /* [d] */
} work;

static void work_layout(work *w, const dims *z, take_ctx *t) {
  size_t big = z->n > z->d ? z->n : z->d;
  w->colacc = take(t, z->d, sizeof(wr));
  w->colrem = take(t, z->d, sizeof(wr));
  w->xs = take(t, z->n * z->d, sizeof(ks));
  w->xst = take(t, z->n * z->d, sizeof(ks));
  w->v = take(t, z->d * z->pp, sizeof(ks));
  w->v2 = take(t, z->d * z->pp, sizeof(ks));
  w->y = take(t, z->n * z->pp, sizeof(ks));
  w->y2 = take(t, z->n * z->pp, sizeof(ks));
  w->acc = take(t, big * z->pp, sizeof(kacc));
  w->h = take(t, z->p * z->p, sizeof(wr));
  w->u = take(t, z->p * z->p, sizeof(wr));
  w->lam = take(t, z->p, sizeof(wr));
  w->uk = take(t, z->p * z->pp, sizeof(ks));
  w->ynorm = take(t, z->p, sizeof(wr));
  w->z = take(t, z->n * z->kp, sizeof(ks));
  w->zt = take(t, z->kmax * z->n, sizeof(ks));
  w->s = take(t, z->n * z->kp, sizeof(ks));
  w->wt = take(t, z->kmax * z->kp, sizeof(ks));
  w->w = take(t, z->kmax * z->kmax, sizeof(wr));
  w->w_old = take(t, z->kmax * z->kmax, sizeof(wr));
  w->m = take(t, z->kmax * z->kmax, sizeof(wr));
  w->e = take(t, z->kmax * z->kmax, sizeof(wr));
  w->t = take(t, z->kmax * z->kmax, sizeof(wr));
  w->dl = take(t, z->kmax, sizeof(wr));
  w->gsum = take(t, z->kmax, sizeof(wr));
  w->ic = take(t, z->kmax * z->d, sizeof(idra_s));
  w->ic_shift = take(t, z->kmax, sizeof(int32_t));
  w->offset = take(t, z->kmax, sizeof(idra_acc));
  w->mean = take(t, z->d, sizeof(idra_s));
}

int idra_ica_workspace_bytes(const idra_ica_params *p, size_t *bytes) {
  int rc = idra_ica_params_check(p);
  if (rc != IDRA_OK) return rc;
  if (!bytes) return IDRA_EINVAL;
  dims z = make_dims(p, p->max_samples);
  take_ctx t = {NULL, 0, 0};
  work w;
  work_layout(&w, &z, &t);
  if (t.err) return t.err;
  *bytes = t.total;
  return IDRA_OK;
}

/* ------------------------------------------------------------------ */
/* Training state shared by the stages.                                 */

typedef struct trainer {
  const idra_ica_params *p;
  dims z;
  work w;
  idra_rng rng;
  int e;         /* the centred data is (x - mean) * 2^e (fixed: in raw Q16 units) */
  size_t k;      /* components kept */
  int zf, gf;    /* fixed: fraction bits of whitened data and of g */
  int sn;        /* fixed: ceil(log2 n), per-term shift of sums over samples */
} trainer;

/* Stage 1: mean, scale, centred copy and its transpose (row-wise passes). */
static int center(trainer *tr, const idra_s *data) {
  const size_t n = tr->z.n, d = tr->z.d;
  work *w = &tr->w;
  for (size_t j = 0; j < d; j++) w->colacc[j] = 0;
#if IDRA_SCALAR_FIXED
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < d; j++) w->colacc[j] += data[i * d + j];
  /* mean_j = m0_j + r_j / n with m0 = floor(sum / n), 0 <= r < n. */
  const int64_t nn = (int64_t)n;
  for (size_t j = 0; j < d; j++) {
    int64_t s = w->colacc[j];
    int64_t m0 = s >= 0 ? s / nn : -((-s + nn - 1) / nn);
    w->mean[j] = (idra_s)idra_div_round64(s, nn);
    w->colacc[j] = m0;
    w->colrem[j] = s - m0 * nn;
  }
  uint64_t maxdev = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < d; j++) {
      int64_t dv = (int64_t)data[i * d + j] - w->colacc[j];
      uint64_t a = dv < 0 ? (uint64_t)(-dv) : (uint64_t)dv;
      if (a > maxdev) maxdev = a;
    }
  if (maxdev == 0) return IDRA_ERANGE;
  /* Largest e with (maxdev + 1) 2^e ceil(sqrt(max(n, d))) < 2^30: then every
   * row and column of the centred data has norm below 2^30. */
  uint64_t big = n > d ? n : d;
  uint64_t root = isqrt_round(big);
  while (root * root < big) root++;
  uint64_t bound = (maxdev + 1) * root; /* < 2^33 * 2^13 */
  int e = 30 - bitlen_u64(bound);       /* bound * 2^e < 2^30 */
  tr->e = e;
  for (size_t j = 0; j < d; j++)
    w->colrem[j] = e >= 0 ? idra_div_round64(lshift(w->colrem[j], e), nn) : idra_div_round64(lshift(w->colrem[j], 16), nn);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < d; j++) {
      int64_t dv = (int64_t)data[i * d + j] - w->colacc[j];
      w->xs[i * d + j] = e >= 0 ? sat32(lshift(dv, e) - w->colrem[j])
                                : sat32(rshift(lshift(dv, 16) - w->colrem[j], 16 - e));
    }
#else
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < d; j++) {
      float v = data[i * d + j];
      if (!(v == v) || v > IDRA_S_MAX || v < IDRA_S_MIN) return IDRA_EINVAL; /* NaN, +-Inf */
      w->colacc[j] += (double)v;
    }
  for (size_t j = 0; j < d; j++) {
    w->colacc[j] /= (double)n;
    w->mean[j] = (float)w->colacc[j];
  }
  double maxdev = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < d; j++) {
      double dv = (double)data[i * d + j] - w->colacc[j];
      if (dv < 0) dv = -dv;
      if (dv > maxdev) maxdev = dv;
    }
  if (!(maxdev > 0)) return IDRA_ERANGE;
  /* Scale so max |x - mean| is in [1/2, 1): keeps float sums far from overflow. */
  int e = 0;
  double sc = 1.0;
  while (maxdev * sc >= 1.0 && e > -300) {
    sc *= 0.5;
    e--;
  }
  while (maxdev * sc < 0.5 && e < 300) {
    sc *= 2.0;
    e++;
  }
  tr->e = e;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < d; j++) w->xs[i * d + j] = (float)(((double)data[i * d + j] - w->colacc[j]) * sc);
#endif
  transpose(w->xst, n, w->xs, d, n, d);
  return IDRA_OK;
}

/* Sum over the n rows of columns a and b of Y (n x ld): fixed, each product
 * shifted right by sn so the sum of n terms stays below 2^61. */
static wr ycol_dot(const ks *Y, size_t ld, size_t n, size_t a, size_t b, int sn) {
#if IDRA_SCALAR_FIXED
  int64_t s = 0;
  for (size_t t = 0; t < n; t++) s += floor_shift((int64_t)Y[t * ld + a] * Y[t * ld + b], sn);
  return s;
#else
  (void)sn;
  double s = 0;
  for (size_t t = 0; t < n; t++) s += (double)Y[t * ld + a] * (double)Y[t * ld + b];
  return s;
#endif
}

/* H (p x p) = Y^T Y over the n rows of Y (n x ld), row by row; fixed: each
 * product shifted right by sn like ycol_dot. */
static void gram(wr *H, const ks *Y, size_t ld, size_t n, size_t p, int sn) {
  for (size_t i = 0; i < p * p; i++) H[i] = 0;
  for (size_t t = 0; t < n; t++) {
    const ks *y = Y + t * ld;
    for (size_t a = 0; a < p; a++) {
      wr *h = H + a * p;
#if IDRA_SCALAR_FIXED
      const int64_t ya = y[a];
      for (size_t b = a; b < p; b++) h[b] += floor_shift(ya * y[b], sn);
#else
      (void)sn;
      const double ya = (double)y[a];
      for (size_t b = a; b < p; b++) h[b] += ya * (double)y[b];
#endif
    }
  }
  for (size_t a = 0; a < p; a++)
    for (size_t b = 0; b < a; b++) H[a * p + b] = H[b * p + a];
}

/* Eigenvectors have no sign: flip each column c of V (and of Y = X V) so that
 * its entry of largest magnitude (the first one on ties) is positive. Then
 * the whitened basis, hence the FastICA path, is the same in both builds. */
static void canonical_signs(ks *V, size_t d, ks *Y, size_t n, size_t ld, size_t p) {
  for (size_t c = 0; c < p; c++) {
    size_t best = 0;
    ks bestabs = 0;
    for (size_t j = 0; j < d; j++) {
      ks v = V[j * ld + c], a = v < 0 ? -v : v;
      if (a > bestabs) {
        bestabs = a;
        best = j;
      }
    }
    if (V[best * ld + c] >= 0) continue;
    for (size_t j = 0; j < d; j++) V[j * ld + c] = -V[j * ld + c];
    for (size_t t = 0; t < n; t++) Y[t * ld + c] = -Y[t * ld + c];
  }
}

/* Stage 2: leading eigen-directions by subspace iteration (see ica.h). On
 * return, v holds k orthonormal directions (columns), y the unit columns of
 * X v, ynorm their norms, lam the Ritz values (normalised, decreasing). */
static int whiten(trainer *tr, idra_ica_report *rep) {
  const size_t n = tr->z.n, d = tr->z.d, p = tr->z.p, pp = tr->z.pp, kmax = tr->z.kmax;
  work *w = &tr->w;
  const int sn = ceil_log2(n) > 0 ? ceil_log2(n) : 1;
  tr->sn = sn;
#if IDRA_SCALAR_FIXED
  const wr tol = (wr)(tr->p->subspace_tol >> 2); /* Q0.32 -> Q30 */
#else
  const wr tol = (double)tr->p->subspace_tol * Q32_TO_REAL;
#endif
  for (size_t i = 0; i < d * pp; i++) w->v[i] = 0;
  for (size_t c = 0; c < p; c++) col_random(w->v, pp, d, c, &tr->rng);
  orthonormalize(w->v, pp, d, p, &tr->rng);
  for (size_t i = 0; i < p * pp; i++) w->uk[i] = 0;

  rep->subspace_converged = 0;
  size_t kcheck = kmax;
  uint32_t it;
  for (it = 1;; it++) {
    /* Y = Xs V: |sum| <= |row of Xs| * |v| <= 2^30 * 2^30. */
    gemm(w->acc, pp, w->xs, d, w->v, pp, n, d, pp);
    narrow(w->y, pp, w->acc, pp, n, pp, 30);
    /* Rayleigh-Ritz: H = Y^T Y = V^T (Xs^T Xs) V. */
    gram(w->h, w->y, pp, n, p, sn);
    if (!normalize_psd(w->h, p)) return IDRA_ERANGE;
    sym_eig(w->h, w->u, w->lam, p);
    if (!(w->lam[0] > 0)) return IDRA_ERANGE;
    /* Rotate the basis and Y onto the Ritz vectors: V U and Y U. */
    for (size_t a = 0; a < p; a++)
      for (size_t b = 0; b < p; b++) w->uk[a * pp + b] = wr_to_ks(w->u[a * p + b]);
    gemm(w->acc, pp, w->v, pp, w->uk, pp, d, p, pp);
    narrow(w->v, pp, w->acc, pp, d, pp, 30);
    gemm(w->acc, pp, w->y, pp, w->uk, pp, n, p, pp);
    narrow(w->y, pp, w->acc, pp, n, pp, 30);
    canonical_signs(w->v, d, w->y, n, pp, p);
    for (size_t c = 0; c < p; c++) w->ynorm[c] = col_normalize(w->y, pp, n, c);
    /* Candidates: Ritz values above the threshold, at most kmax of them. */
    kcheck = 0;
    while (kcheck < kmax) {
#if IDRA_SCALAR_FIXED
      if (!((uint64_t)w->lam[kcheck] * 4294967296u > (uint64_t)tr->p->eig_threshold * (uint64_t)w->lam[0])) break;
#else
      if (!(w->lam[kcheck] > (double)tr->p->eig_threshold * Q32_TO_REAL * w->lam[0])) break;
#endif
      if (w->ynorm[kcheck] == 0) break;
      kcheck++;
    }
    rep->subspace_iterations = it;
    if (kcheck == 0) return IDRA_ERANGE;
    /* Next basis: Xs^T Yhat: |sum| <= |column of Xs| * |yhat| <= 2^60. */
    gemm(w->acc, pp, w->xst, n, w->y, pp, d, n, pp);
    narrow(w->v2, pp, w->acc, pp, d, pp, 30);
    /* Converged when each candidate v_i is parallel to C v_i. */
    int done = 1;
    for (size_t c = 0; c < kcheck && done; c++) {
      if (col_normalize(w->v2, pp, d, c) == 0) {
        done = 0;
        break;
      }
      wr cs = col_dot(w->v2, pp, c, w->v, pp, c, d);
#if IDRA_SCALAR_FIXED
      uint64_t ssq = 0;
      for (size_t j = 0; j < d; j++) {
        int64_t r = (int64_t)w->v2[j * pp + c] - idra_round_shift64(cs * w->v[j * pp + c], 30);
        ssq += (uint64_t)(r * r);
      }
      wr sin_angle = (wr)isqrt_round(ssq);
#else
      double ssq = 0;
      for (size_t j = 0; j < d; j++) {
        double r = (double)w->v2[j * pp + c] - cs * (double)w->v[j * pp + c];
        ssq += r * r;
      }
      wr sin_angle = IDRA_SQRT(ssq);
#endif
      if (sin_angle > tol) done = 0;
    }
    if (done) {
      rep->subspace_converged = 1;
      break;
    }
    if (it >= tr->p->subspace_max_iter) break;
    ks *tmp = w->v;
    w->v = w->v2;
    w->v2 = tmp;
    orthonormalize(w->v, pp, d, p, &tr->rng);
  }
  tr->k = kcheck;
  return IDRA_OK;
}

/* Stage 3: whitened data z = sqrt(n) yhat (n x k, and its transpose). */
static void whitened_data(trainer *tr) {
  const size_t n = tr->z.n, k = tr->k, pp = tr->z.pp, kp = tr->z.kp;
  work *w = &tr->w;
#if IDRA_SCALAR_FIXED
  /* zf: the largest sample norm |z_t| times 2^zf stays <= 2^31, so W z sums
   * are below 2^61; gf: sums over samples of z g stay below 2^62. */
  uint64_t rowmax = 0;
  for (size_t t = 0; t < n; t++) {
    uint64_t s = 0;
    for (size_t i = 0; i < k; i++) s += (uint64_t)((int64_t)w->y[t * pp + i] * w->y[t * pp + i]);
    if (s > rowmax) rowmax = s;
  }
  /* |z_t|^2 = n rowmax / 2^60; need n rowmax 2^(2 zf) <= 2^122. */
  int zf = (122 - bitlen_u64(n) - bitlen_u64(rowmax)) / 2;
  if (zf > 30) zf = 30;
  int gf = 62 - zf - (ceil_log2(n) + 1);
  if (gf > 30) gf = 30;
  tr->zf = zf;
  tr->gf = gf;
  /* sqrt(n) in Q16; z = yhat(Q30) * sqrt(n) -> Q(zf). */
  uint64_t sqn = isqrt_round((uint64_t)n << 32);
  for (size_t t = 0; t < n; t++) {
    for (size_t i = 0; i < k; i++)
      w->z[t * kp + i] = sat32(idra_round_shift64((int64_t)w->y[t * pp + i] * (int64_t)sqn, 46 - zf));
    for (size_t i = k; i < kp; i++) w->z[t * kp + i] = 0;
  }
#else
  float sqn = (float)IDRA_SQRT((double)n);
  for (size_t t = 0; t < n; t++) {
    for (size_t i = 0; i < k; i++) w->z[t * kp + i] = w->y[t * pp + i] * sqn;
    for (size_t i = k; i < kp; i++) w->z[t * kp + i] = 0;
  }
#endif
  transpose(w->zt, n, w->z, kp, n, k);
}

#if IDRA_SCALAR_FIXED
/* tanh of x in Q(zf), returned in Q(gf): table at steps of 1/32 with cubic
 * Hermite interpolation, the derivative at the nodes being 1 - tanh^2. Odd
 * by construction; saturates to +-1 from |x| >= 16. */
static int32_t tanh_fixed(int32_t x, int zf, int gf) {
  uint32_t ax = x < 0 ? (uint32_t)0 - (uint32_t)x : (uint32_t)x;
  int64_t f;
  uint32_t idx = ax >> (zf - 5);
  if (idx >= 512) {
    f = (int64_t)1 << 30;
  } else {
    /* u in Q30: the position between nodes idx and idx + 1. */
    uint64_t frac = ax & (((uint32_t)1 << (zf - 5)) - 1);
    int64_t u = (int64_t)(zf - 5 <= 30 ? frac << (30 - (zf - 5)) : frac >> ((zf - 5) - 30));
    int64_t f0 = TANH_Q30[idx], f1 = TANH_Q30[idx + 1];
    /* h * f'(node) in Q30, h = 1/32: (1 - f^2) / 32. */
    int64_t d0 = (int64_t)((((uint64_t)1 << 60) - (uint64_t)(f0 * f0)) >> 35);
    int64_t d1 = (int64_t)((((uint64_t)1 << 60) - (uint64_t)(f1 * f1)) >> 35);
    int64_t c2 = 3 * (f1 - f0) - 2 * d0 - d1;
    int64_t c3 = 2 * (f0 - f1) + d0 + d1;
    int64_t acc = idra_round_shift64(c3 * u, 30) + c2;
    acc = idra_round_shift64(acc * u, 30) + d0;
    f = idra_round_shift64(acc * u, 30) + f0;
  }
  int64_t g = rshift(f, 30 - gf);
  return (int32_t)(x < 0 ? -g : g);
}
#endif

#if !IDRA_SCALAR_FIXED
/* The same table and interpolation in float: several times faster than
 * libm's tanhf, accurate to 2e-8, and the same g as the fixed build. */
static float tanh_float(float x) {
  float ax = x < 0 ? -x : x;
  float pos = ax * 32.0f;
  if (!(pos < 512.0f)) return x < 0 ? -1.0f : 1.0f;
  int idx = (int)pos;
  float u = pos - (float)idx;
  const float q = 1.0f / 1073741824.0f;
  float f0 = (float)TANH_Q30[idx] * q, f1 = (float)TANH_Q30[idx + 1] * q;
  float d0 = (1.0f - f0 * f0) * (1.0f / 32.0f), d1 = (1.0f - f1 * f1) * (1.0f / 32.0f);
  float c2 = 3.0f * (f1 - f0) - 2.0f * d0 - d1, c3 = 2.0f * (f0 - f1) + d0 + d1;
  float f = ((c3 * u + c2) * u + d0) * u + f0;
  return x < 0 ? -f : f;
}
#endif

/* s (n x kp, Q(zf)) -> g(s) in place (Q(gf)); gsum[r] += sum_t g'(s_tr) over
 * columns r < cols. */
static void apply_g(ks *s, size_t ld, size_t n, size_t cols, int zf, int gf, wr *gsum) {
#if IDRA_SCALAR_FIXED
  for (size_t r = 0; r < cols; r++) gsum[r] = 0;
  const uint64_t one2 = (uint64_t)1 << (2 * gf);
  for (size_t t = 0; t < n; t++)
    for (size_t r = 0; r < cols; r++) {
      int32_t g = tanh_fixed(s[t * ld + r], zf, gf);
      s[t * ld + r] = g;
      gsum[r] += (int64_t)((one2 - (uint64_t)((int64_t)g * g)) >> gf); /* 1 - g^2 in Q(gf) */
    }
#else
  (void)zf;
  (void)gf;
  for (size_t r = 0; r < cols; r++) gsum[r] = 0;
  for (size_t t = 0; t < n; t++)
    for (size_t r = 0; r < cols; r++) {
      float g = tanh_float(s[t * ld + r]);
      s[t * ld + r] = g;
      gsum[r] += 1.0 - (double)g * (double)g;
    }
#endif
}

/* Mean over n samples of a sum with frac fraction bits, as Q30 (fixed).
 * For sums bounded by n 2^frac (|g| <= 1, E|z| <= 1) nothing overflows. */
static wr sample_mean(wr sum, size_t n, int frac) {
#if IDRA_SCALAR_FIXED
  int64_t nn = (int64_t)n;
  if (frac >= 30) return idra_div_round64(sum, lshift(nn, frac - 30));
  return idra_div_round64(lshift(sum, 30 - frac), nn);
#else
  (void)frac;
  return sum / (double)n;
#endif
}

/* max_r |1 - |<w_r, old_r>||: the convergence measure of eq. B.20. */
static wr change_of(const wr *w, const wr *old, size_t rows, size_t k) {
  wr worst = 0;
  for (size_t r = 0; r < rows; r++) {
    wr c = WR_ONE - wr_abs(vdot(w + r * k, old + r * k, k));
    c = wr_abs(c);
    if (c > worst) worst = c;
  }
  return worst;
}

static uint32_t change_q32(wr c) {
#if IDRA_SCALAR_FIXED
  uint64_t v = (uint64_t)c << 2;
  return v > UINT32_MAX ? UINT32_MAX : (uint32_t)v;
#else
  double v = c * 4294967296.0;
  return v >= 4294967295.0 ? UINT32_MAX : (uint32_t)v;
#endif
}

static int below_tol(wr c, uint32_t tol) {
#if IDRA_SCALAR_FIXED
  return (uint64_t)c * 4 < (uint64_t)tol;
#else
  return c < (double)tol * Q32_TO_REAL;
#endif
}

/* One FastICA update of all rows of W (k x k): W+ = E[z g(W z)] - E[g'] W. */
static void fastica_update(trainer *tr, wr *W) {
  const size_t n = tr->z.n, k = tr->k, kp = tr->z.kp;
  work *w = &tr->w;
  /* S = Z W^T (n x kp): |sum| <= |w_r| |z_t| <= 2^30 2^31. */
  for (size_t j = 0; j < k; j++)
    for (size_t r = 0; r < kp; r++) w->wt[j * kp + r] = r < k ? wr_to_ks(W[r * k + j]) : 0;
  gemm(w->acc, kp, w->z, kp, w->wt, kp, n, k, kp);
  narrow(w->s, kp, w->acc, kp, n, kp, 30);
  apply_g(w->s, kp, n, k, tr->zf, tr->gf, w->gsum);
  /* G^T = Z^T g (k x kp): |sum| <= 2^gf sum_t |z_tj| <= 2^62. */
  gemm(w->acc, kp, w->zt, n, w->s, kp, k, n, kp);
  for (size_t r = 0; r < k; r++) {
    wr eg = sample_mean(w->gsum[r], n, tr->gf);
    for (size_t j = 0; j < k; j++) {
      wr ezg = sample_mean((wr)w->acc[j * kp + r], n, tr->zf + tr->gf);
      W[r * k + j] = ezg - wr_mul(eg, W[r * k + j]);
    }
  }
}

/* The same for one row w (deflation): matrix-vector products only. */
static void fastica_update_row(trainer *tr, wr *wrow) {
  const size_t n = tr->z.n, k = tr->k, kp = tr->z.kp;
  work *w = &tr->w;
  for (size_t j = 0; j < k; j++) w->wt[j] = wr_to_ks(wrow[j]);
  for (size_t t = 0; t < n; t++) {
    const ks *zr = w->z + t * kp;
    kacc a = 0;
    for (size_t j = 0; j < k; j++) a += (kacc)zr[j] * (kacc)w->wt[j];
#if IDRA_SCALAR_FIXED
    w->s[t] = sat32(rshift(a, 30));
#else
    w->s[t] = a;
#endif
  }
  apply_g(w->s, 1, n, 1, tr->zf, tr->gf, w->gsum);
  wr eg = sample_mean(w->gsum[0], n, tr->gf);
  for (size_t j = 0; j < k; j++) {
    const ks *zc = w->zt + j * n;
    kacc a = 0;
    for (size_t t = 0; t < n; t++) a += (kacc)zc[t] * (kacc)w->s[t];
    wrow[j] = sample_mean((wr)a, n, tr->zf + tr->gf) - wr_mul(eg, wrow[j]);
  }
}

/* Stage 4: FastICA in the whitened space; W (k x k) rows unit on return. */
static int fastica(trainer *tr, idra_ica_report *rep) {
  const size_t k = tr->k;
  work *w = &tr->w;
  wr *W = w->w, *old = w->w_old;
  for (size_t i = 0; i < k * k; i++) W[i] = wr_from_unit16(rand16(&tr->rng));
  rep->iterations = 0;
  rep->converged = 0;
  wr change = WR_ONE;
  if (tr->p->method == IDRA_ICA_SYMMETRIC) {
    if (!sym_decorrelate(W, k, w->m, w->e, w->t, w->dl)) return IDRA_ERANGE;
    for (uint32_t it = 1; it <= tr->p->max_iter; it++) {
      memcpy(old, W, k * k * sizeof(wr));
      fastica_update(tr, W);
      if (!sym_decorrelate(W, k, w->m, w->e, w->t, w->dl)) return IDRA_ERANGE;
      change = change_of(W, old, k, k);
      rep->iterations = it;
      if (below_tol(change, tr->p->tol)) {
        rep->converged = 1;
        break;
      }
    }
  } else {
    int all = 1;
    wr worst = 0;
    for (size_t r = 0; r < k; r++) {
      wr *wr_row = W + r * k;
      int ok = 0;
      wr c = WR_ONE;
      for (uint32_t it = 0; it <= tr->p->max_iter; it++) {
        /* Gram-Schmidt against the rows found before (eq. B.19), normalise. */
        for (int pass = 0; pass < 2; pass++)
          for (size_t j = 0; j < r; j++) {
            wr cf = vdot(wr_row, W + j * k, k);
            for (size_t i = 0; i < k; i++) wr_row[i] -= wr_mul(cf, W[j * k + i]);
          }
        if (!vnormalize(wr_row, k)) {
          for (size_t i = 0; i < k; i++) wr_row[i] = wr_from_unit16(rand16(&tr->rng));
          continue;
        }
        if (it > 0) {
          c = change_of(wr_row, old, 1, k);
          if (below_tol(c, tr->p->tol)) {
            ok = 1;
            break;
          }
        }
        if (it == tr->p->max_iter) break;
        memcpy(old, wr_row, k * sizeof(wr));
        fastica_update_row(tr, wr_row);
        rep->iterations++;
      }
      if (!ok) all = 0;
      if (c > worst) worst = c;
    }
    rep->converged = all;
    change = worst;
  }
  rep->final_change = change_q32(change);
  return IDRA_OK;
}

#if IDRA_SCALAR_FIXED
/* A positive number m * 2^e with m in [2^30, 2^31): the few scale factors of
 * the model (whitening gain, variance correction) without floating point. */
typedef struct xf {
  int64_t m;
  int e;
} xf;

static xf xf_make(uint64_t v, int e) {
  xf r = {0, 0};
  if (v == 0) return r;
  int b = bitlen_u64(v);
  if (b > 31) {
    v = (v + ((uint64_t)1 << (b - 32))) >> (b - 31);
    e += b - 31;
    if (v >> 31) {
      v >>= 1;
      e++;
    }
  } else {
    v <<= 31 - b;
    e -= 31 - b;
  }
  r.m = (int64_t)v;
  r.e = e;
  return r;
}
static xf xf_mul(xf a, xf b) { return xf_make((uint64_t)a.m * (uint64_t)b.m, a.e + b.e); }
static xf xf_div(xf a, xf b) { return xf_make((((uint64_t)a.m << 32) + (uint64_t)b.m / 2) / (uint64_t)b.m, a.e - b.e - 32); }
static xf xf_sqrt(xf a) {
  uint64_t v = (uint64_t)a.m << 32;
  int e = a.e - 32;
  if (e & 1) {
    v >>= 1;
    e++;
  }
  return xf_make(isqrt_round(v), e / 2);
}
#endif

/* Stage 5: the model rows IC = W . whitening, scaled to unit variance. */
static int build_model(trainer *tr) {
  const size_t n = tr->z.n, d = tr->z.d, k = tr->k, pp = tr->z.pp, kp = tr->z.kp;
  work *w = &tr->w;
  const wr *W = w->w;
  /* Variance of each component on the training data: s = W z. */
  for (size_t j = 0; j < k; j++)
    for (size_t r = 0; r < kp; r++) w->wt[j * kp + r] = r < k ? wr_to_ks(W[r * k + j]) : 0;
  gemm(w->acc, kp, w->z, kp, w->wt, kp, n, k, kp);
  narrow(w->s, kp, w->acc, kp, n, kp, 30);
  /* c_ri = W_ri * rho_i with rho_i = |y_min| / |y_i| <= 1 (the whitening gain
   * of direction i relative to the largest one). */
  size_t imin = k - 1;
  for (size_t i = 0; i < k; i++) {
#if IDRA_SCALAR_FIXED
    int64_t a = w->ynorm[imin], b = w->ynorm[i];
    int s = 32 - bitlen_u64((uint64_t)a);
    wr rho = idra_div_round64(lshift(scale_pow2(a, s), 30), scale_pow2(b, s));
#else
    wr rho = w->ynorm[imin] / w->ynorm[i];
#endif
    w->dl[i] = rho;
  }
  /* u_r = sum_i c_ri v_i (d values): |u| <= |c_r| <= 1. */
  for (size_t i = 0; i < k; i++)
    for (size_t r = 0; r < kp; r++) w->wt[i * kp + r] = r < k ? wr_to_ks(wr_mul(W[r * k + i], w->dl[i])) : 0;
  gemm(w->acc, kp, w->v, pp, w->wt, kp, d, k, kp);
  for (size_t r = 0; r < k; r++) {
    wr var = ycol_dot(w->s, kp, n, r, r, tr->sn);
    if (!(var > 0)) return IDRA_ERANGE;
#if IDRA_SCALAR_FIXED
    /* IC_rj = u_rj * F_r with F_r = sqrt(n) / |y_min| 2^(16+e) / sqrt(var_r)
     * in real units; the stored row is IC * 2^(16 + shift). u is Q60 here. */
    xf var_r = xf_make((uint64_t)var, tr->sn - 2 * tr->zf); /* sum of s^2, real units */
    var_r = xf_div(var_r, xf_make(n, 0));
    xf f = xf_div(xf_sqrt(xf_make(n, 0)), xf_make((uint64_t)w->ynorm[imin], 0));
    f = xf_div(f, xf_sqrt(var_r));
    f.e += 16 + tr->e - 60; /* Xs = (x - mean) 2^(16+e); u in Q60 */
    uint64_t umax = 0;
    for (size_t j = 0; j < d; j++) {
      int64_t u = w->acc[j * kp + r];
      uint64_t a = u < 0 ? -(uint64_t)u : (uint64_t)u;
      if (a > umax) umax = a;
    }
    if (umax == 0) return IDRA_ERANGE;
    /* max |IC_r| = umax * f.m * 2^f.e; choose shift so max * 2^(16+shift) in [2^22, 2^23). */
    xf top = xf_mul(xf_make(umax, 0), f);
    int shift = 22 - (top.e + 30) - 16;
    if (16 + shift < 0 || 16 + shift > 62) return IDRA_ERANGE;
    /* ic = u * f.m * 2^(f.e + 16 + shift); u < 2^61 needs splitting: round u to 31 bits first. */
    int ub = bitlen_u64(umax) - 31;
    if (ub < 0) ub = 0;
    int total = f.e + 16 + shift + ub; /* negative */
    for (size_t j = 0; j < d; j++) {
      int64_t u = rshift(w->acc[j * kp + r], ub);
      int64_t v = u * f.m;
      w->ic[r * d + j] = sat32(total >= 0 ? lshift(v, total) : rshift(v, -total));
    }
    w->ic_shift[r] = shift;
    /* offset = sum_j ic * mean, blocks of 256 terms are exact in int64. */
    int64_t off = 0;
    for (size_t j0 = 0; j0 < d; j0 += 256) {
      int64_t blk = 0;
      for (size_t j = j0; j < d && j < j0 + 256; j++) blk += (int64_t)w->ic[r * d + j] * w->mean[j];
      if ((blk > 0 && off > INT64_MAX - blk) || (blk < 0 && off < -INT64_MAX - blk)) return IDRA_ERANGE;
      off += blk;
    }
    w->offset[r] = off;
#else
    double var_r = var / (double)n;
    double f = IDRA_SQRT((double)n) / w->ynorm[imin] / IDRA_SQRT(var_r) * ldexp(1.0, tr->e);
    double off = 0;
    for (size_t j = 0; j < d; j++) {
      w->ic[r * d + j] = (float)((double)w->acc[j * kp + r] * f);
      off += (double)w->ic[r * d + j] * (double)w->mean[j];
    }
    w->ic_shift[r] = 0;
    w->offset[r] = off;
#endif
  }
  return IDRA_OK;
}

int idra_ica_train(idra_ica_model *m, const idra_ica_params *p, const idra_s *data, uint32_t n_samples,
                   idra_arena *ws, idra_ica_report *report) {
  int rc = idra_ica_params_check(p);
  if (rc != IDRA_OK) return rc;
  if (!m || !data || !ws || !m->mean || !m->ic) return IDRA_EINVAL;
  if (n_samples < 2) return IDRA_EINVAL;
  if (m->dim != p->dim || m->capacity < p->max_components) return IDRA_EMISMATCH;
  if (n_samples > p->max_samples) return IDRA_ENOMEM;

  idra_ica_report rep;
  memset(&rep, 0, sizeof rep);
  trainer tr;
  memset(&tr, 0, sizeof tr);
  tr.p = p;
  tr.z = make_dims(p, n_samples);
  idra_rng_seed(&tr.rng, p->seed, 0x1CA);

  idra_arena_mark_t mark = idra_arena_mark(ws);
  take_ctx t = {ws, 0, 0};
  work_layout(&tr.w, &tr.z, &t);
  if (t.err) {
    idra_arena_reset(ws, mark);
    return t.err;
  }
  rc = center(&tr, data);
  if (rc == IDRA_OK) rc = whiten(&tr, &rep);
  if (rc == IDRA_OK) {
    whitened_data(&tr);
    rc = fastica(&tr, &rep);
  }
  if (rc == IDRA_OK) rc = build_model(&tr);
  if (rc == IDRA_OK) {
    const size_t d = tr.z.d, k = tr.k;
    rep.components = (uint32_t)k;
    if (k < tr.z.kmax) rep.limit = IDRA_ICA_LIMIT_RANK;
    else if (k == p->max_components) rep.limit = IDRA_ICA_LIMIT_MAX_COMPONENTS;
    else if (k == tr.z.d) rep.limit = IDRA_ICA_LIMIT_DIM;
    else rep.limit = IDRA_ICA_LIMIT_SAMPLES;
#if IDRA_SCALAR_FIXED
    {
      /* lam are normalised Ritz values: lam_{k-1} / lam_0 in Q0.32. */
      uint64_t num = (uint64_t)tr.w.lam[k - 1] << 32;
      uint64_t q = num / (uint64_t)tr.w.lam[0];
      rep.eig_ratio_min = q > UINT32_MAX ? UINT32_MAX : (uint32_t)q;
    }
#else
    {
      double q = tr.w.lam[k - 1] / tr.w.lam[0] * 4294967296.0;
      rep.eig_ratio_min = q >= 4294967295.0 ? UINT32_MAX : (uint32_t)q;
    }
#endif
    memcpy(m->mean, tr.w.mean, d * sizeof(idra_s));
    memcpy(m->ic, tr.w.ic, k * d * sizeof(idra_s));
    memcpy(m->ic_shift, tr.w.ic_shift, k * sizeof(int32_t));
    memcpy(m->offset, tr.w.offset, k * sizeof(idra_acc));
    m->n_components = (uint32_t)k;
    if (!rep.converged) rc = IDRA_ENOCONV;
  }
  idra_arena_reset(ws, mark);
  if (report) *report = rep;
  return rc;
}

#if IDRA_SCALAR_FIXED
/* Projection rows handled together: each x[j] is loaded once for all of
 * them (the sums, and so the results, are those of one row at a time). */
#define PROJECT_ROWS 4
/* Terms summed exactly before a saturating add: ic < 2^23, x < 2^31, so
 * 256 products stay below 2^62. */
#define PROJECT_BLOCK 256

/* Adds one exact block sum to a row's total, or marks the row saturated in
 * the block's direction when the total would leave the int64 range. */
static inline void project_accumulate(int64_t *total, int *sat, int64_t blk) {
  if ((blk > 0 && *total > INT64_MAX - blk) || (blk < 0 && *total < -INT64_MAX - blk))
    *sat = blk > 0 ? 1 : -1;
  else
    *total += blk;
}

/* Row r's output from its total: the exact offset subtracted, rescaled. */
static idra_s project_finish(const idra_ica_model *m, size_t r, int64_t total, int sat) {
  if (!sat) {
    int64_t off = m->offset[r];
    if ((off < 0 && total > INT64_MAX + off) || (off > 0 && total < -INT64_MAX + off)) sat = off < 0 ? 1 : -1;
    else total -= off;
  }
  int s = 16 + m->ic_shift[r];
  return sat > 0 ? IDRA_S_MAX : sat < 0 ? IDRA_S_MIN : idra_sat64(rshift(total, s));
}
#endif

int idra_ica_project(const idra_ica_model *m, const idra_s *x, idra_s *w) {
  if (!m || !x || !w) return IDRA_EINVAL;
  if (m->n_components == 0) return IDRA_ESTATE;
  const size_t d = m->dim, k = m->n_components;
#if IDRA_SCALAR_FIXED
  /* sum ic * x exactly per block; blocks add with saturation, then the
   * exact offset is subtracted. */
  size_t r = 0;
  for (; r + PROJECT_ROWS <= k; r += PROJECT_ROWS) {
    const idra_s *r0 = m->ic + r * d, *r1 = r0 + d, *r2 = r1 + d, *r3 = r2 + d;
    int64_t total[PROJECT_ROWS] = {0};
    int sat[PROJECT_ROWS] = {0};
    for (size_t j0 = 0; j0 < d; j0 += PROJECT_BLOCK) {
      size_t j1 = j0 + PROJECT_BLOCK < d ? j0 + PROJECT_BLOCK : d;
      int64_t b0 = 0, b1 = 0, b2 = 0, b3 = 0;
      for (size_t j = j0; j < j1; j++) {
        int64_t xj = x[j];
        b0 += r0[j] * xj;
        b1 += r1[j] * xj;
        b2 += r2[j] * xj;
        b3 += r3[j] * xj;
      }
      project_accumulate(&total[0], &sat[0], b0);
      project_accumulate(&total[1], &sat[1], b1);
      project_accumulate(&total[2], &sat[2], b2);
      project_accumulate(&total[3], &sat[3], b3);
    }
    for (size_t q = 0; q < PROJECT_ROWS; q++) w[r + q] = project_finish(m, r + q, total[q], sat[q]);
  }
  for (; r < k; r++) {
    const idra_s *row = m->ic + r * d;
    int64_t total = 0;
    int sat = 0;
    for (size_t j0 = 0; j0 < d; j0 += PROJECT_BLOCK) {
      size_t j1 = j0 + PROJECT_BLOCK < d ? j0 + PROJECT_BLOCK : d;
      int64_t blk = 0;
      for (size_t j = j0; j < j1; j++) blk += (int64_t)row[j] * x[j];
      project_accumulate(&total, &sat, blk);
    }
    w[r] = project_finish(m, r, total, sat);
  }
#else
  for (size_t r = 0; r < k; r++) {
    const idra_s *row = m->ic + r * d;
    float lane[8] = {0};
    size_t j = 0;
    for (; j + 8 <= d; j += 8)
      for (size_t q = 0; q < 8; q++) lane[q] += row[j + q] * (x[j + q] - m->mean[j + q]);
    for (; j < d; j++) lane[0] += row[j] * (x[j] - m->mean[j]);
    w[r] = ((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7]));
  }
#endif
  return IDRA_OK;
}

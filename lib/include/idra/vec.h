/* Vector and matrix kernels every module builds on.
 *
 * Vectors are plain arrays of idra_s; matrices are row-major m x n arrays.
 * Outputs are written only at their documented indices (tails stay untouched);
 * out may alias an input where noted.
 *
 * Fixed build: sums of products accumulate exactly in 64 bits (Q32.32) and
 * are rounded to nearest once at the end; a sum whose magnitude would leave
 * the 64-bit range (far past the idra_s range) is detected and the result
 * saturates with the right sign, so no kernel wraps or overflows.
 * Float build: sums accumulate in float over 8 independent lanes, so the
 * compiler can vectorise them; expect ~n * 2^-24 relative rounding error. */
#ifndef IDRA_VEC_H
#define IDRA_VEC_H

#include <stddef.h>
#include <stdint.h>

#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* sum a[i] * b[i] as a wide accumulator (fixed: Q32.32, saturated to +-INT64_MAX). */
idra_acc idra_vec_dot_acc(const idra_s *a, const idra_s *b, size_t n);
/* sum a[i] * b[i], rounded and saturated. */
idra_s idra_vec_dot(const idra_s *a, const idra_s *b, size_t n);
/* sum a[i]. */
idra_s idra_vec_sum(const idra_s *a, size_t n);
/* y[i] += alpha * x[i]. */
void idra_vec_axpy(idra_s *y, idra_s alpha, const idra_s *x, size_t n);
/* out[i] = alpha * x[i]; out may be x. */
void idra_vec_scale(idra_s *out, const idra_s *x, idra_s alpha, size_t n);
/* out[i] = a[i] - b[i]; out may be a or b. */
void idra_vec_sub(idra_s *out, const idra_s *a, const idra_s *b, size_t n);
/* out[i] = a[i] + b[i]; out may be a or b. */
void idra_vec_add(idra_s *out, const idra_s *a, const idra_s *b, size_t n);
/* out[i] = v. */
void idra_vec_fill(idra_s *out, idra_s v, size_t n);
/* out[i] = sum_j A[i*n + j] x[j], i < m. out must not alias A or x. */
void idra_mat_vec(idra_s *out, const idra_s *A, const idra_s *x, size_t m, size_t n);
/* out[j] = sum_i A[i*n + j] x[i], j < n (the transpose product). No aliasing. */
void idra_mat_tvec(idra_s *out, const idra_s *A, const idra_s *x, size_t m, size_t n);
/* sum (a[i] - b[i])^2 (differences saturate first in the fixed build). */
idra_s idra_vec_dist2(const idra_s *a, const idra_s *b, size_t n);
/* The same, as a wide accumulator (fixed: Q32.32). */
idra_acc idra_vec_dist2_acc(const idra_s *a, const idra_s *b, size_t n);
/* Root-mean-square distance sqrt(dist2 / n): a per-element distance that
 * keeps its meaning whatever the dimension (0 when n == 0). */
idra_s idra_vec_rms_dist(const idra_s *a, const idra_s *b, size_t n);
/* Euclidean (L2) norm. */
idra_s idra_vec_norm(const idra_s *a, size_t n);
/* out = x / |x|; out may be x. A zero vector is copied unchanged and
 * IDRA_ERANGE is returned. */
int idra_vec_normalize(idra_s *out, const idra_s *x, size_t n);
/* Index of the first largest / smallest element; -1 when n == 0. */
int32_t idra_vec_argmax(const idra_s *a, size_t n);
int32_t idra_vec_argmin(const idra_s *a, size_t n);
/* Largest element (IDRA_S_MIN when n == 0). */
idra_s idra_vec_max(const idra_s *a, size_t n);

#ifdef __cplusplus
}
#endif
#endif

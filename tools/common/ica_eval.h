/* Host helpers around FastICA shared by the ICA tests, idra-ica-demo and the
 * benchmark: the Appendix B test signals, seeded mixtures and the Amari index.
 * Double precision, libm; never linked into the core. */
#ifndef IDRA_TOOLS_ICA_EVAL_H
#define IDRA_TOOLS_ICA_EVAL_H

#include <stddef.h>
#include <stdint.h>

#include "idra/ica.h"

/* The four sources of Appendix B (Fig. B.1a), n samples each, row-major
 * src[4 * n]: sin(i/2), the "funny curve" (((i mod 23) - 11)/9)^5, the saw
 * tooth ((i mod 27) - 13)/9, and impulsive noise. The thesis's C# draws the
 * noise as (Next(0,1)*2 - 1) * log(Next(1,10)/10): Next(0,1) is always 0 there,
 * so the sign never changes and only 9 levels occur. We keep the evident
 * intent: a random sign times -log(u), u uniform in (0,1] (a Laplace
 * distribution, the classic impulsive source), from a seeded generator. */
void ica_eval_appendix_b_sources(double *src, size_t n, uint64_t seed);

/* Mixing matrix a[rows * cols] with entries uniform in [-1, 1) (seeded). */
void ica_eval_random_matrix(double *a, size_t rows, size_t cols, uint64_t seed);

/* x[n * dim] (row-major samples) = A (dim x k) . s (k x n, row-major sources). */
void ica_eval_mix(double *x, const double *a, const double *s, size_t n, size_t dim, size_t k);

/* k unit-variance Laplacian sources, src[k * n] (seeded). */
void ica_eval_laplace_sources(double *src, size_t k, size_t n, uint64_t seed);

/* Amari index of P = W A (k x k) in [0, 1]: 0 for a scaled permutation.
 * sum_i (sum_j |p_ij| / max_j |p_ij| - 1) + the same over columns, divided
 * by 2 k (k - 1). */
double ica_eval_amari(const double *p, size_t k);

/* IC row r, entry j of a trained model, in real units. */
double ica_eval_ic(const idra_ica_model *m, uint32_t r, uint32_t j);

/* P = IC (n_components x dim) . A (dim x k); p[n_components * k]. */
void ica_eval_global(double *p, const idra_ica_model *m, const double *a, size_t k);

/* Amari index of a trained model against the true mixing matrix A (dim x k),
 * when the model has exactly k components; -1 otherwise. */
double ica_eval_model_amari(const idra_ica_model *m, const double *a, size_t k);

#endif

/* FastICA: the Categorization Module's basis (thesis §3.1.3 eq. 3.1, Appendix B).
 *
 * Training, over n samples x dim values (row-major idra_s, one sample a row):
 *   1. centering (eq. B.12);
 *   2. whitening (eq. B.13-B.16) onto the leading eigen-directions of the
 *      covariance. The thesis diagonalises the dim x dim covariance; with dim
 *      = 1,024+ and k = 32 kept that wastes almost all the work, so we find
 *      only the top directions by block (subspace) power iteration with
 *      Rayleigh-Ritz on the centred data itself: p = k + oversample vectors,
 *      each iteration two passes over the data (Y = X V, then X^T Y), no
 *      dim x dim matrix is formed and the cost is O(n dim p) per iteration.
 *      This also covers n < dim (the subspace never exceeds the data's rank).
 *      Iteration stops when every kept Ritz vector v_i is an eigenvector to
 *      within sin(angle(C v_i, v_i)) <= subspace_tol. The whitened data is
 *      exactly white inside the subspace found (Ritz rotation + per-column
 *      normalisation), whatever the subspace's accuracy;
 *   3. a direction is kept when its eigenvalue exceeds eig_threshold times
 *      the LARGEST eigenvalue (the thesis's 1e-4, Chapter 5). Relative, not
 *      absolute: the same threshold then means the same thing for pixel
 *      values in [0,1] and in [0,255], and for both scalar builds. At most
 *      max_components directions are kept (thesis 32), never more than dim
 *      or n - 1 (the rank of centred data);
 *   4. FastICA fixed-point iteration (eq. B.21) with g = tanh (a1 = 1,
 *      eq. B.11), g' = 1 - tanh^2, starting from a seeded random matrix.
 *      Symmetric decorrelation W <- (W W^T)^(-1/2) W is the default (all rows
 *      at once, as scikit-learn's algorithm='parallel'); Gram-Schmidt
 *      deflation (eq. B.19: one row at a time, orthogonalised against the rows
 *      found before it) is the thesis's variant. Convergence (eq. B.20):
 *      1 - min_i |<w_i, w_i_old>| < tol, checked after each update, at most
 *      max_iter updates (per row for deflation);
 *   5. the model: mean (dim) and IC (k x dim) = W x whitening, so that each
 *      component w_i = IC_i . (x - mean) has exactly unit variance on the
 *      training data (Appendix B: "we assume each independent component has
 *      a variance E(s_i^2) = 1"); the sign stays arbitrary (ICA cannot fix it).
 *
 * Memory: the model's storage comes from an arena (idra_ica_model_bytes); the
 * trainer's scratch from a second arena (idra_ica_workspace_bytes), which is
 * restored to its fill level on return. About 8 n dim + 12 (n + dim) p bytes
 * (the centred data and its transpose dominate): 2,000 x 1,024 -> 32 takes
 * 19 MB, 2,000 x 64 -> 32 about 3.4 MB. A failed training leaves the model as it
 * was (no partial model); IDRA_ENOCONV still installs the last estimate.
 *
 * Fixed build (Q16.16 idra_s), internal formats, all integer arithmetic and
 * bit-identical across platforms:
 *   - centred data: int32, scaled by a power of two 2^e chosen from the data
 *     (max |x - mean| * 2^e * sqrt(max(n, dim)) <= 2^30), so values in [0,1]
 *     and values in the thousands get the same ~24 significant bits, and every
 *     64-bit sum below is free of overflow by Cauchy-Schwarz;
 *   - unit vectors (subspace basis, rows of W): Q2.30 in int32;
 *   - small dense algebra (Jacobi eigensolver, (W W^T)^-1/2): Q30 in int64,
 *     matrices normalised to trace 1/2 first;
 *   - whitened data: Q(zf) in int32 with zf chosen from n and the data (24-27
 *     for n = 2,000); tanh in Q(gf) (gf about 24) from a 513-entry table with
 *     cubic Hermite interpolation (error < 2e-8);
 *   - products accumulate in int64, rounded to nearest once.
 *   The convergence test runs on the Q30 rows, so tol = 1e-5 (below one
 *   Q16.16 step) is met for real. IC row r is stored as int32 mantissas with
 *   a per-row exponent: IC[r][j] (real) = ic[r*dim + j] * 2^-(16 + ic_shift[r]),
 *   mantissas normalised to |max| in [2^22, 2^23), so a row keeps ~23 bits
 *   whatever the data's scale (pixel data in [0,255] gives IC entries ~1e-4,
 *   far below what a plain Q16.16 value could resolve).
 * Float build: float data and matrix kernel (sums over up to n terms in
 * float), double for the small dense algebra, the Ritz Gram matrix, column
 * norms and means; the same tanh table; ic_shift is 0.
 * Both builds start from the same integer random draws and give every Ritz
 * vector a canonical sign, so they follow the same FastICA path (the tests
 * compare IC A between them). */
#ifndef IDRA_ICA_H
#define IDRA_ICA_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Capacity limits (a build may lower or raise them). IDRA_ICA_MAX_DIM and
 * IDRA_ICA_MAX_SAMPLES keep the fixed build's 64-bit sums exact. */
#ifndef IDRA_ICA_MAX_COMPONENTS
#define IDRA_ICA_MAX_COMPONENTS 256u
#endif
#ifndef IDRA_ICA_MAX_DIM
#define IDRA_ICA_MAX_DIM 65536u
#endif
#ifndef IDRA_ICA_MAX_SAMPLES
#define IDRA_ICA_MAX_SAMPLES (1u << 24)
#endif

/* A fraction in [0, 1) as an unsigned Q0.32 integer: tolerances and relative
 * thresholds mean the same in both builds. IDRA_ICA_FRAC(1e-5) is a constant. */
#define IDRA_ICA_FRAC(x) ((uint32_t)((x) * 4294967296.0 + 0.5))

/* How the rows of W are kept apart (Appendix B, step 2). */
typedef enum idra_ica_method {
  IDRA_ICA_SYMMETRIC = 0, /* W <- (W W^T)^-1/2 W after every update (default) */
  IDRA_ICA_DEFLATION = 1, /* one row at a time, Gram-Schmidt against earlier rows (eq. B.19) */
} idra_ica_method;

/* Training parameters; idra_ica_params_default fills in the thesis's values. */
typedef struct idra_ica_params {
  uint32_t dim;               /* values per sample, 1..IDRA_ICA_MAX_DIM */
  uint32_t max_samples;       /* most samples one training call may pass, 2..IDRA_ICA_MAX_SAMPLES (sizes the workspace) */
  uint32_t max_components;    /* most components kept, 1..IDRA_ICA_MAX_COMPONENTS (thesis: 32) */
  uint32_t max_iter;          /* FastICA updates at most (per row for deflation), >= 1 (thesis: 200) */
  uint32_t tol;               /* convergence when 1 - min|diag(W Wold^T)| < tol, Q0.32 (thesis: 1e-5) */
  uint32_t eig_threshold;     /* keep a direction when lambda > eig_threshold * lambda_max, Q0.32 (thesis: 1e-4) */
  idra_ica_method method;     /* symmetric (default) or deflation */
  uint64_t seed;              /* seeds the random starts (subspace and W): same seed, same model */
  uint32_t oversample;        /* extra subspace vectors beyond max_components, 0..64 (default 10) */
  uint32_t subspace_max_iter; /* power iterations at most for the whitening, >= 1 (default 100) */
  uint32_t subspace_tol;      /* Ritz vectors accepted when sin(angle(C v, v)) <= this, Q0.32 (default 1e-4) */
} idra_ica_params;

/* Why the model has the number of components it has. */
typedef enum idra_ica_limit {
  IDRA_ICA_LIMIT_MAX_COMPONENTS = 0, /* max_components were kept */
  IDRA_ICA_LIMIT_DIM = 1,            /* dim < max_components: all dim directions kept */
  IDRA_ICA_LIMIT_SAMPLES = 2,        /* n - 1 < max_components: centred data has rank <= n - 1 */
  IDRA_ICA_LIMIT_RANK = 3,           /* eigenvalues fell below eig_threshold * lambda_max */
} idra_ica_limit;

/* What a training call did. */
typedef struct idra_ica_report {
  uint32_t components;          /* rows of IC produced (the model's n_components) */
  idra_ica_limit limit;         /* why not more */
  uint32_t subspace_iterations; /* power iterations of the whitening */
  int subspace_converged;       /* 1 when every kept Ritz vector met subspace_tol */
  uint32_t iterations;          /* FastICA updates (summed over rows for deflation) */
  int converged;                /* 1 when the FastICA iteration met tol (every row for deflation) */
  uint32_t final_change;        /* last 1 - min|<w_i, w_i_old>|, Q0.32, saturated */
  uint32_t eig_ratio_min;       /* smallest kept eigenvalue / largest, Q0.32 */
} idra_ica_report;

/* A trained projector (eq. 3.1). Storage is the caller's arena; fields are read-only for users. */
typedef struct idra_ica_model {
  uint32_t dim;          /* input values per sample */
  uint32_t capacity;     /* rows of ic the storage holds (params.max_components) */
  uint32_t n_components; /* rows in use: 0 until trained */
  idra_s *mean;          /* [dim] training mean, in input units */
  idra_s *ic;            /* [capacity * dim] row-major IC rows; fixed: mantissas scaled by ic_shift, not Q16.16 */
  int32_t *ic_shift;     /* [capacity] fixed: row r real = ic[r][j] * 2^-(16 + ic_shift[r]); float: 0 */
  idra_acc *offset;      /* [capacity] sum_j ic[r][j] * mean[j] in raw units (fixed: exact), so project needs no scratch */
} idra_ica_model;

/* Fills p with the defaults: thesis values (32 components, 200 iterations,
 * tol 1e-5, eigenvalue threshold 1e-4 relative), symmetric, seed 1. */
void idra_ica_params_default(idra_ica_params *p, uint32_t dim, uint32_t max_samples);

/* Checks every field of p: IDRA_OK or IDRA_EINVAL (IDRA_ERANGE for sizes past the limits). */
int idra_ica_params_check(const idra_ica_params *p) IDRA_MUST_CHECK;

/* Arena bytes idra_ica_model_init takes for p (alignment padding included). */
int idra_ica_model_bytes(const idra_ica_params *p, size_t *bytes) IDRA_MUST_CHECK;

/* The same for a model whose IC rows live outside the arena (in_place = 1:
 * idra_ica_model_init_in_place; in_place = 0 is idra_ica_model_bytes). */
int idra_ica_model_bytes_in_place(const idra_ica_params *p, int in_place, size_t *bytes) IDRA_MUST_CHECK;

/* Arena bytes one idra_ica_train call with these params may take as scratch. */
int idra_ica_workspace_bytes(const idra_ica_params *p, size_t *bytes) IDRA_MUST_CHECK;

/* Takes the model's storage from a (IDRA_ENOMEM if too small); the model is empty (0 components). */
int idra_ica_model_init(idra_ica_model *m, const idra_ica_params *p, idra_arena *a) IDRA_MUST_CHECK;

/* The same without the IC rows (in_place = 1): m->ic stays NULL until the
 * caller points it at rows it keeps, e.g. a saved state in a board's flash
 * (idra/im.h IDRA_IM_STORAGE_IN_PLACE). in_place = 0 is idra_ica_model_init. */
int idra_ica_model_init_in_place(idra_ica_model *m, const idra_ica_params *p, int in_place, idra_arena *a)
    IDRA_MUST_CHECK;

/* Trains m on data[n_samples * p->dim] (row-major, not modified), scratch from
 * ws (restored on return). Returns IDRA_OK, IDRA_ENOCONV (model installed from
 * the last estimate), or with m unchanged: IDRA_EINVAL (bad params, NULL, n <
 * 2, NaN/Inf in the float build), IDRA_EMISMATCH (m built for another dim or
 * fewer components), IDRA_ENOMEM (n > max_samples or ws too small), IDRA_ERANGE
 * (data without variance, or a scale the fixed build cannot represent).
 * A whitening subspace that has not met subspace_tol after subspace_max_iter
 * is only reported (subspace_converged = 0): the data is still exactly white
 * in the subspace found. report may be NULL. */
int idra_ica_train(idra_ica_model *m, const idra_ica_params *p, const idra_s *data, uint32_t n_samples,
                   idra_arena *ws, idra_ica_report *report) IDRA_MUST_CHECK;

/* w[0..n_components) = IC . (x - mean) (eq. 3.1) for x[0..dim). Fixed build:
 * exact 64-bit sums, one rounding, saturating. IDRA_ESTATE if not trained. */
int idra_ica_project(const idra_ica_model *m, const idra_s *x, idra_s *w) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif

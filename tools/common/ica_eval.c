#include "ica_eval.h"

#include <math.h>
#include <stdlib.h>

#include "idra/rng.h"

/* Uniform in (0, 1] with 2^-32 resolution from the core's generator (the
 * integer stream is the same in both scalar builds). */
static double u01(idra_rng *r) { return ((double)idra_rng_u32(r) + 1.0) / 4294967296.0; }

void ica_eval_appendix_b_sources(double *src, size_t n, uint64_t seed) {
  idra_rng r;
  idra_rng_seed(&r, seed, 11);
  for (size_t i = 0; i < n; i++) {
    double x = (double)i;
    src[0 * n + i] = sin(x / 2.0);
    src[1 * n + i] = pow((fmod(x, 23.0) - 11.0) / 9.0, 5.0);
    src[2 * n + i] = (fmod(x, 27.0) - 13.0) / 9.0;
    double sign = (idra_rng_u32(&r) & 1u) ? 1.0 : -1.0;
    src[3 * n + i] = sign * -log(u01(&r));
  }
}

void ica_eval_random_matrix(double *a, size_t rows, size_t cols, uint64_t seed) {
  idra_rng r;
  idra_rng_seed(&r, seed, 12);
  for (size_t i = 0; i < rows * cols; i++) a[i] = 2.0 * (double)idra_rng_u32(&r) / 4294967296.0 - 1.0;
}

void ica_eval_mix(double *x, const double *a, const double *s, size_t n, size_t dim, size_t k) {
  for (size_t t = 0; t < n; t++)
    for (size_t i = 0; i < dim; i++) {
      double v = 0;
      for (size_t j = 0; j < k; j++) v += a[i * k + j] * s[j * n + t];
      x[t * dim + i] = v;
    }
}

void ica_eval_laplace_sources(double *src, size_t k, size_t n, uint64_t seed) {
  idra_rng r;
  idra_rng_seed(&r, seed, 13);
  const double scale = 1.0 / sqrt(2.0); /* Laplace(b) has variance 2 b^2 */
  for (size_t i = 0; i < k * n; i++) {
    double sign = (idra_rng_u32(&r) & 1u) ? 1.0 : -1.0;
    src[i] = sign * -log(u01(&r)) * scale;
  }
}

/* sum over the k lines of P (rows: step 1 inside a line, k between lines;
 * columns: the other way round) of sum |p| / max |p| - 1. */
static double line_ratios(const double *p, size_t k, size_t inside, size_t between) {
  double total = 0;
  for (size_t i = 0; i < k; i++) {
    double mx = 0, sum = 0;
    for (size_t j = 0; j < k; j++) {
      double v = fabs(p[i * between + j * inside]);
      sum += v;
      if (v > mx) mx = v;
    }
    total += mx > 0 ? sum / mx - 1.0 : (double)(k - 1);
  }
  return total;
}

double ica_eval_amari(const double *p, size_t k) {
  if (k < 2) return 0.0;
  return (line_ratios(p, k, 1, k) + line_ratios(p, k, k, 1)) / (2.0 * (double)k * (double)(k - 1));
}

double ica_eval_ic(const idra_ica_model *m, uint32_t r, uint32_t j) {
#if IDRA_SCALAR_FIXED
  return ldexp((double)m->ic[(size_t)r * m->dim + j], -(16 + m->ic_shift[r]));
#else
  return (double)m->ic[(size_t)r * m->dim + j];
#endif
}

void ica_eval_global(double *p, const idra_ica_model *m, const double *a, size_t k) {
  for (uint32_t r = 0; r < m->n_components; r++)
    for (size_t c = 0; c < k; c++) {
      double v = 0;
      for (uint32_t j = 0; j < m->dim; j++) v += ica_eval_ic(m, r, j) * a[(size_t)j * k + c];
      p[r * k + c] = v;
    }
}

double ica_eval_model_amari(const idra_ica_model *m, const double *a, size_t k) {
  if (m->n_components != k) return -1.0;
  double *p = malloc(k * k * sizeof *p);
  if (!p) return -1.0;
  ica_eval_global(p, m, a, k);
  double am = ica_eval_amari(p, k);
  free(p);
  return am;
}

/* FastICA training benchmark (not a test): reads a data file written by
 * bench/ica_vs_sklearn.py, trains REPEAT times with the default parameters
 * (symmetric, tanh, tol 1e-5, 32 components) and prints one line:
 *   build=fixed n=2000 dim=1024 k=32 best_ms=... median_ms=... amari=... iterations=...
 * File format (little-endian): "IDRAICA1", int32 n, dim, k, then n*dim
 * float64 samples (row-major) and dim*k float64 mixing matrix A. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"

#include "ica_eval.h"
#include "idra/ica.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--help")) {
    fprintf(argc < 2 ? stderr : stdout, "usage: bench_ica DATAFILE [REPEAT]\n");
    return argc < 2 ? 2 : 0;
  }
  int repeat = argc > 2 ? atoi(argv[2]) : 3;
  if (repeat < 1 || repeat > 100) repeat = 3;
  FILE *f = fopen(argv[1], "rb");
  char magic[8];
  int32_t hdr[3];
  if (!f || fread(magic, 1, 8, f) != 8 || memcmp(magic, "IDRAICA1", 8) || fread(hdr, sizeof hdr[0], 3, f) != 3 ||
      hdr[0] < 2 || hdr[1] < 1 || hdr[2] < 1) {
    fprintf(stderr, "bench_ica: %s is not a benchmark data file\n", argv[1]);
    return 1;
  }
  const size_t n = (size_t)hdr[0], dim = (size_t)hdr[1], k = (size_t)hdr[2];
  double *xd = malloc(n * dim * sizeof *xd), *a = malloc(dim * k * sizeof *a);
  idra_s *x = malloc(n * dim * sizeof *x);
  if (!xd || !a || !x || fread(xd, sizeof *xd, n * dim, f) != n * dim || fread(a, sizeof *a, dim * k, f) != dim * k) {
    fprintf(stderr, "bench_ica: short data file\n");
    return 1;
  }
  fclose(f);
  for (size_t i = 0; i < n * dim; i++) x[i] = idra_from_double(xd[i]);
  free(xd);

  idra_ica_params p;
  idra_ica_params_default(&p, (uint32_t)dim, (uint32_t)n);
  p.max_components = (uint32_t)k;
  size_t mb = 0, wb = 0;
  if (idra_ica_model_bytes(&p, &mb) || idra_ica_workspace_bytes(&p, &wb)) return 1;
  void *mbuf = malloc(mb), *wbuf = malloc(wb);
  idra_arena ma, wa;
  idra_ica_model m;
  if (!mbuf || !wbuf || idra_arena_init(&ma, mbuf, mb) || idra_arena_init(&wa, wbuf, wb) ||
      idra_ica_model_init(&m, &p, &ma))
    return 1;
  memset(wbuf, 0, wb); /* touch the pages once, outside the timing */
  double times[100];
  idra_ica_report rep;
  int rc = IDRA_OK;
  for (int r = 0; r < repeat; r++) {
    double t0 = bench_seconds();
    rc = idra_ica_train(&m, &p, x, (uint32_t)n, &wa, &rep);
    times[r] = (bench_seconds() - t0) * 1e3;
    if (rc != IDRA_OK && rc != IDRA_ENOCONV) {
      fprintf(stderr, "bench_ica: training failed: %s\n", idra_strerror(rc));
      return 1;
    }
  }
  qsort(times, (size_t)repeat, sizeof times[0], cmp_double);
  double amari = ica_eval_model_amari(&m, a, k);
  printf("build=%s n=%zu dim=%zu k=%zu best_ms=%.2f median_ms=%.2f amari=%.5f iterations=%u "
         "subspace_iterations=%u converged=%d workspace_mb=%.1f\n",
         IDRA_SCALAR_NAME, n, dim, k, times[0], times[repeat / 2], amari, rep.iterations, rep.subspace_iterations,
         rep.converged, (double)wb / 1e6);
  free(x);
  free(a);
  free(mbuf);
  free(wbuf);
  return 0;
}

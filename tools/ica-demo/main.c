/* idra-ica-demo: Appendix B of the thesis (Fig. B.1). Generates the four test
 * signals, mixes them with a seeded random matrix, separates them with the
 * core's FastICA, prints the Amari index of the separation and, with --out,
 * writes the four panels of Fig. B.1 as CSV for tools/plot/fig_b1.py. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ica_eval.h"
#include "idra/ica.h"

#define K 4

static void usage(FILE *f) {
  fprintf(f,
          "usage: idra-ica-demo [--seed N] [--samples N] [--method symmetric|deflation] [--out DIR]\n"
          "                     [--max-amari X]\n"
          "Appendix B / Fig. B.1: four signals (sinusoid, \"funny curve\", saw tooth, impulsive\n"
          "noise) mixed by a seeded random 4x4 matrix and separated by FastICA (%s build).\n"
          "  --seed N        seeds the noise, the mixing matrix and FastICA (default 1)\n"
          "  --samples N     samples per signal, 4..1000000 (default 2000)\n"
          "  --method M      symmetric decorrelation (default) or Gram-Schmidt deflation\n"
          "  --out DIR       write DIR/fig_b1.csv: original, mixed, separated, reconstructed\n"
          "  --max-amari X   exit with status 1 when the Amari index exceeds X (for tests)\n"
          "Prints 'amari = 0.0123' (0 = perfect separation up to order, sign and scale).\n",
          IDRA_SCALAR_NAME);
}

static int parse_u64(const char *s, unsigned long long *out) {
  char *end;
  errno = 0;
  unsigned long long v = strtoull(s, &end, 10);
  if (errno || end == s || *end || s[0] == '-') return -1;
  *out = v;
  return 0;
}

/* Inverse of a 4x4 matrix by Gauss-Jordan with partial pivoting; 0 if singular. */
static int invert4(const double *a, double *inv) {
  double m[K][2 * K];
  for (int i = 0; i < K; i++)
    for (int j = 0; j < 2 * K; j++) m[i][j] = j < K ? a[i * K + j] : (j - K == i);
  for (int c = 0; c < K; c++) {
    int piv = c;
    for (int r = c + 1; r < K; r++)
      if (fabs(m[r][c]) > fabs(m[piv][c])) piv = r;
    if (fabs(m[piv][c]) < 1e-12) return 0;
    for (int j = 0; j < 2 * K; j++) {
      double t = m[c][j];
      m[c][j] = m[piv][j];
      m[piv][j] = t;
    }
    double d = m[c][c];
    for (int j = 0; j < 2 * K; j++) m[c][j] /= d;
    for (int r = 0; r < K; r++)
      if (r != c) {
        double f = m[r][c];
        for (int j = 0; j < 2 * K; j++) m[r][j] -= f * m[c][j];
      }
  }
  for (int i = 0; i < K; i++)
    for (int j = 0; j < K; j++) inv[i * K + j] = m[i][K + j];
  return 1;
}

int main(int argc, char **argv) {
  unsigned long long seed = 1, samples = 2000;
  const char *out_dir = NULL;
  double max_amari = -1;
  idra_ica_method method = IDRA_ICA_SYMMETRIC;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    } else if (!strcmp(a, "--seed") && v) {
      if (parse_u64(v, &seed)) goto bad;
      i++;
    } else if (!strcmp(a, "--samples") && v) {
      if (parse_u64(v, &samples) || samples < 4 || samples > 1000000) goto bad;
      i++;
    } else if (!strcmp(a, "--method") && v) {
      if (!strcmp(v, "symmetric")) method = IDRA_ICA_SYMMETRIC;
      else if (!strcmp(v, "deflation")) method = IDRA_ICA_DEFLATION;
      else goto bad;
      i++;
    } else if (!strcmp(a, "--out") && v) {
      out_dir = v;
      i++;
    } else if (!strcmp(a, "--max-amari") && v) {
      char *end;
      max_amari = strtod(v, &end);
      if (end == v || *end || !(max_amari >= 0)) goto bad;
      i++;
    } else {
    bad:
      fprintf(stderr, "idra-ica-demo: bad argument '%s'%s\n", a, v ? "" : " (missing value?)");
      usage(stderr);
      return 2;
    }
  }
  const size_t n = (size_t)samples;
  double *src = malloc(K * n * sizeof *src), *mixed = malloc(n * K * sizeof *mixed);
  idra_s *x = malloc(n * K * sizeof *x);
  idra_s *w = malloc(n * K * sizeof *w);
  double a[K * K];
  if (!src || !mixed || !x || !w) {
    fprintf(stderr, "idra-ica-demo: out of memory\n");
    return 1;
  }
  ica_eval_appendix_b_sources(src, n, seed);
  ica_eval_random_matrix(a, K, K, seed);
  ica_eval_mix(mixed, a, src, n, K, K);
  for (size_t i = 0; i < n * K; i++) x[i] = idra_from_double(mixed[i]);

  idra_ica_params p;
  idra_ica_params_default(&p, K, (uint32_t)n);
  p.max_components = K;
  p.method = method;
  p.seed = seed;
  size_t mb = 0, wb = 0;
  if (idra_ica_model_bytes(&p, &mb) || idra_ica_workspace_bytes(&p, &wb)) {
    fprintf(stderr, "idra-ica-demo: bad parameters\n");
    return 1;
  }
  void *mbuf = malloc(mb), *wbuf = malloc(wb);
  idra_arena ma, wa;
  idra_ica_model m;
  idra_ica_report rep;
  if (!mbuf || !wbuf || idra_arena_init(&ma, mbuf, mb) || idra_arena_init(&wa, wbuf, wb) ||
      idra_ica_model_init(&m, &p, &ma)) {
    fprintf(stderr, "idra-ica-demo: cannot set up the model\n");
    return 1;
  }
  int rc = idra_ica_train(&m, &p, x, (uint32_t)n, &wa, &rep);
  if (rc != IDRA_OK && rc != IDRA_ENOCONV) {
    fprintf(stderr, "idra-ica-demo: training failed: %s\n", idra_strerror(rc));
    return 1;
  }
  if (rc == IDRA_ENOCONV) fprintf(stderr, "idra-ica-demo: warning: FastICA did not converge\n");
  double amari = m.n_components == K ? ica_eval_model_amari(&m, a, K) : 1.0;
  printf("build = %s, samples = %zu, seed = %llu, method = %s\n", IDRA_SCALAR_NAME, n, seed,
         method == IDRA_ICA_SYMMETRIC ? "symmetric" : "deflation");
  printf("components = %u, iterations = %u, converged = %s\n", rep.components, rep.iterations,
         rep.converged ? "yes" : "no");
  printf("amari = %.4f\n", amari);

  if (out_dir) {
    if (mkdir(out_dir, 0777) != 0 && errno != EEXIST) {
      fprintf(stderr, "idra-ica-demo: cannot create %s: %s\n", out_dir, strerror(errno));
      return 1;
    }
    for (size_t t = 0; t < n; t++)
      if (idra_ica_project(&m, x + t * K, w + t * K) != IDRA_OK) return 1;
    /* For display, order and sign the components like the originals (ICA
     * itself cannot know either): greedy best |correlation|. */
    double pg[K * K], ic[K * K], ainv[K * K];
    int perm[K], used[K] = {0};
    double sgn[K];
    ica_eval_global(pg, &m, a, K); /* pg[r][c]: component r against source c */
    for (int c = 0; c < K; c++) {
      int best = -1;
      for (int r = 0; r < K; r++)
        if (!used[r] && (best < 0 || fabs(pg[r * K + c]) > fabs(pg[best * K + c]))) best = r;
      used[best] = 1;
      perm[c] = best;
      sgn[c] = pg[best * K + c] < 0 ? -1.0 : 1.0;
    }
    /* Reconstructed mixtures: x = IC^-1 w + mean (Fig. B.1d). */
    for (int r = 0; r < K; r++)
      for (int j = 0; j < K; j++) ic[r * K + j] = ica_eval_ic(&m, (uint32_t)r, (uint32_t)j);
    if (!invert4(ic, ainv)) {
      fprintf(stderr, "idra-ica-demo: the unmixing matrix is singular\n");
      return 1;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/fig_b1.csv", out_dir);
    FILE *f = fopen(path, "w");
    if (!f) {
      fprintf(stderr, "idra-ica-demo: cannot write %s: %s\n", path, strerror(errno));
      return 1;
    }
    fprintf(f, "t");
    const char *groups[4] = {"original", "mixed", "separated", "reconstructed"};
    for (int g = 0; g < 4; g++)
      for (int c = 0; c < K; c++) fprintf(f, ",%s_%d", groups[g], c);
    fprintf(f, "\n");
    for (size_t t = 0; t < n; t++) {
      fprintf(f, "%zu", t);
      for (int c = 0; c < K; c++) fprintf(f, ",%.6g", src[c * n + t]);
      for (int c = 0; c < K; c++) fprintf(f, ",%.6g", mixed[t * K + c]);
      for (int c = 0; c < K; c++) fprintf(f, ",%.6g", sgn[c] * idra_to_double(w[t * K + perm[c]]));
      for (int c = 0; c < K; c++) {
        double v = idra_to_double(m.mean[c]);
        for (int r = 0; r < K; r++) v += ainv[c * K + r] * idra_to_double(w[t * K + r]);
        fprintf(f, ",%.6g", v);
      }
      fprintf(f, "\n");
    }
    if (fclose(f) != 0) {
      fprintf(stderr, "idra-ica-demo: error writing %s\n", path);
      return 1;
    }
    printf("wrote %s\n", path);
  }
  free(src);
  free(mixed);
  free(x);
  free(w);
  free(mbuf);
  free(wbuf);
  if (max_amari >= 0 && !(amari <= max_amari)) {
    fprintf(stderr, "idra-ica-demo: amari %.4f exceeds %.4f\n", amari, max_amari);
    return 1;
  }
  return 0;
}

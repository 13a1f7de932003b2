/* FastICA: separation quality (Amari index) on the Appendix B mixture and on
 * Laplacian mixtures in 64 and 1,024 dimensions, the component limits, the
 * properties of the projections, every error path, and the fixed build
 * against the float build's results (test/ica_reference.inc).
 *
 * Run test_ica_float --print-reference to regenerate the reference table. */
#include <stdlib.h>

#include "test_util.h"

#include "ica_eval.h"
#include "idra/ica.h"

/* A trained model with its buffers (host test: malloc is fine here). */
typedef struct fixture {
  idra_ica_params p;
  idra_ica_model m;
  idra_ica_report rep;
  void *mbuf, *wbuf;
  idra_arena ma, wa;
  double *a;  /* true mixing matrix, dim x k */
  idra_s *x;  /* data, n x dim */
  size_t n, dim, k;
  int rc;
} fixture;

enum { APPB = 0, LAPLACE = 1 };

/* Sources of the given kind mixed by a seeded matrix into dim values, trained. */
static void setup_run(fixture *f, int kind, size_t n, size_t dim, size_t k, uint32_t max_components,
                      idra_ica_method method) {
  memset(f, 0, sizeof *f);
  f->n = n;
  f->dim = dim;
  f->k = k;
  double *s = malloc(k * n * sizeof *s), *xd = malloc(n * dim * sizeof *xd);
  f->a = malloc(dim * k * sizeof *f->a);
  f->x = malloc(n * dim * sizeof *f->x);
  assert_non_null(s);
  assert_non_null(xd);
  assert_non_null(f->a);
  assert_non_null(f->x);
  if (kind == APPB) ica_eval_appendix_b_sources(s, n, 7);
  else ica_eval_laplace_sources(s, k, n, 7);
  ica_eval_random_matrix(f->a, dim, k, 8);
  ica_eval_mix(xd, f->a, s, n, dim, k);
  for (size_t i = 0; i < n * dim; i++) f->x[i] = idra_from_double(xd[i]);
  free(s);
  free(xd);
  idra_ica_params_default(&f->p, (uint32_t)dim, (uint32_t)n);
  f->p.max_components = max_components;
  f->p.method = method;
  size_t mb = 0, wb = 0;
  assert_int_equal(idra_ica_model_bytes(&f->p, &mb), IDRA_OK);
  assert_int_equal(idra_ica_workspace_bytes(&f->p, &wb), IDRA_OK);
  f->mbuf = malloc(mb);
  f->wbuf = malloc(wb);
  assert_non_null(f->mbuf);
  assert_non_null(f->wbuf);
  assert_int_equal(idra_arena_init(&f->ma, f->mbuf, mb), IDRA_OK);
  assert_int_equal(idra_arena_init(&f->wa, f->wbuf, wb), IDRA_OK);
  assert_int_equal(idra_ica_model_init(&f->m, &f->p, &f->ma), IDRA_OK);
  f->rc = idra_ica_train(&f->m, &f->p, f->x, (uint32_t)n, &f->wa, &f->rep);
}

static void teardown_run(fixture *f) {
  free(f->a);
  free(f->x);
  free(f->mbuf);
  free(f->wbuf);
}

static double amari_of(const fixture *f) {
  double am = ica_eval_model_amari(&f->m, f->a, f->k);
  printf("    amari = %.4f (%u components, %u subspace iterations, %u iterations)\n", am, f->rep.components,
         f->rep.subspace_iterations, f->rep.iterations);
  return am;
}

/* ---- separation quality --------------------------------------------- */

static void appendix_b_mixture_separates_symmetric(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, APPB, 5000, 4, 4, 32, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  assert_int_equal(f.rep.components, 4);
  assert_int_equal(f.rep.limit, IDRA_ICA_LIMIT_DIM);
  assert_true(f.rep.converged);
  assert_true(amari_of(&f) < PER_BUILD(0.05, 0.02));
  teardown_run(&f);
}

static void appendix_b_mixture_separates_deflation(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, APPB, 5000, 4, 4, 32, IDRA_ICA_DEFLATION);
  assert_int_equal(f.rc, IDRA_OK);
  assert_true(f.rep.converged);
  assert_true(amari_of(&f) < PER_BUILD(0.05, 0.02));
  teardown_run(&f);
}

static void laplace_32_into_64_separates_both_methods(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, LAPLACE, 2000, 64, 32, 32, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  assert_int_equal(f.rep.components, 32);
  assert_int_equal(f.rep.limit, IDRA_ICA_LIMIT_MAX_COMPONENTS);
  assert_true(f.rep.subspace_converged);
  assert_true(amari_of(&f) < 0.05);
  teardown_run(&f);
  setup_run(&f, LAPLACE, 2000, 64, 32, 32, IDRA_ICA_DEFLATION);
  assert_int_equal(f.rc, IDRA_OK);
  assert_true(amari_of(&f) < 0.05);
  teardown_run(&f);
}

static void laplace_32_into_1024_separates(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, LAPLACE, 2000, 1024, 32, 32, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  assert_int_equal(f.rep.components, 32);
  assert_true(f.rep.subspace_converged);
  /* Rank-32 data: one power step finds the subspace, the second confirms it. */
  assert_true(f.rep.subspace_iterations <= 3);
  assert_true(amari_of(&f) < 0.05);
  teardown_run(&f);
}

/* ---- how many components --------------------------------------------- */

static void rank_deficient_input_keeps_only_supported_components(void **state) {
  (void)state;
  fixture f;
  /* 4 sources in 12 dimensions: the covariance has rank 4. */
  setup_run(&f, APPB, 3000, 12, 4, 8, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  assert_int_equal(f.rep.components, 4);
  assert_int_equal(f.m.n_components, 4);
  assert_int_equal(f.rep.limit, IDRA_ICA_LIMIT_RANK);
  assert_true(f.rep.eig_ratio_min > f.p.eig_threshold);
  assert_true(amari_of(&f) < PER_BUILD(0.05, 0.02));
  teardown_run(&f);
}

static void max_components_and_sample_count_limit_the_model(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, LAPLACE, 2000, 16, 16, 6, IDRA_ICA_SYMMETRIC);
  assert_true(f.rc == IDRA_OK || f.rc == IDRA_ENOCONV);
  assert_int_equal(f.rep.components, 6);
  assert_int_equal(f.rep.limit, IDRA_ICA_LIMIT_MAX_COMPONENTS);
  teardown_run(&f);
  /* 5 samples in 10 dimensions: centred data has rank 4. */
  setup_run(&f, LAPLACE, 5, 10, 10, 32, IDRA_ICA_SYMMETRIC);
  assert_true(f.rc == IDRA_OK || f.rc == IDRA_ENOCONV);
  assert_int_equal(f.rep.components, 4);
  assert_int_equal(f.rep.limit, IDRA_ICA_LIMIT_SAMPLES);
  teardown_run(&f);
}

/* ---- the projections ------------------------------------------------- */

static void projections_of_training_data_are_white(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, LAPLACE, 2000, 64, 32, 32, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  const size_t n = f.n, k = f.m.n_components;
  double *w = malloc(n * k * sizeof *w), *mean = calloc(k, sizeof *mean);
  idra_s out[33];
  out[32] = IDRA_C(123.25); /* guard past the last component */
  for (size_t t = 0; t < n; t++) {
    assert_int_equal(idra_ica_project(&f.m, f.x + t * f.dim, out), IDRA_OK);
    for (size_t r = 0; r < k; r++) {
      w[t * k + r] = D(out[r]);
      mean[r] += w[t * k + r] / (double)n;
    }
  }
  assert_int_equal(out[32], IDRA_C(123.25));
  double worst_var = 0, worst_corr = 0, worst_mean = 0;
  for (size_t a = 0; a < k; a++) {
    worst_mean = fmax(worst_mean, fabs(mean[a]));
    for (size_t b = a; b < k; b++) {
      double c = 0;
      for (size_t t = 0; t < n; t++) c += (w[t * k + a] - mean[a]) * (w[t * k + b] - mean[b]);
      c /= (double)n;
      if (a == b) worst_var = fmax(worst_var, fabs(c - 1.0));
      else worst_corr = fmax(worst_corr, fabs(c));
    }
  }
  printf("    |mean| <= %.2g, |var - 1| <= %.2g, |cov| <= %.2g\n", worst_mean, worst_var, worst_corr);
  assert_true(worst_mean < PER_BUILD(1e-4, 1e-5));
  assert_true(worst_var < PER_BUILD(1e-4, 1e-5));
  assert_true(worst_corr < PER_BUILD(1e-4, 1e-5));
  free(w);
  free(mean);
  teardown_run(&f);
}

static void projection_matches_the_model_rows(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, APPB, 2000, 4, 4, 32, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  /* w = IC . (x - mean) in double from the stored rows, against project. */
  idra_s out[4];
  for (size_t t = 0; t < 50; t++) {
    const idra_s *x = f.x + t * f.dim;
    assert_int_equal(idra_ica_project(&f.m, x, out), IDRA_OK);
    for (uint32_t r = 0; r < 4; r++) {
      double want = 0;
      for (uint32_t j = 0; j < 4; j++) want += ica_eval_ic(&f.m, r, j) * (D(x[j]) - D(f.m.mean[j]));
      assert_close(D(out[r]), want, PER_BUILD(FIXED_LSB, 1e-5));
    }
  }
  teardown_run(&f);
}

/* ---- errors ------------------------------------------------------------ */

static void train_fails_cleanly_on_bad_input(void **state) {
  (void)state;
  fixture f;
  setup_run(&f, APPB, 200, 4, 4, 4, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  /* Snapshot of the trained model: every failure below must leave it alone. */
  const size_t icb = (size_t)4 * 4 * sizeof(idra_s);
  idra_s ic_before[16], mean_before[4];
  memcpy(ic_before, f.m.ic, icb);
  memcpy(mean_before, f.m.mean, sizeof mean_before);
  size_t used = f.wa.used;
  idra_ica_report rep;

  assert_int_equal(idra_ica_train(NULL, &f.p, f.x, 200, &f.wa, &rep), IDRA_EINVAL);
  assert_int_equal(idra_ica_train(&f.m, NULL, f.x, 200, &f.wa, &rep), IDRA_EINVAL);
  assert_int_equal(idra_ica_train(&f.m, &f.p, NULL, 200, &f.wa, &rep), IDRA_EINVAL);
  assert_int_equal(idra_ica_train(&f.m, &f.p, f.x, 200, NULL, &rep), IDRA_EINVAL);
  assert_int_equal(idra_ica_train(&f.m, &f.p, f.x, 1, &f.wa, &rep), IDRA_EINVAL);
  assert_int_equal(idra_ica_train(&f.m, &f.p, f.x, 0, &f.wa, &rep), IDRA_EINVAL);
  /* More samples than the workspace was sized for. */
  assert_int_equal(idra_ica_train(&f.m, &f.p, f.x, 201, &f.wa, &rep), IDRA_ENOMEM);
  /* Zero variance: every sample the same. */
  idra_s *flat = malloc(200 * 4 * sizeof *flat);
  for (size_t i = 0; i < 200 * 4; i++) flat[i] = IDRA_C(0.25);
  assert_int_equal(idra_ica_train(&f.m, &f.p, flat, 200, &f.wa, &rep), IDRA_ERANGE);
#if !IDRA_SCALAR_FIXED
  /* NaN and infinities exist only in the float build. */
  memcpy(flat, f.x, 200 * 4 * sizeof *flat);
  flat[123] = NAN;
  assert_int_equal(idra_ica_train(&f.m, &f.p, flat, 200, &f.wa, &rep), IDRA_EINVAL);
  flat[123] = INFINITY;
  assert_int_equal(idra_ica_train(&f.m, &f.p, flat, 200, &f.wa, &rep), IDRA_EINVAL);
  flat[123] = -INFINITY;
  assert_int_equal(idra_ica_train(&f.m, &f.p, flat, 200, &f.wa, &rep), IDRA_EINVAL);
#endif
  free(flat);
  /* A workspace too small (the sizes include worst-case alignment padding,
   * so only a clear shortfall is sure to fail). */
  {
    size_t need = 0;
    assert_int_equal(idra_ica_workspace_bytes(&f.p, &need), IDRA_OK);
    idra_arena small;
    assert_int_equal(idra_arena_init(&small, f.wbuf, need / 2), IDRA_OK);
    assert_int_equal(idra_ica_train(&f.m, &f.p, f.x, 200, &small, &rep), IDRA_ENOMEM);
    assert_int_equal(small.used, 0);
  }
  /* A model built for another shape. */
  {
    idra_ica_params other = f.p;
    other.dim = 5;
    assert_int_equal(idra_ica_train(&f.m, &other, f.x, 200, &f.wa, &rep), IDRA_EMISMATCH);
    other = f.p;
    other.max_components = 5;
    assert_int_equal(idra_ica_train(&f.m, &other, f.x, 200, &f.wa, &rep), IDRA_EMISMATCH);
  }
  assert_int_equal(f.m.n_components, 4);
  assert_memory_equal(ic_before, f.m.ic, icb);
  assert_memory_equal(mean_before, f.m.mean, sizeof mean_before);
  assert_int_equal(f.wa.used, used);
  teardown_run(&f);
}

static void params_are_checked(void **state) {
  (void)state;
  idra_ica_params p, q;
  idra_ica_params_default(&p, 16, 100);
  assert_int_equal(idra_ica_params_check(&p), IDRA_OK);
  assert_int_equal(p.max_components, 32);
  assert_int_equal(p.max_iter, 200);
  assert_int_equal(p.tol, IDRA_ICA_FRAC(1e-5));
  assert_int_equal(p.eig_threshold, IDRA_ICA_FRAC(1e-4));
  assert_int_equal(idra_ica_params_check(NULL), IDRA_EINVAL);
  size_t bytes;
  q = p, q.dim = 0;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.max_samples = 1;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.max_components = 0;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.max_iter = 0;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.tol = 0;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.subspace_max_iter = 0;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.subspace_tol = 0;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.oversample = 65;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.method = (idra_ica_method)7;
  assert_int_equal(idra_ica_params_check(&q), IDRA_EINVAL);
  q = p, q.dim = IDRA_ICA_MAX_DIM + 1;
  assert_int_equal(idra_ica_params_check(&q), IDRA_ERANGE);
  assert_int_equal(idra_ica_model_bytes(&q, &bytes), IDRA_ERANGE);
  assert_int_equal(idra_ica_workspace_bytes(&q, &bytes), IDRA_ERANGE);
  q = p, q.max_components = IDRA_ICA_MAX_COMPONENTS + 1;
  assert_int_equal(idra_ica_params_check(&q), IDRA_ERANGE);
  q = p, q.max_samples = IDRA_ICA_MAX_SAMPLES + 1;
  assert_int_equal(idra_ica_params_check(&q), IDRA_ERANGE);
  assert_int_equal(idra_ica_model_bytes(&p, NULL), IDRA_EINVAL);
  assert_int_equal(idra_ica_workspace_bytes(&p, NULL), IDRA_EINVAL);
}

static void model_init_and_project_check_their_arguments(void **state) {
  (void)state;
  idra_ica_params p;
  idra_ica_params_default(&p, 8, 100);
  size_t need = 0;
  assert_int_equal(idra_ica_model_bytes(&p, &need), IDRA_OK);
  uint8_t *buf = malloc(need);
  idra_arena a;
  idra_ica_model m;
  assert_int_equal(idra_arena_init(&a, buf, need / 2), IDRA_OK);
  assert_int_equal(idra_ica_model_init(&m, &p, &a), IDRA_ENOMEM);
  assert_int_equal(a.used, 0);
  assert_int_equal(idra_arena_init(&a, buf, need), IDRA_OK);
  assert_int_equal(idra_ica_model_init(NULL, &p, &a), IDRA_EINVAL);
  assert_int_equal(idra_ica_model_init(&m, &p, NULL), IDRA_EINVAL);
  assert_int_equal(idra_ica_model_init(&m, &p, &a), IDRA_OK);
  assert_int_equal(m.n_components, 0);
  idra_s x[8] = {0}, w[32];
  assert_int_equal(idra_ica_project(&m, x, w), IDRA_ESTATE);
  assert_int_equal(idra_ica_project(NULL, x, w), IDRA_EINVAL);
  assert_int_equal(idra_ica_project(&m, NULL, w), IDRA_EINVAL);
  assert_int_equal(idra_ica_project(&m, x, NULL), IDRA_EINVAL);
  free(buf);
}

static void no_convergence_still_installs_a_usable_model(void **state) {
  (void)state;
  fixture f;
  memset(&f, 0, sizeof f);
  setup_run(&f, LAPLACE, 1000, 16, 16, 16, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  double good = amari_of(&f);
  /* Train again with a single update allowed. */
  f.p.max_iter = 1;
  f.rc = idra_ica_train(&f.m, &f.p, f.x, 1000, &f.wa, &f.rep);
  assert_int_equal(f.rc, IDRA_ENOCONV);
  assert_false(f.rep.converged);
  assert_int_equal(f.rep.iterations, 1);
  assert_true(f.rep.final_change > f.p.tol);
  assert_int_equal(f.m.n_components, 16);
  idra_s w[16];
  assert_int_equal(idra_ica_project(&f.m, f.x, w), IDRA_OK);
  double poor = amari_of(&f);
  assert_true(poor > good);
  teardown_run(&f);
}

static void same_seed_same_model_other_seed_other_start(void **state) {
  (void)state;
  fixture f, g;
  setup_run(&f, APPB, 1000, 4, 4, 4, IDRA_ICA_SYMMETRIC);
  setup_run(&g, APPB, 1000, 4, 4, 4, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  assert_int_equal(g.rc, IDRA_OK);
  assert_memory_equal(f.m.ic, g.m.ic, 16 * sizeof(idra_s));
  g.p.seed = 99;
  assert_int_equal(idra_ica_train(&g.m, &g.p, g.x, 1000, &g.wa, &g.rep), IDRA_OK);
  assert_true(memcmp(f.m.ic, g.m.ic, 16 * sizeof(idra_s)) != 0);
  /* Still a separation, just possibly another permutation and sign. */
  assert_true(ica_eval_model_amari(&g.m, g.a, 4) < PER_BUILD(0.05, 0.02));
  teardown_run(&f);
  teardown_run(&g);
}

/* ---- fixed against float ---------------------------------------------- */

/* P = IC . A for two problems, as the float build computed them. */
static const double ref_appb[16] = {
#include "ica_reference_appb.inc"
};
static const double ref_lap64[8 * 32] = {
#include "ica_reference_lap64.inc"
};

static double max_diff(const double *p, const double *ref, size_t count) {
  double worst = 0;
  for (size_t i = 0; i < count; i++) worst = fmax(worst, fabs(p[i] - ref[i]));
  return worst;
}

static void results_agree_with_the_float_build(void **state) {
  (void)state;
  fixture f;
  double p[32 * 32];
  setup_run(&f, APPB, 5000, 4, 4, 32, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  ica_eval_global(p, &f.m, f.a, 4);
  double d1 = max_diff(p, ref_appb, 16);
  teardown_run(&f);
  setup_run(&f, LAPLACE, 2000, 64, 32, 32, IDRA_ICA_SYMMETRIC);
  assert_int_equal(f.rc, IDRA_OK);
  ica_eval_global(p, &f.m, f.a, 32);
  double d2 = max_diff(p, ref_lap64, 8 * 32);
  teardown_run(&f);
  printf("    max |P - P_float| = %.2g (Appendix B), %.2g (32 into 64)\n", d1, d2);
  /* Entries of P are O(1); the float reference itself varies with compiler
   * flags (FMA contraction) by far less than 1e-4. */
  /* Measured: fixed 9e-7 and 6e-5. */
  assert_true(d1 < PER_BUILD(5e-4, 1e-4));
  assert_true(d2 < PER_BUILD(5e-4, 1e-4));
}

/* Prints the two reference tables from this build (used with the float build). */
static int print_reference(void) {
  fixture f;
  double p[32 * 32];
  FILE *o = fopen("ica_reference_appb.inc", "w");
  if (!o) return 1;
  setup_run(&f, APPB, 5000, 4, 4, 32, IDRA_ICA_SYMMETRIC);
  ica_eval_global(p, &f.m, f.a, 4);
  for (int i = 0; i < 16; i++) fprintf(o, "%.9g,%s", p[i], i % 4 == 3 ? "\n" : " ");
  fclose(o);
  teardown_run(&f);
  o = fopen("ica_reference_lap64.inc", "w");
  if (!o) return 1;
  setup_run(&f, LAPLACE, 2000, 64, 32, 32, IDRA_ICA_SYMMETRIC);
  ica_eval_global(p, &f.m, f.a, 32);
  for (int i = 0; i < 8 * 32; i++) fprintf(o, "%.9g,%s", p[i], i % 8 == 7 ? "\n" : " ");
  fclose(o);
  teardown_run(&f);
  printf("wrote ica_reference_appb.inc and ica_reference_lap64.inc (%s build)\n", IDRA_SCALAR_NAME);
  return 0;
}

int main(int argc, char **argv) {
  if (argc > 1 && strcmp(argv[1], "--print-reference") == 0) return print_reference();
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(appendix_b_mixture_separates_symmetric),
    cmocka_unit_test(appendix_b_mixture_separates_deflation),
    cmocka_unit_test(laplace_32_into_64_separates_both_methods),
    cmocka_unit_test(laplace_32_into_1024_separates),
    cmocka_unit_test(rank_deficient_input_keeps_only_supported_components),
    cmocka_unit_test(max_components_and_sample_count_limit_the_model),
    cmocka_unit_test(projections_of_training_data_are_white),
    cmocka_unit_test(projection_matches_the_model_rows),
    cmocka_unit_test(train_fails_cleanly_on_bad_input),
    cmocka_unit_test(params_are_checked),
    cmocka_unit_test(model_init_and_project_check_their_arguments),
    cmocka_unit_test(no_convergence_still_installs_a_usable_model),
    cmocka_unit_test(same_seed_same_model_other_seed_other_start),
    cmocka_unit_test(results_agree_with_the_float_build),
  };
  return cmocka_run_group_tests_name("ica_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

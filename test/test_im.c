/* The Intentional Module: untrained rule, collection and training, the
 * canonical step (projection, activations, ontogenetic, relevant = max,
 * gated categorisation, Hebbian learning), its options and errors. */
#include "im_fixture.h"

#include <stdlib.h>

#include "idra/vec.h"

enum { DIM = 24, COMPS = 6, CATS = 8, SAMPLES = 300 };

static _Alignas(16) uint8_t arena_buf[1 << 20];
static _Alignas(16) uint8_t ws_buf[4 << 20];

static void trained_module(idra_im *im, idra_im_params p, fx_source *src) {
  idra_arena a, ws;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  assert_int_equal(idra_arena_init(&ws, ws_buf, sizeof ws_buf), IDRA_OK);
  assert_int_equal(idra_im_init(im, &p, IDRA_IM_STORAGE_TRAINING, &a), IDRA_OK);
  idra_s x[DIM];
  for (uint32_t i = 0; i < p.train_samples; i++) {
    fx_sample(src, -1, x);
    assert_int_equal(idra_im_collect(im, x), IDRA_OK);
  }
  assert_int_equal(im->phase, IDRA_IM_READY);
  int rc = idra_im_train(im, &ws, NULL);
  assert_true(rc == IDRA_OK || rc == IDRA_ENOCONV);
  assert_int_equal(im->phase, IDRA_IM_TRAINED);
  assert_int_equal(ws.used, 0); /* scratch given back */
}

static void params_are_checked(void **state) {
  (void)state;
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  assert_int_equal(idra_im_params_check(&p), IDRA_OK);
  assert_int_equal(idra_im_params_check(NULL), IDRA_EINVAL);
  idra_im_params q = p;
  q.input_dim = 0;
  assert_int_equal(idra_im_params_check(&q), IDRA_EINVAL);
  q = p, q.train_samples = 1;
  assert_int_equal(idra_im_params_check(&q), IDRA_EINVAL);
  q = p, q.creation_gate = S(1.5);
  assert_int_equal(idra_im_params_check(&q), IDRA_EINVAL);
  q = p, q.normalise = (idra_im_norm)7;
  assert_int_equal(idra_im_params_check(&q), IDRA_EINVAL);
  q = p, q.hebbian = (idra_signal_source)7;
  assert_int_equal(idra_im_params_check(&q), IDRA_EINVAL);
  q = p, q.when_full = (idra_im_full)2;
  assert_int_equal(idra_im_params_check(&q), IDRA_EINVAL);
  q = p, q.kmeans.threshold = 0;
  assert_int_equal(idra_im_params_check(&q), IDRA_EINVAL);
  q = p, q.ica.max_components = IDRA_KMEANS_MAX_DIM + 1;
  assert_int_equal(idra_im_params_check(&q), IDRA_ERANGE);
  q = p, q.input_dim = IDRA_ICA_MAX_DIM + 1;
  assert_int_equal(idra_im_params_check(&q), IDRA_ERANGE);
  /* the thesis defaults */
  idra_im_params d = idra_im_default_params(1024);
  assert_int_equal(d.train_samples, 2000);
  assert_int_equal(d.ica.max_components, 32);
  assert_int_equal(d.ica.max_iter, 200);
  assert_int_equal(d.kmeans.max_clusters, 128);
  assert_int_equal(idra_im_output_len(&d), 128);
  assert_close(D(d.creation_gate), 0.6, 1e-4);
  assert_close(D(d.kmeans.threshold), 0.3, 1e-4);
  assert_close(D(d.ontogenetic.learning_rate), 0.1, 1e-4);
  assert_close(D(d.ontogenetic.fix_threshold), 0.8, 1e-4);
  assert_int_equal(d.when_full, IDRA_IM_FULL_JOIN);
}

static void storage_is_sized_and_refused_when_short(void **state) {
  (void)state;
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  size_t run = 0, train = 0, ws = 0;
  assert_int_equal(idra_im_bytes(&p, IDRA_IM_STORAGE_RUN, &run), IDRA_OK);
  assert_int_equal(idra_im_bytes(&p, IDRA_IM_STORAGE_TRAINING, &train), IDRA_OK);
  assert_int_equal(idra_im_bytes(&p, (idra_im_storage)5, &run), IDRA_EINVAL);
  assert_int_equal(idra_im_train_workspace_bytes(&p, &ws), IDRA_OK);
  assert_true(train >= run + (size_t)SAMPLES * DIM * sizeof(idra_s) && ws > 0);
  idra_im im;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, run / 2), IDRA_OK);
  assert_int_equal(idra_im_init(&im, &p, IDRA_IM_STORAGE_RUN, &a), IDRA_ENOMEM);
  assert_int_equal(a.used, 0);
  assert_int_equal(idra_arena_init(&a, arena_buf, run), IDRA_OK);
  assert_int_equal(idra_im_init(&im, &p, IDRA_IM_STORAGE_RUN, &a), IDRA_OK);
  assert_int_equal(idra_arena_init(&a, arena_buf, train), IDRA_OK);
  assert_int_equal(idra_im_init(&im, &p, IDRA_IM_STORAGE_TRAINING, &a), IDRA_OK);
  assert_int_equal(idra_im_init(NULL, &p, IDRA_IM_STORAGE_RUN, &a), IDRA_EINVAL);
}

static void untrained_module_outputs_zeros_and_phylogenetic(void **state) {
  (void)state;
  idra_im_params p = fx_params(DIM, COMPS, CATS, 3);
  idra_arena a, ws;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  assert_int_equal(idra_arena_init(&ws, ws_buf, sizeof ws_buf), IDRA_OK);
  idra_im im;
  assert_int_equal(idra_im_init(&im, &p, IDRA_IM_STORAGE_TRAINING, &a), IDRA_OK);
  fx_source src;
  fx_source_init(&src, DIM, 1);
  idra_s x[DIM];
  fx_sample(&src, 0, x);
  assert_int_equal(idra_im_train(&im, &ws, NULL), IDRA_ESTATE); /* nothing collected */
  assert_int_equal(idra_im_activate(&im), IDRA_ESTATE);          /* no model */
  assert_int_equal(idra_im_step(&im, x, S(0.7)), IDRA_OK);
  assert_close(D(im.relevant), 0.7, PER_BUILD(2e-5, 1e-6));
  assert_true(im.ontogenetic_signal == 0 && idra_im_categories(&im) == 0);
  for (uint32_t i = 0; i < CATS; i++) assert_true(im.activations[i] == 0);
  assert_int_equal(idra_im_step(&im, x, S(3.0)), IDRA_OK); /* clamped */
  assert_true(im.relevant == IDRA_ONE);
  assert_int_equal(idra_im_step(&im, NULL, 0), IDRA_EINVAL);
  /* collection: three samples, then READY, then refused */
  for (int i = 0; i < 3; i++) assert_int_equal(idra_im_collect(&im, x), IDRA_OK);
  assert_int_equal(im.phase, IDRA_IM_READY);
  assert_int_equal(idra_im_collect(&im, x), IDRA_ESTATE);
  assert_int_equal(idra_im_collect(&im, NULL), IDRA_EINVAL);
  /* identical samples have no variance: the ICA refuses, the module stays READY */
  assert_int_equal(idra_im_train(&im, &ws, NULL), IDRA_ERANGE);
  assert_int_equal(im.phase, IDRA_IM_READY);
  /* run storage never collects */
  idra_im run;
  assert_int_equal(idra_im_init(&run, &p, IDRA_IM_STORAGE_RUN, &a), IDRA_OK);
  assert_int_equal(idra_im_collect(&run, x), IDRA_ESTATE);
  /* a short workspace is refused and leaves the module READY */
  fx_source_init(&src, DIM, 2);
  idra_im_params q = fx_params(DIM, COMPS, CATS, 50);
  assert_int_equal(idra_im_init(&im, &q, IDRA_IM_STORAGE_TRAINING, &a), IDRA_OK);
  for (int i = 0; i < 50; i++) fx_sample(&src, -1, x), assert_int_equal(idra_im_collect(&im, x), IDRA_OK);
  idra_arena tiny;
  assert_int_equal(idra_arena_init(&tiny, ws_buf, 64), IDRA_OK);
  assert_int_equal(idra_im_train(&im, &tiny, NULL), IDRA_ENOMEM);
  assert_int_equal(im.phase, IDRA_IM_READY);
}

/* Reference of one step from the module's state before it (library
 * projection and activations, the rest in double precision). */
typedef struct step_ref {
  double o, r;
  int gate;
} step_ref;

static step_ref reference(const idra_im *im, const idra_s *x, double phylo) {
  idra_s w[COMPS], y[CATS];
  uint32_t k = im->ica.n_components;
  assert_int_equal(idra_ica_project(&im->ica, x, w), IDRA_OK);
  (void)idra_vec_normalize(w, w, k);
  idra_kmeans_activations(&im->kmeans, w, y);
  step_ref ref = {0, 0, 0};
  for (uint32_t i = 0; i < im->ontogenetic.count; i++) ref.o = fmax(ref.o, D(y[i]) * D(im->ontogenetic.weights[i]));
  ref.r = fmax(phylo, ref.o);
  ref.gate = ref.r > D(im->params.creation_gate);
  return ref;
}

static void step_follows_the_canonical_order(void **state) {
  (void)state;
  fx_source src;
  fx_source_init(&src, DIM, 7);
  idra_im im;
  trained_module(&im, fx_params(DIM, COMPS, CATS, SAMPLES), &src);
  assert_true(im.ica.n_components >= 2 && im.ica.n_components <= COMPS);
  assert_int_equal(im.kmeans.params.dim, im.ica.n_components);
  idra_s x[DIM];
  /* Below the gate nothing is categorised, whatever the input. */
  for (int t = 0; t < 50; t++) {
    fx_sample(&src, -1, x);
    assert_int_equal(idra_im_step(&im, x, S(0.5)), IDRA_OK);
    assert_int_equal(idra_im_categories(&im), 0);
    assert_false(im.categorised);
    assert_close(D(im.relevant), 0.5, PER_BUILD(2e-5, 1e-6));
  }
  /* Above the gate: prototypes found categories; the projection is L2-normalised. */
  int founded = 0;
  double tol = PER_BUILD(4e-4, 1e-6);
  for (int t = 0; t < 400; t++) {
    int p = fx_sample(&src, -1, x);
    double phylo = (t % 3 == 0) ? 0.9 : 0.0; /* relevant at times only */
    step_ref ref = reference(&im, x, phylo);
    uint32_t before = idra_im_categories(&im);
    assert_int_equal(idra_im_step(&im, x, S(phylo)), IDRA_OK);
    assert_close(D(im.ontogenetic_signal), ref.o, tol);
    assert_close(D(im.relevant), ref.r, tol);
    assert_true(im.relevant == idra_max(im.phylogenetic, im.ontogenetic_signal));
    if (fabs(ref.r - D(im.params.creation_gate)) > 1e-3) assert_int_equal(im.categorised, ref.gate);
    if (im.categorised && im.outcome == IDRA_KMEANS_FOUNDED) {
      founded++;
      assert_int_equal(idra_im_categories(&im), before + 1);
      assert_int_equal(im.ontogenetic.count, im.kmeans.count); /* a weight per category */
      /* y recomputed after the founding: the new category is at the input */
      assert_close(D(im.activations[before]), 1.0, PER_BUILD(1e-3, 1e-6));
    }
    assert_close(D(idra_vec_norm(im.projection, im.ica.n_components)), 1.0, PER_BUILD(1e-3, 1e-5));
    (void)p;
  }
  assert_true(founded >= 2 && idra_im_categories(&im) <= CATS);
  for (uint32_t i = idra_im_categories(&im); i < CATS; i++) assert_true(im.activations[i] == 0);
  /* Learned goals: after phylo-driven learning, a prototype seen under the
   * instinct has a high ontogenetic signal with phylogenetic 0. */
  double best = 0;
  for (int p = 0; p < FX_PROTOS; p++) {
    fx_sample(&src, p, x);
    assert_int_equal(idra_im_step(&im, x, 0), IDRA_OK);
    best = fmax(best, D(im.ontogenetic_signal));
  }
  assert_true(best > 0.5);
  assert_int_equal(im.steps, 50 + 400 + FX_PROTOS);
}

static void hebbian_signal_option(void **state) {
  (void)state;
  /* With h = phylogenetic, steps at phylogenetic 0 only decay the
   * (unfixed) weights; with h = relevant they hold them where o stands. */
  double after[2];
  for (int opt = 0; opt < 2; opt++) {
    fx_source src;
    fx_source_init(&src, DIM, 9);
    idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
    p.hebbian = opt ? IDRA_SIGNAL_PHYLOGENETIC : IDRA_SIGNAL_RELEVANT;
    p.ontogenetic.fix_threshold = S(2.0); /* never fix */
    idra_im im;
    trained_module(&im, p, &src);
    idra_s x[DIM];
    fx_sample(&src, 0, x);
    for (int t = 0; t < 5; t++) assert_int_equal(idra_im_step(&im, x, S(0.9)), IDRA_OK);
    for (int t = 0; t < 20; t++) assert_int_equal(idra_im_step(&im, x, 0), IDRA_OK);
    after[opt] = D(im.ontogenetic.weights[0]);
  }
  assert_true(after[1] < 0.5 * after[0]);
  assert_true(after[0] > 0.3);
}

static void unnormalised_option(void **state) {
  (void)state;
  fx_source src;
  fx_source_init(&src, DIM, 11);
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  p.normalise = IDRA_IM_NORM_NONE;
  idra_im im;
  trained_module(&im, p, &src);
  idra_s x[DIM], w[COMPS];
  fx_sample(&src, 1, x);
  assert_int_equal(idra_im_step(&im, x, 0), IDRA_OK);
  assert_int_equal(idra_ica_project(&im.ica, x, w), IDRA_OK);
  for (uint32_t i = 0; i < im.ica.n_components; i++) assert_true(w[i] == im.projection[i]);
}

static void full_module_option(void **state) {
  (void)state;
  /* Two categories of a module that keeps meeting its prototypes above the
   * gate: with full = join a point keeps joining them (their counts grow),
   * with full = stop (Appendix A.2.1) nothing is categorised once both
   * exist, and the centroids stay where they are. */
  for (int opt = 0; opt < 2; opt++) {
    fx_source src;
    fx_source_init(&src, DIM, 13);
    idra_im_params p = fx_params(DIM, COMPS, 2, SAMPLES);
    p.when_full = opt ? IDRA_IM_FULL_STOP : IDRA_IM_FULL_JOIN;
    idra_im im;
    trained_module(&im, p, &src);
    idra_s x[DIM];
    int t = 0;
    for (; t < 400 && idra_im_categories(&im) < 2; t++) {
      fx_sample(&src, t % FX_PROTOS, x);
      assert_int_equal(idra_im_step(&im, x, S(0.9)), IDRA_OK);
    }
    assert_int_equal(idra_im_categories(&im), 2);
    assert_true(im.categorised); /* the step that founded the second one */
    static idra_s centroids[2 * COMPS];
    const size_t n = (size_t)2 * im.kmeans.params.dim;
    memcpy(centroids, im.kmeans.centroids, n * sizeof(idra_s));
    const uint32_t points = im.kmeans.counts[0] + im.kmeans.counts[1];
    int categorised = 0;
    for (int k = 0; k < 40; k++) { /* x, the point the second category was founded at */
      assert_int_equal(idra_im_step(&im, x, S(0.9)), IDRA_OK);
      categorised += im.categorised;
    }
    assert_int_equal(idra_im_categories(&im), 2);
    if (opt) {
      assert_int_equal(categorised, 0);
      assert_int_equal(im.kmeans.counts[0] + im.kmeans.counts[1], points);
      assert_memory_equal(centroids, im.kmeans.centroids, n * sizeof(idra_s));
    } else {
      assert_int_equal(categorised, 40);
      assert_int_equal(im.outcome, IDRA_KMEANS_JOINED);
      assert_int_equal(im.kmeans.counts[0] + im.kmeans.counts[1], points + 40);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(params_are_checked),
    cmocka_unit_test(storage_is_sized_and_refused_when_short),
    cmocka_unit_test(untrained_module_outputs_zeros_and_phylogenetic),
    cmocka_unit_test(step_follows_the_canonical_order),
    cmocka_unit_test(hebbian_signal_option),
    cmocka_unit_test(unnormalised_option),
    cmocka_unit_test(full_module_option),
  };
  return cmocka_run_group_tests_name("im_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

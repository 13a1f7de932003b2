/* The module network: validation of every kind of bad description (with
 * the offending module and link), evaluation order, feedback reading the
 * previous step, signal links, layer-by-layer training and progress, step
 * errors, output and telemetry, sizing, in-place storage. */
#include "im_fixture.h"
#include "idra/persist.h"

enum { DIM = 16, COMPS = 4, CATS = 6, SAMPLES = 120 };

static _Alignas(16) uint8_t arena_buf[4 << 20];
static _Alignas(16) uint8_t ws_buf[4 << 20];

/* Two layer-1 modules on two filters, one layer-2 module fed by both. */
static void three_modules(idra_net_module_desc m[3], idra_net_desc *d) {
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  m[0] = fx_filter_module("IM.1", 1, IDRA_FILTER_LOGPOLAR_GRAY, p);
  m[1] = fx_filter_module("IM.2", 1, IDRA_FILTER_JOINT_VECTOR, p);
  memset(&m[2], 0, sizeof m[2]);
  m[2].name = "IM.3";
  m[2].layer = 2;
  m[2].n_inputs = 2;
  m[2].inputs[0] = (idra_net_input){IDRA_NET_FROM_MODULE, 0, CATS, 0};
  m[2].inputs[1] = (idra_net_input){IDRA_NET_FROM_MODULE, 1, CATS, 0};
  m[2].params = fx_params(2 * CATS, COMPS, CATS, SAMPLES);
  memset(d, 0, sizeof *d);
  d->n_modules = 3;
  d->modules = m;
  d->filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = DIM;
  d->filter_len[IDRA_FILTER_JOINT_VECTOR] = DIM;
  d->output = IDRA_NET_NONE;
}

static void expect_error(const idra_net_desc *d, int rc, idra_net_error_kind kind, uint32_t module, uint32_t link,
                         int signal) {
  idra_net_error err;
  assert_int_equal(idra_net_validate(d, &err), rc);
  assert_int_equal(err.kind, kind);
  assert_int_equal(err.module, module);
  assert_int_equal(err.link, link);
  assert_int_equal(err.signal, signal);
  /* init reports the same and builds nothing */
  idra_net net;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_net_error e2;
  assert_int_equal(idra_net_init(&net, d, IDRA_IM_STORAGE_RUN, &a, &e2), rc);
  assert_int_equal(e2.kind, kind);
  assert_int_equal(a.used, 0);
}

static void every_bad_description_is_named(void **state) {
  (void)state;
  idra_net_module_desc m[3], g[3];
  idra_net_desc d, bad;
  three_modules(m, &d);
  idra_net_error err;
  assert_int_equal(idra_net_validate(&d, &err), IDRA_OK);
  assert_int_equal(err.kind, IDRA_NET_ERR_NONE);
  const uint32_t N = IDRA_NET_NONE;
#define RESET() (memcpy(g, m, sizeof g), bad = d, bad.modules = g)
  RESET(), bad.n_modules = 0;
  expect_error(&bad, IDRA_ERANGE, IDRA_NET_ERR_MODULE_COUNT, N, N, 0);
  RESET(), bad.n_modules = IDRA_NET_MAX_MODULES + 1;
  expect_error(&bad, IDRA_ERANGE, IDRA_NET_ERR_MODULE_COUNT, N, N, 0);
  assert_int_equal(idra_net_validate(NULL, &err), IDRA_ERANGE);
  RESET(), g[1].layer = 0;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_LAYER, 1, N, 0);
  RESET(), g[2].name = "IM.1";
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_DUPLICATE_NAME, 2, N, 0);
  RESET(), g[1].name = "";
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_DUPLICATE_NAME, 1, N, 0);
  RESET(), g[0].n_inputs = 0;
  expect_error(&bad, IDRA_ERANGE, IDRA_NET_ERR_INPUT_COUNT, 0, N, 0);
  RESET(), g[0].n_signals = IDRA_NET_MAX_SIGNALS + 1;
  expect_error(&bad, IDRA_ERANGE, IDRA_NET_ERR_INPUT_COUNT, 0, N, 0);
  RESET(), g[0].inputs[0].index = IDRA_FILTER_KIND_COUNT;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_UNKNOWN_FILTER, 0, 0, 0);
  RESET(), g[0].inputs[0].index = IDRA_FILTER_CARTESIAN_RGB; /* bytes, not a vector */
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_UNKNOWN_FILTER, 0, 0, 0);
  RESET(), g[0].inputs[0].index = IDRA_FILTER_LOGPOLAR_SPECTRUM; /* not provided */
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_UNKNOWN_FILTER, 0, 0, 0);
  RESET(), g[0].inputs[0].from = (idra_net_source)9;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_UNKNOWN_FILTER, 0, 0, 0);
  RESET(), g[2].inputs[1].index = 3;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_UNKNOWN_MODULE, 2, 1, 0);
  RESET(), g[2].n_signals = 2, g[2].signals[1].module = 7;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_UNKNOWN_MODULE, 2, 1, 1);
  RESET(), g[2].inputs[1].len = CATS + 1;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_DIMENSION, 2, 1, 0);
  RESET(), g[0].inputs[0].len = DIM - 1;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_DIMENSION, 0, 0, 0);
  RESET(), g[2].params.input_dim = 2 * CATS + 1;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_DIMENSION, 2, N, 0);
  RESET(), g[0].inputs[0].feedback = 1;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_FEEDBACK_FILTER, 0, 0, 0);
  /* a forward link from layer 2 back to layer 1 */
  RESET(), g[0].n_signals = 1, g[0].signals[0] = (idra_net_signal){2, 0};
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_BACKWARD, 0, 0, 1);
  /* ... is fine as feedback */
  RESET(), g[0].n_signals = 1, g[0].signals[0] = (idra_net_signal){2, 1};
  assert_int_equal(idra_net_validate(&bad, &err), IDRA_OK);
  /* a forward cycle within a layer: IM.1 <-> IM.2 through signal links */
  RESET(), g[0].n_signals = 1, g[0].signals[0] = (idra_net_signal){1, 0};
  g[1].n_signals = 1, g[1].signals[0] = (idra_net_signal){0, 0};
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_CYCLE, 0, 0, 1);
  g[1].signals[0].feedback = 1; /* marked feedback: fine */
  assert_int_equal(idra_net_validate(&bad, &err), IDRA_OK);
  /* a module reading itself forward */
  RESET(), g[2].inputs[1] = (idra_net_input){IDRA_NET_FROM_MODULE, 2, CATS, 0};
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_CYCLE, 2, 1, 0);
  RESET(), g[0].params.kmeans.max_clusters = 0;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_PARAMS, 0, N, 0);
  RESET(), g[1].layer = 2; /* two modules in the top layer, no output named */
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_OUTPUT, N, N, 0);
  bad.output = 1;
  assert_int_equal(idra_net_validate(&bad, &err), IDRA_OK);
  bad.output = 3;
  expect_error(&bad, IDRA_EINVAL, IDRA_NET_ERR_OUTPUT, N, N, 0);
#undef RESET
  assert_int_equal(idra_net_find_module(&d, "IM.2"), 1);
  assert_int_equal(idra_net_find_module(&d, "IM.9"), IDRA_NET_NONE);
  assert_int_equal(idra_net_find_module(NULL, "IM.2"), IDRA_NET_NONE);
}

static void build(idra_net *net, const idra_net_desc *d, idra_im_storage storage) {
  idra_arena a;
  size_t bytes = 0;
  assert_int_equal(idra_net_bytes(d, storage, &bytes), IDRA_OK);
  assert_true(bytes <= sizeof arena_buf);
  assert_int_equal(idra_arena_init(&a, arena_buf, bytes), IDRA_OK);
  idra_net_error err;
  assert_int_equal(idra_net_init(net, d, storage, &a, &err), IDRA_OK);
}

static void order_and_sizes(void **state) {
  (void)state;
  idra_net_module_desc m[3], r[3];
  idra_net_desc d;
  three_modules(m, &d);
  /* list the layer-2 module first: it is still evaluated last */
  r[0] = m[2], r[1] = m[0], r[2] = m[1];
  r[0].inputs[0].index = 1, r[0].inputs[1].index = 2;
  d.modules = r;
  idra_net net;
  build(&net, &d, IDRA_IM_STORAGE_RUN);
  assert_int_equal(net.order[0], 1);
  assert_int_equal(net.order[1], 2);
  assert_int_equal(net.order[2], 0);
  assert_int_equal(net.output, 0);
  size_t run, train, ws;
  assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_RUN, &run), IDRA_OK);
  assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_TRAINING, &train), IDRA_OK);
  assert_int_equal(idra_net_train_workspace_bytes(&d, &ws), IDRA_OK);
  assert_true(train > run && ws > 0);
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, run / 2), IDRA_OK);
  assert_int_equal(idra_net_init(&net, &d, IDRA_IM_STORAGE_RUN, &a, NULL), IDRA_ENOMEM);
  assert_int_equal(a.used, 0);
  assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_RUN, NULL), IDRA_EINVAL);
}

static idra_s gray[DIM], joints[DIM];

static void views_of(fx_source *s1, fx_source *s2, idra_filter_view v[IDRA_FILTER_KIND_COUNT]) {
  memset(v, 0, sizeof(idra_filter_view) * IDRA_FILTER_KIND_COUNT);
  fx_sample(s1, -1, gray);
  fx_sample(s2, -1, joints);
  v[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){gray, DIM};
  v[IDRA_FILTER_JOINT_VECTOR] = (idra_filter_view){joints, DIM};
}

static void layer_by_layer_training(void **state) {
  (void)state;
  idra_net_module_desc m[3];
  idra_net_desc d;
  three_modules(m, &d);
  idra_net net;
  build(&net, &d, IDRA_IM_STORAGE_TRAINING);
  idra_arena ws;
  assert_int_equal(idra_arena_init(&ws, ws_buf, sizeof ws_buf), IDRA_OK);
  fx_source s1, s2;
  fx_source_init(&s1, DIM, 1);
  fx_source_init(&s2, DIM, 2);
  idra_filter_view v[IDRA_FILTER_KIND_COUNT];
  idra_net_progress pr;
  idra_net_progress_get(&net, &pr);
  assert_int_equal(pr.trained, 0);
  assert_int_equal(pr.module, 0);
  assert_int_equal(pr.collecting, 1);
  for (int t = 0; t < SAMPLES; t++) {
    views_of(&s1, &s2, v);
    assert_int_equal(idra_net_step(&net, v, S(0.25)), IDRA_OK);
    /* layer 2 waits until layer 1 is trained */
    assert_int_equal(net.modules[2].collected, 0);
  }
  idra_net_progress_get(&net, &pr);
  assert_int_equal(pr.ready, 2);
  assert_int_equal(pr.phase, IDRA_IM_READY);
  assert_int_equal(pr.collected, SAMPLES);
  assert_int_equal(pr.required, SAMPLES);
  /* untrained network: output = zeros, relevant = phylogenetic */
  const idra_s *out;
  uint32_t len;
  idra_s rel;
  idra_net_output(&net, &out, &len, &rel);
  assert_int_equal(len, CATS);
  assert_close(D(rel), 0.25, PER_BUILD(2e-5, 1e-7));
  uint32_t trained;
  assert_int_equal(idra_net_train(&net, &ws, &trained), IDRA_OK);
  assert_int_equal(trained, 2);
  idra_net_progress_get(&net, &pr);
  assert_int_equal(pr.trained, 2);
  assert_int_equal(pr.module, 2);
  assert_int_equal(pr.collecting, 1);
  assert_int_equal(pr.collected, 0);
  assert_false(idra_net_trained(&net));
  /* layer 2 collects what layer 1 outputs (layer 1 categorises meanwhile) */
  for (int t = 0; t < SAMPLES; t++) {
    views_of(&s1, &s2, v);
    assert_int_equal(idra_net_step(&net, v, (t % 2) ? S(0.9) : 0), IDRA_OK);
    const idra_s *sample = net.modules[2].samples + (size_t)t * 2 * CATS;
    assert_memory_equal(sample, net.modules[0].activations, CATS * sizeof(idra_s));
    assert_memory_equal(sample + CATS, net.modules[1].activations, CATS * sizeof(idra_s));
  }
  assert_true(idra_im_categories(&net.modules[0]) > 0);
  assert_int_equal(idra_net_train(&net, &ws, &trained), IDRA_OK);
  assert_int_equal(trained, 1);
  assert_true(idra_net_trained(&net));
  idra_net_progress_get(&net, &pr);
  assert_int_equal(pr.module, IDRA_NET_NONE);
  assert_int_equal(pr.trained, 3);
  assert_int_equal(idra_net_train(&net, &ws, &trained), IDRA_OK); /* nothing ready */
  assert_int_equal(trained, 0);
  for (int t = 0; t < 60; t++) {
    views_of(&s1, &s2, v);
    assert_int_equal(idra_net_step(&net, v, S(0.9)), IDRA_OK);
  }
  idra_net_output(&net, &out, &len, &rel);
  idra_net_telemetry tm;
  assert_int_equal(idra_net_telemetry_get(&net, 2, &tm), IDRA_OK);
  assert_true(out == tm.activations && rel == tm.relevant && len == tm.n_activations);
  assert_true(tm.categories > 0 && tm.phase == IDRA_IM_TRAINED);
  assert_true(tm.relevant == idra_max(tm.phylogenetic, tm.ontogenetic));
  assert_int_equal(idra_net_telemetry_get(&net, 3, &tm), IDRA_EINVAL);
  assert_int_equal(net.steps, 2 * SAMPLES + 60);
  /* in-place storage: the ICA rows are read from the loaded blob, which is
   * then all the model takes beyond a smaller arena; the same steps follow */
  {
    static _Alignas(16) uint8_t blob[1 << 16], in_place_buf[1 << 16], run_buf[1 << 18];
    size_t blob_len = 0, run_bytes = 0, in_place_bytes = 0;
    assert_int_equal(idra_net_save_blob(&net, blob + 4, sizeof blob - 4, &blob_len), IDRA_OK);
    assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_RUN, &run_bytes), IDRA_OK);
    assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_IN_PLACE, &in_place_bytes), IDRA_OK);
    assert_true(in_place_bytes < run_bytes);
    idra_arena a, ra;
    static idra_net rom, run;
    assert_true(run_bytes <= sizeof run_buf);
    assert_int_equal(idra_arena_init(&a, in_place_buf, in_place_bytes), IDRA_OK);
    assert_int_equal(idra_arena_init(&ra, run_buf, run_bytes), IDRA_OK);
    assert_int_equal(idra_net_init(&rom, &d, IDRA_IM_STORAGE_IN_PLACE, &a, NULL), IDRA_OK);
    assert_int_equal(idra_net_init(&run, &d, IDRA_IM_STORAGE_RUN, &ra, NULL), IDRA_OK);
    assert_int_equal(idra_net_load_blob(&rom, blob + 4, blob_len), IDRA_OK);
    assert_int_equal(idra_net_load_blob(&run, blob + 4, blob_len), IDRA_OK);
    for (uint32_t i = 0; i < 3; i++) {
      const uint8_t *rows = (const uint8_t *)rom.modules[i].ica.ic;
      assert_true(rows > blob && rows < blob + 4 + blob_len); /* in place */
    }
    fx_source t1 = s1, t2 = s2;
    for (int t = 0; t < 5; t++) {
      views_of(&t1, &t2, v);
      assert_int_equal(idra_net_step(&run, v, S(0.9)), IDRA_OK);
      assert_int_equal(idra_net_step(&rom, v, S(0.9)), IDRA_OK);
      assert_memory_equal(run.modules[2].activations, rom.modules[2].activations, CATS * sizeof(idra_s));
    }
    /* the rows must be 4-byte aligned where they are read */
    memmove(blob + 5, blob + 4, blob_len);
    assert_int_equal(idra_net_load_blob(&rom, blob + 5, blob_len), IDRA_EINVAL);
  }
  /* step errors change nothing */
  views_of(&s1, &s2, v);
  v[IDRA_FILTER_JOINT_VECTOR].data = NULL;
  assert_int_equal(idra_net_step(&net, v, 0), IDRA_EINVAL);
  v[IDRA_FILTER_JOINT_VECTOR] = (idra_filter_view){joints, DIM - 1};
  assert_int_equal(idra_net_step(&net, v, 0), IDRA_EMISMATCH);
  assert_int_equal(net.steps, 2 * SAMPLES + 60);
  assert_int_equal(idra_net_train(NULL, &ws, &trained), IDRA_EINVAL);
}

static void feedback_reads_the_previous_step(void **state) {
  (void)state;
  /* IM.1 on the gray filter; IM.2 on joints plus IM.1's vector through a
   * feedback link, and IM.1's relevant signal through a feedback signal
   * link; IM.3 reads IM.1's relevant forward. */
  idra_im_params p = fx_params(DIM, COMPS, CATS, SAMPLES);
  idra_net_module_desc m[3];
  m[0] = fx_filter_module("IM.1", 1, IDRA_FILTER_LOGPOLAR_GRAY, p);
  m[1] = fx_filter_module("IM.2", 1, IDRA_FILTER_JOINT_VECTOR, fx_params(DIM + CATS, COMPS, CATS, SAMPLES + 40));
  m[1].n_inputs = 2;
  m[1].inputs[0].len = DIM;
  m[1].inputs[1] = (idra_net_input){IDRA_NET_FROM_MODULE, 0, CATS, 1};
  m[1].n_signals = 1;
  m[1].signals[0] = (idra_net_signal){0, 1};
  m[2] = fx_filter_module("IM.3", 2, IDRA_FILTER_JOINT_VECTOR, p);
  m[2].n_signals = 1;
  m[2].signals[0] = (idra_net_signal){0, 0};
  idra_net_desc d = {3, m, {0}, IDRA_NET_NONE};
  d.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = DIM;
  d.filter_len[IDRA_FILTER_JOINT_VECTOR] = DIM;
  idra_net net;
  build(&net, &d, IDRA_IM_STORAGE_TRAINING);
  assert_non_null(net.prev_out[0]);
  assert_null(net.prev_out[1]);
  idra_arena ws;
  assert_int_equal(idra_arena_init(&ws, ws_buf, sizeof ws_buf), IDRA_OK);
  fx_source s1, s2;
  fx_source_init(&s1, DIM, 3);
  fx_source_init(&s2, DIM, 4);
  idra_filter_view v[IDRA_FILTER_KIND_COUNT];
  /* train IM.1 first (IM.2 collects from the start: feedback sources do not hold it back) */
  for (int t = 0; t < SAMPLES; t++) views_of(&s1, &s2, v), assert_int_equal(idra_net_step(&net, v, 0), IDRA_OK);
  assert_int_equal(net.modules[1].collected, SAMPLES);
  uint32_t trained;
  assert_int_equal(idra_net_train(&net, &ws, &trained), IDRA_OK);
  assert_true(net.modules[0].phase == IDRA_IM_TRAINED);
  idra_s prev_vec[CATS], prev_rel = 0;
  memcpy(prev_vec, net.prev_out[0], sizeof prev_vec);
  for (int t = 0; t < 40; t++) {
    views_of(&s1, &s2, v);
    idra_s phylo = (t % 3 == 0) ? S(0.95) : S(0.1);
    assert_int_equal(idra_net_step(&net, v, phylo), IDRA_OK);
    /* IM.2's sample: joints, then IM.1's vector of the step before */
    const idra_s *sample = net.modules[1].samples + (size_t)(SAMPLES + t) * (DIM + CATS);
    assert_memory_equal(sample, joints, sizeof joints);
    assert_memory_equal(sample + DIM, prev_vec, sizeof prev_vec);
    assert_true(net.modules[1].phylogenetic == idra_max(phylo, prev_rel));              /* feedback signal */
    assert_true(net.modules[2].phylogenetic == idra_max(phylo, net.modules[0].relevant)); /* forward signal */
    memcpy(prev_vec, net.modules[0].activations, sizeof prev_vec);
    prev_rel = net.modules[0].relevant;
  }
}

/* A network split over nets that each step a part of it (as the nodes of a
 * distributed network do), every module's outputs copied into the other
 * nets as a link would carry them, computes the bits of the whole network
 * stepped at once: through layer-1 training, layer-2 training and running,
 * with a feedback signal link from layer 2 back to layer 1. */
static void split_nets_compute_the_same_bits(void **state) {
  (void)state;
  idra_net_module_desc m[3];
  idra_net_desc d;
  three_modules(m, &d);
  m[0].n_signals = 1;
  m[0].signals[0] = (idra_net_signal){2, 1}; /* IM.3's relevant of the step before */
  static _Alignas(16) uint8_t bufs[4][1 << 20], wsb[1 << 20];
  static idra_net nets[4]; /* [0] the whole network; [1..3] its parts */
  /* owners of IM.1, IM.2, IM.3: two parts (IM.1 and IM.3 together), then three */
  static const uint32_t splits[2][3] = {{1, 2, 1}, {1, 2, 3}};
  for (int sp = 0; sp < 2; sp++) {
    const uint32_t *owner = splits[sp];
    for (int k = 0; k < 4; k++) {
      idra_arena a;
      size_t bytes;
      assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_TRAINING, &bytes), IDRA_OK);
      assert_true(bytes <= sizeof bufs[k]);
      assert_int_equal(idra_arena_init(&a, bufs[k], bytes), IDRA_OK);
      assert_int_equal(idra_net_init(&nets[k], &d, IDRA_IM_STORAGE_TRAINING, &a, NULL), IDRA_OK);
      if (k == 0) continue;
      uint32_t local = 0;
      for (uint32_t i = 0; i < 3; i++) local |= (owner[i] == (uint32_t)k) << i;
      assert_int_equal(idra_net_set_local(&nets[k], local), IDRA_OK);
    }
    idra_arena ws;
    assert_int_equal(idra_arena_init(&ws, wsb, sizeof wsb), IDRA_OK);
    fx_source s1, s2;
    fx_source_init(&s1, DIM, 5);
    fx_source_init(&s2, DIM, 6);
    idra_filter_view v[IDRA_FILTER_KIND_COUNT];
    for (int t = 0; t < 3 * SAMPLES + 40; t++) {
      views_of(&s1, &s2, v);
      const idra_s phylo = (t % 4 == 0) ? S(0.9) : S(0.2);
      assert_int_equal(idra_net_step(&nets[0], v, phylo), IDRA_OK);
      for (uint32_t o = 0; o < 3; o++) {
        const uint32_t i = nets[0].order[o];
        idra_net *own = &nets[owner[i]];
        assert_int_equal(idra_net_step_module(own, i, v, phylo), IDRA_OK);
        const idra_im *im = &own->modules[i];
        for (uint32_t k = 1; k < 4; k++)
          if (k != owner[i])
            assert_int_equal(idra_net_link_set(&nets[k], i, im->activations, CATS, im->relevant, im->ontogenetic_signal, im->phase), IDRA_OK);
        assert_memory_equal(im->activations, nets[0].modules[i].activations, CATS * sizeof(idra_s));
        assert_true(im->relevant == nets[0].modules[i].relevant);
        assert_int_equal(im->collected, nets[0].modules[i].collected);
        assert_int_equal(im->phase, nets[0].modules[i].phase);
      }
      for (uint32_t k = 0; k < 4; k++) {
        if (k) idra_net_step_end(&nets[k]);
        uint32_t trained;
        assert_int_equal(idra_net_train(&nets[k], &ws, &trained), IDRA_OK);
      }
      /* every part knows when the whole network is trained */
      for (uint32_t k = 1; k < 4; k++)
        if (k <= 2 || sp == 1) assert_int_equal(idra_net_trained(&nets[k]), idra_net_trained(&nets[0]));
    }
    assert_true(idra_net_trained(&nets[0]));
    assert_true(idra_im_categories(&nets[0].modules[2]) > 0);
    idra_net_progress pr;
    idra_net_progress_get(&nets[owner[0] == 1 ? 2 : 1], &pr);
    assert_int_equal(pr.trained, 3);
  }
  /* misuse: a local module's link, another length, a remote module's step, a bad mask */
  idra_s zeros[CATS + 1] = {0};
  idra_filter_view v[IDRA_FILTER_KIND_COUNT];
  fx_source s1, s2;
  fx_source_init(&s1, DIM, 7);
  fx_source_init(&s2, DIM, 8);
  views_of(&s1, &s2, v);
  idra_net *n3 = &nets[3]; /* holds IM.3 only */
  assert_int_equal(idra_net_link_set(n3, 2, zeros, CATS, 0, 0, IDRA_IM_TRAINED), IDRA_EINVAL);
  assert_int_equal(idra_net_link_set(n3, 0, zeros, CATS + 1, 0, 0, IDRA_IM_TRAINED), IDRA_EMISMATCH);
  assert_int_equal(idra_net_link_set(n3, 0, NULL, CATS, 0, 0, IDRA_IM_TRAINED), IDRA_EINVAL);
  assert_int_equal(idra_net_link_set(n3, 0, zeros, CATS, 0, 0, (idra_im_phase)3), IDRA_EINVAL);
  assert_int_equal(idra_net_link_set(n3, 3, zeros, CATS, 0, 0, IDRA_IM_TRAINED), IDRA_EINVAL);
  assert_int_equal(idra_net_step_module(n3, 0, v, 0), IDRA_EINVAL);
  assert_int_equal(idra_net_step_module(n3, 3, v, 0), IDRA_EINVAL);
  assert_int_equal(idra_net_set_local(n3, 1u << 3), IDRA_EINVAL);
  /* a part checks only the views its modules read: IM.3 reads none */
  idra_filter_view none[IDRA_FILTER_KIND_COUNT];
  memset(none, 0, sizeof none);
  assert_int_equal(idra_net_step_module(n3, 2, none, 0), IDRA_OK);
  assert_int_equal(idra_net_step(n3, none, 0), IDRA_OK);
  idra_net *n1 = &nets[1]; /* IM.1 */
  assert_int_equal(idra_net_step_module(n1, 0, none, 0), IDRA_EINVAL);
  v[IDRA_FILTER_LOGPOLAR_GRAY].len = DIM - 1;
  assert_int_equal(idra_net_step_module(n1, 0, v, 0), IDRA_EMISMATCH);
  /* a remote module's phase is its link's; READY counts as trained for the whole */
  assert_int_equal(idra_net_set_local(n3, 1u << 2), IDRA_OK);
  assert_int_equal(idra_net_module_phase(n3, 0), IDRA_IM_COLLECTING);
  assert_false(idra_net_trained(n3));
  assert_int_equal(idra_net_link_set(n3, 0, zeros, CATS, 0, 0, IDRA_IM_READY), IDRA_OK);
  assert_int_equal(idra_net_link_set(n3, 1, zeros, CATS, 0, 0, IDRA_IM_TRAINED), IDRA_OK);
  assert_int_equal(idra_net_module_phase(n3, 0), IDRA_IM_READY);
  assert_true(idra_net_trained(n3));
  assert_int_equal(idra_net_module_phase(n3, 9), IDRA_IM_COLLECTING);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(every_bad_description_is_named),
    cmocka_unit_test(order_and_sizes),
    cmocka_unit_test(layer_by_layer_training),
    cmocka_unit_test(feedback_reads_the_previous_step),
    cmocka_unit_test(split_nets_compute_the_same_bits),
  };
  return cmocka_run_group_tests_name("net_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

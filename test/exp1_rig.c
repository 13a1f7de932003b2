#include "exp1_rig.h"

#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "idra/gaze.h"
#include "idra/net.h"
#include "idra/persist.h"
#include "idra/phylogenetic.h"
#include "toy_walk.h"

/* The experiment's core: filters, instinct, a one-module network. */
typedef struct rig {
  idra_logpolar lp;
  idra_lpspectrum sp;
  idra_phylogenetic phylo;
  idra_net net;
  uint8_t *arena_buf, *ws_buf, *filter_buf; /* ws_buf: training rigs only */
  idra_arena arena, ws;
  idra_s gray[1024], sat[1024], spec[IDRA_LOGPOLAR_MAX_CELLS];
  uint8_t view[TOY_VIEW_W * TOY_VIEW_H * 3];
} rig;

enum { FILTER_ARENA_BYTES = 1 << 20 };

/* training: also the ICA's workspace. */
static void rig_init(rig *r, const exp1_feed *feed, uint64_t seed, int training) {
  memset(r, 0, sizeof *r);
  r->filter_buf = aligned_alloc(16, FILTER_ARENA_BYTES);
  assert_non_null(r->filter_buf);
  idra_arena fa;
  assert_int_equal(idra_arena_init(&fa, r->filter_buf, FILTER_ARENA_BYTES), IDRA_OK);
  idra_logpolar_params lpp = idra_logpolar_default_params(TOY_VIEW_W, TOY_VIEW_H);
  assert_int_equal(idra_logpolar_init(&r->lp, &lpp, &fa), IDRA_OK);
  assert_int_equal(idra_lpspectrum_init(&r->sp, &feed->spectrum, &fa), IDRA_OK);
  idra_phylogenetic_params pp = idra_phylogenetic_default_params();
  assert_int_equal(idra_phylogenetic_init(&r->phylo, &pp), IDRA_OK);

  assert_true(feed->filter == IDRA_FILTER_LOGPOLAR_GRAY || feed->filter == IDRA_FILTER_LOGPOLAR_SPECTRUM);
  uint32_t len = feed->filter == IDRA_FILTER_LOGPOLAR_GRAY ? (uint32_t)idra_logpolar_len(&r->lp)
                                                           : (uint32_t)idra_lpspectrum_len(&r->sp);
  idra_net_module_desc m;
  memset(&m, 0, sizeof m);
  m.name = "IM.1";
  m.layer = 1;
  m.n_inputs = 1;
  m.inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, feed->filter, len, 0};
  m.params = feed->im;
  m.params.input_dim = len;
  m.params.ica.dim = len;
  m.params.train_samples = EXP1_TRAIN_VIEWS; /* the experiment's, as phases and baseline are */
  m.params.ica.seed = seed + 1;
  idra_net_desc d = {1, &m, {0}, IDRA_NET_NONE};
  d.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = 1024;
  d.filter_len[IDRA_FILTER_LOGPOLAR_SATURATION] = 1024;
  d.filter_len[IDRA_FILTER_LOGPOLAR_SPECTRUM] = (uint32_t)idra_lpspectrum_len(&r->sp);
  size_t nb = 0, wb = 0;
  assert_int_equal(idra_net_bytes(&d, IDRA_IM_STORAGE_TRAINING, &nb), IDRA_OK);
  r->arena_buf = malloc(nb);
  assert_non_null(r->arena_buf);
  assert_int_equal(idra_arena_init(&r->arena, r->arena_buf, nb), IDRA_OK);
  if (training) {
    assert_int_equal(idra_net_train_workspace_bytes(&d, &wb), IDRA_OK);
    r->ws_buf = malloc(wb);
    assert_non_null(r->ws_buf);
    assert_int_equal(idra_arena_init(&r->ws, r->ws_buf, wb), IDRA_OK);
  }
  idra_net_error err;
  assert_int_equal(idra_net_init(&r->net, &d, IDRA_IM_STORAGE_TRAINING, &r->arena, &err), IDRA_OK);
}

static void rig_free(rig *r) {
  free(r->arena_buf);
  free(r->ws_buf);
  free(r->filter_buf);
}

/* Filters, instinct and one network step on the view at (yaw, pitch). */
static idra_s rig_step(rig *r, const exp1_feed *feed, const toy_world *w, double yaw, double pitch) {
  toy_world_render(w, yaw, pitch, r->view);
  idra_image img = idra_image_packed(r->view, TOY_VIEW_W, TOY_VIEW_H, IDRA_PIXEL_RGB8);
  idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0}};
  assert_int_equal(idra_logpolar_gray_saturation(&r->lp, &img, r->gray, r->sat), IDRA_OK);
  views[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){r->gray, 1024};
  views[IDRA_FILTER_LOGPOLAR_SATURATION] = (idra_filter_view){r->sat, 1024};
  if (feed->filter == IDRA_FILTER_LOGPOLAR_SPECTRUM) {
    assert_int_equal(idra_logpolar_spectrum(&r->sp, &img, r->spec), IDRA_OK);
    views[IDRA_FILTER_LOGPOLAR_SPECTRUM] = (idra_filter_view){r->spec, idra_lpspectrum_len(&r->sp)};
  }
  idra_s phylo;
  assert_int_equal(idra_phylogenetic_step(&r->phylo, views, &phylo), IDRA_OK);
  assert_int_equal(idra_net_step(&r->net, views, phylo), IDRA_OK);
  return phylo;
}

/* The walk of eq. 5.1 in nao_sim.ini's gaze box. */
/* As idra-report's fovea_of: the first shape whose centre is at the fovea decides. */
static exp1_fovea fovea_of(const toy_world *w, sim_shape_kind target, double yaw, double pitch) {
  int k = toy_world_fovea_shape(w, yaw, pitch);
  return k < 0 ? EXP1_FOVEA_NONE : w->shapes[k].kind == target ? EXP1_FOVEA_STAR : EXP1_FOVEA_OTHER;
}

exp1_training exp1_train(const exp1_feed *feed, uint64_t seed, const toy_world *a) {
  rig *r = malloc(sizeof *r);
  assert_non_null(r);
  rig_init(r, feed, seed, 1);
  /* ICA training: views of board A at uniformly random gazes in the gaze box. */
  idra_rng rng;
  idra_rng_seed(&rng, seed, 11);
  for (int i = 0; i < EXP1_TRAIN_VIEWS; i++) {
    double yaw = TOY_YAW_MIN + (TOY_YAW_MAX - TOY_YAW_MIN) * D(idra_rng_uniform01(&rng));
    double pitch = TOY_PITCH_MIN + (TOY_PITCH_MAX - TOY_PITCH_MIN) * D(idra_rng_uniform01(&rng));
    (void)rig_step(r, feed, a, yaw, pitch);
  }
  idra_net_progress pr;
  idra_net_progress_get(&r->net, &pr);
  assert_int_equal(pr.phase, IDRA_IM_READY);
  assert_int_equal(pr.collected, EXP1_TRAIN_VIEWS);
  uint32_t trained = 0;
  assert_int_equal(idra_net_train(&r->net, &r->ws, &trained), IDRA_OK);
  assert_int_equal(trained, 1);
  assert_true(idra_net_trained(&r->net));
  exp1_training t = {NULL, idra_net_blob_bytes(&r->net)};
  t.blob = malloc(t.len);
  assert_non_null(t.blob);
  assert_int_equal(idra_net_save_blob(&r->net, t.blob, t.len, &t.len), IDRA_OK);
  rig_free(r);
  free(r);
  return t;
}

void exp1_training_free(exp1_training *t) {
  free(t->blob);
  t->blob = NULL;
}

exp1_seed_result exp1_run_phases(const exp1_feed *feed, uint64_t seed, const exp1_training *trained,
                                 const toy_world *a, const toy_world *b, sim_shape_kind target) {
  rig *r = malloc(sizeof *r);
  assert_non_null(r);
  rig_init(r, feed, seed, 0);
  assert_int_equal(idra_net_load_blob(&r->net, trained->blob, trained->len), IDRA_OK);
  assert_true(idra_net_trained(&r->net));

  /* Three phases; the gaze walk is driven by the previous step's relevant signal. */
  idra_gaze g;
  idra_gaze_params gp = toy_gaze_params();
  gp.return_gain = feed->return_gain, gp.return_after = feed->return_after;
  assert_int_equal(idra_gaze_init(&g, &gp, seed), IDRA_OK);
  exp1_step *steps = calloc(3 * EXP1_PHASE_STEPS, sizeof *steps);
  assert_non_null(steps);
  idra_s relevant = 0, learned = 0, instinct = 0;
  exp1_seed_result res = {.max_phylogenetic_a = 0};
  for (int t = 0; t < 3 * EXP1_PHASE_STEPS; t++) {
    int phase = 1 + t / EXP1_PHASE_STEPS;
    const toy_world *w = phase == 2 ? b : a;
    idra_s yaw, pitch;
    assert_int_equal(idra_gaze_step_goal(&g, relevant, learned, instinct, &yaw, &pitch), IDRA_OK);
    idra_s phylo = rig_step(r, feed, w, D(yaw), D(pitch));
    idra_net_telemetry tm;
    assert_int_equal(idra_net_telemetry_get(&r->net, 0, &tm), IDRA_OK);
    idra_net_output(&r->net, NULL, NULL, &relevant);
    learned = tm.ontogenetic, instinct = phylo;
    assert_true(relevant == tm.relevant && tm.relevant == idra_max(phylo, tm.ontogenetic));
    steps[t] = (exp1_step){phase, fovea_of(w, target, D(yaw), D(pitch)), D(phylo), D(tm.ontogenetic), tm.categories};
    if (phase != 2) res.max_phylogenetic_a = fmax(res.max_phylogenetic_a, D(phylo));
  }
  double baseline = toy_walk_share(a, (int)target, seed + 1000, EXP1_BASELINE_STEPS); /* R2's denominator */
  exp1_metrics_compute(steps, 3 * EXP1_PHASE_STEPS, baseline, &res.m);
  int n_other = 0;
  for (int k = 0; k < a->count; k++) n_other += a->shapes[k].kind != target;
  exp1_metrics_r4(&res.m, n_other);
  free(steps);
  rig_free(r);
  free(r);
  return res;
}

exp1_seed_result exp1_run_seed(const exp1_feed *feed, uint64_t seed, const toy_world *a, const toy_world *b,
                               sim_shape_kind target) {
  exp1_training t = exp1_train(feed, seed, a);
  exp1_seed_result res = exp1_run_phases(feed, seed, &t, a, b, target);
  exp1_training_free(&t);
  return res;
}

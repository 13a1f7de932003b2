/* The Motor System (idra/motor.h) and the agent (idra/agent.h): modes
 * train-net -> train-motor -> run on the experiment-2 toy arm world,
 * progress counts, save/load of the whole agent mid-run, error codes. */
#include <stdlib.h>

#include "exp2_agent.h"
#include "test_util.h"
#include "toyworld_exp2.h"

#define SMALL 300 /* training samples per module and for the motor clusters */

static uint8_t frame[TOY2_W * TOY2_H * 3];

static void small_desc(exp2_desc *d, idra_motor_preset_id preset, const toy_arm *arm) {
  exp2_desc_make(d, preset, 7, arm->lo, arm->hi);
  for (int i = 0; i < 3; i++) d->modules[i].params.train_samples = SMALL;
  d->agent.motor.train_samples = SMALL;
}

typedef struct rig {
  exp2_desc d;
  idra_agent ag;
  idra_arena arena, ws;
  void *buf, *ws_buf;
} rig;

static void rig_init(rig *r, idra_motor_preset_id preset, const toy_arm *arm, idra_im_storage storage) {
  small_desc(&r->d, preset, arm);
  size_t bytes, ws;
  assert_int_equal(idra_agent_bytes(&r->d.agent, storage, &bytes), IDRA_OK);
  assert_int_equal(idra_agent_workspace_bytes(&r->d.agent, &ws), IDRA_OK);
  r->buf = malloc(bytes);
  r->ws_buf = malloc(ws);
  assert_int_equal(idra_arena_init(&r->arena, r->buf, bytes), IDRA_OK);
  assert_int_equal(idra_arena_init(&r->ws, r->ws_buf, ws), IDRA_OK);
  assert_int_equal(idra_agent_init(&r->ag, &r->d.agent, storage, &r->arena, &r->ws, NULL), IDRA_OK);
}
static void rig_free(rig *r) {
  free(r->buf);
  free(r->ws_buf);
}

/* Executes the first command on the arm; returns a hash of its bits. */
static uint32_t execute_and_hash(toy_arm *arm, const idra_motor_output *out) {
  const idra_motor_command *c = &out->commands[0];
  toy_arm_execute(arm, c->profiles, c->samples, c->stroke);
  uint32_t h = FNV_INIT;
  for (uint32_t k = 0; k < c->n_actuators * c->samples; k++) {
    uint32_t u;
    memcpy(&u, &c->profiles[k], 4);
    h = fnv1a_u32(h, u);
  }
  return fnv1a_u32(h, (uint32_t)c->movement);
}

/* One world step: render, agent step, execute; returns a hash of the command. */
static uint32_t world_step(idra_agent *ag, toy_arm *arm, idra_motor_output *out) {
  toy_arm_render(arm, frame);
  idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
  idra_agent_input in = {&img, arm->q};
  assert_int_equal(idra_agent_step(ag, &in, out), IDRA_OK);
  return execute_and_hash(arm, out);
}

/* What an idra_agent_probe saw. */
typedef struct stage_log {
  int n;
  idra_agent_stage stages[2 * IDRA_AGENT_STAGE_COUNT];
} stage_log;

static void log_stage(void *ctx, idra_agent_stage done) {
  stage_log *l = ctx;
  if (l->n < 2 * IDRA_AGENT_STAGE_COUNT) l->stages[l->n] = done;
  l->n++;
}

static void modes_and_progress(void **state) {
  (void)state;
  idra_rng wr;
  idra_rng_seed(&wr, 1, 2);
  toy_arm arm;
  toy_arm_init(&arm, &wr);
  static rig r;
  rig_init(&r, IDRA_PRESET_FAITHFUL, &arm, IDRA_IM_STORAGE_TRAINING);
  idra_agent_progress p;
  idra_agent_progress_get(&r.ag, &p);
  assert_int_equal(p.mode, IDRA_AGENT_TRAIN_NET);
  assert_int_equal(p.n_modules, 3);
  assert_int_equal(p.modules_trained, 0);
  idra_motor_output out;
  /* layer 1 collects SMALL frames: the motor moves randomly meanwhile */
  for (uint32_t k = 1; k < SMALL; k++) {
    world_step(&r.ag, &arm, &out);
    idra_agent_progress_get(&r.ag, &p);
    assert_int_equal(p.mode, IDRA_AGENT_TRAIN_NET);
    assert_int_equal(p.collected, k);
    assert_int_equal(p.required, SMALL);
    assert_int_equal(out.commands[0].movement, -1);
    assert_int_equal(out.commands[0].samples, EXP2_SAMPLES);
  }
  world_step(&r.ag, &arm, &out); /* the SMALL-th sample: layer 1 trains */
  idra_agent_progress_get(&r.ag, &p);
  assert_int_equal(p.mode, IDRA_AGENT_TRAIN_NET);
  assert_int_equal(p.modules_trained, 2);
  assert_int_equal(p.module, 2); /* IM3 collects now */
  assert_int_equal(p.collected, 0);
  assert_true(p.ica_iterations > 0);
  assert_true(p.last_train_status == IDRA_OK || p.last_train_status == IDRA_ENOCONV);
  for (uint32_t k = 1; k <= SMALL; k++) world_step(&r.ag, &arm, &out);
  idra_agent_progress_get(&r.ag, &p);
  assert_int_equal(p.mode, IDRA_AGENT_TRAIN_MOTOR);
  assert_int_equal(p.modules_trained, 3);
  assert_int_equal(p.collected, 0);
  for (uint32_t k = 1; k < SMALL; k++) {
    world_step(&r.ag, &arm, &out);
    idra_agent_progress_get(&r.ag, &p);
    assert_int_equal(p.mode, IDRA_AGENT_TRAIN_MOTOR);
    assert_int_equal(p.collected, k);
    assert_int_equal(out.commands[0].movement, -1);
  }
  world_step(&r.ag, &arm, &out);
  idra_agent_progress_get(&r.ag, &p);
  assert_int_equal(p.mode, IDRA_AGENT_RUN);
  assert_int_equal(r.ag.motor.slots[0].clusters.count, 25);
  for (int k = 0; k < 20; k++) {
    world_step(&r.ag, &arm, &out);
    assert_true(out.commands[0].movement >= 0);
    assert_true(out.commands[0].motor_state >= 0 && out.commands[0].motor_state < 25);
  }
  assert_int_equal(r.ag.motor.slots[0].table.picks[0] + r.ag.motor.slots[0].table.picks[1] +
                       r.ag.motor.slots[0].table.picks[2],
                   20);
  /* the stage probe: called once per stage, in order, then not at all when unset */
  stage_log log = {0, {0}};
  r.ag.probe = log_stage;
  r.ag.probe_ctx = &log;
  world_step(&r.ag, &arm, &out);
  assert_int_equal(log.n, IDRA_AGENT_STAGE_COUNT);
  for (int k = 0; k < IDRA_AGENT_STAGE_COUNT; k++) assert_int_equal(log.stages[k], k);
  r.ag.probe = NULL;
  world_step(&r.ag, &arm, &out);
  assert_int_equal(log.n, IDRA_AGENT_STAGE_COUNT);
  rig_free(&r);
}

/* Save mid-run, keep going; a fresh agent (run storage) loaded with the
 * blob, from the same arm pose, does exactly the same. */
static void save_load_continues(void **state) {
  (void)state;
  const idra_motor_preset_id presets[2] = {IDRA_PRESET_BEST, IDRA_PRESET_THESIS};
  const idra_persist_origin origin = {0x9e3779b97f4a7c15ull, "test_agent"};
  const uint64_t other_config_hash = 0x9e3779b97f4a7c16ull;
  for (int pi = 0; pi < 2; pi++) {
    idra_rng wr;
    idra_rng_seed(&wr, 3, 2);
    toy_arm arm;
    toy_arm_init(&arm, &wr);
    static rig a, b;
    rig_init(&a, presets[pi], &arm, IDRA_IM_STORAGE_TRAINING);
    idra_motor_output out;
    while (a.ag.mode != IDRA_AGENT_RUN) world_step(&a.ag, &arm, &out);
    for (int k = 0; k < 30; k++) world_step(&a.ag, &arm, &out);
    size_t cap = idra_agent_save_bytes(&a.ag), len;
    uint8_t *blob = malloc(cap);
    assert_int_equal(idra_agent_save(&a.ag, &origin, blob, cap, &len), IDRA_OK);
    assert_int_equal(len, cap);
    assert_int_equal(idra_agent_save(&a.ag, &origin, blob, cap - 1, &len), IDRA_ENOMEM);
    assert_int_equal(idra_agent_save(&a.ag, NULL, blob, cap, &len), IDRA_EINVAL);
    assert_int_equal(idra_agent_save(&a.ag, &origin, blob, cap, &len), IDRA_OK);
    /* the origin comes back from the blob; a caller with another hash sees it */
    idra_persist_info info;
    assert_int_equal(idra_persist_peek(blob, len, &info), IDRA_OK);
    assert_true(info.has_origin && info.origin.config_hash == origin.config_hash);
    assert_string_equal(info.origin.tag, origin.tag);
    assert_int_equal(info.lib_version, IDRA_VERSION);
    /* with another hash: the same bytes but the hash's and the CRC's */
    idra_persist_origin other = origin;
    other.config_hash = other_config_hash;
    uint8_t *other_blob = malloc(len);
    assert_int_equal(idra_agent_save(&a.ag, &other, other_blob, len, NULL), IDRA_OK);
    const size_t hash_at = IDRA_PERSIST_HEADER_BYTES + IDRA_PERSIST_CHUNK_HEADER_BYTES;
    for (size_t i = 0; i < len; i++)
      if ((i < 16 || i >= 20) && (i < hash_at || i >= hash_at + 8)) assert_int_equal(blob[i], other_blob[i]);
    assert_int_equal(idra_persist_peek(other_blob, len, &info), IDRA_OK);
    assert_true(info.origin.config_hash == other_config_hash);
    toy_arm arm2 = arm;
    uint32_t ha[60], hb[60];
    for (int k = 0; k < 60; k++) ha[k] = world_step(&a.ag, &arm, &out);

    rig_init(&b, presets[pi], &arm2, IDRA_IM_STORAGE_RUN);
    assert_int_equal(b.ag.mode, IDRA_AGENT_TRAIN_NET);
    /* a damaged blob changes nothing */
    size_t before_len = idra_agent_save_bytes(&b.ag);
    uint8_t *before = malloc(before_len), *after = malloc(before_len);
    assert_int_equal(idra_agent_save(&b.ag, &origin, before, before_len, NULL), IDRA_OK);
    blob[len / 2] ^= 0x40;
    assert_int_equal(idra_agent_load(&b.ag, blob, len), IDRA_ECORRUPT);
    blob[len / 2] ^= 0x40;
    assert_int_equal(idra_agent_load(&b.ag, blob, len - 4), IDRA_ECORRUPT);
    assert_int_equal(idra_agent_save(&b.ag, &origin, after, before_len, NULL), IDRA_OK);
    assert_memory_equal(before, after, before_len);
    /* the library records the origin, it does not judge it: another
     * configuration's hash loads too (refusing it is the caller's call) */
    assert_int_equal(idra_agent_load(&b.ag, other_blob, len), IDRA_OK);
    assert_int_equal(idra_agent_load(&b.ag, blob, len), IDRA_OK);
    assert_int_equal(b.ag.mode, IDRA_AGENT_RUN);
    for (int k = 0; k < 60; k++) hb[k] = world_step(&b.ag, &arm2, &out);
    assert_memory_equal(ha, hb, sizeof ha);
    assert_memory_equal(arm.q, arm2.q, sizeof arm.q);
    free(blob);
    free(other_blob);
    free(before);
    free(after);
    rig_free(&a);
    rig_free(&b);
  }
}

/* A save in the middle of net training keeps the collected samples: the
 * agent loaded from it, fed the same world, ends byte for byte where the
 * unbroken one does; the ranks order the two states. Run storage keeps no
 * samples and starts collecting again. */
static void training_cut_short_resumes_exactly(void **state) {
  (void)state;
  const idra_persist_origin origin = {0x51u, "test_agent"};
  idra_rng wr;
  idra_rng_seed(&wr, 11, 2);
  toy_arm arm;
  toy_arm_init(&arm, &wr);
  static rig a, b, r;
  rig_init(&a, IDRA_PRESET_BEST, &arm, IDRA_IM_STORAGE_TRAINING);
  rig_init(&b, IDRA_PRESET_BEST, &arm, IDRA_IM_STORAGE_TRAINING);
  rig_init(&r, IDRA_PRESET_BEST, &arm, IDRA_IM_STORAGE_RUN);
  idra_motor_output out;
  for (int k = 0; k < SMALL / 2; k++) world_step(&a.ag, &arm, &out);
  assert_int_equal(a.ag.mode, IDRA_AGENT_TRAIN_NET);
  assert_true(a.ag.net.modules[0].collected > 0);
  size_t cap = idra_agent_save_bytes(&a.ag), len;
  uint8_t *cut = malloc(cap);
  assert_int_equal(idra_agent_save(&a.ag, &origin, cut, cap, &len), IDRA_OK);
  idra_agent_rank at_cut, from_blob;
  idra_agent_rank_get(&a.ag, &at_cut);
  assert_int_equal(idra_agent_blob_rank(cut, len, &from_blob), IDRA_OK);
  assert_int_equal(idra_agent_rank_cmp(&at_cut, &from_blob), 0);
  assert_true(from_blob.steps == (uint64_t)(SMALL / 2) && from_blob.mode == IDRA_AGENT_TRAIN_NET);
  cut[len / 3] ^= 1;
  assert_int_equal(idra_agent_blob_rank(cut, len, &from_blob), IDRA_ECORRUPT);
  cut[len / 3] ^= 1;

  assert_int_equal(idra_agent_load(&b.ag, cut, len), IDRA_OK);
  assert_int_equal(b.ag.net.modules[0].collected, a.ag.net.modules[0].collected);
  assert_int_equal(idra_agent_load(&r.ag, cut, len), IDRA_OK);
  assert_int_equal(r.ag.net.modules[0].collected, 0);
  assert_int_equal(r.ag.net.modules[0].phase, IDRA_IM_COLLECTING);

  toy_arm arm2 = arm;
  while (a.ag.mode != IDRA_AGENT_RUN) world_step(&a.ag, &arm, &out);
  for (int k = 0; k < 30; k++) world_step(&a.ag, &arm, &out);
  while (b.ag.mode != IDRA_AGENT_RUN) world_step(&b.ag, &arm2, &out);
  for (int k = 0; k < 30; k++) world_step(&b.ag, &arm2, &out);
  size_t la = idra_agent_save_bytes(&a.ag), lb = idra_agent_save_bytes(&b.ag);
  assert_int_equal(la, lb);
  uint8_t *ba = malloc(la), *bb = malloc(lb);
  assert_int_equal(idra_agent_save(&a.ag, &origin, ba, la, NULL), IDRA_OK);
  assert_int_equal(idra_agent_save(&b.ag, &origin, bb, lb, NULL), IDRA_OK);
  assert_memory_equal(ba, bb, la);
  idra_agent_rank done;
  idra_agent_rank_get(&a.ag, &done);
  assert_true(idra_agent_rank_cmp(&at_cut, &done) < 0 && idra_agent_rank_cmp(&done, &at_cut) > 0);
  assert_int_equal(done.modules_trained, 3);
  free(cut);
  free(ba);
  free(bb);
  rig_free(&a);
  rig_free(&b);
  rig_free(&r);
}

/* ---- an agent split over nodes ---- */

/* One step of an agent split over n nodes (module i on node owner[i], the
 * phylogenetic module on node phylo_at, the behaviors on node act_at): the
 * link values go from node to node as the daemon's messages carry them.
 * Returns the command hash as world_step does. */
static uint32_t split_step(rig *nodes, uint32_t n, const uint32_t owner[3], uint32_t phylo_at, uint32_t act_at,
                           uint32_t view_at, toy_arm *arm, idra_motor_output *out) {
  toy_arm_render(arm, frame);
  idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
  idra_agent_input in = {&img, arm->q};
  for (uint32_t k = 0; k < n; k++) assert_int_equal(idra_agent_sense(&nodes[k].ag, &in), IDRA_OK);
  for (uint32_t k = 0; k < n; k++) /* the views node view_at computed for the others */
    for (uint32_t f = 0; f < IDRA_FILTER_KIND_COUNT; f++)
      if (nodes[k].ag.filters_in >> f & 1u) {
        const idra_filter_view *v = &nodes[view_at].ag.views[f];
        assert_non_null(v->data);
        assert_int_equal(idra_agent_view_set(&nodes[k].ag, f, v->data, (uint32_t)v->len), IDRA_OK);
      }
  for (uint32_t k = 0; k < n; k++)
    if (k != phylo_at) idra_agent_phylogenetic_set(&nodes[k].ag, nodes[phylo_at].ag.phylo);
  const idra_net *whole = &nodes[0].ag.net;
  for (uint32_t o = 0; o < whole->n_modules; o++) {
    const uint32_t i = whole->order[o];
    idra_agent *own = &nodes[owner[i]].ag;
    assert_int_equal(idra_agent_step_module(own, i), IDRA_OK);
    const idra_im *im = &own->net.modules[i];
    for (uint32_t k = 0; k < n; k++)
      if (k != owner[i])
        assert_int_equal(idra_agent_link_set(&nodes[k].ag, i, im->activations, idra_im_output_len(&im->params),
                                             im->relevant, im->ontogenetic_signal, im->phase),
                         IDRA_OK);
  }
  idra_motor_output none;
  for (uint32_t k = 0; k < n; k++) {
    assert_int_equal(idra_agent_act(&nodes[k].ag, &in, k == act_at ? out : &none), IDRA_OK);
    if (k != act_at) assert_int_equal(none.n_behaviors, 0);
  }
  return execute_and_hash(arm, out);
}

/* The experiment-2 agent (IM1, IM2 in layer 1, IM3 in layer 2, one
 * behavior) in one process and split over two and three nodes gives the
 * same commands at every step, through net training, motor training and
 * running; each node filters only what its part reads, or (the third
 * split) one node computes the camera's views and the node of IM1 receives
 * its gray view instead of filtering the frame. */
static void split_agent_commands_are_identical(void **state) {
  (void)state;
  enum { NO_VIEWS = 99 };
  static const struct {
    uint32_t n, owner[3], phylo_at, act_at, view_at;
  } splits[] = {{2, {0, 1, 1}, 0, 1, NO_VIEWS}, {3, {0, 1, 2}, 1, 2, NO_VIEWS}, {2, {1, 1, 0}, 0, 1, 0}};
  const uint32_t camera = (1u << IDRA_FILTER_LOGPOLAR_GRAY) | (1u << IDRA_FILTER_LOGPOLAR_SATURATION) |
                          (1u << IDRA_FILTER_LOGPOLAR_SPECTRUM);
  for (size_t sp = 0; sp < sizeof splits / sizeof splits[0]; sp++) {
    idra_rng wr;
    idra_rng_seed(&wr, 21, 2);
    toy_arm arm;
    toy_arm_init(&arm, &wr);
    toy_arm arm_split = arm;
    static rig whole, nodes[3];
    rig_init(&whole, IDRA_PRESET_BEST, &arm, IDRA_IM_STORAGE_TRAINING);
    idra_agent_placement pl[3];
    uint32_t shipped = 0;
    for (uint32_t k = 0; k < splits[sp].n; k++) {
      rig_init(&nodes[k], IDRA_PRESET_BEST, &arm, IDRA_IM_STORAGE_TRAINING);
      pl[k] = (idra_agent_placement){0, k == splits[sp].phylo_at, k == splits[sp].act_at, 0, 0};
      for (uint32_t i = 0; i < 3; i++) pl[k].modules |= (uint32_t)(splits[sp].owner[i] == k) << i;
      if (splits[sp].view_at != NO_VIEWS && k != splits[sp].view_at)
        shipped |= pl[k].filters_in = idra_agent_filters_read(&nodes[k].ag, &pl[k]) & camera;
    }
    if (splits[sp].view_at != NO_VIEWS) pl[splits[sp].view_at].filters_out = shipped;
    for (uint32_t k = 0; k < splits[sp].n; k++) assert_int_equal(idra_agent_place(&nodes[k].ag, &pl[k]), IDRA_OK);
    if (splits[sp].view_at == NO_VIEWS) {
      /* IM2 reads the joints only: its node computes no gray view, and the saturation only for the
       * phylogenetic module (a saturation-only pass, no gray beside it) */
      assert_int_equal(nodes[1].ag.sense_filters & (1u << IDRA_FILTER_LOGPOLAR_GRAY), 0);
      assert_int_equal(nodes[1].ag.sense_filters & (1u << IDRA_FILTER_LOGPOLAR_SATURATION),
                       splits[sp].phylo_at == 1 ? (1u << IDRA_FILTER_LOGPOLAR_SATURATION) : 0);
    } else {
      /* IM1's node reads the gray view from the links, the camera not at all; the view node computes
       * it although none of its modules reads it */
      assert_int_equal(shipped, 1u << IDRA_FILTER_LOGPOLAR_GRAY);
      assert_int_equal(nodes[1].ag.sense_filters & camera, 0);
      assert_true(nodes[0].ag.sense_filters & (1u << IDRA_FILTER_LOGPOLAR_GRAY));
    }
    idra_motor_output a, b;
    int steps = 0, run_steps = 0;
    while (run_steps < 40) {
      uint32_t ha = world_step(&whole.ag, &arm, &a);
      uint32_t hb = split_step(nodes, splits[sp].n, splits[sp].owner, splits[sp].phylo_at, splits[sp].act_at,
                               splits[sp].view_at, &arm_split, &b);
      assert_int_equal(ha, hb);
      assert_int_equal(nodes[splits[sp].act_at].ag.mode, whole.ag.mode);
      steps++;
      run_steps += whole.ag.mode == IDRA_AGENT_RUN;
      assert_true(steps < 6 * SMALL);
    }
    assert_true(steps > 3 * SMALL); /* two layers and the motor were trained on the way */
    for (uint32_t k = 0; k < splits[sp].n; k++) assert_int_equal(nodes[k].ag.mode, IDRA_AGENT_RUN);
    rig_free(&whole);
    for (uint32_t k = 0; k < splits[sp].n; k++) rig_free(&nodes[k]);
  }
  /* a module bit past the net's modules */
  idra_rng wr;
  idra_rng_seed(&wr, 1, 2);
  toy_arm arm;
  toy_arm_init(&arm, &wr);
  static rig r;
  rig_init(&r, IDRA_PRESET_BEST, &arm, IDRA_IM_STORAGE_TRAINING);
  idra_agent_placement bad = {1u << 3, 1, 1, 0, 0};
  assert_int_equal(idra_agent_place(&r.ag, &bad), IDRA_EINVAL);
  /* the phylogenetic module's saturation cannot come from another node (it runs in idra_agent_sense),
   * a view is not both received and sent, and only a received kind is set */
  idra_agent_placement phylo_in = {1u << 0, 1, 0, 1u << IDRA_FILTER_LOGPOLAR_SATURATION, 0};
  assert_int_equal(idra_agent_place(&r.ag, &phylo_in), IDRA_EINVAL);
  idra_agent_placement both = {1u << 0, 0, 0, 1u << IDRA_FILTER_LOGPOLAR_GRAY, 1u << IDRA_FILTER_LOGPOLAR_GRAY};
  assert_int_equal(idra_agent_place(&r.ag, &both), IDRA_EINVAL);
  idra_agent_placement gray_in = {1u << 0, 0, 0, 1u << IDRA_FILTER_LOGPOLAR_GRAY, 0};
  assert_int_equal(idra_agent_place(&r.ag, &gray_in), IDRA_OK);
  const uint32_t gl = idra_agent_view_len(&r.ag, IDRA_FILTER_LOGPOLAR_GRAY);
  assert_true(gl > 0);
  assert_int_equal(idra_agent_view_set(&r.ag, IDRA_FILTER_LOGPOLAR_GRAY, r.ag.gray, gl - 1), IDRA_EINVAL);
  assert_int_equal(idra_agent_view_set(&r.ag, IDRA_FILTER_LOGPOLAR_SATURATION, r.ag.sat, gl), IDRA_EINVAL);
  assert_int_equal(idra_agent_view_set(&r.ag, IDRA_FILTER_LOGPOLAR_GRAY, r.ag.gray, gl), IDRA_OK);
  assert_int_equal(idra_agent_place(&r.ag, NULL), IDRA_EINVAL);
  rig_free(&r);
}

/* ---- the Motor System alone ---- */

static uint8_t mbuf[4 << 20], wbuf[1 << 20];

static idra_motor_params two_behaviors(void) {
  const idra_s lo[2] = {IDRA_C(-1.0), IDRA_C(-2.0)}, hi[2] = {IDRA_C(1.0), IDRA_C(0.5)};
  idra_motor_behavior_params b = idra_motor_dynamic_params(2, lo, hi, 3, 4, 16);
  idra_motor_params p = idra_motor_default_params(&b, 20, 5);
  p.train_samples = 30;
  idra_motor_behavior_params g;
  memset(&g, 0, sizeof g);
  g.kind = IDRA_MOTOR_GAZE;
  g.n_actuators = 2;
  g.gaze = idra_gaze_default_params();
  p.behaviors[1] = g;
  p.n_behaviors = 2;
  return p;
}

static void motor_modes_and_errors(void **state) {
  (void)state;
  idra_motor_params p = two_behaviors();
  idra_arena a, w;
  assert_int_equal(idra_arena_init(&a, mbuf, sizeof mbuf), IDRA_OK);
  assert_int_equal(idra_arena_init(&w, wbuf, sizeof wbuf), IDRA_OK);
  static idra_motor m;
  size_t need = idra_motor_bytes(&p);
  assert_true(need > 0);
  assert_int_equal(idra_motor_init(&m, &p, &a), IDRA_OK);
  size_t used = a.used;
  assert_true(used <= need);
  idra_arena small;
  assert_int_equal(idra_arena_init(&small, mbuf, used - 1), IDRA_OK);
  assert_int_equal(idra_motor_init(&m, &p, &small), IDRA_ENOMEM);
  assert_int_equal(small.used, 0);
  assert_int_equal(idra_arena_init(&a, mbuf, sizeof mbuf), IDRA_OK);
  idra_motor_params bad = p;
  bad.behaviors[0].lo[1] = bad.behaviors[0].hi[1];
  assert_int_equal(idra_motor_init(&m, &bad, &a), IDRA_EINVAL);
  bad = p;
  bad.behaviors[1].n_actuators = 3;
  assert_int_equal(idra_motor_bytes(&bad), 0);
  assert_int_equal(idra_motor_init(&m, &p, &a), IDRA_OK);
  assert_true(a.used <= need);
  assert_int_equal(m.mode, IDRA_MOTOR_RANDOM);
  assert_int_equal(idra_motor_set_mode(&m, IDRA_MOTOR_RUN), IDRA_ESTATE);
  assert_int_equal(idra_motor_fit(&m, &w), IDRA_ESTATE);

  idra_s x[3] = {0, 0, 0};
  idra_motor_input in = {{x, NULL}, IDRA_C(0.5), IDRA_C(0.2), NULL, 0, 0};
  idra_motor_output out;
  assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
  assert_int_equal(out.n_behaviors, 2);
  assert_int_equal(out.commands[0].kind, IDRA_MOTOR_DYNAMIC);
  assert_int_equal(out.commands[0].samples, 20);
  assert_int_equal(out.commands[0].movement, -1);
  /* the profile is the synthesis of the performed weights */
  idra_s ref[20];
  idra_primitives_synthesize(&m.bank, m.slots[0].weights + 5, ref);
  assert_memory_equal(ref, out.commands[0].profiles + 20, sizeof ref);
  assert_int_equal(out.commands[1].kind, IDRA_MOTOR_GAZE);
  assert_true(out.commands[1].targets[0] >= IDRA_NAO_HEAD_YAW_MIN && out.commands[1].targets[0] <= IDRA_NAO_HEAD_YAW_MAX);

  assert_int_equal(idra_motor_set_mode(&m, IDRA_MOTOR_COLLECT), IDRA_OK);
  idra_motor_input none = {{NULL, NULL}, 0, 0, NULL, 0, 0};
  assert_int_equal(idra_motor_step(&m, &none, &out), IDRA_EINVAL);
  idra_rng r;
  idra_rng_seed(&r, 9, 9);
  for (uint32_t k = 0; k < 40; k++) {
    for (int j = 0; j < 3; j++) x[j] = idra_rng_uniform(&r, 0, IDRA_ONE);
    assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
    uint32_t c, q;
    idra_motor_progress(&m, &c, &q);
    assert_int_equal(c, k + 1 < 30 ? k + 1 : 30);
    assert_int_equal(q, 30);
  }
  assert_true(idra_motor_collect_done(&m));
  idra_arena tiny;
  assert_int_equal(idra_arena_init(&tiny, wbuf, 16), IDRA_OK);
  assert_int_equal(idra_motor_fit(&m, &tiny), IDRA_ENOMEM);
  assert_int_equal(m.mode, IDRA_MOTOR_COLLECT);
  assert_int_equal(idra_motor_fit(&m, &w), IDRA_OK);
  assert_int_equal(w.used, 0);
  assert_int_equal(m.mode, IDRA_MOTOR_RUN);
  assert_int_equal(m.slots[0].clusters.count, 4);
  for (int k = 0; k < 25; k++) {
    for (int j = 0; j < 3; j++) x[j] = idra_rng_uniform(&r, 0, IDRA_ONE);
    assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
    uint32_t nearest;
    assert_int_equal(idra_kmeans_nearest(&m.slots[0].clusters, x, &nearest, NULL), IDRA_OK);
    assert_int_equal(out.commands[0].motor_state, (int32_t)nearest);
    assert_memory_equal(m.slots[0].weights, idra_behavior_movement(&m.slots[0].table, (uint32_t)out.commands[0].movement),
                        10 * sizeof(idra_s));
  }
  /* the reward source: phylogenetic for this behavior now */
  m.params.behaviors[0].reward = IDRA_SIGNAL_PHYLOGENETIC;
  int32_t st = out.commands[0].motor_state, mv = out.commands[0].movement;
  assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
  uint32_t visits;
  assert_true(idra_behavior_cell(&m.slots[0].table, (uint32_t)st, (uint32_t)mv, &visits) == IDRA_C(0.2) ||
              m.slots[0].table.params.cell_rule == IDRA_CELL_MEAN);

  /* a movement after which the arm did not move is credited 0 (motor.h) */
  assert_int_equal(m.slots[0].table.params.cell_rule, IDRA_CELL_LATEST);
  idra_s joints[2] = {IDRA_C(0.1), IDRA_C(-0.2)};
  in.joints = joints;
  in.n_joints = 2;
  const uint32_t stills = m.slots[0].stills;
  assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK); /* the readings at this command */
  assert_int_equal(m.slots[0].stills, stills);
  for (int k = 0; k < 3; k++) {
    st = out.commands[0].motor_state, mv = out.commands[0].movement;
    /* k 0: no move; 1: within the tolerance (still); 2: moved */
    if (k == 1) joints[1] = idra_add(joints[1], idra_div_int(m.params.behaviors[0].still_tolerance, 2));
    if (k == 2) joints[0] = idra_add(joints[0], IDRA_C(0.01));
    assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
    assert_int_equal(m.slots[0].stills, stills + (uint32_t)(k < 2 ? k + 1 : 2));
    assert_true(idra_behavior_cell(&m.slots[0].table, (uint32_t)st, (uint32_t)mv, NULL) ==
                (k < 2 ? 0 : IDRA_C(0.2)));
  }
  in.n_joints = 1; /* actuator 1 unread: no readings, the signal is credited */
  st = out.commands[0].motor_state, mv = out.commands[0].movement;
  assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
  assert_int_equal(m.slots[0].q_valid, 0);
  assert_true(idra_behavior_cell(&m.slots[0].table, (uint32_t)st, (uint32_t)mv, NULL) == IDRA_C(0.2));
  in.n_joints = 2;
  assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK); /* readings held for the saved state */
  assert_int_equal(m.slots[0].q_valid, 1);

  /* save / load round trip and the load errors */
  size_t n = idra_motor_save_bytes(&m), len;
  uint8_t *blob = malloc(n);
  assert_int_equal(idra_motor_save(&m, blob, n - 1, &len), IDRA_ENOMEM);
  assert_int_equal(idra_motor_save(&m, blob, n, &len), IDRA_OK);
  assert_int_equal(len, n);
  static idra_motor m2;
  idra_arena a2;
  static uint8_t m2buf[4 << 20];
  assert_int_equal(idra_arena_init(&a2, m2buf, sizeof m2buf), IDRA_OK);
  assert_int_equal(idra_motor_init(&m2, &p, &a2), IDRA_OK);
  m2.params.behaviors[0].reward = IDRA_SIGNAL_PHYLOGENETIC;
  assert_int_equal(idra_motor_load(&m2, blob, n - 1), IDRA_ECORRUPT);
  blob[8] ^= 1; /* scalar kind */
  assert_int_equal(idra_motor_load(&m2, blob, n), IDRA_EMISMATCH);
  blob[8] ^= 1;
  blob[0] ^= 1;
  assert_int_equal(idra_motor_load(&m2, blob, n), IDRA_ECORRUPT);
  blob[0] ^= 1;
  assert_int_equal(m2.mode, IDRA_MOTOR_RANDOM);
  assert_int_equal(idra_motor_load(&m2, blob, n), IDRA_OK);
  assert_int_equal(m2.mode, IDRA_MOTOR_RUN);
  for (int k = 0; k < 20; k++) {
    idra_motor_output o1, o2;
    for (int j = 0; j < 3; j++) x[j] = idra_rng_uniform(&r, 0, IDRA_ONE);
    assert_int_equal(idra_motor_step(&m, &in, &o1), IDRA_OK);
    assert_int_equal(idra_motor_step(&m2, &in, &o2), IDRA_OK);
    assert_int_equal(o1.commands[0].movement, o2.commands[0].movement);
    assert_memory_equal(o1.commands[0].profiles, o2.commands[0].profiles, 40 * sizeof(idra_s));
    assert_memory_equal(o1.commands[1].targets, o2.commands[1].targets, sizeof o1.commands[1].targets);
  }
  /* a state of other sizes */
  idra_motor_params p3 = p;
  p3.behaviors[0].n_clusters = 5;
  static idra_motor m3;
  assert_int_equal(idra_arena_init(&a2, m2buf, sizeof m2buf), IDRA_OK);
  assert_int_equal(idra_motor_init(&m3, &p3, &a2), IDRA_OK);
  free(blob);
  n = idra_motor_save_bytes(&m); /* the tables grew meanwhile */
  blob = malloc(n);
  assert_int_equal(idra_motor_save(&m, blob, n, &len), IDRA_OK);
  assert_int_equal(idra_motor_load(&m3, blob, len), IDRA_EMISMATCH);
  free(blob);
  /* presets reach the behavior's params */
  idra_motor_behavior_params bp = p.behaviors[0];
  idra_motor_apply_preset(&bp, idra_motor_preset_get(IDRA_PRESET_BEST));
  assert_int_equal(bp.state_source, IDRA_STATE_JOINTS);
  assert_int_equal(bp.n_clusters, 25);
  assert_int_equal(bp.reward, IDRA_SIGNAL_PHYLOGENETIC);
  assert_int_equal(bp.policy.explore, IDRA_EXPLORE_COUNTED);
  assert_true(bp.policy.discount == IDRA_C(0.3) && bp.policy.growth == IDRA_C(1));
  assert_int_equal(bp.policy.unrewarded, IDRA_UNREWARDED_ALWAYS);
  assert_int_equal(bp.policy.cell_rule, IDRA_CELL_MEAN);
}

/* Behaviors on different nodes: each dynamic behavior draws from its own
 * generator, so a motor that steps behavior 0 only and one that steps the
 * others give, behavior by behavior, the whole motor's commands, through
 * random movements, collection, the cluster fit (k-means++ draws) and
 * running. A placed motor's state saved mid-run continues the same; a
 * version-2 state (one generator, read into the first dynamic behavior's)
 * still loads. */
static void behaviors_split_over_motors_draw_as_one(void **state) {
  (void)state;
  idra_motor_params p = two_behaviors();
  p.behaviors[2] = p.behaviors[0]; /* a second dynamic behavior after the gaze */
  p.behaviors[2].n_clusters = 3;
  p.n_behaviors = 3;
  static idra_motor whole, left, right, again;
  static uint8_t buf[4][1 << 20], wb[1 << 18];
  idra_arena a[4], w;
  for (int k = 0; k < 3; k++) assert_int_equal(idra_arena_init(&a[k], buf[k], sizeof buf[k]), IDRA_OK);
  assert_int_equal(idra_arena_init(&w, wb, sizeof wb), IDRA_OK);
  assert_int_equal(idra_motor_init(&whole, &p, &a[0]), IDRA_OK);
  assert_int_equal(idra_motor_init(&left, &p, &a[1]), IDRA_OK);
  assert_int_equal(idra_motor_init(&right, &p, &a[2]), IDRA_OK);
  assert_int_equal(idra_motor_set_local(&left, 1u), IDRA_OK);
  assert_int_equal(idra_motor_set_local(&right, 6u), IDRA_OK);
  assert_int_equal(idra_motor_set_local(&right, 8u), IDRA_EINVAL); /* no behavior 3 */
  assert_true(idra_motor_dynamic_here(&left) && idra_motor_dynamic_here(&right));
  idra_motor *parts[2] = {&left, &right};
  idra_rng r;
  idra_rng_seed(&r, 4, 4);
  idra_s x[3];
  idra_motor_input in = {{x, NULL, x}, IDRA_C(0.5), IDRA_C(0.3), NULL, 0, 0};
  for (int t = 0; t < 150; t++) {
    if (t == 10)
      for (int k = 0; k < 3; k++) assert_int_equal(idra_motor_set_mode(k ? parts[k - 1] : &whole, IDRA_MOTOR_COLLECT), IDRA_OK);
    if (whole.mode == IDRA_MOTOR_COLLECT && idra_motor_collect_done(&whole)) {
      assert_int_equal(idra_motor_fit(&whole, &w), IDRA_OK);
      for (int k = 0; k < 2; k++) {
        assert_true(idra_motor_collect_done(parts[k]));
        assert_int_equal(idra_motor_fit(parts[k], &w), IDRA_OK);
      }
    }
    for (int j = 0; j < 3; j++) x[j] = idra_rng_uniform(&r, 0, IDRA_ONE);
    idra_motor_output o, ol, orr;
    assert_int_equal(idra_motor_step(&whole, &in, &o), IDRA_OK);
    assert_int_equal(idra_motor_step(&left, &in, &ol), IDRA_OK);
    assert_int_equal(idra_motor_step(&right, &in, &orr), IDRA_OK);
    for (uint32_t b = 0; b < 3; b++) {
      const idra_motor_command *mine = b == 0 ? &ol.commands[b] : &orr.commands[b];
      const idra_motor_command *other = b == 0 ? &orr.commands[b] : &ol.commands[b];
      assert_true(o.commands[b].here && mine->here && !other->here);
      assert_int_equal(mine->movement, o.commands[b].movement);
      if (b == 1) assert_memory_equal(mine->targets, o.commands[b].targets, sizeof mine->targets);
      else assert_memory_equal(mine->profiles, o.commands[b].profiles, 2 * 20 * sizeof(idra_s));
    }
    if (t == 120) { /* running: the right part's state, saved and loaded into a fresh part */
      assert_int_equal(right.mode, IDRA_MOTOR_RUN);
      size_t len = idra_motor_save_bytes(&right);
      uint8_t *blob = malloc(len);
      assert_int_equal(idra_motor_save(&right, blob, len, NULL), IDRA_OK);
      assert_int_equal(idra_arena_init(&a[3], buf[3], sizeof buf[3]), IDRA_OK);
      assert_int_equal(idra_motor_init(&again, &p, &a[3]), IDRA_OK);
      assert_int_equal(idra_motor_load(&again, blob, len), IDRA_ECORRUPT); /* behavior 0 runs with no clusters */
      assert_int_equal(idra_motor_set_local(&again, 6u), IDRA_OK);
      assert_int_equal(idra_motor_load(&again, blob, len), IDRA_OK);
      free(blob);
    }
    if (t > 120) { /* it goes on as the right part does */
      idra_motor_output og;
      assert_int_equal(idra_motor_step(&again, &in, &og), IDRA_OK);
      assert_int_equal(og.commands[2].movement, orr.commands[2].movement);
      assert_memory_equal(og.commands[2].profiles, orr.commands[2].profiles, 2 * 20 * sizeof(idra_s));
    }
  }
  assert_int_equal(right.mode, IDRA_MOTOR_RUN);
  assert_true(right.slots[2].table.n_movements > 0 && left.slots[0].table.n_movements > 0);
  assert_int_equal(idra_motor_set_local(&right, 7u), IDRA_ESTATE); /* behavior 0 has no clusters here */
  assert_int_equal(right.local, 6u);

  /* version 2 (one generator in the header): with one dynamic behavior its bytes are version 3's */
  p = two_behaviors();
  static idra_motor one, two;
  assert_int_equal(idra_arena_init(&a[0], buf[0], sizeof buf[0]), IDRA_OK);
  assert_int_equal(idra_arena_init(&a[1], buf[1], sizeof buf[1]), IDRA_OK);
  assert_int_equal(idra_motor_init(&one, &p, &a[0]), IDRA_OK);
  assert_int_equal(idra_motor_init(&two, &p, &a[1]), IDRA_OK);
  idra_motor_output o1, o2;
  for (int t = 0; t < 5; t++) assert_int_equal(idra_motor_step(&one, &in, &o1), IDRA_OK);
  size_t len = idra_motor_save_bytes(&one);
  uint8_t *blob = malloc(len);
  assert_int_equal(idra_motor_save(&one, blob, len, NULL), IDRA_OK);
  assert_int_equal(blob[4], 3);
  blob[4] = 2;
  assert_int_equal(idra_motor_load(&two, blob, len), IDRA_OK);
  blob[4] = 1; /* older ones are refused */
  assert_int_equal(idra_motor_load(&two, blob, len), IDRA_EMISMATCH);
  free(blob);
  assert_int_equal(idra_motor_step(&one, &in, &o1), IDRA_OK);
  assert_int_equal(idra_motor_step(&two, &in, &o2), IDRA_OK);
  assert_memory_equal(o1.commands[0].profiles, o2.commands[0].profiles, 2 * 20 * sizeof(idra_s));
}

/* A returning gaze walk (return_gain > 0) saves the view it would return
 * to: a motor loaded mid-walk continues with the same targets, and a kept
 * signal outside [0, 1] is refused as corrupt. */
static void returning_gaze_saves_its_kept_view(void **state) {
  (void)state;
  idra_motor_params p = idra_motor_default_params(NULL, 20, 5);
  memset(&p.behaviors[0], 0, sizeof p.behaviors[0]);
  p.behaviors[0].kind = IDRA_MOTOR_GAZE;
  p.behaviors[0].n_actuators = 2;
  p.behaviors[0].gaze = idra_gaze_default_params();
  p.behaviors[0].gaze.return_gain = IDRA_C(3);
  p.n_behaviors = 1;
  static idra_motor m, m2;
  idra_arena a, a2;
  static uint8_t buf2[1 << 16];
  assert_int_equal(idra_arena_init(&a, mbuf, sizeof mbuf), IDRA_OK);
  assert_int_equal(idra_arena_init(&a2, buf2, sizeof buf2), IDRA_OK);
  assert_int_equal(idra_motor_init(&m, &p, &a), IDRA_OK);
  assert_int_equal(idra_motor_init(&m2, &p, &a2), IDRA_OK);
  idra_motor_input in;
  memset(&in, 0, sizeof in);
  idra_motor_output out, out2;
  for (int t = 0; t < 50; t++) { /* a learned signal that comes and goes, no instinct */
    in.learned = in.relevant = IDRA_C(0.1) * (t % 9);
    assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
  }
  assert_true(m.slots[0].gaze.has_kept);
  uint8_t blob[256];
  size_t len;
  assert_int_equal(idra_motor_save(&m, blob, sizeof blob, &len), IDRA_OK);
  assert_int_equal(len, idra_motor_save_bytes(&m));
  assert_int_equal(idra_motor_load(&m2, blob, len), IDRA_OK);
  for (int t = 0; t < 200; t++) {
    in.learned = in.relevant = IDRA_C(0.1) * (t % 7);
    assert_int_equal(idra_motor_step(&m, &in, &out), IDRA_OK);
    assert_int_equal(idra_motor_step(&m2, &in, &out2), IDRA_OK);
    assert_memory_equal(out.commands[0].targets, out2.commands[0].targets, sizeof out.commands[0].targets);
  }
  /* the kept learned signal is the blob's last scalar */
  assert_int_equal(idra_motor_save(&m, blob, sizeof blob, &len), IDRA_OK);
  idra_s over = IDRA_ONE + 1;
  memcpy(blob + len - sizeof over, &over, sizeof over);
  assert_int_equal(idra_motor_load(&m2, blob, len), IDRA_ECORRUPT);
}

static void agent_bad_descriptions(void **state) {
  (void)state;
  idra_rng wr;
  idra_rng_seed(&wr, 1, 2);
  toy_arm arm;
  toy_arm_init(&arm, &wr);
  exp2_desc d;
  small_desc(&d, IDRA_PRESET_FAITHFUL, &arm);
  size_t bytes;
  exp2_desc e = d;
  e.agent.net.modules = e.modules;
  e.agent.motor.behaviors[0].state_dim = 4; /* IA state is 10 long */
  assert_int_equal(idra_agent_bytes(&e.agent, IDRA_IM_STORAGE_RUN, &bytes), IDRA_EINVAL);
  e = d;
  e.agent.net.modules = e.modules;
  e.agent.filters |= 1u << IDRA_FILTER_CARTESIAN_RGB;
  assert_int_equal(idra_agent_bytes(&e.agent, IDRA_IM_STORAGE_RUN, &bytes), IDRA_EINVAL);
  e = d;
  e.agent.net.modules = e.modules;
  e.modules[2].inputs[0].len = 9; /* wrong link length: the net's validation */
  idra_agent ag;
  static uint8_t buf[1 << 16];
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, buf, sizeof buf), IDRA_OK);
  idra_net_error err;
  assert_int_not_equal(idra_agent_init(&ag, &e.agent, IDRA_IM_STORAGE_RUN, &a, NULL, &err), IDRA_OK);
  assert_int_equal(err.kind, IDRA_NET_ERR_DIMENSION);
  assert_int_equal(err.module, 2);
  d.agent.net.modules = d.modules;
  assert_int_equal(idra_agent_init(&ag, &d.agent, IDRA_IM_STORAGE_RUN, &a, NULL, NULL), IDRA_ENOMEM);
  assert_int_equal(a.used, 0);
  /* a gaze-only motor has nothing to fit: the workspace is the net's training scratch alone */
  e = d;
  e.agent.net.modules = e.modules;
  idra_motor_behavior_params g;
  memset(&g, 0, sizeof g);
  g.kind = IDRA_MOTOR_GAZE;
  g.n_actuators = 2;
  g.gaze = idra_gaze_default_params();
  e.agent.motor.behaviors[0] = g;
  e.agent.motor.n_behaviors = 1;
  assert_int_equal(idra_motor_fit_bytes(&e.agent.motor), 0);
  size_t ws, with_arm;
  assert_int_equal(idra_agent_workspace_bytes(&e.agent, &ws), IDRA_OK);
  assert_true(ws > 0); /* the ICA's training scratch */
  assert_int_equal(idra_agent_workspace_bytes(&d.agent, &with_arm), IDRA_OK);
  assert_true(ws <= with_arm);
  e.agent.motor.behaviors[0].n_actuators = 3; /* a gaze drives exactly two actuators */
  assert_int_equal(idra_agent_workspace_bytes(&e.agent, &ws), IDRA_EINVAL);
  /* no workspace: training cannot run */
  static rig r;
  rig_init(&r, IDRA_PRESET_FAITHFUL, &arm, IDRA_IM_STORAGE_TRAINING);
  r.ag.workspace = NULL;
  idra_motor_output out;
  toy_arm_render(&arm, frame);
  idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
  idra_agent_input in = {&img, arm.q}, no_image = {NULL, arm.q};
  assert_int_equal(idra_agent_step(&r.ag, &no_image, &out), IDRA_EINVAL);
  int rc = IDRA_OK;
  for (int k = 0; k < SMALL && rc == IDRA_OK; k++) rc = idra_agent_step(&r.ag, &in, &out);
  assert_int_equal(rc, IDRA_ESTATE);
  rig_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(modes_and_progress),
      cmocka_unit_test(save_load_continues),
      cmocka_unit_test(training_cut_short_resumes_exactly),
      cmocka_unit_test(motor_modes_and_errors),
      cmocka_unit_test(returning_gaze_saves_its_kept_view),
      cmocka_unit_test(agent_bad_descriptions),
      cmocka_unit_test(split_agent_commands_are_identical),
      cmocka_unit_test(behaviors_split_over_motors_draw_as_one),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

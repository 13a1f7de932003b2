#include "engine.h"
#include "placement.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra/arena.h"
#include "idra/status.h"

#define SLACK 64 /* alignment slack per allocation */

const key_name engine_mode_names[] = {{"auto", ENGINE_AUTO},   {"train-net", ENGINE_TRAIN_NET},
                                      {"train-motor", ENGINE_TRAIN_MOTOR}, {"run", ENGINE_RUN},
                                      {"random", ENGINE_RANDOM}, {NULL, 0}};

static int fail(char *why, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *why, size_t n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (why && n) vsnprintf(why, n, fmt, ap);
  va_end(ap);
  return -1;
}

/* ---- configuration -> core parameters ----
 * The configuration holds the library's parameter structs already (the key
 * tables parse into them); this adds what spans sections: which filter
 * serves each kind, the module descriptions with their links and seeds, the
 * actuators' limits and the motor seeds. */

/* Which robot filter provides each filter kind the agent computes. */
static int pick_filters(const cfg_all *cfg, int of_kind[IDRA_FILTER_KIND_COUNT], char *why, size_t n) {
  const cfg_robot *r = &cfg->robot;
  const cfg_net *net = &cfg->net;
  for (int k = 0; k < IDRA_FILTER_KIND_COUNT; k++) of_kind[k] = -1;
  int used[CFG_MAX_FILTERS] = {0};
  for (int i = 0; i < net->n_instincts; i++) used[r->instincts[net->instincts[i]].filter] = 1;
  for (int m = 0; m < net->n_modules; m++)
    for (int j = 0; j < net->modules[m].n_inputs; j++)
      if (!net->modules[m].inputs[j].is_module) used[net->modules[m].inputs[j].index] = 1;
  for (int b = 0; b < net->n_behaviors; b++) {
    const cfg_robot_behavior *rb = &r->behaviors[net->behaviors[b].robot_behavior];
    /* a dynamic behavior's joints: its state (JOINTS) and the still-movement rule (motor.h) */
    if (rb->kind == PARAM_BEHAVIOR_DYNAMIC && rb->joints_filter >= 0) used[rb->joints_filter] = 1;
  }
  for (int i = 0; i < r->n_filters; i++) {
    if (!used[i]) continue;
    int k = r->filters[i].kind;
    if (of_kind[k] >= 0)
      return fail(why, n, "the net uses [filter %s] and [filter %s], both %s: one filter per kind", r->filters[of_kind[k]].name,
                  r->filters[i].name, cfg_filter_kind_name(k));
    of_kind[k] = i;
  }
  int g = of_kind[IDRA_FILTER_LOGPOLAR_GRAY], s = of_kind[IDRA_FILTER_LOGPOLAR_SATURATION];
  if (g >= 0 && s >= 0) {
    const cfg_filter *a = &r->filters[g], *b = &r->filters[s];
    const idra_logpolar_params *ga = &a->lp.geometry, *gb = &b->lp.geometry;
    if (a->sensor != b->sensor || ga->rings != gb->rings || ga->wedges != gb->wedges || ga->r_inner != gb->r_inner ||
        ga->r_outer != gb->r_outer)
      return fail(why, n, "[filter %s] and [filter %s] must share sensor and geometry (one log-polar map)", a->name, b->name);
  }
  return 0;
}

static void module_desc(const cfg_all *cfg, int i, idra_net_module_desc *d) {
  const cfg_module *m = &cfg->net.modules[i];
  const cfg_robot *r = &cfg->robot;
  memset(d, 0, sizeof *d);
  d->name = m->name;
  d->layer = (uint32_t)m->layer;
  d->n_inputs = (uint32_t)m->n_inputs;
  for (int j = 0; j < m->n_inputs; j++) {
    const cfg_input *in = &m->inputs[j];
    d->inputs[j].from = in->is_module ? IDRA_NET_FROM_MODULE : IDRA_NET_FROM_FILTER;
    d->inputs[j].index = in->is_module ? (uint32_t)in->index : (uint32_t)r->filters[in->index].kind;
    d->inputs[j].len = (uint32_t)in->len;
    d->inputs[j].feedback = (uint8_t)in->feedback;
  }
  d->n_signals = (uint32_t)m->n_signals;
  for (int j = 0; j < m->n_signals; j++) {
    d->signals[j].module = (uint32_t)m->signals[j];
    d->signals[j].feedback = (uint8_t)m->signal_feedback[j];
  }
  d->params = m->p;
  d->params.input_dim = (uint32_t)m->dim;
  d->params.ica.seed = cfg->net.seed * 1000u + (uint64_t)i + 1;
  d->params.hebbian = cfg->net.agent.hebbian; /* the agent's one source ([net] hebbian or the preset) */
}

static const char *NET_ERRORS[] = {"none", "module count", "layer", "duplicate name", "input count", "unknown filter",
                                   "unknown module", "dimension", "feedback from a filter", "backward link", "cycle",
                                   "module parameters", "output"};

static int net_error(const cfg_all *cfg, const idra_net_error *err, int rc, char *why, size_t n) {
  const char *mod = err->module != IDRA_NET_NONE && err->module < (uint32_t)cfg->net.n_modules
                        ? cfg->net.modules[err->module].name
                        : "-";
  return fail(why, n, "the network does not bind: %s at [module %s] (%s)",
              err->kind <= IDRA_NET_ERR_OUTPUT ? NET_ERRORS[err->kind] : "?", mod, idra_strerror(rc));
}

/* Position of robot actuator `act` in the joint_vector filter, -1. */
static int joint_index(const cfg_filter *f, int act) {
  for (int j = 0; j < f->n_joints; j++)
    if (f->joint_actuator[j] == act) return j;
  return -1;
}

int engine_desc_build(const cfg_all *cfg, idra_net_module_desc *md, idra_agent_desc *d, int of_kind[IDRA_FILTER_KIND_COUNT],
                      int net_behavior[IDRA_MOTOR_MAX_BEHAVIORS], int *n_dynamic, char *why, size_t n) {
  const cfg_robot *r = &cfg->robot;
  const cfg_net *net = &cfg->net;
  memset(d, 0, sizeof *d);
  if (pick_filters(cfg, of_kind, why, n)) return -1;
  for (int k = 0; k < IDRA_FILTER_KIND_COUNT; k++) {
    if (of_kind[k] < 0 || k == IDRA_FILTER_CARTESIAN_RGB) continue;
    const cfg_filter *f = &r->filters[of_kind[k]];
    d->filters |= 1u << k;
    if (k == IDRA_FILTER_LOGPOLAR_SPECTRUM) d->spectrum = f->lp;
    else if (k == IDRA_FILTER_LOGPOLAR_GRAY || (k == IDRA_FILTER_LOGPOLAR_SATURATION && of_kind[IDRA_FILTER_LOGPOLAR_GRAY] < 0))
      d->logpolar = f->lp.geometry;
    else if (k == IDRA_FILTER_JOINT_VECTOR) {
      d->n_joints = (uint32_t)f->n_joints;
      for (int j = 0; j < f->n_joints; j++) {
        d->joint_lo[j] = idra_from_double(r->actuators[f->joint_actuator[j]].min);
        d->joint_hi[j] = idra_from_double(r->actuators[f->joint_actuator[j]].max);
      }
    }
  }
  if (!(d->filters & ((1u << IDRA_FILTER_LOGPOLAR_GRAY) | (1u << IDRA_FILTER_LOGPOLAR_SATURATION))))
    d->logpolar = idra_logpolar_default_params(160, 120);
  /* the phylogenetic module */
  d->phylogenetic = net->phylogenetic;
  d->phylogenetic.count = (uint32_t)net->n_instincts;
  for (int i = 0; i < net->n_instincts; i++) d->phylogenetic.instincts[i] = r->instincts[net->instincts[i]].p;
  /* the network; the agent has one Hebbian source for every module */
  for (int i = 0; i < net->n_modules; i++) module_desc(cfg, i, &md[i]);
  d->net.n_modules = (uint32_t)net->n_modules;
  d->net.modules = md;
  d->net.output = (uint32_t)net->output;
  for (int i = 0; i < r->n_filters; i++) {
    const cfg_filter *f = &r->filters[i];
    if (f->kind != IDRA_FILTER_CARTESIAN_RGB) d->net.filter_len[f->kind] = (uint32_t)f->len;
  }
  d->hebbian = net->agent.hebbian;
  /* the Motor System */
  idra_motor_params *mp = &d->motor;
  *mp = idra_motor_default_params(NULL, IDRA_PRIMITIVES_DEFAULT_SAMPLES, net->seed * 7919u + 17u);
  int first_dyn = -1, gaze_slot = -1;
  *n_dynamic = 0;
  if (net->n_behaviors > IDRA_MOTOR_MAX_BEHAVIORS) return fail(why, n, "more than %d behaviors", IDRA_MOTOR_MAX_BEHAVIORS);
  for (int b = 0; b < net->n_behaviors; b++) {
    const cfg_net_behavior *nb = &net->behaviors[b];
    const cfg_robot_behavior *rb = &r->behaviors[nb->robot_behavior];
    idra_motor_behavior_params *mb = &mp->behaviors[mp->n_behaviors];
    net_behavior[mp->n_behaviors] = b;
    if (rb->kind == PARAM_BEHAVIOR_GAZE) {
      if (nb->signal_module != net->output)
        return fail(why, n, "[behavior %s] signal: the gaze walks on the network output's relevant signal; set it to the output module",
                    nb->name);
      memset(mb, 0, sizeof *mb);
      mb->kind = IDRA_MOTOR_GAZE;
      if (gaze_slot < 0) gaze_slot = (int)mp->n_behaviors;
      mb->n_actuators = 2, mb->actuators[0] = 0, mb->actuators[1] = 1;
      for (int a = 0; a < 2; a++) {
        mb->lo[a] = idra_from_double(r->actuators[rb->actuators[a]].min);
        mb->hi[a] = idra_from_double(r->actuators[rb->actuators[a]].max);
      }
      mb->gaze = nb->gaze;
    } else {
      if (rb->joints_filter < 0)
        return fail(why, n, "[behavior %s] needs a joints_filter (the arm state and the still-movement rule)", rb->name);
      const cfg_filter *jf = &r->filters[rb->joints_filter];
      if (first_dyn < 0) {
        first_dyn = b;
        mp->primitives = rb->primitives;
        mp->train_samples = nb->training.train_samples, mp->kmeans_max_iter = nb->training.kmeans_max_iter;
      } else {
        const cfg_robot_behavior *r0 = &r->behaviors[net->behaviors[first_dyn].robot_behavior];
        const cfg_net_behavior *n0 = &net->behaviors[first_dyn];
        if (memcmp(&r0->primitives, &rb->primitives, sizeof rb->primitives) ||
            n0->training.train_samples != nb->training.train_samples ||
            n0->training.kmeans_max_iter != nb->training.kmeans_max_iter)
          return fail(why, n, "[behavior %s] and [behavior %s]: dynamic behaviors share one primitive bank and motor training "
                      "(primitives_*, train_samples, kmeans_max_iter must agree)", rb->name, r0->name);
      }
      *mb = nb->motor;
      mb->kind = IDRA_MOTOR_DYNAMIC;
      mb->n_actuators = (uint32_t)rb->n_actuators;
      for (int a = 0; a < rb->n_actuators; a++) {
        int j = joint_index(jf, rb->actuators[a]);
        if (j < 0)
          return fail(why, n, "[behavior %s]: actuator %s is not in its joints_filter %s", rb->name,
                      r->actuators[rb->actuators[a]].name, jf->name);
        mb->actuators[a] = (uint32_t)j; /* the agent indexes the joint vector */
        mb->lo[a] = idra_from_double(r->actuators[rb->actuators[a]].min);
        mb->hi[a] = idra_from_double(r->actuators[rb->actuators[a]].max);
      }
      mb->state_dim = (uint32_t)nb->state_dim;
      mb->state_module = mb->state_source == IDRA_STATE_MODULE ? (uint32_t)nb->state_module : 0;
      (*n_dynamic)++;
    }
    mp->n_behaviors++;
  }
  if (mp->n_behaviors == 0) return fail(why, n, "the net uses no behavior");
  /* The motor seeds gaze behavior i with seed ^ (0x9e3779b97f4a7c15 (i + 1))
   * (motor.c): choose the seed so that the first gaze walk draws from
   * net.seed * 7919 + 17, the stream experiment 1's results were measured with. */
  if (gaze_slot >= 0) mp->seed ^= 0x9e3779b97f4a7c15ull * (uint64_t)(gaze_slot + 1);
  return 0;
}

int engine_sizes_get(const cfg_all *cfg, engine_sizes *sz, char *why, size_t n) {
  memset(sz, 0, sizeof *sz);
  static idra_net_module_desc md[IDRA_NET_MAX_MODULES];
  idra_agent_desc d;
  int of_kind[IDRA_FILTER_KIND_COUNT], nb[IDRA_MOTOR_MAX_BEHAVIORS], ndyn;
  if (engine_desc_build(cfg, md, &d, of_kind, nb, &ndyn, why, n)) return -1;
  idra_net_desc nd = d.net;
  idra_net_error err;
  int rc = idra_net_validate(&nd, &err);
  if (rc != IDRA_OK) return net_error(cfg, &err, rc, why, n);
  if (idra_net_bytes(&nd, IDRA_IM_STORAGE_RUN, &sz->net_run) != IDRA_OK ||
      idra_net_bytes(&nd, IDRA_IM_STORAGE_TRAINING, &sz->net_train) != IDRA_OK)
    return fail(why, n, "the network's sizes overflow");
  rc = idra_agent_bytes(&d, IDRA_IM_STORAGE_TRAINING, &sz->agent);
  if (rc == IDRA_OK) rc = idra_agent_workspace_bytes(&d, &sz->workspace);
  if (rc != IDRA_OK)
    return fail(why, n, "the agent (filters, instincts, behaviors) is refused by the core: %s", idra_strerror(rc));
  sz->filters = sz->agent - sz->net_train - idra_motor_bytes(&d.motor);
  sz->total = sz->agent + sz->workspace + 4 * SLACK;
  return 0;
}

/* A stream per gaze behavior (99 + k for the k-th: the first draws what the engine's one stream drew),
 * so gazes on different nodes of a placed net draw as in one process. */
static void seed_training_gazes(engine *e) {
  for (uint32_t b = 0, k = 0; b < e->desc.motor.n_behaviors; b++)
    if (e->desc.motor.behaviors[b].kind == IDRA_MOTOR_GAZE) idra_rng_seed(&e->train_rng[b], e->cfg->net.seed, 99 + k++);
}

int engine_init(engine *e, const cfg_all *cfg, char *why, size_t n) {
  memset(e, 0, sizeof *e);
  e->cfg = cfg;
  const cfg_net *net = &cfg->net;
  engine_sizes sz;
  if (engine_sizes_get(cfg, &sz, why, n)) return -1;
  if (sz.total > (size_t)(net->arena_mb * 1048576.0))
    return fail(why, n, "needs %.1f MB, more than [net] arena_mb = %g", (double)sz.total / 1048576.0, net->arena_mb);
  if (engine_desc_build(cfg, e->mdesc, &e->desc, e->filter_of_kind, e->net_behavior, &e->n_dynamic, why, n)) return -1;
  e->buf = malloc(sz.total);
  if (!e->buf) return fail(why, n, "cannot allocate %zu bytes", sz.total);
  e->buf_size = sz.total;
  size_t main_size = sz.agent + 2 * SLACK;
  if (idra_arena_init(&e->arena, e->buf, main_size) != IDRA_OK ||
      idra_arena_init(&e->ws, e->buf + main_size, sz.total - main_size) != IDRA_OK)
    return fail(why, n, "arena");
  idra_net_error err;
  memset(&err, 0, sizeof err);
  int rc = idra_agent_init(&e->ag, &e->desc, IDRA_IM_STORAGE_TRAINING, &e->arena, &e->ws, &err);
  if (rc != IDRA_OK) {
    if (err.kind != IDRA_NET_ERR_NONE) return net_error(cfg, &err, rc, why, n);
    return fail(why, n, "the agent is refused by the core: %s", idra_strerror(rc));
  }
  seed_training_gazes(e);
  return 0;
}

void engine_free(engine *e) {
  free(e->buf);
  e->buf = NULL;
}

engine_mode engine_mode_get(const engine *e) {
  switch (e->ag.mode) {
  case IDRA_AGENT_TRAIN_NET: return ENGINE_TRAIN_NET;
  case IDRA_AGENT_TRAIN_MOTOR: return e->n_dynamic ? ENGINE_TRAIN_MOTOR : ENGINE_RUN;
  default: return ENGINE_RUN;
  }
}

int engine_set_random(engine *e, char *why, size_t n) {
  if (!idra_net_trained(&e->ag.net)) return fail(why, n, "the random baseline needs a trained network");
  int rc = idra_motor_set_mode(&e->ag.motor, IDRA_MOTOR_RANDOM);
  if (rc != IDRA_OK) return fail(why, n, "motor: %s", idra_strerror(rc));
  /* RUN: the agent trains nothing more; its motor stays RANDOM. */
  e->ag.mode = IDRA_AGENT_RUN;
  e->random_baseline = 1;
  return 0;
}

/* The gaze of a training step of gaze behavior b: ICA samples at uniformly
 * random gazes (DESIGN §6), not along the walk. */
static void training_gaze(engine *e, uint32_t b, idra_s *yaw, idra_s *pitch) {
  const idra_gaze_params *gp = &e->desc.motor.behaviors[b].gaze;
  *yaw = idra_rng_uniform(&e->train_rng[b], gp->yaw_min, gp->yaw_max);
  *pitch = idra_rng_uniform(&e->train_rng[b], gp->pitch_min, gp->pitch_max);
}

int engine_sense(engine *e, const idra_image *img, const double *joints, char *why, size_t n) {
  const cfg_robot *r = &e->cfg->robot;
  memset(e->q, 0, sizeof e->q);
  e->in = (idra_agent_input){img, NULL};
  int jf = e->filter_of_kind[IDRA_FILTER_JOINT_VECTOR];
  if (jf >= 0 && (e->ag.sense_filters & (1u << IDRA_FILTER_JOINT_VECTOR))) {
    if (!joints) return fail(why, n, "no joint state");
    const cfg_filter *f = &r->filters[jf];
    for (int j = 0; j < f->n_joints; j++) e->q[j] = idra_from_double(joints[f->joints[j]]);
    e->in.joints = e->q;
  }
  if ((e->ag.sense_filters & ~(1u << IDRA_FILTER_JOINT_VECTOR)) && !img) return fail(why, n, "no camera frame");
  e->train_net = e->ag.mode == IDRA_AGENT_TRAIN_NET;
  e->steps_before = e->ag.steps;
  /* While the net trains the gaze looks at uniformly random points (engine_act)
   * and its walk does not advance: the walk starts when the run does. */
  for (uint32_t b = 0; b < e->ag.motor.params.n_behaviors; b++) e->walks[b] = e->ag.motor.slots[b].gaze;
  int rc = idra_agent_sense(&e->ag, &e->in);
  return rc == IDRA_OK ? 0 : fail(why, n, "agent step: %s", idra_strerror(rc));
}

int engine_step_module(engine *e, uint32_t module, char *why, size_t n) {
  int rc = idra_agent_step_module(&e->ag, module);
  return rc == IDRA_OK ? 0 : fail(why, n, "[module %s] step: %s", e->mdesc[module].name, idra_strerror(rc));
}

int engine_act(engine *e, engine_output *out, char *why, size_t n) {
  memset(out, 0, sizeof *out);
  int rc = idra_agent_act(&e->ag, &e->in, &e->out);
  if (e->train_net)
    for (uint32_t b = 0; b < e->ag.motor.params.n_behaviors; b++)
      if (e->ag.motor.params.behaviors[b].kind == IDRA_MOTOR_GAZE) e->ag.motor.slots[b].gaze = e->walks[b];
  if (rc != IDRA_OK && e->ag.steps == e->steps_before) return fail(why, n, "agent step: %s", idra_strerror(rc));
  if (rc != IDRA_OK) { /* the commands are valid; the training failed for good (same samples, same result) */
    out->train_status = rc;
    idra_net_progress pr;
    idra_net_progress_get(&e->ag.net, &pr);
    if (e->train_net && pr.module != IDRA_NET_NONE) {
      const idra_im *im = &e->ag.net.modules[pr.module];
      fail(why, n, "training [module %s] failed: %s (%u samples of %u values, %u components asked)",
           e->mdesc[pr.module].name, idra_strerror(rc), im->params.train_samples, im->params.input_dim,
           im->params.ica.max_components);
    } else {
      fail(why, n, "building the motor clusters failed: %s", idra_strerror(rc));
    }
  }
  for (uint32_t b = 0; b < e->out.n_behaviors; b++) {
    const idra_motor_command *c = &e->out.commands[b];
    if (!c->here) continue; /* placed on another node */
    if (c->kind == IDRA_MOTOR_GAZE) {
      idra_s yaw = c->targets[0], pitch = c->targets[1];
      if (e->train_net) training_gaze(e, b, &yaw, &pitch);
      out->has_gaze = 1;
      out->gaze_behavior = e->net_behavior[b];
      out->yaw = idra_to_double(yaw), out->pitch = idra_to_double(pitch);
    } else {
      out->motor_behavior[out->n_motor] = e->net_behavior[b];
      out->motor[out->n_motor++] = c;
    }
  }
  return 0;
}

int engine_step(engine *e, const idra_image *img, const double *joints, engine_output *out, char *why, size_t n) {
  memset(out, 0, sizeof *out);
  if (engine_sense(e, img, joints, why, n)) return -1;
  for (uint32_t o = 0; o < e->ag.net.n_modules; o++)
    if (e->ag.net.local >> e->ag.net.order[o] & 1u && engine_step_module(e, e->ag.net.order[o], why, n)) return -1;
  return engine_act(e, out, why, n);
}

/* What of the agent node runs, without the views: its modules, the phylogenetic module, its behaviors. */
static idra_agent_placement part_of(const engine *e, int node) {
  const cfg_placement *p = &e->cfg->net.placement;
  idra_agent_placement pl = {0, p->phylogenetic_node == node, 0, 0, 0};
  for (int i = 0; i < e->cfg->net.n_modules; i++)
    if (p->module_node[i] == node) pl.modules |= 1u << i;
  for (uint32_t b = 0; b < e->ag.motor.params.n_behaviors; b++)
    if (p->behavior_node[e->net_behavior[b]] == node) pl.behaviors |= 1u << b;
  return pl;
}

/* The camera views node reads but does not compute: every one its part reads when another node is the
 * view node, except its phylogenetic module's (that runs on its own filters, idra_agent_place). */
static uint32_t views_in(const engine *e, int node) {
  const int vn = e->cfg->net.placement.view_node;
  if (vn < 0 || node == vn) return 0;
  idra_agent_placement pl = part_of(e, node), phylo = {0, pl.phylogenetic, 0, 0, 0};
  return idra_agent_filters_read(&e->ag, &pl) & PLACEMENT_CAMERA_VIEWS & ~idra_agent_filters_read(&e->ag, &phylo);
}

idra_agent_placement engine_placement(const engine *e, int node) {
  idra_agent_placement pl = part_of(e, node);
  pl.filters_in = views_in(e, node);
  if (node == e->cfg->net.placement.view_node)
    for (int k = 0; k < e->cfg->net.placement.n_nodes; k++) pl.filters_out |= views_in(e, k);
  return pl;
}

int engine_place(engine *e, int node, char *why, size_t n) {
  const cfg_placement *p = &e->cfg->net.placement;
  if (node < 0 || node >= p->n_nodes) return fail(why, n, "no node %d in the placement", node);
  const idra_agent_placement pl = engine_placement(e, node);
  e->n_dynamic = 0; /* a node without dynamic behaviors has none to train (engine_mode_get) */
  for (uint32_t b = 0; b < e->ag.motor.params.n_behaviors; b++)
    e->n_dynamic += (pl.behaviors >> b & 1u) && e->ag.motor.params.behaviors[b].kind == IDRA_MOTOR_DYNAMIC;
  int rc = idra_agent_place(&e->ag, &pl);
  if (rc != IDRA_OK) return fail(why, n, "placement refused by the core: %s", idra_strerror(rc));
  return 0;
}

/* The agent's mode, not idra_net_trained: a node's saved part says whether the net was trained when it
 * saved, while its remote modules' phases come with their first links. */
int engine_net_trained(const engine *e) { return e->ag.mode != IDRA_AGENT_TRAIN_NET; }

uint64_t engine_steps(const engine *e) { return e->ag.steps; }

double engine_progress(const engine *e) {
  idra_agent_progress p;
  idra_agent_progress_get(&e->ag, &p);
  engine_mode m = engine_mode_get(e);
  if (m == ENGINE_RUN) return 1.0;
  if (m == ENGINE_TRAIN_MOTOR) return p.required ? (double)p.collected / p.required : 1.0;
  double got = 0, need = 0;
  for (uint32_t i = 0; i < e->ag.net.n_modules; i++) {
    const idra_im *im = &e->ag.net.modules[i];
    need += im->params.train_samples;
    got += im->phase == IDRA_IM_TRAINED ? im->params.train_samples : im->collected;
  }
  return need > 0 ? got / need : 1.0;
}

/* ---- saved state ---- */

/* The state file is the library's agent blob as it is (idra/persist.h):
 * its header and origin chunk carry the format version, the scalar kind,
 * the configuration hash and the CRC, so there is no framing of our own. */
#define TAG "idra-core"
/* The magic and version of the framed files idra-core wrote before. */
#define LEGACY_MAGIC "IDRACORE"

int engine_save(const engine *e, void **data, size_t *size) {
  const idra_persist_origin origin = {.config_hash = e->cfg->hash, .tag = TAG};
  size_t cap = idra_agent_save_bytes(&e->ag), len = 0;
  uint8_t *p = malloc(cap);
  if (!p) return -1;
  if (idra_agent_save(&e->ag, &origin, p, cap, &len) != IDRA_OK) {
    free(p);
    return -1;
  }
  *data = p;
  *size = len;
  return 0;
}

static const char *scalar_name(uint32_t kind) {
  return kind == IDRA_PERSIST_SCALAR_FIXED ? "fixed" : kind == IDRA_PERSIST_SCALAR_FLOAT ? "float" : NULL;
}

int engine_load(engine *e, const void *data, size_t size, char *why, size_t n) {
  const uint8_t *b = data;
  if (size >= 12 && !memcmp(b, LEGACY_MAGIC, 8))
    return fail(why, n, "an idra-core state file of the old framed format (version %u): this program reads "
                "the library's saved state (persist format version %u); train again",
                b[8] | b[9] << 8 | (unsigned)b[10] << 16 | (unsigned)b[11] << 24, IDRA_PERSIST_VERSION);
  idra_persist_info info;
  if (idra_persist_peek(data, size, &info) != IDRA_OK) {
    if (info.fault == IDRA_PERSIST_FAULT_MAGIC) return fail(why, n, "not an idra-core state file (bad magic)");
    if (info.fault == IDRA_PERSIST_FAULT_VERSION)
      return fail(why, n, "format version %u, this program reads %u", info.version, IDRA_PERSIST_VERSION);
    if (info.fault == IDRA_PERSIST_FAULT_SCALAR && !scalar_name(info.scalar_kind))
      return fail(why, n, "corrupt: unknown scalar code %u (this is the %s build)", (unsigned)info.scalar_kind,
                  scalar_name(IDRA_PERSIST_SCALAR_KIND));
    if (info.fault == IDRA_PERSIST_FAULT_SCALAR)
      return fail(why, n, "saved by the %s build, this is the %s build", scalar_name(info.scalar_kind),
                  scalar_name(IDRA_PERSIST_SCALAR_KIND));
    return fail(why, n, "corrupt: %s", idra_persist_fault_name(info.fault));
  }
  if (info.len != size)
    return fail(why, n, "corrupt: the state is %lu bytes, the file holds %zu", (unsigned long)info.len, size);
  if (!info.has_origin) return fail(why, n, "not an idra-core state file (no origin record)");
  if (info.origin.config_hash != e->cfg->hash)
    return fail(why, n, "saved with another configuration (hash %016llx, now %016llx)",
                (unsigned long long)info.origin.config_hash, (unsigned long long)e->cfg->hash);
  int rc = idra_agent_load(&e->ag, data, size);
  if (rc == IDRA_ECORRUPT) return fail(why, n, "corrupt: the agent refuses its state (%s)", idra_strerror(rc));
  if (rc == IDRA_EMISMATCH) return fail(why, n, "mismatch: the state is of another agent shape (%s)", idra_strerror(rc));
  if (rc != IDRA_OK) return fail(why, n, "the agent refuses its state: %s", idra_strerror(rc));
  /* A net training cut short resumes with the training gazes an unbroken
   * one would have drawn: every step so far drew one per gaze behavior. */
  seed_training_gazes(e);
  if (e->ag.mode == IDRA_AGENT_TRAIN_NET)
    for (uint64_t step = 0; step < e->ag.steps; step++)
      for (uint32_t k = 0; k < e->ag.motor.params.n_behaviors; k++)
        if (e->ag.motor.params.behaviors[k].kind == IDRA_MOTOR_GAZE) {
          idra_s yaw, pitch;
          training_gaze(e, k, &yaw, &pitch);
        }
  return 0;
}

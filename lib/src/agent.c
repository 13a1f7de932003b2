#include "idra/agent.h"

#include <string.h>

#define BIT(k) (1u << (k))
#define CAMERA_FILTERS (BIT(IDRA_FILTER_LOGPOLAR_GRAY) | BIT(IDRA_FILTER_LOGPOLAR_SATURATION))
#define KNOWN_FILTERS (CAMERA_FILTERS | BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM) | BIT(IDRA_FILTER_JOINT_VECTOR))

/* The net description as the agent builds it: its own copy of the modules
 * with the Hebbian source applied, and the filter lengths of its filters. */
static int agent_net_desc(const idra_agent_desc *d, idra_net_module_desc *mods, idra_net_desc *out) {
  if (!d->net.modules || d->net.n_modules == 0 || d->net.n_modules > IDRA_NET_MAX_MODULES) return IDRA_EINVAL;
  memcpy(mods, d->net.modules, sizeof(idra_net_module_desc) * d->net.n_modules);
  for (uint32_t i = 0; i < d->net.n_modules; i++)
    mods[i].params.hebbian = d->hebbian;
  *out = d->net;
  out->modules = mods;
  memset(out->filter_len, 0, sizeof out->filter_len);
  const uint32_t lp_cells = (uint32_t)d->logpolar.rings * d->logpolar.wedges;
  if (d->filters & BIT(IDRA_FILTER_LOGPOLAR_GRAY)) out->filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = lp_cells;
  if (d->filters & BIT(IDRA_FILTER_LOGPOLAR_SATURATION)) out->filter_len[IDRA_FILTER_LOGPOLAR_SATURATION] = lp_cells;
  if (d->filters & BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM))
    out->filter_len[IDRA_FILTER_LOGPOLAR_SPECTRUM] = (uint32_t)idra_lpspectrum_params_len(&d->spectrum);
  if (d->filters & BIT(IDRA_FILTER_JOINT_VECTOR)) out->filter_len[IDRA_FILTER_JOINT_VECTOR] = d->n_joints;
  return IDRA_OK;
}

static int desc_valid(const idra_agent_desc *d) {
  if (!d || (d->filters & ~KNOWN_FILTERS) || (unsigned)d->hebbian > IDRA_SIGNAL_PHYLOGENETIC) return 0;
  if ((d->filters & BIT(IDRA_FILTER_JOINT_VECTOR)) && (d->n_joints < 1 || d->n_joints > IDRA_JOINTS_MAX)) return 0;
  return 1;
}

/* Every dynamic behavior's state must match its source; JOINTS actuators index the joint vector. */
static int motor_wiring_valid(const idra_agent_desc *d, const idra_net_desc *nd) {
  for (uint32_t b = 0; b < d->motor.n_behaviors && b < IDRA_MOTOR_MAX_BEHAVIORS; b++) {
    const idra_motor_behavior_params *mb = &d->motor.behaviors[b];
    if (mb->kind != IDRA_MOTOR_DYNAMIC) continue;
    uint32_t want;
    switch (mb->state_source) {
    case IDRA_STATE_JOINTS:
      if (!(d->filters & BIT(IDRA_FILTER_JOINT_VECTOR))) return 0;
      for (uint32_t a = 0; a < mb->n_actuators; a++)
        if (mb->actuators[a] >= d->n_joints) return 0;
      want = mb->n_actuators;
      break;
    case IDRA_STATE_MODULE:
      if (mb->state_module >= nd->n_modules) return 0;
      want = idra_im_output_len(&nd->modules[mb->state_module].params);
      break;
    case IDRA_STATE_IA: {
      uint32_t out = nd->output;
      if (out == IDRA_NET_NONE) { /* the highest layer's module (validated by the net) */
        out = 0;
        for (uint32_t i = 1; i < nd->n_modules; i++)
          if (nd->modules[i].layer > nd->modules[out].layer) out = i;
      }
      if (out >= nd->n_modules) return 0;
      want = idra_im_output_len(&nd->modules[out].params);
      break;
    }
    default:
      return 0;
    }
    if (mb->state_dim != want) return 0;
  }
  return 1;
}

/* The sizing queries' common start: clear *bytes, check desc, derive its net. */
static int sizing_net_desc(const idra_agent_desc *desc, size_t *bytes, idra_net_module_desc *mods, idra_net_desc *nd) {
  if (!bytes) return IDRA_EINVAL;
  *bytes = 0;
  if (!desc_valid(desc)) return IDRA_EINVAL;
  return agent_net_desc(desc, mods, nd);
}

/* idra_agent_bytes with mods (IDRA_NET_MAX_MODULES entries, overwritten)
 * as the scratch of the derived net description: idra_agent_init passes the
 * agent's own array, so that init does not hold two 5 KiB copies of it on
 * the stack (a board's stack was 13 KiB for that alone). */
static int agent_bytes_in(const idra_agent_desc *desc, idra_im_storage storage, size_t *bytes,
                          idra_net_module_desc *mods) {
  idra_net_desc nd;
  int rc = sizing_net_desc(desc, bytes, mods, &nd);
  if (rc != IDRA_OK) return rc;
  size_t net_bytes = 0, total = 0;
  rc = idra_net_bytes(&nd, storage, &net_bytes);
  if (rc != IDRA_OK) return rc;
  size_t motor_bytes = idra_motor_bytes(&desc->motor);
  if (motor_bytes == 0 || !motor_wiring_valid(desc, &nd)) return IDRA_EINVAL;
  const size_t lp_cells = (size_t)desc->logpolar.rings * desc->logpolar.wedges;
  if (idra_arena_size_add(&total, net_bytes, 0) || idra_arena_size_add(&total, motor_bytes, 0))
    return IDRA_ERANGE;
  if (desc->filters & CAMERA_FILTERS) {
    size_t lp = idra_logpolar_bytes(&desc->logpolar);
    if (lp == 0) return IDRA_EINVAL;
    if (idra_arena_size_add(&total, lp, 0) || idra_arena_size_add(&total, 2 * lp_cells * sizeof(idra_s), 0))
      return IDRA_ERANGE;
  }
  if (desc->filters & BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM)) {
    size_t sp = idra_lpspectrum_bytes(&desc->spectrum);
    if (sp == 0) return IDRA_EINVAL;
    if (idra_arena_size_add(&total, sp, 0) ||
        idra_arena_size_add(&total, (size_t)nd.filter_len[IDRA_FILTER_LOGPOLAR_SPECTRUM] * sizeof(idra_s), 0))
      return IDRA_ERANGE;
  }
  if (idra_arena_size_add(&total, IDRA_JOINTS_MAX * sizeof(idra_s), 0)) return IDRA_ERANGE;
  for (uint32_t b = 0; b < desc->motor.n_behaviors; b++)
    if (idra_arena_size_add(&total, IDRA_BEHAVIOR_MAX_ACTUATORS * sizeof(idra_s), 0)) return IDRA_ERANGE;
  *bytes = total;
  return IDRA_OK;
}

int idra_agent_bytes(const idra_agent_desc *desc, idra_im_storage storage, size_t *bytes) {
  idra_net_module_desc mods[IDRA_NET_MAX_MODULES];
  return agent_bytes_in(desc, storage, bytes, mods);
}

int idra_agent_workspace_bytes(const idra_agent_desc *desc, size_t *bytes) {
  idra_net_module_desc mods[IDRA_NET_MAX_MODULES];
  idra_net_desc nd;
  int rc = sizing_net_desc(desc, bytes, mods, &nd);
  if (rc != IDRA_OK) return rc;
  size_t net_ws = 0;
  rc = idra_net_train_workspace_bytes(&nd, &net_ws);
  if (rc != IDRA_OK) return rc;
  if (idra_motor_bytes(&desc->motor) == 0) return IDRA_EINVAL;
  /* 0 here means no dynamic behavior, so nothing to fit (a gaze-only agent). */
  size_t motor_ws = idra_motor_fit_bytes(&desc->motor);
  /* idra_motor_fit asks for a little slack beyond its batch scratch. */
  if (motor_ws > 0) motor_ws += 4 * IDRA_ARENA_ALIGN;
  *bytes = net_ws > motor_ws ? net_ws : motor_ws;
  return IDRA_OK;
}

static void set_views(idra_agent *ag, uint32_t kind, const idra_s *data, size_t len) {
  ag->views[kind].data = data;
  ag->views[kind].len = len;
}

int idra_agent_init(idra_agent *ag, const idra_agent_desc *desc, idra_im_storage storage, idra_arena *arena,
                    idra_arena *workspace, idra_net_error *err) {
  if (!ag || !arena || !desc_valid(desc)) return IDRA_EINVAL;
  size_t need;
  /* ag->modules is the scratch of both sizing and validation (ag is rebuilt below). */
  int rc = agent_bytes_in(desc, storage, &need, ag->modules);
  if (rc != IDRA_OK) {
    if (err && desc->net.modules) {
      idra_net_desc nd;
      if (agent_net_desc(desc, ag->modules, &nd) == IDRA_OK && idra_net_validate(&nd, err) == IDRA_OK)
        err->kind = IDRA_NET_ERR_NONE;
    }
    memset(ag, 0, sizeof *ag);
    return rc;
  }
  if (idra_arena_remaining(arena) < need) {
    memset(ag, 0, sizeof *ag);
    return IDRA_ENOMEM;
  }
  idra_arena_mark_t mark = idra_arena_mark(arena);
  memset(ag, 0, sizeof *ag);
  ag->filters = desc->filters;
  ag->workspace = workspace;
  idra_net_desc nd;
  rc = agent_net_desc(desc, ag->modules, &nd);
  const size_t lp_cells = (size_t)desc->logpolar.rings * desc->logpolar.wedges;
  if (rc == IDRA_OK && (desc->filters & CAMERA_FILTERS)) {
    rc = idra_logpolar_init(&ag->logpolar, &desc->logpolar, arena);
    ag->gray = idra_arena_zalloc(arena, lp_cells * sizeof(idra_s), 0);
    ag->sat = idra_arena_zalloc(arena, lp_cells * sizeof(idra_s), 0);
    if (rc == IDRA_OK && (!ag->gray || !ag->sat)) rc = IDRA_ENOMEM;
  }
  if (rc == IDRA_OK && (desc->filters & BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM))) {
    rc = idra_lpspectrum_init(&ag->spectrum, &desc->spectrum, arena);
    ag->spec = idra_arena_zalloc(arena, nd.filter_len[IDRA_FILTER_LOGPOLAR_SPECTRUM] * sizeof(idra_s), 0);
    if (rc == IDRA_OK && !ag->spec) rc = IDRA_ENOMEM;
  }
  if (rc == IDRA_OK && (desc->filters & BIT(IDRA_FILTER_JOINT_VECTOR)))
    rc = idra_jointvec_init(&ag->joints, desc->n_joints, desc->joint_lo, desc->joint_hi);
  if (rc == IDRA_OK) {
    ag->jvec = idra_arena_zalloc(arena, IDRA_JOINTS_MAX * sizeof(idra_s), 0);
    if (!ag->jvec) rc = IDRA_ENOMEM;
  }
  if (rc == IDRA_OK) rc = idra_phylogenetic_init(&ag->phylogenetic, &desc->phylogenetic);
  if (rc == IDRA_OK) rc = idra_net_init(&ag->net, &nd, storage, arena, err);
  if (rc == IDRA_OK) rc = idra_motor_init(&ag->motor, &desc->motor, arena);
  for (uint32_t b = 0; rc == IDRA_OK && b < desc->motor.n_behaviors; b++) {
    const idra_motor_behavior_params *mb = &desc->motor.behaviors[b];
    if (mb->kind != IDRA_MOTOR_DYNAMIC || mb->state_source != IDRA_STATE_JOINTS) continue;
    ag->state[b] = idra_arena_zalloc(arena, IDRA_BEHAVIOR_MAX_ACTUATORS * sizeof(idra_s), 0);
    if (!ag->state[b]) rc = IDRA_ENOMEM;
  }
  if (rc != IDRA_OK) {
    idra_arena_reset(arena, mark);
    memset(ag, 0, sizeof *ag);
    return rc;
  }
  ag->sense_filters = ag->filters;
  ag->filters_in = 0;
  ag->phylogenetic_here = 1;
  ag->mode = IDRA_AGENT_TRAIN_NET;
  if (idra_net_trained(&ag->net)) {
    ag->mode = IDRA_AGENT_TRAIN_MOTOR;
    if (idra_motor_set_mode(&ag->motor, IDRA_MOTOR_COLLECT) != IDRA_OK) return IDRA_ESTATE;
  }
  return IDRA_OK;
}

/* Filters of this frame into the views. */
static int run_filters(idra_agent *ag, const idra_agent_input *in) {
  memset(ag->views, 0, sizeof ag->views);
  int rc = IDRA_OK;
  const uint32_t filters = ag->sense_filters;
  if (filters & (CAMERA_FILTERS | BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM))) {
    if (!in->image) return IDRA_EINVAL;
  }
  if (filters & CAMERA_FILTERS) {
    /* both in one pass when both are read; a node's part may read only one (the same values) */
    if ((filters & CAMERA_FILTERS) == CAMERA_FILTERS)
      rc = idra_logpolar_gray_saturation(&ag->logpolar, in->image, ag->gray, ag->sat);
    else if (filters & BIT(IDRA_FILTER_LOGPOLAR_GRAY))
      rc = idra_logpolar_gray(&ag->logpolar, in->image, ag->gray);
    else
      rc = idra_logpolar_saturation(&ag->logpolar, in->image, ag->sat);
    if (rc != IDRA_OK) return rc;
    size_t n = idra_logpolar_len(&ag->logpolar);
    if (filters & BIT(IDRA_FILTER_LOGPOLAR_GRAY)) set_views(ag, IDRA_FILTER_LOGPOLAR_GRAY, ag->gray, n);
    if (filters & BIT(IDRA_FILTER_LOGPOLAR_SATURATION)) set_views(ag, IDRA_FILTER_LOGPOLAR_SATURATION, ag->sat, n);
  }
  if (filters & BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM)) {
    rc = idra_logpolar_spectrum(&ag->spectrum, in->image, ag->spec);
    if (rc != IDRA_OK) return rc;
    set_views(ag, IDRA_FILTER_LOGPOLAR_SPECTRUM, ag->spec, idra_lpspectrum_len(&ag->spectrum));
  }
  if (filters & BIT(IDRA_FILTER_JOINT_VECTOR)) {
    if (!in->joints) return IDRA_EINVAL;
    rc = idra_joint_vector(&ag->joints, in->joints, ag->jvec);
    if (rc != IDRA_OK) return rc;
    set_views(ag, IDRA_FILTER_JOINT_VECTOR, ag->jvec, ag->joints.count);
  }
  return IDRA_OK;
}

/* Training that became due after this step. */
static int advance(idra_agent *ag) {
  if (ag->mode == IDRA_AGENT_TRAIN_NET) {
    for (uint32_t o = 0; o < ag->net.n_modules; o++) {
      idra_im *im = &ag->net.modules[ag->net.order[o]];
      if (im->phase != IDRA_IM_READY || !(ag->net.local >> ag->net.order[o] & 1u)) continue;
      if (!ag->workspace) return IDRA_ESTATE;
      idra_ica_report rep;
      memset(&rep, 0, sizeof rep);
      int rc = idra_im_train(im, ag->workspace, &rep);
      ag->last_train_status = rc;
      ag->ica_iterations = rep.iterations;
      if (rc != IDRA_OK && rc != IDRA_ENOCONV) return rc;
    }
    if (idra_net_trained(&ag->net)) {
      int rc = idra_motor_set_mode(&ag->motor, IDRA_MOTOR_COLLECT);
      if (rc != IDRA_OK) return rc;
      ag->mode = IDRA_AGENT_TRAIN_MOTOR;
    }
  } else if (ag->mode == IDRA_AGENT_TRAIN_MOTOR && idra_motor_placed(&ag->motor) &&
             !idra_motor_dynamic_here(&ag->motor)) {
    ag->mode = IDRA_AGENT_RUN; /* a part of the net: the motor clusters are built on the dynamic behaviors' nodes */
  } else if (ag->mode == IDRA_AGENT_TRAIN_MOTOR && idra_motor_collect_done(&ag->motor)) {
    if (!ag->workspace) return IDRA_ESTATE;
    int rc = idra_motor_fit(&ag->motor, ag->workspace);
    ag->last_train_status = rc;
    if (rc != IDRA_OK) return rc;
    ag->mode = IDRA_AGENT_RUN;
  }
  return IDRA_OK;
}

static void probe(const idra_agent *ag, idra_agent_stage done) {
  if (ag->probe) ag->probe(ag->probe_ctx, done);
}

int idra_agent_sense(idra_agent *ag, const idra_agent_input *in) {
  if (!ag || !in) return IDRA_EINVAL;
  int rc = run_filters(ag, in);
  if (rc != IDRA_OK) return rc;
  probe(ag, IDRA_AGENT_STAGE_FILTERS);
  if (ag->phylogenetic_here) {
    rc = idra_phylogenetic_step(&ag->phylogenetic, ag->views, &ag->phylo);
    if (rc != IDRA_OK) return rc;
  }
  probe(ag, IDRA_AGENT_STAGE_PHYLOGENETIC);
  return IDRA_OK;
}

void idra_agent_phylogenetic_set(idra_agent *ag, idra_s phylogenetic) {
  if (ag) ag->phylo = phylogenetic;
}

int idra_agent_link_set(idra_agent *ag, uint32_t module, const idra_s *values, uint32_t len, idra_s relevant,
                        idra_s ontogenetic, idra_im_phase phase) {
  if (!ag) return IDRA_EINVAL;
  return idra_net_link_set(&ag->net, module, values, len, relevant, ontogenetic, phase);
}

int idra_agent_step_module(idra_agent *ag, uint32_t module) {
  if (!ag) return IDRA_EINVAL;
  return idra_net_step_module(&ag->net, module, ag->views, ag->phylo);
}

/* The behaviors' step on this step's network outputs. */
static int run_behaviors(idra_agent *ag, const idra_agent_input *in, idra_motor_output *out) {
  const idra_s *ia;
  idra_net_output(&ag->net, &ia, NULL, &ag->relevant);
  idra_motor_input mi;
  memset(&mi, 0, sizeof mi);
  mi.relevant = ag->relevant;
  mi.phylogenetic = ag->phylo;
  mi.learned = ag->net.modules[ag->net.output].ontogenetic_signal;
  if (ag->filters & BIT(IDRA_FILTER_JOINT_VECTOR)) { /* the readings tell a movement that did not move (motor.h) */
    mi.joints = in->joints;
    mi.n_joints = ag->joints.count;
  }
  for (uint32_t b = 0; b < ag->motor.params.n_behaviors; b++) {
    const idra_motor_behavior_params *mb = &ag->motor.params.behaviors[b];
    if (mb->kind != IDRA_MOTOR_DYNAMIC) continue;
    switch (mb->state_source) {
    case IDRA_STATE_JOINTS:
      for (uint32_t a = 0; a < mb->n_actuators; a++) ag->state[b][a] = ag->jvec[mb->actuators[a]];
      mi.state[b] = ag->state[b];
      break;
    case IDRA_STATE_MODULE:
      mi.state[b] = ag->net.modules[mb->state_module].activations;
      break;
    case IDRA_STATE_IA:
    default:
      mi.state[b] = ia;
      break;
    }
  }
  return idra_motor_step(&ag->motor, &mi, out);
}

int idra_agent_act(idra_agent *ag, const idra_agent_input *in, idra_motor_output *out) {
  if (!ag || !in || !out) return IDRA_EINVAL;
  idra_net_step_end(&ag->net);
  probe(ag, IDRA_AGENT_STAGE_NET);
  int rc;
  if (ag->motor.local) { /* some behavior steps here */
    if ((rc = run_behaviors(ag, in, out)) != IDRA_OK) return rc;
  } else {
    idra_net_output(&ag->net, NULL, NULL, &ag->relevant);
    memset(out, 0, sizeof *out);
  }
  ag->steps++;
  rc = advance(ag);
  probe(ag, IDRA_AGENT_STAGE_MOTOR);
  return rc;
}

int idra_agent_step(idra_agent *ag, const idra_agent_input *in, idra_motor_output *out) {
  if (!ag || !in || !out) return IDRA_EINVAL;
  int rc = idra_agent_sense(ag, in);
  if (rc != IDRA_OK) return rc;
  for (uint32_t o = 0; o < ag->net.n_modules; o++) {
    const uint32_t i = ag->net.order[o];
    if (!(ag->net.local >> i & 1u)) continue;
    if ((rc = idra_net_step_module(&ag->net, i, ag->views, ag->phylo)) != IDRA_OK) return rc;
  }
  return idra_agent_act(ag, in, out);
}

/* The filter kinds the phylogenetic module's instincts read. */
static uint32_t phylogenetic_reads(const idra_agent *ag) {
  uint32_t f = 0;
  for (uint32_t k = 0; k < ag->phylogenetic.params.count; k++) f |= BIT(ag->phylogenetic.params.instincts[k].filter);
  return f;
}

uint32_t idra_agent_filters_read(const idra_agent *ag, const idra_agent_placement *p) {
  if (!ag || !p) return 0;
  uint32_t need = p->phylogenetic ? phylogenetic_reads(ag) : 0;
  for (uint32_t i = 0; i < ag->net.n_modules; i++)
    if (p->modules >> i & 1u) need |= ag->net.filter_mask[i];
  if (p->behaviors) need |= BIT(IDRA_FILTER_JOINT_VECTOR); /* JOINTS states, still movements */
  return need & ag->filters;
}

int idra_agent_place(idra_agent *ag, const idra_agent_placement *p) {
  if (!ag || !p) return IDRA_EINVAL;
  const uint32_t need = idra_agent_filters_read(ag, p), phylo_reads = p->phylogenetic ? phylogenetic_reads(ag) : 0;
  /* a received view is set after idra_agent_sense, where the phylogenetic signal is computed: its
   * instincts' views are computed here; the cartesian view is no vector */
  if ((p->filters_in & ~ag->filters) || (p->filters_in & phylo_reads) ||
      (p->filters_in & BIT(IDRA_FILTER_CARTESIAN_RGB)) || (p->filters_in & p->filters_out))
    return IDRA_EINVAL;
  int rc = idra_net_set_local(&ag->net, p->modules);
  if (rc != IDRA_OK) return rc;
  rc = idra_motor_set_local(&ag->motor, p->behaviors);
  if (rc != IDRA_OK) return rc;
  ag->phylogenetic_here = p->phylogenetic != 0;
  ag->filters_in = p->filters_in;
  ag->sense_filters = ((need | p->filters_out) & ag->filters) & ~p->filters_in;
  return IDRA_OK;
}

int idra_agent_view_set(idra_agent *ag, uint32_t kind, const idra_s *values, uint32_t len) {
  if (!ag || kind >= IDRA_FILTER_KIND_COUNT || !(ag->filters_in >> kind & 1u) || (len && !values)) return IDRA_EINVAL;
  idra_s *buf = kind == IDRA_FILTER_LOGPOLAR_GRAY ? ag->gray
                : kind == IDRA_FILTER_LOGPOLAR_SATURATION ? ag->sat
                : kind == IDRA_FILTER_LOGPOLAR_SPECTRUM ? ag->spec
                : ag->jvec;
  if (len != idra_agent_view_len(ag, kind)) return IDRA_EINVAL;
  memcpy(buf, values, len * sizeof *buf);
  set_views(ag, kind, buf, len);
  return IDRA_OK;
}

uint32_t idra_agent_view_len(const idra_agent *ag, uint32_t kind) {
  if (!ag || kind >= IDRA_FILTER_KIND_COUNT || !(ag->filters >> kind & 1u)) return 0;
  switch (kind) {
  case IDRA_FILTER_LOGPOLAR_GRAY:
  case IDRA_FILTER_LOGPOLAR_SATURATION: return (uint32_t)idra_logpolar_len(&ag->logpolar);
  case IDRA_FILTER_LOGPOLAR_SPECTRUM: return (uint32_t)idra_lpspectrum_len(&ag->spectrum);
  case IDRA_FILTER_JOINT_VECTOR: return ag->joints.count;
  default: return 0;
  }
}

void idra_agent_progress_get(const idra_agent *ag, idra_agent_progress *p) {
  if (!p) return;
  memset(p, 0, sizeof *p);
  p->module = IDRA_NET_NONE;
  if (!ag) return;
  idra_net_progress np;
  idra_net_progress_get(&ag->net, &np);
  p->mode = ag->mode;
  p->modules_trained = np.trained;
  p->n_modules = np.n_modules;
  p->ica_iterations = ag->ica_iterations;
  p->last_train_status = ag->last_train_status;
  if (ag->mode == IDRA_AGENT_TRAIN_NET) {
    p->module = np.module;
    p->collected = np.collected;
    p->required = np.required;
  } else if (ag->mode == IDRA_AGENT_TRAIN_MOTOR) {
    idra_motor_progress(&ag->motor, &p->collected, &p->required);
  }
}

void idra_agent_signals(const idra_agent *ag, idra_s *phylogenetic, idra_s *relevant) {
  if (phylogenetic) *phylogenetic = ag ? ag->phylo : 0;
  if (relevant) *relevant = ag ? ag->relevant : 0;
}

static void write_agent(const idra_agent *ag, idra_persist_writer *w) {
  idra_persist_chunk_begin(w, IDRA_PERSIST_AGENT, 0);
  idra_persist_put_u32(w, (uint32_t)ag->mode);
  idra_persist_put_u64(w, ag->steps);
  idra_persist_put_s(w, &ag->phylo, 1);
  idra_persist_put_s(w, &ag->relevant, 1);
  idra_persist_put_u32(w, ag->ica_iterations);
  idra_persist_put_u32(w, (uint32_t)ag->last_train_status);
  idra_persist_chunk_end(w);
}

size_t idra_agent_save_bytes(const idra_agent *ag) {
  if (!ag) return 0;
  size_t motor = idra_motor_save_bytes(&ag->motor);
  /* header + origin + agent chunk (header, 4 + 8 + 4 + 4 + 4 + 4) + net + motor chunk (header, padded payload) */
  return IDRA_PERSIST_HEADER_BYTES + IDRA_PERSIST_ORIGIN_BYTES + IDRA_PERSIST_CHUNK_HEADER_BYTES + 28 +
         idra_net_save_bytes(&ag->net) + IDRA_PERSIST_CHUNK_HEADER_BYTES + 4 + ((motor + 3) & ~(size_t)3);
}

int idra_agent_save(const idra_agent *ag, const idra_persist_origin *origin, void *buf, size_t cap, size_t *len) {
  if (!ag || !origin || !buf) return IDRA_EINVAL;
  idra_persist_writer w;
  int rc = idra_persist_writer_init(&w, buf, cap);
  if (rc != IDRA_OK) return rc;
  idra_persist_put_origin(&w, origin);
  write_agent(ag, &w);
  rc = idra_net_save(&ag->net, &w);
  if (rc != IDRA_OK) return rc;
  /* The motor state is written straight into the blob: the chunk's payload
   * goes where the writer is, once the chunk is open. */
  idra_persist_chunk_begin(&w, IDRA_PERSIST_MOTOR, 0);
  size_t motor = idra_motor_save_bytes(&ag->motor);
  idra_persist_put_u32(&w, (uint32_t)motor); /* the payload's exact length (the chunk is padded) */
  if (w.err == IDRA_OK && w.len + motor <= w.cap) {
    size_t written = 0;
    rc = idra_motor_save(&ag->motor, w.buf + w.len, w.cap - w.len, &written);
    if (rc != IDRA_OK) return rc;
    w.len += written;
  } else if (w.err == IDRA_OK) {
    w.err = IDRA_ENOMEM;
  }
  idra_persist_chunk_end(&w);
  return idra_persist_writer_finish(&w, len);
}

void idra_agent_rank_get(const idra_agent *ag, idra_agent_rank *r) {
  memset(r, 0, sizeof *r);
  if (!ag) return;
  r->mode = (uint32_t)ag->mode;
  r->steps = ag->steps;
  for (uint32_t i = 0; i < ag->net.n_modules; i++) r->modules_trained += ag->net.modules[i].phase == IDRA_IM_TRAINED;
}

int idra_agent_blob_rank(const void *buf, size_t len, idra_agent_rank *r) {
  if (!buf || !r) return IDRA_EINVAL;
  memset(r, 0, sizeof *r);
  idra_persist_reader rd;
  if (idra_persist_reader_init(&rd, buf, len) != IDRA_OK) return IDRA_ECORRUPT;
  idra_persist_chunk c;
  if (idra_persist_find(&rd, IDRA_PERSIST_AGENT, 0, &c) != IDRA_OK) return IDRA_ECORRUPT;
  r->mode = idra_persist_get_u32(&c);
  r->steps = idra_persist_get_u64(&c);
  if (c.err != IDRA_OK || r->mode > IDRA_AGENT_RUN) return IDRA_ECORRUPT;
  if (idra_persist_find(&rd, IDRA_PERSIST_NET, 0, &c) != IDRA_OK) return IDRA_ECORRUPT;
  uint32_t n = idra_persist_get_u32(&c);
  if (c.err != IDRA_OK || n > IDRA_NET_MAX_MODULES) return IDRA_ECORRUPT;
  for (uint32_t i = 0; i < n; i++) {
    if (idra_persist_find(&rd, IDRA_PERSIST_IM, i, &c) != IDRA_OK) return IDRA_ECORRUPT;
    uint32_t kind = idra_persist_get_u32(&c);
    if (c.err != IDRA_OK) return IDRA_ECORRUPT;
    r->modules_trained += kind == IDRA_PERSIST_IM_TRAINED;
  }
  return IDRA_OK;
}

int idra_agent_rank_cmp(const idra_agent_rank *a, const idra_agent_rank *b) {
  if (a->mode != b->mode) return a->mode < b->mode ? -1 : 1;
  if (a->modules_trained != b->modules_trained) return a->modules_trained < b->modules_trained ? -1 : 1;
  return a->steps < b->steps ? -1 : a->steps > b->steps;
}

int idra_agent_load(idra_agent *ag, const void *buf, size_t len) {
  if (!ag || !buf) return IDRA_EINVAL;
  idra_persist_reader r;
  int rc = idra_persist_reader_init(&r, buf, len);
  if (rc != IDRA_OK) return rc;
  idra_persist_chunk c, mc;
  if (idra_persist_find(&r, IDRA_PERSIST_AGENT, 0, &c) != IDRA_OK) return IDRA_ECORRUPT;
  if (idra_persist_find(&r, IDRA_PERSIST_MOTOR, 0, &mc) != IDRA_OK) return IDRA_ECORRUPT;
  uint32_t mode = idra_persist_get_u32(&c);
  uint64_t steps = idra_persist_get_u64(&c);
  idra_s phylo, relevant;
  idra_persist_get_s(&c, &phylo, 1);
  idra_persist_get_s(&c, &relevant, 1);
  uint32_t ica_iter = idra_persist_get_u32(&c), train_status = idra_persist_get_u32(&c);
  if (c.err != IDRA_OK || idra_persist_remaining(&c) != 0 || mode > IDRA_AGENT_RUN) return IDRA_ECORRUPT;
  size_t motor_len = idra_persist_get_u32(&mc);
  if (mc.err != IDRA_OK || motor_len > idra_persist_remaining(&mc) || idra_persist_remaining(&mc) - motor_len > 3)
    return IDRA_ECORRUPT;
  const uint8_t *motor = mc.data + mc.pos;
  rc = idra_motor_check(&ag->motor, motor, motor_len);
  if (rc != IDRA_OK) return rc;
  rc = idra_net_load(&ag->net, &r); /* all or nothing */
  if (rc != IDRA_OK) return rc;
  rc = idra_motor_load(&ag->motor, motor, motor_len); /* checked above: cannot fail */
  if (rc != IDRA_OK) return rc;
  ag->mode = (idra_agent_mode)mode;
  ag->steps = steps;
  ag->phylo = phylo;
  ag->relevant = relevant;
  ag->ica_iterations = ica_iter;
  ag->last_train_status = (int)train_status;
  return IDRA_OK;
}

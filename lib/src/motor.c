#include "idra/motor.h"

#include <string.h>

#include "idra/profile.h"

idra_motor_behavior_params idra_motor_dynamic_params(uint32_t n_actuators, const idra_s *lo, const idra_s *hi,
                                                     uint32_t state_dim, uint32_t n_clusters,
                                                     uint32_t max_movements) {
  idra_motor_behavior_params b;
  memset(&b, 0, sizeof b);
  b.kind = IDRA_MOTOR_DYNAMIC;
  b.n_actuators = n_actuators;
  for (uint32_t a = 0; a < n_actuators && a < IDRA_BEHAVIOR_MAX_ACTUATORS; a++) {
    b.actuators[a] = a;
    b.lo[a] = lo ? lo[a] : IDRA_C(-1.0);
    b.hi[a] = hi ? hi[a] : IDRA_ONE;
  }
  b.state_source = IDRA_STATE_IA;
  b.state_dim = state_dim;
  b.n_clusters = n_clusters;
  b.reward = IDRA_SIGNAL_RELEVANT;
  b.policy = idra_behavior_default_params(n_actuators, 5, n_clusters, max_movements);
  b.duration = IDRA_ONE;
  b.still_tolerance = IDRA_C(0.001);
  b.gaze = idra_gaze_default_params();
  return b;
}

void idra_motor_apply_preset(idra_motor_behavior_params *b, const idra_motor_preset *preset) {
  if (!b || !preset) return;
  b->state_source = preset->state_source;
  b->n_clusters = preset->n_clusters;
  b->reward = preset->reward;
  idra_behavior_apply_preset(&b->policy, preset);
}

idra_motor_params idra_motor_default_params(const idra_motor_behavior_params *behavior, uint32_t samples,
                                            uint64_t seed) {
  idra_motor_params p;
  memset(&p, 0, sizeof p);
  if (behavior) {
    p.n_behaviors = 1;
    p.behaviors[0] = *behavior;
  }
  p.primitives = idra_primitives_default_params(samples);
  p.train_samples = 2000;
  p.kmeans_max_iter = 100;
  p.seed = seed;
  return p;
}

/* The policy's sizes follow the behavior's fields and the bank. */
static idra_behavior_params table_params(const idra_motor_params *p, const idra_motor_behavior_params *b) {
  idra_behavior_params t = b->policy;
  t.n_actuators = b->n_actuators;
  t.n_primitives = p->primitives.count;
  t.max_states = b->n_clusters;
  return t;
}

static idra_kmeans_params cluster_params(const idra_motor_behavior_params *b) {
  idra_kmeans_params k = idra_kmeans_default_params(b->state_dim, b->n_clusters);
  k.threshold = IDRA_ONE; /* unused: motor clusters are only fitted in batch */
  return k;
}

static int behavior_valid(const idra_motor_params *p, const idra_motor_behavior_params *b) {
  if (b->kind == IDRA_MOTOR_GAZE) return b->n_actuators == 2;
  if (b->kind != IDRA_MOTOR_DYNAMIC) return 0;
  if (b->n_actuators < 1 || b->n_actuators > IDRA_BEHAVIOR_MAX_ACTUATORS) return 0;
  if (b->state_dim < 1 || b->state_dim > IDRA_MOTOR_MAX_STATE_DIM || b->n_clusters < 1) return 0;
  if ((unsigned)b->state_source > IDRA_STATE_JOINTS || (unsigned)b->reward > IDRA_SIGNAL_PHYLOGENETIC) return 0;
  if (b->duration <= 0 || b->still_tolerance < 0) return 0;
  for (uint32_t a = 0; a < b->n_actuators; a++)
    if (!(b->lo[a] < b->hi[a])) return 0;
  idra_behavior_params t = table_params(p, b);
  idra_kmeans_params k = cluster_params(b);
  return idra_behavior_bytes(&t) > 0 && idra_kmeans_bytes(&k) > 0;
}

static int params_valid(const idra_motor_params *p) {
  if (!p || p->n_behaviors < 1 || p->n_behaviors > IDRA_MOTOR_MAX_BEHAVIORS || p->train_samples < 1 ||
      p->train_samples > IDRA_MOTOR_MAX_TRAIN_SAMPLES || p->kmeans_max_iter < 1 ||
      idra_primitives_bytes(&p->primitives) == 0)
    return 0;
  for (uint32_t i = 0; i < p->n_behaviors; i++)
    if (!behavior_valid(p, &p->behaviors[i])) return 0;
  return 1;
}

size_t idra_motor_bytes(const idra_motor_params *params) {
  if (!params_valid(params)) return 0;
  size_t total = idra_primitives_bytes(&params->primitives);
  const size_t S = params->primitives.samples, P = params->primitives.count;
  for (uint32_t i = 0; i < params->n_behaviors; i++) {
    const idra_motor_behavior_params *b = &params->behaviors[i];
    if (b->kind != IDRA_MOTOR_DYNAMIC) continue;
    idra_behavior_params t = table_params(params, b);
    idra_kmeans_params k = cluster_params(b);
    size_t samples_bytes;
    if (idra_size_mul(&samples_bytes, (size_t)params->train_samples * sizeof(idra_s), b->state_dim) ||
        idra_arena_size_add(&total, idra_behavior_bytes(&t), 0) ||
        idra_arena_size_add(&total, idra_kmeans_bytes(&k), 0) || idra_arena_size_add(&total, samples_bytes, 0) ||
        idra_arena_size_add(&total, sizeof(idra_s) * b->n_actuators * P, 0) ||
        idra_arena_size_add(&total, sizeof(idra_s) * b->n_actuators * S, 0))
      return 0;
  }
  return total;
}

/* The mask of every behavior of m. */
static uint32_t every_behavior(const idra_motor *m) {
  return m->params.n_behaviors >= 32 ? UINT32_MAX : (1u << m->params.n_behaviors) - 1u;
}

int idra_motor_init(idra_motor *m, const idra_motor_params *params, idra_arena *arena) {
  if (!m || !arena || !params_valid(params)) return IDRA_EINVAL;
  idra_arena_mark_t mark = idra_arena_mark(arena);
  memset(m, 0, sizeof *m);
  m->params = *params;
  int rc = idra_primitives_init(&m->bank, &params->primitives, arena);
  const size_t S = params->primitives.samples, P = params->primitives.count;
  for (uint32_t i = 0; rc == IDRA_OK && i < params->n_behaviors; i++) {
    idra_motor_behavior_params *b = &m->params.behaviors[i];
    idra_motor_slot *s = &m->slots[i];
    s->state = -1;
    s->movement = -1;
    if (b->kind == IDRA_MOTOR_GAZE) {
      rc = idra_gaze_init(&s->gaze, &b->gaze, params->seed ^ (0x9e3779b97f4a7c15ull * (i + 1)));
      continue;
    }
    b->policy = table_params(params, b);
    idra_kmeans_params k = cluster_params(b);
    rc = idra_behavior_init(&s->table, &b->policy, arena);
    if (rc == IDRA_OK) rc = idra_kmeans_init(&s->clusters, &k, arena);
    if (rc != IDRA_OK) break;
    s->samples = idra_arena_zalloc(arena, (size_t)params->train_samples * b->state_dim * sizeof(idra_s), 0);
    s->weights = idra_arena_zalloc(arena, sizeof(idra_s) * b->n_actuators * P, 0);
    s->profiles = idra_arena_zalloc(arena, sizeof(idra_s) * b->n_actuators * S, 0);
    if (!s->samples || !s->weights || !s->profiles) rc = IDRA_ENOMEM;
  }
  if (rc != IDRA_OK) {
    idra_arena_reset(arena, mark);
    memset(m, 0, sizeof *m);
    return rc;
  }
  /* stream "moto" + k for the k-th dynamic behavior: the first one draws what the motor's one generator drew */
  for (uint32_t i = 0, k = 0; i < m->params.n_behaviors; i++)
    if (m->params.behaviors[i].kind == IDRA_MOTOR_DYNAMIC) idra_rng_seed(&m->slots[i].rng, params->seed, 0x6d6f746fu + k++);
  m->local = every_behavior(m);
  m->mode = IDRA_MOTOR_RANDOM;
  return IDRA_OK;
}

int idra_motor_here(const idra_motor *m, uint32_t i) { return (int)(m->local >> i & 1u); }

int idra_motor_placed(const idra_motor *m) { return m->local != every_behavior(m); }

/* A dynamic behavior that steps here. */
static int dynamic_here(const idra_motor *m, uint32_t i) {
  return m->params.behaviors[i].kind == IDRA_MOTOR_DYNAMIC && idra_motor_here(m, i);
}

int idra_motor_set_local(idra_motor *m, uint32_t behaviors) {
  if (!m || (m->params.n_behaviors < 32 && behaviors >> m->params.n_behaviors)) return IDRA_EINVAL;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++) /* running, what steps here needs its clusters */
    if ((behaviors >> i & 1u) && m->params.behaviors[i].kind == IDRA_MOTOR_DYNAMIC && m->mode == IDRA_MOTOR_RUN &&
        m->slots[i].clusters.count == 0)
      return IDRA_ESTATE;
  m->local = behaviors;
  return IDRA_OK;
}

int idra_motor_dynamic_here(const idra_motor *m) {
  for (uint32_t i = 0; m && i < m->params.n_behaviors; i++)
    if (dynamic_here(m, i)) return 1;
  return 0;
}

int idra_motor_set_mode(idra_motor *m, idra_motor_mode mode) {
  if (!m || (unsigned)mode > IDRA_MOTOR_RUN) return IDRA_EINVAL;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++)
    if (dynamic_here(m, i) && mode == IDRA_MOTOR_RUN && m->slots[i].clusters.count == 0) return IDRA_ESTATE;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++) {
    if (m->params.behaviors[i].kind != IDRA_MOTOR_DYNAMIC) continue;
    idra_behavior_forget_previous(&m->slots[i].table);
    m->slots[i].q_valid = 0;
    if (mode == IDRA_MOTOR_COLLECT) m->slots[i].collected = 0;
  }
  m->mode = mode;
  return IDRA_OK;
}

static void synthesize(const idra_motor *m, const idra_motor_behavior_params *b, idra_motor_slot *s) {
  const size_t P = m->params.primitives.count, S = m->params.primitives.samples;
  for (uint32_t a = 0; a < b->n_actuators; a++)
    idra_primitives_synthesize(&m->bank, s->weights + a * P, s->profiles + a * S);
}

/* The behavior's actuator readings, if the caller passed all of them. */
static int read_actuators(const idra_motor_behavior_params *b, const idra_motor_input *in, idra_s *q) {
  if (!in->joints) return 0;
  for (uint32_t a = 0; a < b->n_actuators; a++) {
    if (b->actuators[a] >= in->n_joints) return 0;
    q[a] = in->joints[b->actuators[a]];
  }
  return 1;
}

/* True if no actuator moved by more than the tolerance since the command. */
static int arm_still(const idra_motor_behavior_params *b, const idra_motor_slot *s, const idra_s *q) {
  for (uint32_t a = 0; a < b->n_actuators; a++)
    if (idra_abs(idra_sub(q[a], s->q_command[a])) > b->still_tolerance) return 0;
  return 1;
}

static int step_dynamic(idra_motor *m, uint32_t i, const idra_motor_input *in, idra_motor_command *c) {
  const idra_motor_behavior_params *b = &m->params.behaviors[i];
  idra_motor_slot *s = &m->slots[i];
  const size_t per = (size_t)b->n_actuators * m->params.primitives.count;
  const idra_s *x = in->state[i];
  if (m->mode != IDRA_MOTOR_RANDOM && !x) return IDRA_EINVAL;
  s->state = -1;
  s->movement = -1;
  if (m->mode == IDRA_MOTOR_RUN) {
    uint32_t state;
    int rc = idra_kmeans_nearest(&s->clusters, x, &state, NULL);
    if (rc != IDRA_OK) return rc;
    idra_s reward = b->reward == IDRA_SIGNAL_PHYLOGENETIC ? in->phylogenetic : in->relevant;
    idra_s q[IDRA_BEHAVIOR_MAX_ACTUATORS];
    const int have_q = read_actuators(b, in, q);
    if (have_q && s->q_valid && s->table.prev_movement >= 0 && arm_still(b, s, q)) {
      reward = 0; /* the movement failed: see the file comment */
      s->stills++;
    }
    if (have_q) memcpy(s->q_command, q, b->n_actuators * sizeof(idra_s));
    s->q_valid = (uint8_t)have_q;
    idra_behavior_choice choice;
    rc = idra_behavior_step(&s->table, state, reward, &s->rng, &choice);
    if (rc != IDRA_OK) return rc;
    memcpy(s->weights, choice.weights, per * sizeof(idra_s));
    s->state = (int32_t)state;
    s->movement = (int32_t)choice.movement;
    s->pick = choice.kind;
  } else {
    s->q_valid = 0;
    if (m->mode == IDRA_MOTOR_COLLECT && s->collected < m->params.train_samples) {
      memcpy(s->samples + (size_t)s->collected * b->state_dim, x, b->state_dim * sizeof(idra_s));
      s->collected++;
    }
    idra_profile_random_weights(&s->rng, s->weights, per);
  }
  synthesize(m, b, s);
  c->samples = m->params.primitives.samples;
  c->profiles = s->profiles;
  c->duration = b->duration;
  c->stroke = b->policy.stroke;
  c->motor_state = s->state;
  c->movement = s->movement;
  c->pick = s->pick;
  return IDRA_OK;
}

int idra_motor_step(idra_motor *m, const idra_motor_input *in, idra_motor_output *out) {
  if (!m || !in || !out) return IDRA_EINVAL;
  memset(out, 0, sizeof *out);
  out->n_behaviors = m->params.n_behaviors;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++) {
    const idra_motor_behavior_params *b = &m->params.behaviors[i];
    idra_motor_command *c = &out->commands[i];
    c->kind = b->kind;
    c->n_actuators = b->n_actuators;
    c->actuators = b->actuators;
    c->lo = b->lo;
    c->hi = b->hi;
    c->motor_state = -1;
    c->movement = -1;
    if (!idra_motor_here(m, i)) continue;
    c->here = 1;
    int rc;
    if (b->kind == IDRA_MOTOR_GAZE)
      rc = idra_gaze_step_goal(&m->slots[i].gaze, in->relevant, in->learned, in->phylogenetic, &c->targets[0],
                               &c->targets[1]);
    else
      rc = step_dynamic(m, i, in, c);
    if (rc != IDRA_OK) return rc;
  }
  m->steps++;
  return IDRA_OK;
}

void idra_motor_progress(const idra_motor *m, uint32_t *collected, uint32_t *required) {
  uint32_t c = UINT32_MAX;
  for (uint32_t i = 0; m && i < m->params.n_behaviors; i++)
    if (dynamic_here(m, i) && m->slots[i].collected < c) c = m->slots[i].collected;
  if (collected) *collected = c == UINT32_MAX ? 0 : c;
  if (required) *required = m ? m->params.train_samples : 0;
}

int idra_motor_collect_done(const idra_motor *m) {
  uint32_t c, r;
  idra_motor_progress(m, &c, &r);
  return m && c >= r;
}

size_t idra_motor_fit_bytes(const idra_motor_params *params) {
  if (!params_valid(params)) return 0;
  size_t most = 0;
  for (uint32_t i = 0; i < params->n_behaviors; i++) {
    const idra_motor_behavior_params *b = &params->behaviors[i];
    if (b->kind != IDRA_MOTOR_DYNAMIC) continue;
    idra_kmeans_params k = cluster_params(b);
    uint32_t kk = b->n_clusters < params->train_samples ? b->n_clusters : params->train_samples;
    size_t need = idra_kmeans_batch_bytes(&k, params->train_samples, kk);
    if (need > most) most = need;
  }
  return most;
}

int idra_motor_fit(idra_motor *m, idra_arena *workspace) {
  if (!m || !workspace) return IDRA_EINVAL;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++)
    if (dynamic_here(m, i) && m->slots[i].collected == 0) return IDRA_ESTATE;
  /* All or nothing: a short workspace must fail before any behavior is refitted. */
  size_t need = idra_motor_fit_bytes(&m->params);
  if (idra_arena_remaining(workspace) < need + IDRA_ARENA_ALIGN * 4) return IDRA_ENOMEM;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++) {
    const idra_motor_behavior_params *b = &m->params.behaviors[i];
    idra_motor_slot *s = &m->slots[i];
    if (!dynamic_here(m, i)) continue;
    idra_kmeans_batch_params bp = {b->n_clusters < s->collected ? b->n_clusters : s->collected,
                                   m->params.kmeans_max_iter, NULL};
    int rc = idra_kmeans_batch(&s->clusters, s->samples, s->collected, &bp, &s->rng, workspace, NULL, NULL);
    if (rc != IDRA_OK && rc != IDRA_ENOCONV) return rc;
    idra_behavior_forget_previous(&s->table);
    s->q_valid = 0;
  }
  m->mode = IDRA_MOTOR_RUN;
  return IDRA_OK;
}

/* ---- saving -------------------------------------------------------------- */

#define MOTOR_MAGIC 0x544f4d49u /* "IMOT" little-endian */
#define MOTOR_VERSION 3u /* 2: still-movement readings; 3: a generator per dynamic behavior */

/* A byte writer; p == NULL only counts. */
typedef struct writer {
  uint8_t *p;
  size_t cap, n;
  int ok;
} writer;

static void put_u64(writer *w, uint64_t v, int bytes) {
  if (w->p && w->n + (size_t)bytes > w->cap) w->ok = 0;
  if (w->p && w->ok)
    for (int i = 0; i < bytes; i++) w->p[w->n + (size_t)i] = (uint8_t)(v >> (8 * i));
  w->n += (size_t)bytes;
}
static void put_u32(writer *w, uint32_t v) { put_u64(w, v, 4); }
static void put_s(writer *w, idra_s v) {
#if IDRA_SCALAR_FIXED
  put_u32(w, (uint32_t)v);
#else
  uint32_t u;
  memcpy(&u, &v, 4);
  put_u32(w, u);
#endif
}
static void put_sum(writer *w, idra_kmeans_sum v) {
  uint64_t u;
  memcpy(&u, &v, 8);
  put_u64(w, u, 8);
}

typedef struct reader {
  const uint8_t *p;
  size_t n, pos;
  int ok;
} reader;

static uint64_t get_u64(reader *r, int bytes) {
  if (!r->ok || r->n - r->pos < (size_t)bytes) {
    r->ok = 0;
    return 0;
  }
  uint64_t v = 0;
  for (int i = 0; i < bytes; i++) v |= (uint64_t)r->p[r->pos + (size_t)i] << (8 * i);
  r->pos += (size_t)bytes;
  return v;
}
static uint32_t get_u32(reader *r) { return (uint32_t)get_u64(r, 4); }
static int32_t get_i32(reader *r) {
  uint32_t u = get_u32(r);
  return u <= INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;
}
static idra_s get_s(reader *r) {
  uint32_t u = get_u32(r);
#if IDRA_SCALAR_FIXED
  return u <= INT32_MAX ? (idra_s)u : (idra_s)(-(int32_t)(~u) - 1);
#else
  idra_s v;
  memcpy(&v, &u, 4);
  return v;
#endif
}
static idra_kmeans_sum get_sum(reader *r) {
  uint64_t u = get_u64(r, 8);
  idra_kmeans_sum v;
  memcpy(&v, &u, 8);
  return v;
}

static void put_s_array(writer *w, const idra_s *v, size_t n) {
  for (size_t i = 0; i < n; i++) put_s(w, v[i]);
}

/* The first dynamic behavior, whose generator the header holds (where version 2 had the motor's one); -1 if none. */
static int first_dynamic(const idra_motor *m) {
  for (uint32_t i = 0; i < m->params.n_behaviors; i++)
    if (m->params.behaviors[i].kind == IDRA_MOTOR_DYNAMIC) return (int)i;
  return -1;
}

static void write_state(const idra_motor *m, writer *w) {
  const int first = first_dynamic(m);
  idra_rng head; /* without dynamic behaviors: the stream that one would have, never drawn from */
  if (first >= 0) head = m->slots[first].rng;
  else idra_rng_seed(&head, m->params.seed, 0x6d6f746fu);
  put_u32(w, MOTOR_MAGIC);
  put_u32(w, MOTOR_VERSION);
  put_u32(w, IDRA_SCALAR_FIXED ? 1u : 0u);
  put_u32(w, m->params.n_behaviors);
  put_u32(w, (uint32_t)m->mode);
  put_u64(w, head.state, 8);
  put_u64(w, head.inc, 8);
  put_u64(w, m->steps, 8);
  const uint32_t P = m->params.primitives.count;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++) {
    const idra_motor_behavior_params *b = &m->params.behaviors[i];
    const idra_motor_slot *s = &m->slots[i];
    put_u32(w, (uint32_t)b->kind);
    if (b->kind == IDRA_MOTOR_GAZE) {
      put_u64(w, s->gaze.rng.state, 8);
      put_u64(w, s->gaze.rng.inc, 8);
      put_s(w, s->gaze.yaw);
      put_s(w, s->gaze.pitch);
      put_s(w, s->gaze.delta);
      if (b->gaze.return_gain > 0) { /* only then: a thesis walk's state is as before */
        put_u32(w, s->gaze.has_kept);
        put_u32(w, s->gaze.silent);
        put_s(w, s->gaze.kept_yaw);
        put_s(w, s->gaze.kept_pitch);
        put_s(w, s->gaze.kept_relevant);
        put_s(w, s->gaze.kept_learned);
      }
      continue;
    }
    if ((int)i != first) {
      put_u64(w, s->rng.state, 8);
      put_u64(w, s->rng.inc, 8);
    }
    const idra_behavior *t = &s->table;
    const uint32_t dim = b->state_dim, per = b->n_actuators * P;
    /* sizes, so a state saved for other params is told apart */
    put_u32(w, b->n_actuators);
    put_u32(w, P);
    put_u32(w, dim);
    put_u32(w, b->n_clusters);
    put_u32(w, t->params.max_movements);
    put_u32(w, m->params.train_samples);
    put_u32(w, s->collected);
    put_s_array(w, s->samples, (size_t)s->collected * dim);
    put_u32(w, s->clusters.count);
    for (uint32_t c = 0; c < s->clusters.count; c++) put_u32(w, s->clusters.counts[c]);
    for (size_t e = 0; e < (size_t)s->clusters.count * dim; e++) put_sum(w, s->clusters.sums[e]);
    put_u32(w, t->n_movements);
    put_u32(w, t->n_states_seen);
    put_u32(w, (uint32_t)t->prev_state);
    put_u32(w, (uint32_t)t->prev_movement);
    for (int k = 0; k < IDRA_PICK_KINDS; k++) put_u32(w, t->picks[k]);
    put_s_array(w, t->weights, (size_t)t->n_movements * per);
    for (uint32_t st = 0; st < t->params.max_states; st++) {
      put_u32(w, t->state_seen[st]);
      for (uint32_t mv = 0; mv < t->n_movements; mv++) {
        size_t c = (size_t)st * t->params.max_movements + mv;
        put_u32(w, t->cell_visits[c]);
        put_s(w, t->cell_value[c]);
      }
    }
    for (uint32_t mv = 0; mv < t->n_movements; mv++) put_u32(w, t->move_visits[mv]);
    put_u32(w, (uint32_t)s->state);
    put_u32(w, (uint32_t)s->movement);
    put_u32(w, (uint32_t)s->pick);
    put_s_array(w, s->weights, per);
    put_u32(w, s->q_valid);
    put_u32(w, s->stills);
    put_s_array(w, s->q_command, b->n_actuators);
  }
}

size_t idra_motor_save_bytes(const idra_motor *m) {
  if (!m) return 0;
  writer w = {NULL, 0, 0, 1};
  write_state(m, &w);
  return w.n;
}

int idra_motor_save(const idra_motor *m, uint8_t *buf, size_t size, size_t *written) {
  if (!m || !buf) return IDRA_EINVAL;
  writer w = {buf, size, 0, 1};
  write_state(m, &w);
  if (!w.ok) return IDRA_ENOMEM;
  if (written) *written = w.n;
  return IDRA_OK;
}

/* A saved cluster mean must lie in the k-means range (idra_kmeans_restore's rule). */
static int mean_ok(idra_kmeans_sum s, uint32_t count) {
#if IDRA_SCALAR_FIXED
  uint64_t u = s >= 0 ? (uint64_t)s : 0u - (uint64_t)s;
  return u / count <= (uint64_t)IDRA_KMEANS_RANGE;
#else
  double v = s / (double)count;
  return v >= -(double)IDRA_KMEANS_RANGE && v <= (double)IDRA_KMEANS_RANGE;
#endif
}

#define CHECK(cond, code) \
  do {                    \
    if (!(cond)) return (code); \
  } while (0)

/* Reads a state; writes into m only when apply (the first pass validates). */
static int read_state(idra_motor *m, reader *r, int apply) {
  CHECK(get_u32(r) == MOTOR_MAGIC && r->ok, IDRA_ECORRUPT);
  /* version 2 had one generator: the first dynamic behavior continues it, the others start their own streams */
  const uint32_t version = get_u32(r);
  CHECK((version == MOTOR_VERSION || version == 2u) && r->ok, IDRA_EMISMATCH);
  const int first = first_dynamic(m);
  idra_rng rngs[IDRA_MOTOR_MAX_BEHAVIORS];
  for (uint32_t i = 0; i < m->params.n_behaviors; i++) rngs[i] = m->slots[i].rng;
  CHECK(get_u32(r) == (IDRA_SCALAR_FIXED ? 1u : 0u) && r->ok, IDRA_EMISMATCH);
  CHECK(get_u32(r) == m->params.n_behaviors && r->ok, IDRA_EMISMATCH);
  uint32_t mode = get_u32(r);
  idra_rng rng;
  rng.state = get_u64(r, 8);
  rng.inc = get_u64(r, 8);
  uint64_t steps = get_u64(r, 8);
  CHECK(r->ok, IDRA_ECORRUPT);
  CHECK(mode <= IDRA_MOTOR_RUN && (rng.inc & 1u), IDRA_ECORRUPT);
  if (first >= 0) rngs[first] = rng;
  const uint32_t P = m->params.primitives.count;
  for (uint32_t i = 0; i < m->params.n_behaviors; i++) {
    const idra_motor_behavior_params *b = &m->params.behaviors[i];
    idra_motor_slot *s = &m->slots[i];
    CHECK(get_u32(r) == (uint32_t)b->kind && r->ok, IDRA_EMISMATCH);
    if (b->kind == IDRA_MOTOR_GAZE) {
      idra_gaze g = s->gaze;
      g.rng.state = get_u64(r, 8);
      g.rng.inc = get_u64(r, 8);
      g.yaw = get_s(r);
      g.pitch = get_s(r);
      g.delta = get_s(r);
      if (b->gaze.return_gain > 0) {
        uint32_t has = get_u32(r);
        g.silent = get_u32(r);
        g.kept_yaw = get_s(r);
        g.kept_pitch = get_s(r);
        g.kept_relevant = get_s(r);
        g.kept_learned = get_s(r);
        CHECK(r->ok && has <= 1 && g.kept_yaw >= g.params.yaw_min && g.kept_yaw <= g.params.yaw_max &&
                  g.kept_pitch >= g.params.pitch_min && g.kept_pitch <= g.params.pitch_max && g.kept_relevant >= 0 &&
                  g.kept_relevant <= IDRA_ONE && g.kept_learned >= 0 && g.kept_learned <= IDRA_ONE,
              IDRA_ECORRUPT);
        g.has_kept = (uint8_t)has;
      }
      CHECK(r->ok, IDRA_ECORRUPT);
      CHECK((g.rng.inc & 1u) && g.yaw >= g.params.yaw_min && g.yaw <= g.params.yaw_max &&
                g.pitch >= g.params.pitch_min && g.pitch <= g.params.pitch_max,
            IDRA_ECORRUPT);
      if (apply) s->gaze = g;
      continue;
    }
    if ((int)i != first && version >= 3u) {
      rngs[i].state = get_u64(r, 8);
      rngs[i].inc = get_u64(r, 8);
      CHECK(r->ok && (rngs[i].inc & 1u), IDRA_ECORRUPT);
    }
    idra_behavior *t = &s->table;
    const uint32_t dim = b->state_dim, per = b->n_actuators * P;
    const uint32_t sizes[6] = {b->n_actuators, P, dim, b->n_clusters, t->params.max_movements,
                               m->params.train_samples};
    for (int k = 0; k < 6; k++) CHECK(get_u32(r) == sizes[k] && r->ok, IDRA_EMISMATCH);
    uint32_t collected = get_u32(r);
    CHECK(r->ok && collected <= m->params.train_samples, IDRA_ECORRUPT);
    for (size_t e = 0; e < (size_t)collected * dim; e++) {
      idra_s v = get_s(r);
      if (apply) s->samples[e] = v;
    }
    uint32_t count = get_u32(r);
    /* running, a behavior stepped here has its clusters (one stepped on another node has none) */
    CHECK(r->ok && count <= b->n_clusters && (mode != IDRA_MOTOR_RUN || count > 0 || !idra_motor_here(m, i)),
          IDRA_ECORRUPT);
    const size_t counts_at = r->pos;
    for (uint32_t c = 0; c < count; c++) {
      uint32_t n = get_u32(r);
      CHECK(r->ok && n > 0, IDRA_ECORRUPT);
      if (apply) s->clusters.counts[c] = n;
    }
    for (size_t e = 0; e < (size_t)count * dim; e++) {
      idra_kmeans_sum v = get_sum(r);
      reader at = {r->p, r->n, counts_at + 4 * (e / dim), 1}; /* this cluster's count, read above */
      CHECK(r->ok && mean_ok(v, get_u32(&at)), IDRA_ECORRUPT);
      if (apply) s->clusters.sums[e] = v;
    }
    CHECK(r->ok, IDRA_ECORRUPT);
    uint32_t n_mov = get_u32(r), n_seen = get_u32(r);
    int32_t prev_state = get_i32(r), prev_movement = get_i32(r);
    uint32_t picks[IDRA_PICK_KINDS];
    for (int k = 0; k < IDRA_PICK_KINDS; k++) picks[k] = get_u32(r);
    CHECK(r->ok, IDRA_ECORRUPT);
    CHECK(n_mov <= t->params.max_movements && n_seen <= t->params.max_states, IDRA_ECORRUPT);
    CHECK((prev_state < 0) == (prev_movement < 0) && prev_state >= -1 && prev_movement >= -1 &&
              prev_state < (int32_t)t->params.max_states && prev_movement < (int32_t)n_mov,
          IDRA_ECORRUPT);
    if (apply) {
      memset(t->cell_value, 0, sizeof(idra_s) * t->params.max_states * t->params.max_movements);
      memset(t->cell_visits, 0, sizeof(uint32_t) * t->params.max_states * t->params.max_movements);
      memset(t->move_visits, 0, sizeof(uint32_t) * t->params.max_movements);
      memset(t->weights, 0, sizeof(idra_s) * t->params.max_movements * per);
      t->n_movements = n_mov;
      t->n_states_seen = n_seen;
      t->prev_state = prev_state;
      t->prev_movement = prev_movement;
      for (int k = 0; k < IDRA_PICK_KINDS; k++) t->picks[k] = picks[k];
    }
    for (size_t e = 0; e < (size_t)n_mov * per; e++) {
      idra_s v = get_s(r);
      if (apply) t->weights[e] = v;
    }
    uint32_t seen_count = 0;
    for (uint32_t st = 0; st < t->params.max_states; st++) {
      uint32_t seen = get_u32(r);
      CHECK(r->ok && seen <= 1, IDRA_ECORRUPT);
      seen_count += seen;
      if (apply) t->state_seen[st] = (uint8_t)seen;
      for (uint32_t mv = 0; mv < n_mov; mv++) {
        uint32_t visits = get_u32(r);
        idra_s v = get_s(r);
        CHECK(r->ok && (seen || visits == 0), IDRA_ECORRUPT);
        if (apply) {
          size_t c = (size_t)st * t->params.max_movements + mv;
          t->cell_visits[c] = visits;
          t->cell_value[c] = v;
        }
      }
    }
    CHECK(seen_count == n_seen, IDRA_ECORRUPT);
    for (uint32_t mv = 0; mv < n_mov; mv++) {
      uint32_t v = get_u32(r);
      if (apply) t->move_visits[mv] = v;
    }
    int32_t state = get_i32(r), movement = get_i32(r);
    uint32_t pick = get_u32(r);
    CHECK(r->ok, IDRA_ECORRUPT);
    CHECK(state >= -1 && state < (int32_t)b->n_clusters && movement >= -1 && movement < (int32_t)n_mov &&
              pick < IDRA_PICK_KINDS,
          IDRA_ECORRUPT);
    for (uint32_t e = 0; e < per; e++) {
      idra_s v = get_s(r);
      if (apply) s->weights[e] = v;
    }
    uint32_t q_valid = get_u32(r), stills = get_u32(r);
    idra_s q_command[IDRA_BEHAVIOR_MAX_ACTUATORS];
    for (uint32_t a = 0; a < b->n_actuators; a++) q_command[a] = get_s(r);
    CHECK(r->ok && q_valid <= 1, IDRA_ECORRUPT);
    if (apply) {
      s->q_valid = (uint8_t)q_valid;
      s->stills = stills;
      memcpy(s->q_command, q_command, b->n_actuators * sizeof(idra_s));
      s->collected = collected;
      s->state = state;
      s->movement = movement;
      s->pick = (idra_pick_kind)pick;
      int rc = idra_kmeans_restore(&s->clusters, count, s->clusters.sums, s->clusters.counts);
      if (rc != IDRA_OK) return rc; /* cannot happen: validated in the first pass */
      synthesize(m, b, s);
    }
  }
  CHECK(r->pos == r->n, IDRA_ECORRUPT);
  if (apply) {
    m->mode = (idra_motor_mode)mode;
    for (uint32_t i = 0; i < m->params.n_behaviors; i++)
      if (m->params.behaviors[i].kind == IDRA_MOTOR_DYNAMIC) m->slots[i].rng = rngs[i];
    m->steps = steps;
  }
  return IDRA_OK;
}

int idra_motor_load(idra_motor *m, const uint8_t *buf, size_t size) {
  if (!m || !buf) return IDRA_EINVAL;
  reader r = {buf, size, 0, 1};
  int rc = read_state(m, &r, 0);
  if (rc != IDRA_OK) return rc;
  reader r2 = {buf, size, 0, 1};
  return read_state(m, &r2, 1);
}

int idra_motor_check(const idra_motor *m, const uint8_t *buf, size_t size) {
  if (!m || !buf) return IDRA_EINVAL;
  reader r = {buf, size, 0, 1};
  return read_state((idra_motor *)m, &r, 0); /* the validating pass writes nothing */
}

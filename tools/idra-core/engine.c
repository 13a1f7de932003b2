#include "engine.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra/arena.h"
#include "idra/status.h"

#define SLACK 64 /* alignment slack per allocation */

static int fail(char *why, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *why, size_t n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (why && n) vsnprintf(why, n, fmt, ap);
  va_end(ap);
  return -1;
}

/* ---- configuration -> core parameters ---- */

static idra_logpolar_params lp_params(const cfg_filter *f, const cfg_sensor *s) {
  idra_logpolar_params p = idra_logpolar_default_params((uint16_t)s->width, (uint16_t)s->height);
  p.rings = (uint16_t)f->rings, p.wedges = (uint16_t)f->wedges;
  p.r_inner = idra_from_double(f->r_inner), p.r_outer = idra_from_double(f->r_outer);
  p.contrast = f->contrast_minmax ? IDRA_CONTRAST_MINMAX : IDRA_CONTRAST_NONE;
  p.contrast_floor = idra_from_double(f->contrast_floor);
  return p;
}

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
    if (rb->joints_filter >= 0 && net->behaviors[b].state == CFG_STATE_JOINTS) used[rb->joints_filter] = 1;
  }
  for (int i = 0; i < r->n_filters; i++) {
    if (!used[i]) continue;
    int k = (int)r->filters[i].kind;
    if (of_kind[k] >= 0)
      return fail(why, n, "the net uses [filter %s] and [filter %s], both %s: one filter per kind", r->filters[of_kind[k]].name,
                  r->filters[i].name, cfg_filter_kind_name((cfg_filter_kind)k));
    of_kind[k] = i;
  }
  int g = of_kind[IDRA_FILTER_LOGPOLAR_GRAY], s = of_kind[IDRA_FILTER_LOGPOLAR_SATURATION];
  if (g >= 0 && s >= 0) {
    const cfg_filter *a = &r->filters[g], *b = &r->filters[s];
    if (a->sensor != b->sensor || a->rings != b->rings || a->wedges != b->wedges || a->r_inner != b->r_inner ||
        a->r_outer != b->r_outer)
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
  idra_im_params p = idra_im_default_params((uint32_t)m->dim);
  p.train_samples = m->ica_samples;
  p.ica.max_components = m->ica_components;
  p.ica.max_iter = m->ica_max_iter;
  p.ica.tol = IDRA_ICA_FRAC(m->ica_tol);
  p.ica.eig_threshold = IDRA_ICA_FRAC(m->ica_eig_threshold);
  p.ica.method = m->ica_deflation ? IDRA_ICA_DEFLATION : IDRA_ICA_SYMMETRIC;
  p.ica.seed = cfg->net.seed * 1000u + (uint64_t)i + 1;
  p.kmeans.max_clusters = m->max_categories;
  p.kmeans.threshold = idra_from_double(m->join_threshold);
  p.kmeans.min_centroid_distance = idra_from_double(m->min_centroid_distance);
  p.kmeans.max_points = m->max_points;
  p.kmeans.metric = m->metric_rms ? IDRA_KMEANS_RMS : IDRA_KMEANS_EUCLIDEAN;
  p.kmeans.activation = m->activation_linear ? IDRA_KMEANS_LINEAR : IDRA_KMEANS_GAUSSIAN;
  p.kmeans.width = idra_from_double(m->width);
  p.ontogenetic.learning_rate = idra_from_double(m->learning_rate);
  p.ontogenetic.fix_threshold = idra_from_double(m->fix_threshold);
  p.creation_gate = idra_from_double(m->gate);
  p.norm = m->normalise_l2 ? IDRA_IM_NORM_L2 : IDRA_IM_NORM_NONE;
  p.hebbian = m->hebbian == CFG_SIGNAL_PHYLOGENETIC ? IDRA_IM_HEBBIAN_PHYLOGENETIC : IDRA_IM_HEBBIAN_RELEVANT;
  d->params = p;
}

static void net_desc(const cfg_all *cfg, idra_net_module_desc *md, idra_net_desc *nd) {
  memset(nd, 0, sizeof *nd);
  for (int i = 0; i < cfg->net.n_modules; i++) module_desc(cfg, i, &md[i]);
  nd->n_modules = (uint32_t)cfg->net.n_modules;
  nd->modules = md;
  for (int i = 0; i < cfg->robot.n_filters; i++) {
    const cfg_filter *f = &cfg->robot.filters[i];
    if (f->kind != CFG_FILTER_CARTESIAN_RGB) nd->filter_len[f->kind] = (uint32_t)f->len;
  }
  nd->output = (uint32_t)cfg->net.output;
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

int engine_sizes_get(const cfg_all *cfg, engine_sizes *sz, char *why, size_t n) {
  memset(sz, 0, sizeof *sz);
  int of_kind[IDRA_FILTER_KIND_COUNT];
  if (pick_filters(cfg, of_kind, why, n)) return -1;
  const cfg_robot *r = &cfg->robot;
  for (int k = 0; k < IDRA_FILTER_KIND_COUNT; k++) {
    if (of_kind[k] < 0) continue;
    const cfg_filter *f = &r->filters[of_kind[k]];
    const cfg_sensor *s = &r->sensors[f->sensor];
    sz->filters += f->len * sizeof(idra_s) + SLACK;
    if (k == IDRA_FILTER_LOGPOLAR_SPECTRUM) {
      idra_lpspectrum_params p = idra_lpspectrum_default_params((uint16_t)s->width, (uint16_t)s->height);
      p.geometry = lp_params(f, s);
      p.sigma = idra_from_double(f->sigma), p.harmonics = (uint16_t)f->harmonics, p.gain = idra_from_double(f->gain);
      size_t b = idra_lpspectrum_bytes(&p);
      if (!b) return fail(why, n, "[filter %s]: the spectrum parameters are refused by the core", f->name);
      sz->filters += b + SLACK;
    } else if (k == IDRA_FILTER_LOGPOLAR_GRAY || k == IDRA_FILTER_LOGPOLAR_SATURATION) {
      if (k == IDRA_FILTER_LOGPOLAR_SATURATION && of_kind[IDRA_FILTER_LOGPOLAR_GRAY] >= 0) continue;
      idra_logpolar_params p = lp_params(f, s);
      size_t b = idra_logpolar_bytes(&p);
      if (!b) return fail(why, n, "[filter %s]: the log-polar parameters are refused by the core", f->name);
      sz->filters += b + SLACK;
    }
  }
  idra_net_module_desc md[IDRA_NET_MAX_MODULES];
  idra_net_desc nd;
  net_desc(cfg, md, &nd);
  idra_net_error err;
  int rc = idra_net_validate(&nd, &err);
  if (rc != IDRA_OK) return net_error(cfg, &err, rc, why, n);
  if (idra_net_bytes(&nd, IDRA_IM_STORAGE_RUN, &sz->net_run) != IDRA_OK ||
      idra_net_bytes(&nd, IDRA_IM_STORAGE_TRAINING, &sz->net_train) != IDRA_OK ||
      idra_net_train_workspace_bytes(&nd, &sz->workspace) != IDRA_OK)
    return fail(why, n, "the network's sizes overflow");
  sz->total = sz->filters + sz->net_train + sz->workspace + 4 * SLACK;
  return 0;
}

int engine_init(engine *e, const cfg_all *cfg, engine_mode mode, char *why, size_t n) {
  memset(e, 0, sizeof *e);
  e->cfg = cfg, e->mode = mode, e->gaze_behavior = -1;
  const cfg_robot *r = &cfg->robot;
  const cfg_net *net = &cfg->net;
  for (int b = 0; b < net->n_behaviors; b++)
    if (r->behaviors[net->behaviors[b].robot_behavior].kind == CFG_BEHAVIOR_DYNAMIC)
      return fail(why, n, "[behavior %s] is a dynamic behavior: the Motor System (idra/agent.h) is not merged yet",
                  net->behaviors[b].name);
  engine_sizes sz;
  if (engine_sizes_get(cfg, &sz, why, n)) return -1;
  size_t want = mode == ENGINE_RUN ? sz.filters + sz.net_run + 4 * SLACK : sz.total;
  if (want > (size_t)(net->arena_mb * 1048576.0))
    return fail(why, n, "needs %.1f MB, more than [net] arena_mb = %g", (double)want / 1048576.0, net->arena_mb);
  e->buf = malloc(want);
  if (!e->buf) return fail(why, n, "cannot allocate %zu bytes", want);
  e->buf_size = want;
  size_t main_size = mode == ENGINE_RUN ? want : want - sz.workspace - SLACK;
  if (idra_arena_init(&e->arena, e->buf, main_size) != IDRA_OK) return fail(why, n, "arena");
  if (mode != ENGINE_RUN && idra_arena_init(&e->ws, e->buf + main_size, want - main_size) != IDRA_OK)
    return fail(why, n, "workspace arena");
  if (pick_filters(cfg, e->filter_of_kind, why, n)) return -1;
  for (int k = 0; k < IDRA_FILTER_KIND_COUNT; k++) {
    int fi = e->filter_of_kind[k];
    if (fi < 0) continue;
    const cfg_filter *f = &r->filters[fi];
    const cfg_sensor *s = &r->sensors[f->sensor];
    int rc = IDRA_OK;
    if (k == IDRA_FILTER_LOGPOLAR_GRAY || (k == IDRA_FILTER_LOGPOLAR_SATURATION && e->filter_of_kind[0] < 0)) {
      idra_logpolar_params p = lp_params(f, s);
      rc = idra_logpolar_init(&e->lp, &p, &e->arena);
    } else if (k == IDRA_FILTER_LOGPOLAR_SPECTRUM) {
      idra_lpspectrum_params p = idra_lpspectrum_default_params((uint16_t)s->width, (uint16_t)s->height);
      p.geometry = lp_params(f, s);
      p.sigma = idra_from_double(f->sigma), p.harmonics = (uint16_t)f->harmonics, p.gain = idra_from_double(f->gain);
      rc = idra_lpspectrum_init(&e->sp, &p, &e->arena);
    } else if (k == IDRA_FILTER_JOINT_VECTOR) {
      idra_s lo[IDRA_JOINTS_MAX], hi[IDRA_JOINTS_MAX];
      for (int j = 0; j < f->n_joints; j++) {
        lo[j] = idra_from_double(r->actuators[f->joint_actuator[j]].lo);
        hi[j] = idra_from_double(r->actuators[f->joint_actuator[j]].hi);
      }
      rc = idra_jointvec_init(&e->jv, (uint32_t)f->n_joints, lo, hi);
    }
    if (rc != IDRA_OK) return fail(why, n, "[filter %s]: %s", f->name, idra_strerror(rc));
    e->out_len[k] = f->len;
    e->out[k] = idra_arena_zalloc(&e->arena, f->len * sizeof(idra_s), 16);
    if (!e->out[k]) return fail(why, n, "arena too small for [filter %s]", f->name);
  }
  idra_phylogenetic_params pp = {0};
  pp.count = (uint32_t)net->n_instincts;
  pp.combine = (idra_phylo_combine)net->combine;
  for (int i = 0; i < net->n_instincts; i++) {
    const cfg_instinct *in = &r->instincts[net->instincts[i]];
    idra_instinct_params *ip = &pp.instincts[i];
    ip->kind = (idra_instinct_kind)in->kind;
    ip->filter = (idra_filter_kind)r->filters[in->filter].kind;
    ip->threshold = idra_from_double(in->threshold);
    ip->gain = idra_from_double(in->gain);
    ip->expected_len = r->filters[in->filter].len;
  }
  int rc = idra_phylogenetic_init(&e->phylo, &pp);
  if (rc != IDRA_OK) return fail(why, n, "[phylogenetic]: %s", idra_strerror(rc));
  net_desc(cfg, e->mdesc, &e->ndesc);
  idra_net_error err;
  rc = idra_net_init(&e->net, &e->ndesc, mode == ENGINE_RUN ? IDRA_IM_STORAGE_RUN : IDRA_IM_STORAGE_TRAINING, &e->arena,
                     &err);
  if (rc != IDRA_OK) return net_error(cfg, &err, rc, why, n);
  for (int b = 0; b < net->n_behaviors; b++) {
    const cfg_robot_behavior *rb = &r->behaviors[net->behaviors[b].robot_behavior];
    if (rb->kind != CFG_BEHAVIOR_GAZE) continue;
    e->gaze_behavior = b;
    e->gaze_signal = net->behaviors[b].signal_module;
    idra_gaze_params gp = idra_gaze_default_params();
    gp.c1 = idra_from_double(rb->c1), gp.c2 = idra_from_double(rb->c2), gp.c3 = idra_from_double(rb->c3);
    gp.yaw_min = idra_from_double(rb->yaw_min), gp.yaw_max = idra_from_double(rb->yaw_max);
    gp.pitch_min = idra_from_double(rb->pitch_min), gp.pitch_max = idra_from_double(rb->pitch_max);
    rc = idra_gaze_init(&e->gaze, &gp, net->seed * 7919u + 17);
    if (rc != IDRA_OK) return fail(why, n, "[behavior %s]: %s", rb->name, idra_strerror(rc));
  }
  idra_rng_seed(&e->train_rng, net->seed, 99);
  return 0;
}

void engine_free(engine *e) {
  free(e->buf);
  e->buf = NULL;
}

int engine_step(engine *e, const idra_image *img, const double *joints, engine_output *out, char *why, size_t n) {
  memset(out, 0, sizeof *out);
  const cfg_robot *r = &e->cfg->robot;
  idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0}};
  int rc = IDRA_OK;
  int g = e->filter_of_kind[IDRA_FILTER_LOGPOLAR_GRAY], s = e->filter_of_kind[IDRA_FILTER_LOGPOLAR_SATURATION];
  if ((g >= 0 || s >= 0 || e->filter_of_kind[IDRA_FILTER_LOGPOLAR_SPECTRUM] >= 0) && !img)
    return fail(why, n, "no camera frame");
  if (g >= 0 && s >= 0) rc = idra_logpolar_gray_saturation(&e->lp, img, e->out[0], e->out[1]);
  else if (g >= 0) rc = idra_logpolar_gray(&e->lp, img, e->out[0]);
  else if (s >= 0) rc = idra_logpolar_saturation(&e->lp, img, e->out[1]);
  if (rc != IDRA_OK) return fail(why, n, "log-polar filter: %s", idra_strerror(rc));
  if (e->filter_of_kind[IDRA_FILTER_LOGPOLAR_SPECTRUM] >= 0) {
    rc = idra_logpolar_spectrum(&e->sp, img, e->out[IDRA_FILTER_LOGPOLAR_SPECTRUM]);
    if (rc != IDRA_OK) return fail(why, n, "spectrum filter: %s", idra_strerror(rc));
  }
  int jf = e->filter_of_kind[IDRA_FILTER_JOINT_VECTOR];
  if (jf >= 0) {
    if (!joints) return fail(why, n, "no joint state");
    const cfg_filter *f = &r->filters[jf];
    idra_s q[IDRA_JOINTS_MAX];
    for (int j = 0; j < f->n_joints; j++) q[j] = idra_from_double(joints[f->joints[j]]);
    rc = idra_joint_vector(&e->jv, q, e->out[IDRA_FILTER_JOINT_VECTOR]);
    if (rc != IDRA_OK) return fail(why, n, "joint filter: %s", idra_strerror(rc));
  }
  for (int k = 0; k < IDRA_FILTER_KIND_COUNT; k++)
    if (e->out[k]) views[k] = (idra_filter_view){e->out[k], e->out_len[k]};
  idra_s phylo = 0;
  rc = idra_phylogenetic_step(&e->phylo, views, &phylo);
  if (rc != IDRA_OK) return fail(why, n, "phylogenetic: %s", idra_strerror(rc));
  e->last_phylo = phylo;
  rc = idra_net_step(&e->net, views, phylo);
  if (rc != IDRA_OK) return fail(why, n, "network step: %s", idra_strerror(rc));
  if (e->gaze_behavior >= 0) {
    idra_s yaw, pitch;
    if (e->mode == ENGINE_TRAIN_NET) {
      /* ICA samples at uniformly random gazes (DESIGN §6), not along the walk. */
      const idra_gaze_params *gp = &e->gaze.params;
      yaw = idra_rng_uniform(&e->train_rng, gp->yaw_min, gp->yaw_max);
      pitch = idra_rng_uniform(&e->train_rng, gp->pitch_min, gp->pitch_max);
    } else {
      idra_s rel = e->net.modules[e->gaze_signal].relevant;
      rc = idra_gaze_step(&e->gaze, rel, &yaw, &pitch);
      if (rc != IDRA_OK) return fail(why, n, "gaze: %s", idra_strerror(rc));
    }
    out->has_gaze = 1;
    out->yaw = idra_to_double(yaw), out->pitch = idra_to_double(pitch);
  }
  e->steps++;
  return 0;
}

int engine_train(engine *e, uint32_t *trained, char *why, size_t n) {
  uint32_t t = 0;
  int rc = idra_net_train(&e->net, &e->ws, &t);
  if (trained) *trained = t;
  if (rc != IDRA_OK && rc != IDRA_ENOCONV) return fail(why, n, "training: %s", idra_strerror(rc));
  return 0;
}

int engine_net_trained(const engine *e) { return idra_net_trained(&e->net); }

double engine_progress(const engine *e) {
  double got = 0, need = 0;
  for (uint32_t i = 0; i < e->net.n_modules; i++) {
    const idra_im *im = &e->net.modules[i];
    need += im->params.train_samples;
    got += im->phase == IDRA_IM_TRAINED ? im->params.train_samples : im->collected;
  }
  return need > 0 ? got / need : 1.0;
}

/* ---- saved state ---- */

#define MAGIC "IDRACORE"
#define FORMAT_VERSION 1u

static uint32_t crc32_of(const uint8_t *p, size_t n) {
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; i++) {
    c ^= p[i];
    for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

typedef struct wbuf {
  uint8_t *p;
  size_t len, cap;
} wbuf;

static void put(wbuf *w, const void *src, size_t n) {
  if (w->len + n > w->cap) {
    w->cap = (w->len + n) * 2 + 256;
    w->p = realloc(w->p, w->cap);
    if (!w->p) abort();
  }
  memcpy(w->p + w->len, src, n);
  w->len += n;
}
static void put_u32(wbuf *w, uint32_t v) { put(w, &v, sizeof v); }
static void put_u64(wbuf *w, uint64_t v) { put(w, &v, sizeof v); }

int engine_save(const engine *e, void **data, size_t *size) {
  wbuf w = {0};
  put(&w, MAGIC, 8);
  put_u32(&w, FORMAT_VERSION);
  put_u32(&w, IDRA_SCALAR_FIXED ? 1u : 2u);
  put_u64(&w, e->cfg->hash);
  put_u32(&w, e->net.n_modules);
  put_u64(&w, e->steps);
  for (uint32_t i = 0; i < e->net.n_modules; i++) {
    const idra_im *im = &e->net.modules[i];
    uint32_t nc = im->phase == IDRA_IM_TRAINED ? im->ica.n_components : 0, dim = im->ica.dim;
    put_u32(&w, dim);
    put_u32(&w, nc);
    if (!nc) continue;
    put(&w, im->ica.mean, dim * sizeof(idra_s));
    put(&w, im->ica.ic, (size_t)nc * dim * sizeof(idra_s));
    put(&w, im->ica.ic_shift, nc * sizeof(int32_t));
    put(&w, im->ica.offset, nc * sizeof(idra_acc));
    uint32_t count = im->kmeans.count, kdim = im->kmeans.params.dim;
    put_u32(&w, kdim);
    put_u32(&w, count);
    put(&w, im->kmeans.counts, count * sizeof(uint32_t));
    put(&w, im->kmeans.sums, (size_t)count * kdim * sizeof(idra_kmeans_sum));
    put_u32(&w, im->ontogenetic.count);
    put(&w, im->ontogenetic.weights, im->ontogenetic.count * sizeof(idra_s));
  }
  put(&w, &e->gaze.rng, sizeof e->gaze.rng);
  put(&w, &e->gaze.yaw, sizeof e->gaze.yaw);
  put(&w, &e->gaze.pitch, sizeof e->gaze.pitch);
  put_u32(&w, crc32_of(w.p, w.len));
  *data = w.p;
  *size = w.len;
  return 0;
}

typedef struct rbuf {
  const uint8_t *p;
  size_t len, off;
  int bad;
} rbuf;

static const void *get(rbuf *r, size_t n) {
  if (r->bad || n > r->len - r->off) {
    r->bad = 1;
    return NULL;
  }
  const void *p = r->p + r->off;
  r->off += n;
  return p;
}
static uint32_t get_u32(rbuf *r) {
  uint32_t v = 0;
  const void *p = get(r, sizeof v);
  if (p) memcpy(&v, p, sizeof v);
  return v;
}
static uint64_t get_u64(rbuf *r) {
  uint64_t v = 0;
  const void *p = get(r, sizeof v);
  if (p) memcpy(&v, p, sizeof v);
  return v;
}

int engine_load(engine *e, const void *data, size_t size, char *why, size_t n) {
  const uint8_t *b = data;
  if (size < 8 + 4 + 4 || memcmp(b, MAGIC, 8)) return fail(why, n, "not an idra-core state file (bad magic)");
  uint32_t crc;
  memcpy(&crc, b + size - 4, 4);
  if (crc32_of(b, size - 4) != crc) return fail(why, n, "corrupt: CRC-32 mismatch");
  rbuf r = {b, size - 4, 8, 0};
  uint32_t ver = get_u32(&r), scalar = get_u32(&r);
  if (ver != FORMAT_VERSION) return fail(why, n, "format version %u, this program reads %u", ver, FORMAT_VERSION);
  if (scalar != (IDRA_SCALAR_FIXED ? 1u : 2u))
    return fail(why, n, "saved by the %s build, this is the %s build", scalar == 1 ? "fixed" : "float",
                IDRA_SCALAR_FIXED ? "fixed" : "float");
  uint64_t hash = get_u64(&r);
  if (hash != e->cfg->hash)
    return fail(why, n, "saved with another configuration (hash %016llx, now %016llx)", (unsigned long long)hash,
                (unsigned long long)e->cfg->hash);
  uint32_t nm = get_u32(&r);
  if (nm != e->net.n_modules) return fail(why, n, "mismatch: %u modules saved, the net has %u", nm, e->net.n_modules);
  uint64_t steps = get_u64(&r);
  for (uint32_t i = 0; i < nm && !r.bad; i++) {
    idra_im *im = &e->net.modules[i];
    uint32_t dim = get_u32(&r), nc = get_u32(&r);
    if (dim != im->ica.dim || nc > im->ica.capacity)
      return fail(why, n, "mismatch: module %s saved with dim %u / %u components", e->cfg->net.modules[i].name, dim, nc);
    if (!nc) continue;
    const void *mean = get(&r, dim * sizeof(idra_s)), *ic = get(&r, (size_t)nc * dim * sizeof(idra_s));
    const void *sh = get(&r, nc * sizeof(int32_t)), *off = get(&r, nc * sizeof(idra_acc));
    if (r.bad) break;
    memcpy(im->ica.mean, mean, dim * sizeof(idra_s));
    memcpy(im->ica.ic, ic, (size_t)nc * dim * sizeof(idra_s));
    memcpy(im->ica.ic_shift, sh, nc * sizeof(int32_t));
    memcpy(im->ica.offset, off, nc * sizeof(idra_acc));
    im->ica.n_components = nc;
    int rc = idra_im_activate(im);
    if (rc != IDRA_OK) return fail(why, n, "module %s: %s", e->cfg->net.modules[i].name, idra_strerror(rc));
    uint32_t kdim = get_u32(&r), count = get_u32(&r);
    if (r.bad) break;
    if (kdim != im->kmeans.params.dim || count > im->kmeans.params.max_clusters)
      return fail(why, n, "corrupt: module %s clusters", e->cfg->net.modules[i].name);
    const void *counts = get(&r, count * sizeof(uint32_t)), *sums = get(&r, (size_t)count * kdim * sizeof(idra_kmeans_sum));
    if (r.bad) break;
    uint32_t *cbuf = malloc(count * sizeof(uint32_t) + 1);
    idra_kmeans_sum *sbuf = malloc((size_t)count * kdim * sizeof(idra_kmeans_sum) + 1);
    if (!cbuf || !sbuf) abort();
    memcpy(cbuf, counts, count * sizeof(uint32_t));
    memcpy(sbuf, sums, (size_t)count * kdim * sizeof(idra_kmeans_sum));
    rc = idra_kmeans_restore(&im->kmeans, count, sbuf, cbuf);
    free(cbuf);
    free(sbuf);
    if (rc != IDRA_OK) return fail(why, n, "module %s clusters: %s", e->cfg->net.modules[i].name, idra_strerror(rc));
    uint32_t oc = get_u32(&r);
    if (r.bad || oc != count) return fail(why, n, "corrupt: module %s weights", e->cfg->net.modules[i].name);
    const void *wts = get(&r, oc * sizeof(idra_s));
    if (r.bad) break;
    idra_s *wbuf2 = malloc(oc * sizeof(idra_s) + 1);
    if (!wbuf2) abort();
    memcpy(wbuf2, wts, oc * sizeof(idra_s));
    rc = idra_ontogenetic_restore(&im->ontogenetic, oc, wbuf2);
    free(wbuf2);
    if (rc != IDRA_OK) return fail(why, n, "module %s weights: %s", e->cfg->net.modules[i].name, idra_strerror(rc));
  }
  const void *rng = get(&r, sizeof e->gaze.rng), *yaw = get(&r, sizeof e->gaze.yaw), *pitch = get(&r, sizeof e->gaze.pitch);
  if (r.bad || r.off != r.len) return fail(why, n, "corrupt: truncated or trailing bytes");
  memcpy(&e->gaze.rng, rng, sizeof e->gaze.rng);
  memcpy(&e->gaze.yaw, yaw, sizeof e->gaze.yaw);
  memcpy(&e->gaze.pitch, pitch, sizeof e->gaze.pitch);
  e->steps = steps;
  return 0;
}

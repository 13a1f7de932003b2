#include "idra/net.h"

#include <string.h>

uint32_t idra_net_find_module(const idra_net_desc *d, const char *name) {
  if (!d || !d->modules || !name || d->n_modules > IDRA_NET_MAX_MODULES) return IDRA_NET_NONE;
  for (uint32_t i = 0; i < d->n_modules; i++)
    if (d->modules[i].name && strcmp(d->modules[i].name, name) == 0) return i;
  return IDRA_NET_NONE;
}

static int fail(idra_net_error *err, idra_net_error_kind kind, uint32_t module, uint32_t link, uint8_t signal) {
  if (err) {
    err->kind = kind;
    err->module = module;
    err->link = link;
    err->signal = signal;
  }
  return kind == IDRA_NET_ERR_MODULE_COUNT || kind == IDRA_NET_ERR_INPUT_COUNT ? IDRA_ERANGE : IDRA_EINVAL;
}

static int is_vector_filter(uint32_t kind) {
  return kind < IDRA_FILTER_KIND_COUNT && kind != IDRA_FILTER_CARTESIAN_RGB;
}

/* The source module of link l of m (vector links first, then signal links),
 * or IDRA_NET_NONE for a filter input. */
static uint32_t link_source(const idra_net_module_desc *m, uint32_t l, uint8_t *feedback) {
  if (l < m->n_inputs) {
    *feedback = m->inputs[l].feedback;
    return m->inputs[l].from == IDRA_NET_FROM_MODULE ? m->inputs[l].index : IDRA_NET_NONE;
  }
  *feedback = m->signals[l - m->n_inputs].feedback;
  return m->signals[l - m->n_inputs].module;
}

static int report_link(idra_net_error *err, idra_net_error_kind kind, uint32_t i, const idra_net_module_desc *m,
                       uint32_t l) {
  return l < m->n_inputs ? fail(err, kind, i, l, 0) : fail(err, kind, i, l - m->n_inputs, 1);
}

/* Topological order over forward links, ties by (layer, index). Returns the
 * number of modules ordered (n when there is no cycle). */
static uint32_t topo_order(const idra_net_desc *d, uint32_t *order) {
  uint8_t done[IDRA_NET_MAX_MODULES] = {0};
  uint32_t n = d->n_modules, placed = 0;
  while (placed < n) {
    uint32_t best = IDRA_NET_NONE;
    for (uint32_t i = 0; i < n; i++) {
      if (done[i]) continue;
      const idra_net_module_desc *m = &d->modules[i];
      int ready = 1;
      for (uint32_t l = 0; l < m->n_inputs + m->n_signals && ready; l++) {
        uint8_t fb;
        uint32_t s = link_source(m, l, &fb);
        if (s != IDRA_NET_NONE && !fb && !done[s]) ready = 0;
      }
      if (ready && (best == IDRA_NET_NONE || m->layer < d->modules[best].layer)) best = i;
    }
    if (best == IDRA_NET_NONE) break;
    done[best] = 1;
    order[placed++] = best;
  }
  return placed;
}

int idra_net_validate(const idra_net_desc *d, idra_net_error *err) {
  fail(err, IDRA_NET_ERR_NONE, IDRA_NET_NONE, IDRA_NET_NONE, 0);
  if (!d || !d->modules || d->n_modules == 0 || d->n_modules > IDRA_NET_MAX_MODULES)
    return fail(err, IDRA_NET_ERR_MODULE_COUNT, IDRA_NET_NONE, IDRA_NET_NONE, 0);
  const uint32_t n = d->n_modules;
  for (uint32_t i = 0; i < n; i++) {
    const idra_net_module_desc *m = &d->modules[i];
    if (m->layer == 0 || m->layer > IDRA_NET_MAX_LAYERS) return fail(err, IDRA_NET_ERR_LAYER, i, IDRA_NET_NONE, 0);
    if (m->name) {
      if (m->name[0] == 0) return fail(err, IDRA_NET_ERR_DUPLICATE_NAME, i, IDRA_NET_NONE, 0);
      for (uint32_t j = 0; j < i; j++)
        if (d->modules[j].name && strcmp(d->modules[j].name, m->name) == 0)
          return fail(err, IDRA_NET_ERR_DUPLICATE_NAME, i, IDRA_NET_NONE, 0);
    }
    if (idra_im_params_check(&m->params) != IDRA_OK) return fail(err, IDRA_NET_ERR_PARAMS, i, IDRA_NET_NONE, 0);
    if (m->n_inputs == 0 || m->n_inputs > IDRA_NET_MAX_INPUTS || m->n_signals > IDRA_NET_MAX_SIGNALS)
      return fail(err, IDRA_NET_ERR_INPUT_COUNT, i, IDRA_NET_NONE, 0);
    uint64_t sum = 0;
    for (uint32_t l = 0; l < m->n_inputs; l++) {
      const idra_net_input *in = &m->inputs[l];
      uint32_t have;
      if (in->from == IDRA_NET_FROM_FILTER) {
        if (!is_vector_filter(in->index) || d->filter_len[in->index] == 0)
          return fail(err, IDRA_NET_ERR_UNKNOWN_FILTER, i, l, 0);
        if (in->feedback) return fail(err, IDRA_NET_ERR_FEEDBACK_FILTER, i, l, 0);
        have = d->filter_len[in->index];
      } else if (in->from == IDRA_NET_FROM_MODULE) {
        if (in->index >= n) return fail(err, IDRA_NET_ERR_UNKNOWN_MODULE, i, l, 0);
        have = idra_im_output_len(&d->modules[in->index].params);
      } else {
        return fail(err, IDRA_NET_ERR_UNKNOWN_FILTER, i, l, 0);
      }
      if (in->len != have) return fail(err, IDRA_NET_ERR_DIMENSION, i, l, 0);
      sum += in->len;
    }
    if (sum != m->params.input_dim) return fail(err, IDRA_NET_ERR_DIMENSION, i, IDRA_NET_NONE, 0);
    for (uint32_t s = 0; s < m->n_signals; s++)
      if (m->signals[s].module >= n) return fail(err, IDRA_NET_ERR_UNKNOWN_MODULE, i, s, 1);
    for (uint32_t l = 0; l < m->n_inputs + m->n_signals; l++) {
      uint8_t fb;
      uint32_t src = link_source(m, l, &fb);
      if (src != IDRA_NET_NONE && !fb && d->modules[src].layer > m->layer)
        return report_link(err, IDRA_NET_ERR_BACKWARD, i, m, l);
    }
  }
  uint32_t order[IDRA_NET_MAX_MODULES];
  if (topo_order(d, order) < n) {
    /* Some module is on a cycle (or behind one): report a forward link
     * between two unordered modules that lies on a cycle, i.e. whose source
     * reaches its destination again through forward links. */
    for (uint32_t i = 0; i < n; i++) {
      const idra_net_module_desc *m = &d->modules[i];
      for (uint32_t l = 0; l < m->n_inputs + m->n_signals; l++) {
        uint8_t fb;
        uint32_t src = link_source(m, l, &fb);
        if (src == IDRA_NET_NONE || fb) continue;
        /* does i reach src (i feeds ... feeds src)? search backwards from src */
        uint8_t seen[IDRA_NET_MAX_MODULES] = {0};
        uint32_t stack[IDRA_NET_MAX_MODULES], top = 0;
        stack[top++] = src;
        seen[src] = 1;
        int cyc = 0;
        while (top && !cyc) {
          const idra_net_module_desc *v = &d->modules[stack[--top]];
          for (uint32_t q = 0; q < v->n_inputs + v->n_signals; q++) {
            uint8_t f2;
            uint32_t u = link_source(v, q, &f2);
            if (u == IDRA_NET_NONE || f2) continue;
            if (u == i) cyc = 1;
            if (!seen[u]) seen[u] = 1, stack[top++] = u;
          }
        }
        if (cyc || src == i) return report_link(err, IDRA_NET_ERR_CYCLE, i, m, l);
      }
    }
    return fail(err, IDRA_NET_ERR_CYCLE, IDRA_NET_NONE, IDRA_NET_NONE, 0); /* not reached */
  }
  if (d->output != IDRA_NET_NONE) {
    if (d->output >= n) return fail(err, IDRA_NET_ERR_OUTPUT, IDRA_NET_NONE, IDRA_NET_NONE, 0);
  } else {
    uint32_t top = 0, count = 0;
    for (uint32_t i = 0; i < n; i++) top = d->modules[i].layer > top ? d->modules[i].layer : top;
    for (uint32_t i = 0; i < n; i++) count += d->modules[i].layer == top;
    if (count != 1) return fail(err, IDRA_NET_ERR_OUTPUT, IDRA_NET_NONE, IDRA_NET_NONE, 0);
  }
  return IDRA_OK;
}

/* 1 if some feedback link (vector or signal) reads module j's vector. */
static int vector_fed_back(const idra_net_desc *d, uint32_t j) {
  for (uint32_t i = 0; i < d->n_modules; i++)
    for (uint32_t l = 0; l < d->modules[i].n_inputs; l++) {
      const idra_net_input *in = &d->modules[i].inputs[l];
      if (in->from == IDRA_NET_FROM_MODULE && in->feedback && in->index == j) return 1;
    }
  return 0;
}

/* Values of the concatenation scratch: the largest input of a module with more than one source. */
static uint32_t max_scratch(const idra_net_desc *d) {
  uint32_t best = 0;
  for (uint32_t i = 0; i < d->n_modules; i++)
    if (d->modules[i].n_inputs > 1 && d->modules[i].params.input_dim > best) best = d->modules[i].params.input_dim;
  return best;
}

int idra_net_bytes(const idra_net_desc *d, idra_im_storage storage, size_t *bytes) {
  if (!bytes) return IDRA_EINVAL;
  int rc = idra_net_validate(d, NULL);
  if (rc != IDRA_OK) return rc;
  size_t total = 0, part;
  for (uint32_t i = 0; i < d->n_modules; i++) {
    if ((rc = idra_im_bytes(&d->modules[i].params, storage, &part)) != IDRA_OK) return rc;
    if ((rc = idra_arena_size_add(&total, part, 0)) != IDRA_OK) return rc;
    if (vector_fed_back(d, i) &&
        (rc = idra_arena_size_add(&total, idra_im_output_len(&d->modules[i].params) * sizeof(idra_s), 0)) != IDRA_OK)
      return rc;
  }
  if ((rc = idra_arena_size_add(&total, (size_t)max_scratch(d) * sizeof(idra_s), 0)) != IDRA_OK) return rc;
  *bytes = total;
  return IDRA_OK;
}

int idra_net_train_workspace_bytes(const idra_net_desc *d, size_t *bytes) {
  if (!bytes) return IDRA_EINVAL;
  int rc = idra_net_validate(d, NULL);
  if (rc != IDRA_OK) return rc;
  size_t best = 0, part;
  for (uint32_t i = 0; i < d->n_modules; i++) {
    if ((rc = idra_im_train_workspace_bytes(&d->modules[i].params, &part)) != IDRA_OK) return rc;
    best = part > best ? part : best;
  }
  *bytes = best;
  return IDRA_OK;
}

int idra_net_init(idra_net *net, const idra_net_desc *d, idra_im_storage storage, idra_arena *a,
                  idra_net_error *err) {
  int rc = idra_net_validate(d, err);
  if (rc != IDRA_OK) return rc;
  if (!net || !a || !idra_im_storage_valid(storage)) return IDRA_EINVAL;
  idra_arena_mark_t mark = idra_arena_mark(a);
  memset(net, 0, sizeof *net);
  net->n_modules = d->n_modules;
  net->storage = storage;
  memcpy(net->filter_len, d->filter_len, sizeof net->filter_len);
  (void)topo_order(d, net->order);
  for (uint32_t i = 0; i < d->n_modules && rc == IDRA_OK; i++) {
    const idra_net_module_desc *m = &d->modules[i];
    idra_net_node *nd = &net->nodes[i];
    nd->layer = m->layer;
    nd->n_inputs = m->n_inputs;
    memcpy(nd->inputs, m->inputs, m->n_inputs * sizeof m->inputs[0]);
    nd->n_signals = m->n_signals;
    memcpy(nd->signals, m->signals, m->n_signals * sizeof m->signals[0]);
    nd->feeds_back = (uint8_t)vector_fed_back(d, i);
    for (uint32_t l = 0; l < m->n_inputs; l++)
      if (m->inputs[l].from == IDRA_NET_FROM_FILTER) net->filter_mask[i] |= 1u << m->inputs[l].index;
    net->filter_used |= net->filter_mask[i];
    rc = idra_im_init(&net->modules[i], &m->params, storage, a);
    if (rc == IDRA_OK && nd->feeds_back) {
      net->prev_out[i] = idra_arena_zalloc(a, idra_im_output_len(&m->params) * sizeof(idra_s), 0);
      if (!net->prev_out[i]) rc = IDRA_ENOMEM;
    }
  }
  uint32_t scratch = max_scratch(d);
  if (rc == IDRA_OK && scratch) {
    net->input = idra_arena_alloc(a, scratch * sizeof(idra_s), 0);
    if (!net->input) rc = IDRA_ENOMEM;
  }
  if (rc != IDRA_OK) {
    idra_arena_reset(a, mark);
    memset(net, 0, sizeof *net);
    return rc;
  }
  net->local = d->n_modules == 32 ? UINT32_MAX : (1u << d->n_modules) - 1u;
  if (d->output != IDRA_NET_NONE) {
    net->output = d->output;
  } else {
    for (uint32_t i = 0; i < d->n_modules; i++)
      if (d->modules[i].layer >= d->modules[net->output].layer) net->output = i;
  }
  return IDRA_OK;
}

static int is_local(const idra_net *net, uint32_t i) { return (int)(net->local >> i & 1u); }

idra_im_phase idra_net_module_phase(const idra_net *net, uint32_t i) {
  if (!net || i >= net->n_modules) return IDRA_IM_COLLECTING;
  return is_local(net, i) ? net->modules[i].phase : net->link_phase[i];
}

/* 1 when every forward module source of module i is trained. */
static int sources_trained(const idra_net *net, uint32_t i) {
  const idra_net_node *nd = &net->nodes[i];
  for (uint32_t l = 0; l < nd->n_inputs; l++)
    if (nd->inputs[l].from == IDRA_NET_FROM_MODULE && !nd->inputs[l].feedback &&
        idra_net_module_phase(net, nd->inputs[l].index) != IDRA_IM_TRAINED)
      return 0;
  for (uint32_t s = 0; s < nd->n_signals; s++)
    if (!nd->signals[s].feedback && idra_net_module_phase(net, nd->signals[s].module) != IDRA_IM_TRAINED) return 0;
  return 1;
}

/* The vector link l of node nd reads this. */
static const idra_s *input_data(const idra_net *net, const idra_net_input *in,
                                const idra_filter_view views[IDRA_FILTER_KIND_COUNT]) {
  if (in->from == IDRA_NET_FROM_FILTER) return views[in->index].data;
  return in->feedback ? net->prev_out[in->index] : net->modules[in->index].activations;
}

/* The filters the modules of bit mask `modules` read: present, of their length. */
static int views_check(const idra_net *net, uint32_t modules, const idra_filter_view views[IDRA_FILTER_KIND_COUNT]) {
  uint32_t used = 0;
  for (uint32_t i = 0; i < net->n_modules; i++)
    if (modules >> i & 1u) used |= net->filter_mask[i];
  for (uint32_t k = 0; k < IDRA_FILTER_KIND_COUNT; k++) {
    if (!(used >> k & 1u)) continue;
    if (!views[k].data) return IDRA_EINVAL;
    if (views[k].len != net->filter_len[k]) return IDRA_EMISMATCH;
  }
  return IDRA_OK;
}

static idra_s clamp_phylogenetic(idra_s phylogenetic) {
#if !IDRA_SCALAR_FIXED
  if (!(phylogenetic == phylogenetic)) phylogenetic = 0;
#endif
  return idra_clamp(phylogenetic, 0, IDRA_ONE);
}

/* Module i's step on checked views. */
static int step_one(idra_net *net, uint32_t i, const idra_filter_view views[IDRA_FILTER_KIND_COUNT],
                    idra_s phylogenetic) {
  const idra_net_node *nd = &net->nodes[i];
  idra_im *im = &net->modules[i];
  const idra_s *x;
  if (nd->n_inputs == 1) {
    x = input_data(net, &nd->inputs[0], views);
  } else {
    size_t at = 0;
    for (uint32_t l = 0; l < nd->n_inputs; l++) {
      memcpy(net->input + at, input_data(net, &nd->inputs[l], views), nd->inputs[l].len * sizeof(idra_s));
      at += nd->inputs[l].len;
    }
    x = net->input;
  }
  idra_s ph = phylogenetic;
  for (uint32_t s = 0; s < nd->n_signals; s++) {
    uint32_t src = nd->signals[s].module;
    ph = idra_max(ph, nd->signals[s].feedback ? net->prev_relevant[src] : net->modules[src].relevant);
  }
  if (im->phase == IDRA_IM_COLLECTING && im->samples && sources_trained(net, i)) {
    int rc = idra_im_collect(im, x);
    if (rc != IDRA_OK) return rc;
  }
  return idra_im_step(im, x, ph);
}

int idra_net_step(idra_net *net, const idra_filter_view views[IDRA_FILTER_KIND_COUNT], idra_s phylogenetic) {
  if (!net || !views || net->n_modules == 0) return IDRA_EINVAL;
  int rc = views_check(net, net->local, views);
  if (rc != IDRA_OK) return rc;
  phylogenetic = clamp_phylogenetic(phylogenetic);
  net->phylogenetic = phylogenetic;
  for (uint32_t o = 0; o < net->n_modules; o++) {
    if (!is_local(net, net->order[o])) continue;
    if ((rc = step_one(net, net->order[o], views, phylogenetic)) != IDRA_OK) return rc;
  }
  idra_net_step_end(net);
  return IDRA_OK;
}

int idra_net_step_module(idra_net *net, uint32_t i, const idra_filter_view views[IDRA_FILTER_KIND_COUNT],
                         idra_s phylogenetic) {
  if (!net || !views || i >= net->n_modules || !is_local(net, i)) return IDRA_EINVAL;
  int rc = views_check(net, 1u << i, views);
  if (rc != IDRA_OK) return rc;
  phylogenetic = clamp_phylogenetic(phylogenetic);
  net->phylogenetic = phylogenetic;
  return step_one(net, i, views, phylogenetic);
}

void idra_net_step_end(idra_net *net) {
  if (!net) return;
  for (uint32_t i = 0; i < net->n_modules; i++) {
    net->prev_relevant[i] = net->modules[i].relevant;
    if (net->prev_out[i])
      memcpy(net->prev_out[i], net->modules[i].activations,
             idra_im_output_len(&net->modules[i].params) * sizeof(idra_s));
  }
  net->steps++;
}

int idra_net_set_local(idra_net *net, uint32_t local) {
  if (!net || net->n_modules == 0) return IDRA_EINVAL;
  if (net->n_modules < 32 && (local >> net->n_modules) != 0) return IDRA_EINVAL;
  net->local = local;
  for (uint32_t i = 0; i < net->n_modules; i++)
    if (!is_local(net, i)) net->link_phase[i] = net->modules[i].phase;
  return IDRA_OK;
}

int idra_net_link_set(idra_net *net, uint32_t i, const idra_s *values, uint32_t len, idra_s relevant,
                      idra_s ontogenetic, idra_im_phase phase) {
  if (!net || !values || i >= net->n_modules || is_local(net, i) || (unsigned)phase > IDRA_IM_TRAINED)
    return IDRA_EINVAL;
  idra_im *im = &net->modules[i];
  if (len != idra_im_output_len(&im->params)) return IDRA_EMISMATCH;
  memcpy(im->activations, values, len * sizeof(idra_s));
  im->relevant = clamp_phylogenetic(relevant);
  im->ontogenetic_signal = clamp_phylogenetic(ontogenetic);
  net->link_phase[i] = phase;
  return IDRA_OK;
}

int idra_net_train(idra_net *net, idra_arena *ws, uint32_t *trained) {
  if (trained) *trained = 0;
  if (!net || !ws) return IDRA_EINVAL;
  for (uint32_t o = 0; o < net->n_modules; o++) {
    idra_im *im = &net->modules[net->order[o]];
    if (im->phase != IDRA_IM_READY) continue;
    int rc = idra_im_train(im, ws, NULL);
    if (rc == IDRA_ENOCONV) rc = IDRA_OK;
    if (rc != IDRA_OK) return rc;
    if (trained) (*trained)++;
  }
  return IDRA_OK;
}

void idra_net_output(const idra_net *net, const idra_s **state, uint32_t *len, idra_s *relevant) {
  const idra_im *im = net ? &net->modules[net->output] : NULL;
  if (state) *state = im ? im->activations : NULL;
  if (len) *len = im ? idra_im_output_len(&im->params) : 0;
  if (relevant) *relevant = im ? im->relevant : 0;
}

int idra_net_telemetry_get(const idra_net *net, uint32_t i, idra_net_telemetry *t) {
  if (!net || !t || i >= net->n_modules) return IDRA_EINVAL;
  const idra_im *im = &net->modules[i];
  t->phylogenetic = im->phylogenetic;
  t->ontogenetic = im->ontogenetic_signal;
  t->relevant = im->relevant;
  t->categories = idra_im_categories(im);
  t->activations = im->activations;
  t->n_activations = idra_im_output_len(&im->params);
  t->phase = im->phase;
  t->collected = im->collected;
  t->required = im->params.train_samples;
  return IDRA_OK;
}

void idra_net_progress_get(const idra_net *net, idra_net_progress *p) {
  if (!p) return;
  memset(p, 0, sizeof *p);
  p->module = IDRA_NET_NONE;
  if (!net) return;
  p->n_modules = net->n_modules;
  for (uint32_t o = 0; o < net->n_modules; o++) {
    uint32_t i = net->order[o];
    const idra_im *im = &net->modules[i];
    const idra_im_phase phase = idra_net_module_phase(net, i);
    if (phase == IDRA_IM_TRAINED) {
      p->trained++;
      continue;
    }
    p->ready += phase == IDRA_IM_READY;
    if (p->module == IDRA_NET_NONE) {
      p->module = i;
      p->phase = phase;
      p->collecting = is_local(net, i) && phase == IDRA_IM_COLLECTING && im->samples && sources_trained(net, i);
      p->collected = im->collected;
      p->required = im->params.train_samples;
    }
  }
}

int idra_net_trained(const idra_net *net) {
  if (!net || net->n_modules == 0) return 0;
  for (uint32_t i = 0; i < net->n_modules; i++) {
    idra_im_phase ph = idra_net_module_phase(net, i);
    if (ph != IDRA_IM_TRAINED && (is_local(net, i) || ph != IDRA_IM_READY)) return 0;
  }
  return 1;
}

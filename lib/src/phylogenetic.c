#include "idra/phylogenetic.h"

idra_instinct_params idra_instinct_saturation_fraction(void) {
  idra_instinct_params p = {IDRA_INSTINCT_SATURATION_FRACTION, IDRA_FILTER_LOGPOLAR_SATURATION,
                            IDRA_SATURATION_DEFAULT_THRESHOLD, IDRA_SATURATION_DEFAULT_GAIN, 0};
  return p;
}

idra_phylogenetic_params idra_phylogenetic_default_params(void) {
  idra_phylogenetic_params p = {0};
  p.count = 1;
  p.instincts[0] = idra_instinct_saturation_fraction();
  p.combine = IDRA_PHYLO_MAX;
  return p;
}

static int instinct_valid(const idra_instinct_params *p) {
  if (!p || (unsigned)p->kind >= IDRA_INSTINCT_KIND_COUNT || (unsigned)p->filter >= IDRA_FILTER_KIND_COUNT) return 0;
  if (p->filter == IDRA_FILTER_CARTESIAN_RGB) return 0; /* bytes, not an idra_s vector */
  if (p->kind == IDRA_INSTINCT_SATURATION_FRACTION && p->filter != IDRA_FILTER_LOGPOLAR_SATURATION) return 0;
  return p->gain >= 0;
}

int idra_instinct_eval(const idra_instinct_params *p, const idra_s *data, size_t len, idra_s *out) {
  if (!out) return IDRA_EINVAL;
  *out = 0;
  if (!instinct_valid(p) || !data || len == 0) return IDRA_EINVAL;
  if (p->expected_len && len != p->expected_len) return IDRA_EMISMATCH;
  idra_s v;
  if (p->kind == IDRA_INSTINCT_MEAN) {
    idra_acc acc = idra_acc_zero();
    for (size_t i = 0; i < len; i++) acc = idra_acc_add(acc, data[i]);
    v = idra_mul(p->gain, idra_acc_mean(acc, (int64_t)len));
  } else {
    size_t above = 0;
    for (size_t i = 0; i < len; i++) above += data[i] > p->threshold;
    /* The share as an exact Q16 integer first, so a large count cannot
     * saturate before the gain is applied. */
    int32_t share_q16 = (int32_t)(((uint64_t)above * 65536u + len / 2) / len);
    v = idra_mul(p->gain, idra_from_q(share_q16, 16));
  }
  *out = idra_clamp(v, 0, IDRA_ONE);
  return IDRA_OK;
}

int idra_phylogenetic_init(idra_phylogenetic *m, const idra_phylogenetic_params *params) {
  if (!m || !params || params->count > IDRA_PHYLO_MAX_INSTINCTS) return IDRA_EINVAL;
  if (params->combine != IDRA_PHYLO_MAX && params->combine != IDRA_PHYLO_MEAN && params->combine != IDRA_PHYLO_PROBSUM)
    return IDRA_EINVAL;
  for (uint32_t i = 0; i < params->count; i++)
    if (!instinct_valid(&params->instincts[i])) return IDRA_EINVAL;
  m->params = *params;
  for (uint32_t i = 0; i < IDRA_PHYLO_MAX_INSTINCTS; i++) m->values[i] = 0;
  m->signal = 0;
  return IDRA_OK;
}

int idra_phylogenetic_step(idra_phylogenetic *m, const idra_filter_view views[IDRA_FILTER_KIND_COUNT],
                           idra_s *signal) {
  if (signal) *signal = 0;
  if (!m || !views || !signal) return IDRA_EINVAL;
  m->signal = 0;
  const uint32_t n = m->params.count;
  for (uint32_t i = 0; i < n; i++) {
    const idra_instinct_params *p = &m->params.instincts[i];
    const idra_filter_view *v = &views[p->filter];
    int rc = idra_instinct_eval(p, v->data, v->len, &m->values[i]);
    if (rc != IDRA_OK) return rc;
  }
  idra_s s = 0;
  if (m->params.combine == IDRA_PHYLO_MAX) {
    for (uint32_t i = 0; i < n; i++) s = idra_max(s, m->values[i]);
  } else if (m->params.combine == IDRA_PHYLO_MEAN) {
    idra_acc acc = idra_acc_zero();
    for (uint32_t i = 0; i < n; i++) acc = idra_acc_add(acc, m->values[i]);
    s = n ? idra_acc_mean(acc, n) : 0;
  } else {
    idra_s keep = IDRA_ONE; /* prod (1 - s_i) */
    for (uint32_t i = 0; i < n; i++) keep = idra_mul(keep, idra_sub(IDRA_ONE, m->values[i]));
    s = idra_sub(IDRA_ONE, keep);
  }
  m->signal = idra_clamp(s, 0, IDRA_ONE);
  *signal = m->signal;
  return IDRA_OK;
}

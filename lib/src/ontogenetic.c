#include "idra/ontogenetic.h"

#include <string.h>

static int params_valid(const idra_ontogenetic_params *p) {
  return p && p->capacity >= 1 && p->capacity <= IDRA_ONTOGENETIC_MAX_CATEGORIES && p->learning_rate > 0 &&
         p->learning_rate <= IDRA_ONE && p->fix_threshold > 0;
}

idra_ontogenetic_params idra_ontogenetic_default_params(uint32_t capacity) {
  idra_ontogenetic_params p = {capacity, IDRA_C(0.1), IDRA_C(0.8)};
  return p;
}

size_t idra_ontogenetic_bytes(const idra_ontogenetic_params *params) {
  if (!params_valid(params)) return 0;
  size_t total = 0;
  if (idra_arena_size_add(&total, params->capacity * sizeof(idra_s), 0) != IDRA_OK) return 0;
  return total;
}

int idra_ontogenetic_init(idra_ontogenetic *o, const idra_ontogenetic_params *params, idra_arena *arena) {
  if (!o || !arena || !params_valid(params)) return IDRA_EINVAL;
  idra_s *w = idra_arena_zalloc(arena, params->capacity * sizeof(idra_s), 0);
  if (!w) return IDRA_ENOMEM;
  o->params = *params;
  o->count = 0;
  o->weights = w;
  return IDRA_OK;
}

int idra_ontogenetic_grow(idra_ontogenetic *o, uint32_t count) {
  if (!o || count < o->count) return IDRA_EINVAL;
  if (count > o->params.capacity) return IDRA_ERANGE;
  for (uint32_t i = o->count; i < count; i++) o->weights[i] = 0;
  o->count = count;
  return IDRA_OK;
}

static inline idra_s unit(idra_s v) {
#if !IDRA_SCALAR_FIXED
  if (!(v == v)) return 0;
#endif
  return idra_clamp(v, 0, IDRA_ONE);
}

idra_s idra_ontogenetic_signal(const idra_ontogenetic *o, const idra_s *y) {
  idra_s best = 0;
  for (uint32_t i = 0; i < o->count; i++) best = idra_max(best, idra_mul(unit(y[i]), o->weights[i]));
  return best;
}

void idra_ontogenetic_learn(idra_ontogenetic *o, const idra_s *y, idra_s h) {
  const idra_s eta = o->params.learning_rate, fix = o->params.fix_threshold;
  h = unit(h);
  for (uint32_t i = 0; i < o->count; i++) {
    idra_s w = o->weights[i];
    if (w >= fix) {
      o->weights[i] = IDRA_ONE;
      continue;
    }
    idra_s yi = unit(y[i]);
    /* h y - w y^2 with one rounding: both products accumulate exactly. */
    idra_acc a = idra_acc_mac(idra_acc_zero(), h, yi);
    a = idra_acc_mac(a, idra_neg(w), idra_sq(yi));
    w = unit(idra_add(w, idra_mul(eta, idra_acc_to_s(a))));
    o->weights[i] = w >= fix ? IDRA_ONE : w;
  }
}

int idra_ontogenetic_is_fixed(const idra_ontogenetic *o, uint32_t i) {
  return i < o->count && o->weights[i] >= o->params.fix_threshold;
}

int idra_ontogenetic_restore(idra_ontogenetic *o, uint32_t count, const idra_s *weights) {
  if (!o || (count > 0 && !weights)) return IDRA_EINVAL;
  if (count > o->params.capacity) return IDRA_ECORRUPT;
  for (uint32_t i = 0; i < count; i++) {
    idra_s w = weights[i];
    if (!(w >= 0 && w <= IDRA_ONE) || (w >= o->params.fix_threshold && w != IDRA_ONE)) return IDRA_ECORRUPT;
  }
  memset(o->weights, 0, o->params.capacity * sizeof(idra_s));
  if (count) memcpy(o->weights, weights, count * sizeof(idra_s));
  o->count = count;
  return IDRA_OK;
}

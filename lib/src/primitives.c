#include "idra/primitives.h"

#include "idra/vec.h"

idra_primitives_params idra_primitives_default_params(uint32_t samples) {
  idra_primitives_params p = {IDRA_PRIMITIVE_GAUSSIAN, 5, samples, IDRA_C(6.7)};
  return p;
}

static int params_valid(const idra_primitives_params *p) {
  return p && (p->shape == IDRA_PRIMITIVE_GAUSSIAN || p->shape == IDRA_PRIMITIVE_COSINE) && p->count >= 1 &&
         p->count <= IDRA_PRIMITIVES_MAX_COUNT && p->samples >= 1 && p->samples <= IDRA_PRIMITIVES_MAX_SAMPLES &&
         (p->shape == IDRA_PRIMITIVE_COSINE || p->sigma > 0);
}

size_t idra_primitives_bytes(const idra_primitives_params *params) {
  if (!params_valid(params)) return 0;
  size_t total = 0;
  if (idra_arena_size_add(&total, sizeof(idra_s) * params->count * params->samples, 0) != IDRA_OK) return 0;
  return total;
}

/* (2j + 1) * 50 / n: the midpoint of cell j of n on 0..100. */
static idra_s cell_midpoint(uint32_t j, uint32_t n) {
  return idra_div_int(idra_from_int((int32_t)(2 * j + 1) * 50), (int32_t)n);
}

idra_s idra_primitives_centre(const idra_primitives_params *params, uint32_t i) {
  return cell_midpoint(i, params->count);
}

idra_s idra_primitives_time(const idra_primitives_params *params, uint32_t k) {
  return cell_midpoint(k, params->samples);
}

idra_s idra_primitive_value(const idra_primitives_params *params, uint32_t i, idra_s t) {
  idra_s d = idra_sub(t, idra_primitives_centre(params, i));
  if (params->shape == IDRA_PRIMITIVE_GAUSSIAN) {
    /* (d / sigma)^2 / 2 computed as a ratio first, so it cannot overflow. */
    idra_s z = idra_div(d, params->sigma);
    return idra_exp(idra_neg(idra_mul(idra_sq(z), IDRA_HALF)));
  }
  idra_s half_width = idra_div_int(idra_from_int(100), (int32_t)params->count);
  if (idra_abs(d) >= half_width) return 0;
  idra_s phase = idra_mul(IDRA_PI, idra_div(d, half_width));
  return idra_mul(IDRA_HALF, idra_add(IDRA_ONE, idra_cos(phase)));
}

int idra_primitives_init(idra_primitives *bank, const idra_primitives_params *params, idra_arena *arena) {
  if (!bank || !arena || !params_valid(params)) return IDRA_EINVAL;
  idra_s *table = idra_arena_alloc(arena, sizeof(idra_s) * params->count * params->samples, 0);
  if (!table) return IDRA_ENOMEM;
  for (uint32_t i = 0; i < params->count; i++)
    for (uint32_t k = 0; k < params->samples; k++)
      table[i * params->samples + k] = idra_primitive_value(params, i, idra_primitives_time(params, k));
  bank->params = *params;
  bank->table = table;
  return IDRA_OK;
}

void idra_primitives_synthesize(const idra_primitives *bank, const idra_s *weights, idra_s *out) {
  /* out = table^T weights: the table is P x S, weights has P entries. */
  idra_mat_tvec(out, bank->table, weights, bank->params.count, bank->params.samples);
}

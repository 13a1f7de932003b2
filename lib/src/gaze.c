#include "idra/gaze.h"

idra_gaze_params idra_gaze_default_params(void) {
  idra_gaze_params p = {IDRA_C(0.05),          IDRA_C(15.0),          IDRA_C(0.5),
                        IDRA_NAO_HEAD_YAW_MIN, IDRA_NAO_HEAD_YAW_MAX, IDRA_NAO_HEAD_PITCH_MIN,
                        IDRA_NAO_HEAD_PITCH_MAX, 0,                   0,
                        0,                     0};
  return p;
}

static int params_valid(const idra_gaze_params *p) {
  return p && p->c1 >= 0 && p->c1 < IDRA_ONE && p->c2 >= 0 && p->c3 >= 0 && p->yaw_min <= p->yaw_max &&
         p->pitch_min <= p->pitch_max && p->return_gain >= 0;
}

idra_s idra_gaze_delta(const idra_gaze_params *p, idra_s relevant) {
  idra_s r = idra_clamp(relevant, 0, IDRA_ONE);
  return idra_div(p->c3, idra_add(idra_mul(p->c2, r), IDRA_C(2.0)));
}

void idra_gaze_set(idra_gaze *g, idra_s yaw, idra_s pitch) {
  if (!g) return;
  g->yaw = idra_clamp(yaw, g->params.yaw_min, g->params.yaw_max);
  g->pitch = idra_clamp(pitch, g->params.pitch_min, g->params.pitch_max);
}

int idra_gaze_init(idra_gaze *g, const idra_gaze_params *params, uint64_t seed) {
  if (!g || !params_valid(params)) return IDRA_EINVAL;
  g->params = *params;
  idra_rng_seed(&g->rng, seed, 0x67617a65u); /* stream "gaze" */
  g->delta = 0;
  g->kept_yaw = g->kept_pitch = g->kept_relevant = g->kept_learned = 0;
  g->has_kept = 0;
  g->silent = 0;
  idra_gaze_set(g, params->yaw0, params->pitch0);
  return IDRA_OK;
}

/* Metropolis acceptance of the view reached (see gaze.h): returns the
 * relevant signal of the view the walk steps from. */
static idra_s keep_or_return(idra_gaze *g, idra_s relevant, idra_s learned, idra_s instinct) {
  if (instinct > 0) {
    g->has_kept = 0;
    g->silent = 0;
    return relevant;
  }
  if (g->silent < UINT32_MAX) g->silent++;
  if (g->has_kept && g->silent > g->params.return_after && learned < g->kept_learned) {
    idra_s u0 = idra_rng_uniform01(&g->rng);
    idra_s keep = idra_exp(idra_mul(g->params.return_gain, idra_sub(learned, g->kept_learned)));
    if (u0 >= keep) {
      g->yaw = g->kept_yaw, g->pitch = g->kept_pitch;
      return g->kept_relevant;
    }
  }
  g->kept_yaw = g->yaw, g->kept_pitch = g->pitch;
  g->kept_relevant = relevant, g->kept_learned = learned;
  g->has_kept = 1;
  return relevant;
}

int idra_gaze_step(idra_gaze *g, idra_s relevant, idra_s *yaw, idra_s *pitch) {
  return idra_gaze_step_goal(g, relevant, 0, 0, yaw, pitch);
}

int idra_gaze_step_goal(idra_gaze *g, idra_s relevant, idra_s learned, idra_s instinct, idra_s *yaw, idra_s *pitch) {
  if (!g || !yaw || !pitch) return IDRA_EINVAL;
  const idra_gaze_params *p = &g->params;
  relevant = idra_clamp(relevant, 0, IDRA_ONE);
  if (p->return_gain > 0) relevant = keep_or_return(g, relevant, idra_clamp(learned, 0, IDRA_ONE), instinct);
  g->delta = idra_gaze_delta(p, relevant);
  /* u1 (1 - c1) + c1 lies in [c1, 1): the log is finite and <= 0. */
  idra_s u1 = idra_rng_uniform01(&g->rng);
  idra_s u2 = idra_rng_uniform01(&g->rng);
  idra_s u3 = idra_rng_uniform01(&g->rng);
  idra_s x = idra_add(idra_mul(u1, idra_sub(IDRA_ONE, p->c1)), p->c1);
  idra_s radius = x > 0 ? idra_sqrt(idra_mul_int(idra_neg(idra_log(x)), 2)) : 0;
  idra_s amp = idra_mul(radius, idra_sin(idra_mul(IDRA_TWO_PI, u2)));
  idra_s angle = idra_mul(IDRA_TWO_PI, u3);
  idra_s step = idra_mul(g->delta, amp);
  idra_gaze_set(g, idra_add(g->yaw, idra_mul(step, idra_cos(angle))), idra_add(g->pitch, idra_mul(step, idra_sin(angle))));
  *yaw = g->yaw;
  *pitch = g->pitch;
  return IDRA_OK;
}

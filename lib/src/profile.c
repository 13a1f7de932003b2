#include "idra/profile.h"

void idra_profile_random_weights(idra_rng *rng, idra_s *weights, size_t n) {
  for (size_t i = 0; i < n; i++) weights[i] = idra_rng_uniform(rng, IDRA_C(-1.0), IDRA_ONE);
}

int idra_profile_integrate(const idra_s *profile, size_t samples, idra_s stroke, idra_s q0, idra_s lo,
                           idra_s hi, idra_s *out) {
  if (!profile || !out || samples == 0 || lo > hi || samples > (size_t)INT32_MAX) return IDRA_EINVAL;
  /* The angle is carried in the wide accumulator so that S sub-steps of
   * stroke * a / S do not accumulate S roundings (fixed: Q32.32). */
  const idra_acc acc_lo = idra_acc_from(lo), acc_hi = idra_acc_from(hi);
  idra_acc q = idra_acc_from(idra_clamp(q0, lo, hi));
  for (size_t k = 0; k < samples; k++) {
    q += idra_acc_div_int(idra_acc_mac(idra_acc_zero(), stroke, profile[k]), (int64_t)samples);
    if (q < acc_lo) q = acc_lo;
    if (q > acc_hi) q = acc_hi;
    out[k] = idra_acc_to_s(q);
  }
  return IDRA_OK;
}

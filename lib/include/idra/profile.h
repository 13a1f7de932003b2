/* Motor profiles: how a movement becomes joint motion (DESIGN.md §2), shared
 * by the Motor System (which makes movements) and the simulator (which
 * executes them), so both sides agree to the sample.
 *
 * A movement is, per joint, P primitive weights; a new random movement draws
 * each weight uniformly in [-1, 1]. The joint's activation profile
 * a(t) = sum_i w_i p_i(t) is sampled at S points (idra/primitives.h) and
 * executed as S sub-steps
 *     q_k = clamp(q_{k-1} + stroke * a(t_k) / S, lo, hi),   k = 1..S,
 * where stroke = v_max * T in radians (default 1 rad, what the thesis
 * prototype used) and T is the movement's duration. A profile of all ones
 * therefore moves a joint by exactly `stroke`: a(t) is the joint speed as a
 * fraction of v_max. */
#ifndef IDRA_PROFILE_H
#define IDRA_PROFILE_H

#include <stddef.h>

#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default stroke v_max * T (radians). */
#define IDRA_PROFILE_DEFAULT_STROKE IDRA_C(1.0)

/* Draws n movement weights uniformly in [-1, 1]. */
void idra_profile_random_weights(idra_rng *rng, idra_s *weights, size_t n);

/* Integrates one joint's activation profile (S samples) from q0 into the
 * trajectory out[0..S): out[k] is the joint angle after sub-step k+1, each
 * clamped to [lo, hi]. q0 outside the limits is clamped first. Returns
 * IDRA_EINVAL for S == 0, lo > hi or NULL pointers. out may not alias profile. */
int idra_profile_integrate(const idra_s *profile, size_t samples, idra_s stroke, idra_s q0, idra_s lo,
                           idra_s hi, idra_s *out) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif

/* The experiment-1 gaze behaviour (thesis §5.1.3, eq. 5.1 and its code,
 * Fig. 5.4): a random head walk whose step shrinks as the relevant signal
 * grows, so the robot dwells on what interests it.
 *
 * Each step, following the thesis code line by line (three uniform draws
 * u1, u2, u3 in that order):
 *     delta = c3 / (c2 * relevant + 2)                      (0.25 rad at 0, 0.029 at 1)
 *     amp   = sqrt(-2 ln(u1 (1 - c1) + c1)) * sin(2 pi u2)  (Box-Muller, |amp| <= 2.45)
 *     angle = 2 pi u3
 *     yaw   += delta * amp * cos(angle)
 *     pitch += delta * amp * sin(angle)
 * with c1 = 0.05, c2 = 15, c3 = 0.5, angles in radians. The outputs are
 * absolute HeadYaw / HeadPitch targets. The thesis adds the step to the
 * previous target without bounds; we clamp each target to a box so the view
 * centre stays on the board (DESIGN.md §6), and the box is also where the
 * joint limits go. The caller derives the box from its geometry (a flat
 * wall's exact region is not a box in angle space; use the box inside it).
 *
 * The thesis writes eq. 5.1 as a density with lambda = relevant; its code,
 * which is what we implement, scales a truncated normal instead.
 *
 * Beyond the thesis, return_gain g > 0 makes the walk come back to what it
 * has learned to like when the instinct is silent (idra_gaze_step_goal).
 * It remembers the last view it kept and that view's learned (ontogenetic)
 * signal l_k. When this step's learned signal l is lower, the walk keeps
 * the new view only with probability exp(g (l - l_k)) (one more uniform
 * draw, u0, before u1) and otherwise steps from the kept view again, with
 * that view's step scale (Metropolis acceptance: over time the walk visits
 * a view in proportion to exp(g l)). The eq. 5.1 walk shrinks its step
 * where the signal is high but leaves at the first view off the shape;
 * this one comes back.
 * The instinct has the right of way: a view where it fires (instinct > 0)
 * forgets the kept view, and the walk returns only once the instinct has
 * been silent for more than return_after steps, so while the instinct
 * drives the robot the walk is the thesis's. Returning there too narrowed
 * what the robot saw while it learned (thesis board, experiment 1: 31-50
 * categories instead of 128 in phase 2, and the goal lost on 4 of 5
 * seeds; returning wherever the instinct was silent at that very step
 * still left 30-45 on some boards). With l never below l_k (nothing
 * learned) it draws and moves exactly as the thesis walk; g = 0 is the
 * thesis walk. */
#ifndef IDRA_GAZE_H
#define IDRA_GAZE_H

#include <stdint.h>

#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* NAO H25 V5 head joint limits (rad), ../shared/NOTES.md. */
#define IDRA_NAO_HEAD_YAW_MIN IDRA_C(-2.0857)
#define IDRA_NAO_HEAD_YAW_MAX IDRA_C(2.0857)
#define IDRA_NAO_HEAD_PITCH_MIN IDRA_C(-0.6720)
#define IDRA_NAO_HEAD_PITCH_MAX IDRA_C(0.5149)

typedef struct idra_gaze_params {
  idra_s c1, c2, c3;           /* thesis constants 0.05 (0 <= c1 < 1), 15 (>= 0), 0.5 rad (>= 0) */
  idra_s yaw_min, yaw_max;     /* clamp box for HeadYaw targets, rad, min <= max */
  idra_s pitch_min, pitch_max; /* clamp box for HeadPitch targets, rad, min <= max */
  idra_s yaw0, pitch0;         /* start targets, rad (clamped into the box) */
  idra_s return_gain;          /* g >= 0: 0 = the thesis walk; else returns to the view it kept */
  uint32_t return_after;       /* steps of silent instinct before the walk returns */
} idra_gaze_params;

/* The walk: its parameters, its own random stream and the current targets. */
typedef struct idra_gaze {
  idra_gaze_params params;
  idra_rng rng;
  idra_s yaw, pitch; /* current targets, rad */
  idra_s delta;      /* step scale used by the last step, rad */
  /* return_gain > 0: the view the walk returns to, its relevant and learned signals */
  idra_s kept_yaw, kept_pitch, kept_relevant, kept_learned;
  uint32_t silent; /* steps since the instinct last fired (saturates) */
  uint8_t has_kept;
} idra_gaze;

/* Thesis constants, the NAO head joint limits as the box, start at (0, 0). */
idra_gaze_params idra_gaze_default_params(void);

/* Step scale delta = c3 / (c2 * relevant + 2) for relevant clamped to [0, 1]. */
idra_s idra_gaze_delta(const idra_gaze_params *params, idra_s relevant);

/* Checks params, seeds the walk's generator (the same seed gives the same
 * walk in both builds up to scalar rounding, bit-identical in the fixed
 * build) and sets the start targets. */
int idra_gaze_init(idra_gaze *g, const idra_gaze_params *params, uint64_t seed) IDRA_MUST_CHECK;

/* Moves the targets to measured angles (e.g. the head did not reach the
 * last target), clamped into the box. */
void idra_gaze_set(idra_gaze *g, idra_s yaw, idra_s pitch);

/* One step of the thesis walk for this step's relevant signal (clamped to
 * [0, 1]): writes the new absolute targets to *yaw and *pitch. The same as
 * idra_gaze_step_goal with nothing learned and no instinct. */
int idra_gaze_step(idra_gaze *g, idra_s relevant, idra_s *yaw, idra_s *pitch) IDRA_MUST_CHECK;

/* One step that may return (return_gain > 0, see above): relevant is this
 * step's relevant signal, learned its ontogenetic part and instinct the
 * phylogenetic signal, each clamped to [0, 1]. */
int idra_gaze_step_goal(idra_gaze *g, idra_s relevant, idra_s learned, idra_s instinct, idra_s *yaw,
                        idra_s *pitch) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif

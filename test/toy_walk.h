/* The gaze walk of eq. 5.1 in the toy world (test-only): nao_sim.ini's gaze
 * box, and the share of steps a relevant = 0 walk has a shape at the fovea
 * (R2's denominator, DESIGN.md §6: geometry only, no rendering). Compiled
 * with each scalar build of libidra. */
#ifndef IDRA_TEST_TOY_WALK_H
#define IDRA_TEST_TOY_WALK_H

#include <stdint.h>

#include "idra/gaze.h"
#include "toyworld_exp1.h"

/* Thesis constants, nao_sim.ini's [behavior gaze] box. */
idra_gaze_params toy_gaze_params(void);

/* Share of `steps` steps of the relevant = 0 walk (seeded with seed) whose
 * fovea shape (toy_world_fovea_shape) is of kind `kind`; kind < 0: any shape. */
double toy_walk_share(const toy_world *w, int kind, uint64_t seed, int steps);

#endif

/* idra-core --dump-state: the learned state of a loaded engine as JSON. */
#ifndef IDRA_CORE_DUMP_STATE_H
#define IDRA_CORE_DUMP_STATE_H
#include <stdio.h>

#include "engine.h"

/* Writes, for the state loaded from `path`: mode and steps; per module its
 * layer, phase and ICA components, and per category the points it absorbed,
 * its centroid's norm, its Hebbian weight and fixed flag; per dynamic
 * behavior the motor clusters and the State-Action table (every tried cell:
 * value and visits). 0, or -1 if writing failed. */
int dump_state_json(const engine *e, const char *path, FILE *out);

#endif

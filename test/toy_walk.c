#include "toy_walk.h"

#include <stdlib.h>

idra_gaze_params toy_gaze_params(void) {
  idra_gaze_params p = idra_gaze_default_params();
  p.yaw_min = idra_from_double(TOY_YAW_MIN), p.yaw_max = idra_from_double(TOY_YAW_MAX);
  p.pitch_min = idra_from_double(TOY_PITCH_MIN), p.pitch_max = idra_from_double(TOY_PITCH_MAX);
  return p;
}

double toy_walk_share(const toy_world *w, int kind, uint64_t seed, int steps) {
  idra_gaze g;
  idra_gaze_params gp = toy_gaze_params();
  if (idra_gaze_init(&g, &gp, seed) != IDRA_OK) abort(); /* the box is nao_sim.ini's: valid */
  int hits = 0;
  for (int t = 0; t < steps; t++) {
    idra_s yaw, pitch;
    if (idra_gaze_step(&g, 0, &yaw, &pitch) != IDRA_OK) abort();
    int k = toy_world_fovea_shape(w, idra_to_double(yaw), idra_to_double(pitch));
    hits += k >= 0 && (kind < 0 || (int)w->shapes[k].kind == kind);
  }
  return (double)hits / steps;
}

/* idra-sim benchmarks (not tests; timings never fail anything).
 *   lockstep: steps per second with the camera rendered at 160x120, one
 *     frame plus one 1-s arm movement (4 joints, 5 Gaussian primitives,
 *     stroke 1 rad) per step, on experiment 2's scene; target >= 200/s.
 *   physics: real-time factor of the ODE model alone (simulated seconds per
 *     wall second) while the arm follows those movements.
 * Both are printed as ratios against references measured in the same run:
 * the render-only rate and the bare dWorldStep-free loop. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>

#include "bench_clock.h"

#include "idra/primitives.h"
#include "idra/profile.h"
#include "idra/rng.h"
#include "scene_images.h"
#include "sim.h"

enum { S = 50, P = 5 };
static idra_primitives bank;

static void random_move(sim *s, idra_rng *rng) {
  const int joints[4] = {2, 3, 4, 5};
  float prof[4 * S];
  for (int i = 0; i < 4; i++) {
    idra_s w[P], out[S];
    idra_profile_random_weights(rng, w, P);
    idra_primitives_synthesize(&bank, w, out);
    for (int k = 0; k < S; k++) prof[i * S + k] = idra_to_float(out[k]);
  }
  (void)sim_begin_profile(s, 4, joints, S, prof, 1.0, 1.0);
}

int main(int argc, char **argv) {
  const char *scene_path = argc > 1 ? argv[1] : "config/scenes/exp2.ini";
  static sim_scene sc;
  if (sim_scene_load(scene_path, &sc, stderr) || sim_scene_load_images(&sc, stderr)) return 2;
  static _Alignas(16) unsigned char mem[16384];
  idra_arena arena;
  idra_primitives_params pp = idra_primitives_default_params(S);
  if (idra_arena_init(&arena, mem, sizeof mem) || idra_primitives_init(&bank, &pp, &arena)) return 1;
  char err[128];
  sim *s = sim_create(&sc, true, err, sizeof err);
  if (!s) return fprintf(stderr, "%s\n", err), 1;
  idra_rng rng;
  idra_rng_seed(&rng, 1, 1);
  const int steps = 600;
  /* Reference: rendering alone. */
  double t0 = bench_seconds();
  sim_truth tr;
  for (int k = 0; k < steps; k++) sim_frame(s, &tr);
  double render_s = (bench_seconds() - t0) / steps;
  /* Lockstep: frame + movement. */
  double sim_t0 = sim_time(s);
  t0 = bench_seconds();
  for (int k = 0; k < steps; k++) {
    sim_frame(s, &tr);
    random_move(s, &rng);
    sim_finish(s);
    sim_advance(s);
  }
  double wall = bench_seconds() - t0, simulated = sim_time(s) - sim_t0;
  sim_destroy(s);
  /* Physics alone. */
  s = sim_create(&sc, false, err, sizeof err);
  sim_t0 = sim_time(s);
  t0 = bench_seconds();
  for (int k = 0; k < steps; k++) {
    random_move(s, &rng);
    sim_finish(s);
  }
  double pwall = bench_seconds() - t0, psim = sim_time(s) - sim_t0;
  sim_destroy(s);
  sim_scene_free(&sc);
  printf("render only: %.0f frames/s (%.1f us/frame, %dx%d)\n", 1 / render_s, render_s * 1e6, sc.camera_width, sc.camera_height);
  printf("lockstep: %.0f steps/s (target >= 200), %.2f simulated s per step, rendering %.1f%% of a step\n",
         steps / wall, simulated / steps, 100 * render_s * steps / wall);
  printf("physics alone: real-time factor %.0fx (%.0f simulated s in %.2f wall s, dt %.0f ms)\n", psim / pwall, psim, pwall,
         sc.physics.dt * 1e3);
  return 0;
}

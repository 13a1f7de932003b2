/* One idra_agent_step() of the experiment-2 agent (test/exp2_agent.c:
 * log-polar gray + saturation filters, saturation instinct, IM1/IM2/IM3,
 * Motor System) in RUN mode on the toy arm world, per preset; printed next to
 * a plain-double reference measured in the same run (the 32 x 1,024
 * matrix-vector product of IM1's projection), and the agent's arena bytes
 * in run storage (what a board holds after loading saved state).
 * Target: <= 50 us per step in the fixed build. The median step is the
 * figure to compare (a loaded machine inflates the mean through
 * preemptions; the worst step is printed too), and the reference is the
 * best of 20 runs. Never pass/fail on timing. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"

#include "exp2_agent.h"
#include "toyworld_exp2.h"

static volatile double sink;
static uint8_t frame[TOY2_W * TOY2_H * 3];

static double reference_us(void) {
  static double m[32 * 1024], x[1024], y[32];
  for (int i = 0; i < 32 * 1024; i++) m[i] = (i % 97) * 0.01;
  for (int i = 0; i < 1024; i++) x[i] = (i % 13) * 0.1;
  const int reps = 1000;
  double best = 1e30;
  for (int run = 0; run < 20; run++) {
    double t0 = bench_seconds();
    for (int r = 0; r < reps; r++) {
      x[r & 1023] += 1e-9;
      for (int i = 0; i < 32; i++) {
        double s = 0;
        for (int j = 0; j < 1024; j++) s += m[i * 1024 + j] * x[j];
        y[i] = s;
      }
      sink += y[r & 31];
    }
    double dt = (bench_seconds() - t0) / reps * 1e6;
    if (dt < best) best = dt;
  }
  return best;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static int bench_preset(idra_motor_preset_id preset, double ref) {
  idra_rng wr;
  idra_rng_seed(&wr, 0, 2);
  toy_arm arm;
  toy_arm_init(&arm, &wr);
  exp2_desc d;
  exp2_desc_make(&d, preset, 0, arm.lo, arm.hi);
  size_t bytes, ws_bytes, run_bytes;
  if (idra_agent_bytes(&d.agent, IDRA_IM_STORAGE_TRAINING, &bytes) || idra_agent_workspace_bytes(&d.agent, &ws_bytes) ||
      idra_agent_bytes(&d.agent, IDRA_IM_STORAGE_RUN, &run_bytes))
    return 1;
  void *buf = malloc(bytes), *ws_buf = malloc(ws_bytes), *run_buf = malloc(run_bytes);
  idra_arena arena, ws, run_arena;
  static idra_agent ag, run;
  if (!buf || !ws_buf || !run_buf || idra_arena_init(&arena, buf, bytes) || idra_arena_init(&ws, ws_buf, ws_bytes) ||
      idra_arena_init(&run_arena, run_buf, run_bytes) ||
      idra_agent_init(&ag, &d.agent, IDRA_IM_STORAGE_TRAINING, &arena, &ws, NULL))
    return 2;
  idra_motor_output out;
  while (ag.mode != IDRA_AGENT_RUN) {
    toy_arm_render(&arm, frame);
    idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
    idra_agent_input in = {&img, arm.q};
    if (idra_agent_step(&ag, &in, &out)) return 3;
    toy_arm_execute(&arm, out.commands[0].profiles, out.commands[0].samples, out.commands[0].stroke);
  }
  /* the same agent in run storage, loaded from a save: what gets timed */
  size_t cap = idra_agent_save_bytes(&ag), len;
  uint8_t *blob = malloc(cap);
  if (!blob || idra_agent_save(&ag, &(idra_persist_origin){0}, blob, cap, &len) ||
      idra_agent_init(&run, &d.agent, IDRA_IM_STORAGE_RUN, &run_arena, NULL, NULL) || idra_agent_load(&run, blob, len))
    return 4;
  enum { steps = 3000 };
  static double times[steps];
  double total = 0, worst = 0;
  for (int k = 0; k < steps; k++) {
    toy_arm_render(&arm, frame);
    idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
    idra_agent_input in = {&img, arm.q};
    double t0 = bench_seconds();
    int rc = idra_agent_step(&run, &in, &out);
    double dt = bench_seconds() - t0;
    if (rc) return 5;
    total += dt;
    times[k] = dt;
    if (k >= 100 && dt > worst) worst = dt;
    toy_arm_execute(&arm, out.commands[0].profiles, out.commands[0].samples, out.commands[0].stroke);
  }
  double mean = total / steps * 1e6;
  qsort(times, steps, sizeof times[0], cmp_double);
  double median = times[steps / 2] * 1e6;
  printf("%-9s %s: agent step %.1f us median = %.2fx the reference (mean %.1f, worst %.1f us); run-storage arena"
         " %zu bytes (used %zu), training arena %zu, training workspace %zu, saved state %zu bytes, table %u x %u\n",
         idra_motor_preset_get(preset)->name, IDRA_SCALAR_FIXED ? "fixed" : "float", median, median / ref, mean,
         worst * 1e6,
         run_bytes, run_arena.used, bytes, ws_bytes, len, run.motor.slots[0].table.n_states_seen,
         run.motor.slots[0].table.n_movements);
  free(buf);
  free(ws_buf);
  free(run_buf);
  free(blob);
  return 0;
}

int main(void) {
  double ref = reference_us();
  printf("reference: 32 x 1024 double matrix-vector product %.2f us (best of 20 runs); load average %.2f\n", ref,
         bench_load_average());
  for (int p = 0; p < IDRA_PRESET_COUNT; p++) {
    int rc = bench_preset((idra_motor_preset_id)p, ref);
    if (rc) {
      fprintf(stderr, "bench_agent: preset %d failed (%d)\n", p, rc);
      return 1;
    }
  }
  return 0;
}

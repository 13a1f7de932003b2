/* Experiment 2 without the simulator (thesis §5.2, DESIGN.md §6-§7): the
 * experiment-2 agent (test/exp2_agent.c) drives the toy arm world
 * (test/toyworld_exp2.c) through the whole protocol, for each preset of the
 * Motor System, against random movements from the same seed.
 *
 * Protocol per seed: train-net (layer 1 collects 2,000 frames and trains,
 * then layer 2), train-motor (2,000 state vectors, batch k-means), then
 * 5,000 run iterations. Baseline: 5,000 random movements from the same start.
 * Metrics over the outcomes of the last 1,000 movements: high-instinct share
 * (phylogenetic > 0.8), ball visible (any ball pixel), ball centred
 * (projected centre within 40 px of the image centre), table size, picks.
 * Ratios divide by the random share floored at 1/1,000 (one outcome).
 * "stills": run movements after which the arm had not moved (refused at
 * their first sub-step by the clearance rule), credited reward 0 (motor.h).
 *
 * IDRA_EXP2_SEEDS / IDRA_EXP2_RUN set fewer seeds / run iterations (the
 * sanitizer run); the assertions hold for the full protocol only. */
#include <stdlib.h>

#include "exp2_agent.h"
#include "idra/profile.h"
#include "test_util.h"
#include "toyworld_exp2.h"

#define MAX_SEEDS 5
#define COUNTED 1000

typedef struct metrics {
  double high, visible, centred;
  uint32_t states, movements, stills;
  uint32_t picks[IDRA_PICK_KINDS];
} metrics;

static uint32_t env_or(const char *name, uint32_t dflt) {
  const char *v = getenv(name);
  return v && *v ? (uint32_t)strtoul(v, NULL, 10) : dflt;
}

static uint8_t frame[TOY2_W * TOY2_H * 3];

/* Outcome bookkeeping of one frame. */
static void count(metrics *m, idra_s phylo, uint32_t pixels, const toy_arm *arm) {
  m->high += phylo > IDRA_C(0.8);
  m->visible += pixels > 0;
  m->centred += toy_arm_centred(arm);
}

static void finish(metrics *m, uint32_t counted) {
  m->high /= counted;
  m->visible /= counted;
  m->centred /= counted;
}

static void run_agent(idra_motor_preset_id preset, uint64_t seed, uint32_t run_iters, metrics *m) {
  memset(m, 0, sizeof *m);
  idra_rng wr;
  idra_rng_seed(&wr, seed, 2);
  toy_arm arm;
  toy_arm_init(&arm, &wr);
  exp2_desc d;
  exp2_desc_make(&d, preset, seed, arm.lo, arm.hi);
  size_t bytes, ws_bytes;
  assert_int_equal(idra_agent_bytes(&d.agent, IDRA_IM_STORAGE_TRAINING, &bytes), IDRA_OK);
  assert_int_equal(idra_agent_workspace_bytes(&d.agent, &ws_bytes), IDRA_OK);
  void *buf = malloc(bytes), *ws_buf = malloc(ws_bytes);
  assert_non_null(buf);
  assert_non_null(ws_buf);
  idra_arena arena, ws;
  assert_int_equal(idra_arena_init(&arena, buf, bytes), IDRA_OK);
  assert_int_equal(idra_arena_init(&ws, ws_buf, ws_bytes), IDRA_OK);
  static idra_agent ag;
  assert_int_equal(idra_agent_init(&ag, &d.agent, IDRA_IM_STORAGE_TRAINING, &arena, &ws, NULL), IDRA_OK);

  uint32_t run_done = 0, counted = 0;
  for (uint64_t it = 0; run_done < run_iters; it++) {
    assert_true(it < 20000); /* training must end */
    uint32_t pixels = toy_arm_render(&arm, frame);
    idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
    idra_agent_input in = {&img, arm.q};
    idra_agent_mode mode = ag.mode;
    idra_motor_output out;
    assert_int_equal(idra_agent_step(&ag, &in, &out), IDRA_OK);
    if (mode == IDRA_AGENT_RUN) {
      /* this frame is the outcome of the previous run movement */
      if (run_done > run_iters - COUNTED) {
        count(m, ag.phylo, pixels, &arm);
        counted++;
      }
      if (run_done >= run_iters - COUNTED && out.commands[0].movement >= 0) m->picks[out.commands[0].pick]++;
      run_done++;
    }
    toy_arm_execute(&arm, out.commands[0].profiles, out.commands[0].samples, out.commands[0].stroke);
  }
  /* the outcome of the last movement */
  uint32_t pixels = toy_arm_render(&arm, frame);
  idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
  idra_s gray[1024], sat[1024], phylo;
  assert_int_equal(idra_logpolar_gray_saturation(&ag.logpolar, &img, gray, sat), IDRA_OK);
  idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0}};
  views[IDRA_FILTER_LOGPOLAR_SATURATION] = (idra_filter_view){sat, 1024};
  assert_int_equal(idra_phylogenetic_step(&ag.phylogenetic, views, &phylo), IDRA_OK);
  count(m, phylo, pixels, &arm);
  counted++;
  finish(m, counted);
  m->states = ag.motor.slots[0].table.n_states_seen;
  m->movements = ag.motor.slots[0].table.n_movements;
  m->stills = ag.motor.slots[0].stills; /* whole run: movements credited 0, the arm did not move */
  free(buf);
  free(ws_buf);
}

/* Random movements from the same start, measured the same way. */
static void run_random(uint64_t seed, uint32_t iters, metrics *m) {
  memset(m, 0, sizeof *m);
  idra_rng wr, mv;
  idra_rng_seed(&wr, seed, 2);
  idra_rng_seed(&mv, seed, 3);
  toy_arm arm;
  toy_arm_init(&arm, &wr);
  static uint8_t lp_buf[1 << 20];
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, lp_buf, sizeof lp_buf), IDRA_OK);
  idra_logpolar lp;
  idra_logpolar_params lpp = idra_logpolar_default_params(160, 120);
  assert_int_equal(idra_logpolar_init(&lp, &lpp, &a), IDRA_OK);
  idra_primitives bank;
  idra_primitives_params pp = idra_primitives_default_params(EXP2_SAMPLES);
  assert_int_equal(idra_primitives_init(&bank, &pp, &a), IDRA_OK);
  idra_phylogenetic ph;
  idra_phylogenetic_params php = idra_phylogenetic_default_params();
  assert_int_equal(idra_phylogenetic_init(&ph, &php), IDRA_OK);
  uint32_t counted = 0;
  for (uint32_t it = 0; it <= iters; it++) {
    if (it > iters - COUNTED) {
      uint32_t pixels = toy_arm_render(&arm, frame);
      idra_image img = idra_image_packed(frame, TOY2_W, TOY2_H, IDRA_PIXEL_RGB8);
      idra_s gray[1024], sat[1024], phylo;
      assert_int_equal(idra_logpolar_gray_saturation(&lp, &img, gray, sat), IDRA_OK);
      idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0}};
      views[IDRA_FILTER_LOGPOLAR_SATURATION] = (idra_filter_view){sat, 1024};
      assert_int_equal(idra_phylogenetic_step(&ph, views, &phylo), IDRA_OK);
      count(m, phylo, pixels, &arm);
      counted++;
    }
    if (it == iters) break;
    idra_s w[4 * 5], prof[4 * EXP2_SAMPLES];
    idra_profile_random_weights(&mv, w, 20);
    for (int j = 0; j < 4; j++) idra_primitives_synthesize(&bank, w + 5 * j, prof + EXP2_SAMPLES * j);
    toy_arm_execute(&arm, prof, EXP2_SAMPLES, IDRA_C(1.0));
  }
  finish(m, counted);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}
static double median(const double *v, int n) {
  double s[MAX_SEEDS];
  memcpy(s, v, sizeof(double) * (size_t)n);
  qsort(s, (size_t)n, sizeof(double), cmp_double);
  return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}
static double ratio(double x, double base) { return x / (base > 1.0 / COUNTED ? base : 1.0 / COUNTED); }

static void experiment2(void **state) {
  (void)state;
  const uint32_t seeds = env_or("IDRA_EXP2_SEEDS", MAX_SEEDS), run_iters = env_or("IDRA_EXP2_RUN", 5000);
  const int full = seeds == MAX_SEEDS && run_iters == 5000;
  assert_true(seeds >= 1 && seeds <= MAX_SEEDS && run_iters >= COUNTED);
  metrics rnd[MAX_SEEDS], res[IDRA_PRESET_COUNT][MAX_SEEDS];
  for (uint32_t s = 0; s < seeds; s++) run_random(s, run_iters, &rnd[s]);
  printf("experiment 2, synthetic (%s build), last %d of %u run iterations\n", IDRA_SCALAR_FIXED ? "fixed" : "float",
         COUNTED, run_iters);
  printf("%-9s %4s %7s %7s %8s %8s %7s %6s %5s %15s %6s\n", "preset", "seed", "high", "xrand", "visible", "centred",
         "xrand", "states", "moves", "best/untr/new", "stills");
  for (uint32_t s = 0; s < seeds; s++)
    printf("%-9s %4u %6.1f%% %7s %7.1f%% %7.1f%%\n", "random", s, 100 * rnd[s].high, "", 100 * rnd[s].visible,
           100 * rnd[s].centred);
  for (int p = 0; p < IDRA_PRESET_COUNT; p++) {
    double hr[MAX_SEEDS], cr[MAX_SEEDS];
    for (uint32_t s = 0; s < seeds; s++) {
      metrics *m = &res[p][s];
      run_agent((idra_motor_preset_id)p, s, run_iters, m);
      hr[s] = ratio(m->high, rnd[s].high);
      cr[s] = ratio(m->centred, rnd[s].centred);
      printf("%-9s %4u %6.1f%% %6.1fx %7.1f%% %7.1f%% %6.1fx %6u %5u %5u/%4u/%4u %6u\n", idra_motor_preset_get(p)->name,
             s, 100 * m->high, hr[s], 100 * m->visible, 100 * m->centred, cr[s], m->states, m->movements, m->picks[0],
             m->picks[1], m->picks[2], m->stills);
    }
    printf("%-9s median high %.1fx random, centred %.1fx random\n", idra_motor_preset_get(p)->name,
           median(hr, (int)seeds), median(cr, (int)seeds));
    if (!full) continue;
    if (p == IDRA_PRESET_FAITHFUL) {
      int good = 0;
      for (uint32_t s = 0; s < seeds; s++) good += hr[s] >= 2.0;
      if (good < 4) fail_msg("faithful: high-instinct share >= 2x random in %d of 5 seeds (want >= 4)", good);
    } else if (p == IDRA_PRESET_BEST) {
      /* 4 of 5: best's unrewarded = always, chosen on the simulated experiment's seeds 0-14 (all >= 2x
       * there), loses toy seed 1 in the fixed build (0.00x: the arm never reaches the toy's target);
       * the counted schedule alone had all 5 */
      int good = 0;
      for (uint32_t s = 0; s < seeds; s++) good += hr[s] >= 2.0;
      if (good < 4) fail_msg("best: high-instinct share >= 2x random in %d of 5 seeds (want >= 4)", good);
      if (median(hr, (int)seeds) < 10.0) fail_msg("best: median %.2fx random (want >= 10x)", median(hr, (int)seeds));
      if (median(cr, (int)seeds) < 3.0) fail_msg("best: centred median %.2fx random (want >= 3x)", median(cr, (int)seeds));
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(experiment2)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}

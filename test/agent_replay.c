/* The experiment-1 agent replayed through the library alone (no daemon, no
 * LCM) on the frames of test/replay_world, closed loop: each step's gaze
 * targets place the next frame's window. The same source runs on x86-64,
 * aarch64 (qemu-user) and the emulated Cortex-M4 (cross/board), fixed build:
 * equal command-stream checksums there prove the board computes what the
 * host computes.
 *
 *   agent_replay exp1 train STATE   trains the agent (ICA on REPLAY_TRAIN views
 *                                   of board A at uniformly random gazes) and
 *                                   writes its saved state (a host does this)
 *   agent_replay exp1 run STATE     loads STATE into an agent in run storage,
 *                                   replays REPLAY_STEPS frames (boards A, B, A
 *                                   as in §5.1), prints one JSON line (the
 *                                   checksums; on a board the instructions per
 *                                   step of each stage) and fails unless the
 *                                   checksums are the pinned x86-64 ones
 *   ... run STATE --print           prints only, whatever the checksums
 *   ... run STATE --steps N         N frames instead (implies --print: the
 *                                   pinned checksums are REPLAY_STEPS's)
 *
 * The state is read whole (the board reads it over semihosting). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra/agent.h"
#include "idra/gaze.h"
#include "idra/rng.h"
#include "fnv.h"
#include "replay_world.h"

#if !IDRA_SCALAR_FIXED
#error "agent_replay pins fixed-point results: build it against the fixed library"
#endif
#ifdef BOARD_CPU_HZ
#include "icount.h"
#endif

enum { REPLAY_TRAIN = 500, REPLAY_STEPS = 300 };

/* Pinned on x86-64 (agent_replay exp1 run STATE --print after a deliberate
 * change of a fixed-point result or of the replay). */
#define EXP1_COMMANDS 0x868bcf76u
#define EXP1_SIGNALS 0x0861e7bfu


/* The experiment-1 agent of config/nets/exp1.ini as a static description
 * (the daemon fills the same from INI): log-polar gray and saturation, the
 * saturation instinct, one module on gray (idra_im_default_params: the
 * experiment-1 settings, REPLAY_TRAIN samples instead of 2,000), Hebbian
 * source relevant, the gaze walk in the NAO head box. */
static void exp1_desc(idra_agent_desc *d, idra_net_module_desc *m) {
  memset(d, 0, sizeof *d);
  memset(m, 0, sizeof *m);
  d->filters = (1u << IDRA_FILTER_LOGPOLAR_GRAY) | (1u << IDRA_FILTER_LOGPOLAR_SATURATION);
  d->logpolar = idra_logpolar_default_params(REPLAY_W, REPLAY_H);
  d->phylogenetic = idra_phylogenetic_default_params();
  m->name = "im1";
  m->layer = 1;
  m->n_inputs = 1;
  m->inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_LOGPOLAR_GRAY, 1024, 0};
  m->params = idra_im_default_params(1024);
  m->params.train_samples = REPLAY_TRAIN;
  m->params.ica.seed = 1;
  d->net.n_modules = 1;
  d->net.modules = m;
  d->net.output = 0;
  d->net.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = 1024;
  d->net.filter_len[IDRA_FILTER_LOGPOLAR_SATURATION] = 1024;
  d->hebbian = IDRA_SIGNAL_RELEVANT;
  d->motor = idra_motor_default_params(NULL, IDRA_PRIMITIVES_DEFAULT_SAMPLES, 1 * 7919u + 17u);
  idra_motor_behavior_params *g = &d->motor.behaviors[0];
  memset(g, 0, sizeof *g);
  g->kind = IDRA_MOTOR_GAZE;
  g->n_actuators = 2, g->actuators[0] = 0, g->actuators[1] = 1;
  g->lo[0] = IDRA_NAO_HEAD_YAW_MIN, g->hi[0] = IDRA_NAO_HEAD_YAW_MAX;
  g->lo[1] = IDRA_NAO_HEAD_PITCH_MIN, g->hi[1] = IDRA_NAO_HEAD_PITCH_MAX;
  g->gaze = idra_gaze_default_params();
  d->motor.n_behaviors = 1;
}

/* malloc'ed and 16-byte aligned (the library's arenas ask for it); never freed: the process ends. */
static void *alloc16(size_t n) {
  uint8_t *p = malloc(n + 16);
  if (!p) return NULL;
  return p + (16 - ((uintptr_t)p & 15));
}

static int fail(const char *what, int rc) {
  printf("agent_replay: %s: %s\n", what, idra_strerror(rc));
  return 1;
}

/* Where each stage's instructions go (board only; zero on a host). */
typedef struct stage_clock {
  uint64_t last, total[IDRA_AGENT_STAGE_COUNT];
} stage_clock;

static uint64_t clock_now(void) {
#ifdef BOARD_CPU_HZ
  return icount_now();
#else
  return 0;
#endif
}

static void stage_done(void *ctx, idra_agent_stage done) {
  stage_clock *c = ctx;
  uint64_t now = clock_now();
  c->total[done] += now - c->last;
  c->last = now;
}

typedef struct replay {
  idra_agent_desc desc;
  idra_net_module_desc modules[1];
  idra_agent ag;
  replay_world a, b;
  uint8_t frame[REPLAY_W * REPLAY_H * 3];
} replay;

static replay R;

static int init_agent(replay *r, idra_im_storage storage, int training, size_t *arena_bytes) {
  exp1_desc(&r->desc, r->modules);
  replay_world_make(&r->a, 'A', 1);
  replay_world_make(&r->b, 'B', 2);
  size_t bytes = 0, ws_bytes = 0;
  int rc = idra_agent_bytes(&r->desc, storage, &bytes);
  if (rc == IDRA_OK && training) rc = idra_agent_workspace_bytes(&r->desc, &ws_bytes);
  if (rc != IDRA_OK) return fail("sizes", rc);
  static idra_arena arena, ws;
  void *buf = alloc16(bytes), *ws_buf = training ? alloc16(ws_bytes) : NULL;
  if (!buf || (training && !ws_buf)) return fail("memory", IDRA_ENOMEM);
  if (idra_arena_init(&arena, buf, bytes) != IDRA_OK || (training && idra_arena_init(&ws, ws_buf, ws_bytes) != IDRA_OK))
    return fail("arena", IDRA_EINVAL);
  rc = idra_agent_init(&r->ag, &r->desc, storage, &arena, training ? &ws : NULL, NULL);
  if (rc != IDRA_OK) return fail("init", rc);
  *arena_bytes = bytes;
  return 0;
}

static int step_at(replay *r, const replay_world *w, idra_s yaw, idra_s pitch, idra_motor_output *out) {
  const idra_gaze_params *g = &r->desc.motor.behaviors[0].gaze;
  int x0, y0;
  replay_window(yaw, pitch, g->yaw_min, g->yaw_max, g->pitch_min, g->pitch_max, &x0, &y0);
  replay_world_render(w, x0, y0, r->frame);
  idra_image img = idra_image_packed(r->frame, REPLAY_W, REPLAY_H, IDRA_PIXEL_RGB8);
  idra_agent_input in = {&img, NULL};
  return idra_agent_step(&r->ag, &in, out);
}

/* Trained: in RUN, or (a gaze-only motor has nothing to collect) past
 * TRAIN_NET, which idra-core's engine counts as running too. */
static int trained(const idra_agent *ag) {
  int dynamic = 0;
  for (uint32_t b = 0; b < ag->motor.params.n_behaviors; b++) dynamic |= ag->motor.params.behaviors[b].kind == IDRA_MOTOR_DYNAMIC;
  return ag->mode == IDRA_AGENT_RUN || (ag->mode == IDRA_AGENT_TRAIN_MOTOR && !dynamic);
}

static int train(const char *path) {
  size_t bytes;
  if (init_agent(&R, IDRA_IM_STORAGE_TRAINING, 1, &bytes)) return 1;
  const idra_gaze_params *g = &R.desc.motor.behaviors[0].gaze;
  idra_rng rng;
  idra_rng_seed(&rng, 1, 11);
  idra_motor_output out;
  for (int i = 0; !trained(&R.ag); i++) {
    if (i > 2 * REPLAY_TRAIN) return fail("training did not end", IDRA_ESTATE);
    idra_s yaw = idra_rng_uniform(&rng, g->yaw_min, g->yaw_max);
    idra_s pitch = idra_rng_uniform(&rng, g->pitch_min, g->pitch_max);
    int rc = step_at(&R, &R.a, yaw, pitch, &out);
    if (rc != IDRA_OK && rc != IDRA_ENOCONV) return fail("training step", rc);
  }
  size_t cap = idra_agent_save_bytes(&R.ag), len;
  uint8_t *blob = malloc(cap);
  const idra_persist_origin origin = {.config_hash = 1, .tag = "agent_replay"};
  int rc = blob ? idra_agent_save(&R.ag, &origin, blob, cap, &len) : IDRA_ENOMEM;
  if (rc != IDRA_OK) return fail("save", rc);
  FILE *f = fopen(path, "wb");
  if (!f || fwrite(blob, 1, len, f) != len || fclose(f) != 0) {
    printf("agent_replay: cannot write %s\n", path);
    return 1;
  }
  printf("agent_replay: trained, %lu bytes of state in %s\n", (unsigned long)len, path);
  return 0;
}

/* Reads a whole file (malloc'ed). */
static uint8_t *read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1u << 16, n = 0;
  uint8_t *buf = malloc(cap);
  for (size_t got; buf && (got = fread(buf + n, 1, cap - n, f)) > 0;) {
    n += got;
    if (n == cap) buf = realloc(buf, cap *= 2);
  }
  fclose(f);
  *len = n;
  return buf;
}

static int run(const char *path, int steps, int print_only) {
  size_t bytes, len;
  if (init_agent(&R, IDRA_IM_STORAGE_RUN, 0, &bytes)) return 1;
  uint8_t *blob = read_file(path, &len);
  if (!blob) {
    printf("agent_replay: cannot read %s\n", path);
    return 1;
  }
  int rc = idra_agent_load(&R.ag, blob, len);
  if (rc != IDRA_OK) return fail("load", rc);
  free(blob);
  if (!trained(&R.ag)) return fail("the state is not a trained agent's", IDRA_ESTATE);
  static stage_clock clk;
  R.ag.probe = stage_done;
  R.ag.probe_ctx = &clk;
  const idra_gaze_params *g = &R.desc.motor.behaviors[0].gaze;
  idra_s yaw = g->yaw0, pitch = g->pitch0;
  uint32_t commands = FNV_INIT, signals = FNV_INIT;
  idra_motor_output out;
  int fired = 0; /* steps whose instinct fired (> 0.5): the replay exercises learning */
  for (int t = 0; t < steps; t++) {
    const replay_world *w = t >= steps / 3 && t < 2 * steps / 3 ? &R.b : &R.a;
    clk.last = clock_now();
    rc = step_at(&R, w, yaw, pitch, &out);
    if (rc != IDRA_OK) return fail("step", rc);
    yaw = out.commands[0].targets[0], pitch = out.commands[0].targets[1];
    commands = fnv(fnv(commands, yaw), pitch);
    idra_s phy, rel;
    idra_agent_signals(&R.ag, &phy, &rel);
    signals = fnv(fnv(signals, phy), rel);
    fired += phy > IDRA_HALF;
  }
  printf("{\"agent\": \"exp1\", \"steps\": %d, \"commands\": \"0x%08x\", \"signals\": \"0x%08x\", \"instinct_steps\": %d, "
         "\"categories\": %u, \"arena_bytes\": %lu",
         steps, (unsigned)commands, (unsigned)signals, fired, (unsigned)R.ag.net.modules[0].kmeans.count, (unsigned long)bytes);
#ifdef BOARD_CPU_HZ
  static const char *const names[IDRA_AGENT_STAGE_COUNT] = {"filters", "phylogenetic", "net", "motor"};
  uint64_t sum = 0;
  printf(", \"instructions_per_step\": {");
  for (int s = 0; s < IDRA_AGENT_STAGE_COUNT; s++) {
    printf("\"%s\": %lu, ", names[s], (unsigned long)(clk.total[s] / (uint64_t)steps));
    sum += clk.total[s];
  }
  printf("\"step\": %lu}", (unsigned long)(sum / (uint64_t)steps));
#endif
  printf("}\n");
  if (print_only) return 0;
  int ok = commands == EXP1_COMMANDS && signals == EXP1_SIGNALS;
  if (!ok) printf("agent_replay: MISMATCH, pinned commands 0x%08x, signals 0x%08x\n", EXP1_COMMANDS, EXP1_SIGNALS);
  return ok ? 0 : 1;
}

int main(int argc, char **argv) {
  if (argc >= 4 && strcmp(argv[1], "exp1") == 0 && strcmp(argv[2], "train") == 0) return train(argv[3]);
  if (argc >= 4 && strcmp(argv[1], "exp1") == 0 && strcmp(argv[2], "run") == 0) {
    int steps = REPLAY_STEPS, print_only = 0;
    for (int i = 4; i < argc; i++) {
      if (strcmp(argv[i], "--print") == 0) {
        print_only = 1;
      } else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc && atoi(argv[i + 1]) > 0) {
        steps = atoi(argv[++i]);
        print_only = 1;
      } else {
        break;
      }
    }
    return run(argv[3], steps, print_only);
  }
  printf("usage: agent_replay exp1 train STATE | agent_replay exp1 run STATE [--print] [--steps N]\n");
  return 2;
}

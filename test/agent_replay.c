/* The experiment-1 and experiment-2 agents replayed through the library
 * alone (no daemon, no LCM) on the frames of test/replay_world, closed loop.
 * The same source runs on x86-64, aarch64 (qemu-user) and the emulated
 * Cortex-M4 (cross/board), fixed build: equal command-stream checksums there
 * prove the board computes what the host computes.
 *   exp1: the agent of config/nets/exp1.ini; each step's gaze targets place
 *         the next frame's window; boards A, B, A as in §5.1.
 *   exp1s: the same with config/nets/exp1_spectrum.ini's module: on
 *         nao_sim.ini's spectrum filter (min(R, G, B), recentred, 24 rings
 *         cut about the shape's edge, 9 harmonics: 216 values), width 0.4.
 *   exp2: the agent of test/exp2_agent (preset best) on the 4 right-arm
 *         joints; each step's movement, integrated (idra_profile_integrate),
 *         gives the next joint state, whose first two joints place the
 *         window on board C.
 *
 *   agent_replay AGENT train STATE  trains the agent (every module and the
 *                                   motor on REPLAY_TRAIN samples; exp1's ICA
 *                                   on views of board A at uniformly random
 *                                   gazes) and writes its saved state (a host
 *                                   does this)
 *   agent_replay AGENT run STATE    loads STATE into an agent in run storage,
 *                                   replays REPLAY_STEPS frames, prints one JSON
 *                                   line (the checksums; on a board the
 *                                   instructions per step of each stage) and
 *                                   fails unless the checksums are the pinned
 *                                   x86-64 ones
 *   ... run STATE --print           prints only, whatever the checksums
 *   ... run STATE --steps N         N frames instead (implies --print: the
 *                                   pinned checksums are REPLAY_STEPS's)
 *   ... run STATE --in-place        the modules in IDRA_IM_STORAGE_IN_PLACE:
 *                                   the ICA rows are read from the loaded state
 *   ... run flash                   (board images linked with the state,
 *                                   REPLAY_STATE_IN_FLASH) the state in flash,
 *                                   in place
 *   ... run STATE --frames FILE     (exp1, exp1s) open loop on recorded
 *                                   inputs: the frames of FILE (packed
 *                                   REPLAY_W x REPLAY_H RGB8, one a step, as
 *                                   test/log_frames writes them from an LCM
 *                                   log), whatever the gaze commands; every
 *                                   frame of FILE unless --steps; prints only,
 *                                   or with --expect JSON fails unless the
 *                                   steps, inputs, commands, signals and
 *                                   instinct steps (when JSON has them) equal
 *                                   those of JSON (another platform's output).
 *                                   Exit 77 (skipped) if FILE does not exist.
 *   ... run STATE --rgb565          the frames arrive as RGB565 (replay_world
 *                                   packs each pixel, --frames packs what it
 *                                   reads) in a camera's double buffer, frame
 *                                   t in buffer t & 1, and the filters read
 *                                   them in place (IDRA_PIXEL_RGB565): what a
 *                                   board's camera DMA gives; pinned for exp1
 *   ... run STATE --frames FILE --joints JFILE
 *                                   (exp2) the same, each step's arm joints
 *                                   (the agent's q, whatever the movements)
 *                                   read from JFILE: 4 little-endian int32
 *                                   idra_s a step (RShoulderPitch,
 *                                   RShoulderRoll, RElbowYaw, RElbowRoll, as
 *                                   test/log_frames --joints writes them);
 *                                   the inputs checksum covers them too.
 *   ... --min-instinct-steps N      fails unless the instinct fired on at
 *                                   least N steps (a recording meant to
 *                                   exercise the instinct-gated learning)
 *
 * The state is read whole (the board reads it over semihosting); the frames
 * and joints one at a time with open and read (SYS_OPEN, SYS_READ on a
 * board). */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "exp2_agent.h"
#include "fnv.h"
#include "idra/agent.h"
#include "idra/gaze.h"
#include "idra/profile.h"
#include "idra/rng.h"
#include "replay_world.h"

#ifndef O_BINARY
#define O_BINARY 0
#endif

#if !IDRA_SCALAR_FIXED
#error "agent_replay pins fixed-point results: build it against the fixed library"
#endif
#ifdef BOARD_CPU_HZ
#include "icount.h"
#include "stack_paint.h"
#endif

enum { REPLAY_TRAIN = 500, REPLAY_STEPS = 300 };

#ifdef REPLAY_STATE_IN_FLASH
/* The native build's state, linked into the image (cross/board/state_blob.S). */
extern const uint8_t replay_state[], replay_state_end[];
#endif

/* Pinned on x86-64 (agent_replay AGENT run STATE --print after a deliberate
 * change of a fixed-point result or of the replay): commands, signals. */
static const uint32_t pinned[3][2] = {{0x868bcf76u, 0x0861e7bfu}, {0xc77e0db2u, 0x0b6dd758u}, {0xc6d8aaefu, 0x4b4c9b2du}};
/* The same with --rgb565 (exp1 only; 0: not pinned). */
static const uint32_t pinned_rgb565[3][2] = {{0xc72d89fau, 0xbeae288fu}, {0u, 0u}, {0u, 0u}};

/* The experiment-1 agent of config/nets/exp1.ini as a static description
 * (the daemon fills the same from INI): log-polar gray and saturation, the
 * saturation instinct, one module on gray (idra_im_default_params: the
 * experiment-1 settings), Hebbian source relevant, the gaze walk in the NAO
 * head box. */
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

/* exp1s: the module on nao_sim.ini's [filter spectrum] (exp1_spectrum.ini). */
static void spectrum_feed(idra_agent_desc *d, idra_net_module_desc *m) {
  idra_lpspectrum_params *sp = &d->spectrum;
  *sp = idra_lpspectrum_default_params(REPLAY_W, REPLAY_H);
  sp->channel = IDRA_SPECTRUM_MIN_RGB;
  sp->recentre = IDRA_C(30);
  sp->size_rings = 24;
  sp->size_inside = 18;
  sp->affine_max = IDRA_ONE; /* the sub-pixel centroid */
  const uint32_t len = (uint32_t)idra_lpspectrum_params_len(sp);
  d->filters = (1u << IDRA_FILTER_LOGPOLAR_SATURATION) | (1u << IDRA_FILTER_LOGPOLAR_SPECTRUM);
  d->net.filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = 0;
  d->net.filter_len[IDRA_FILTER_LOGPOLAR_SPECTRUM] = len;
  m->inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_LOGPOLAR_SPECTRUM, len, 0};
  m->params = idra_im_default_params(len);
  m->params.ica.seed = 1;
  m->params.kmeans.width = IDRA_C(0.4);
}

/* The NAO's right arm (RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll), rad (NOTES.md). */
static const idra_s arm_lo[4] = {IDRA_C(-2.0857), IDRA_C(-1.3265), IDRA_C(-2.0857), IDRA_C(0.0349)};
static const idra_s arm_hi[4] = {IDRA_C(2.0857), IDRA_C(0.3142), IDRA_C(2.0857), IDRA_C(1.5446)};

typedef struct replay {
  int exp;               /* 1, 2, or 3 for exp1s */
  exp2_desc d;           /* exp1 uses d.agent and d.modules[0] */
  idra_agent ag;
  replay_world world[2]; /* exp1: boards A and B; exp2: board C (world[0]) */
  idra_s yaw, pitch;     /* exp1: the head's targets, rad */
  idra_s q[4];           /* exp2: the arm's joints, rad */
  int rgb565;            /* frames in the camera's double buffer (--rgb565), not in frame */
  uint32_t t;            /* frames delivered so far: frame t is in camera[t & 1] */
} replay;

static replay R;
#ifndef REPLAY_CAMERA_ONLY
/* REPLAY_W x REPLAY_H RGB8 (a board image of the real part's memory has no
 * room for it: REPLAY_CAMERA_ONLY, --rgb565 only). */
static uint8_t frame[REPLAY_W * REPLAY_H * 3];
#endif
/* The camera's double buffer (--rgb565): the DMA writes one frame while the
 * agent reads the other. In .bss, i.e. SRAM on a board, where DMA reaches
 * (the CCM is the core's only). */
static _Alignas(4) uint8_t camera[2][REPLAY_W * REPLAY_H * 2];
static const char *const agent_names[3] = {"exp1", "exp2", "exp1s"};

/* Where each stage's instructions go (board only; zero on a host). The
 * count starts once the frame is drawn (step_on). */
typedef struct stage_clock {
  uint64_t last, total[IDRA_AGENT_STAGE_COUNT];
} stage_clock;
static stage_clock clk;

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

static void desc_make(replay *r) {
  if (r->exp != 2) {
    exp1_desc(&r->d.agent, r->d.modules);
    if (r->exp == 3) spectrum_feed(&r->d.agent, r->d.modules);
    r->d.modules[0].params.train_samples = REPLAY_TRAIN;
    replay_world_make(&r->world[0], 'A', 1);
    replay_world_make(&r->world[1], 'B', 2);
  } else {
    exp2_desc_make(&r->d, IDRA_PRESET_BEST, 0, arm_lo, arm_hi);
    for (int k = 0; k < 3; k++) r->d.modules[k].params.train_samples = REPLAY_TRAIN;
    r->d.agent.motor.train_samples = REPLAY_TRAIN;
    replay_world_make(&r->world[0], 'C', 3);
  }
}

#ifdef REPLAY_POOL_BYTES
/* A small board's arenas come from .bss, so that its linker regions count
 * them (an agent that does not fit fails the link, not the run). */
static _Alignas(16) uint8_t pool[REPLAY_POOL_BYTES];
static size_t pool_used;
#endif

#ifdef REPLAY_POOL_CCM_BYTES
/* The second part of a run-storage arena, in the core-coupled memory: the
 * agent's storage comes from what is left of pool until a piece does not
 * fit, then from here (idra_arena_init_split): the SRAM keeps room for the
 * camera's buffers. */
__attribute__((section(".ccm"))) static _Alignas(16) uint8_t pool_ccm[REPLAY_POOL_CCM_BYTES];
#endif

/* 16-byte aligned (the library's arenas ask for it), from the pool or
 * malloc; never freed: the process ends. */
static void *alloc16(size_t n) {
#ifdef REPLAY_POOL_BYTES
  n = (n + 15) & ~(size_t)15;
  if (n > sizeof pool - pool_used) return NULL;
  pool_used += n;
  return pool + pool_used - n;
#else
  uint8_t *p = malloc(n + 16);
  if (!p) return NULL;
  return p + (16 - ((uintptr_t)p & 15));
#endif
}

/* The agent's storage. */
static idra_arena agent_arena;

static int fail(const char *what, int rc) {
  printf("agent_replay: %s: %s\n", what, idra_strerror(rc));
  return 1;
}

static int init_agent(replay *r, idra_im_storage storage, int training, size_t *arena_bytes) {
  desc_make(r);
  const idra_agent_desc *d = &r->d.agent;
  size_t bytes = 0, ws_bytes = 0;
  int rc;
  static idra_arena ws;
#ifdef REPLAY_POOL_CCM_BYTES
  /* Static pools sized at build time, as firmware sizes them: no sizing
   * query here (idra_agent_bytes holds a 5 KiB copy of the module table on
   * the stack; init sizes in the agent's own). Pools too small fail the
   * init. */
  if (!training) {
    if (idra_arena_init_split(&agent_arena, pool + pool_used, sizeof pool - pool_used, pool_ccm, sizeof pool_ccm) != IDRA_OK)
      return fail("arena", IDRA_EINVAL);
  } else
#endif
  {
    rc = idra_agent_bytes(d, storage, &bytes);
    if (rc == IDRA_OK && training) rc = idra_agent_workspace_bytes(d, &ws_bytes);
    if (rc != IDRA_OK) return fail("sizes", rc);
    void *buf = alloc16(bytes), *ws_buf = training ? alloc16(ws_bytes) : NULL;
    if (!buf || (training && !ws_buf)) return fail("memory", IDRA_ENOMEM);
    if (idra_arena_init(&agent_arena, buf, bytes) != IDRA_OK ||
        (training && idra_arena_init(&ws, ws_buf, ws_bytes) != IDRA_OK))
      return fail("arena", IDRA_EINVAL);
  }
  rc = idra_agent_init(&r->ag, d, storage, &agent_arena, training ? &ws : NULL, NULL);
  if (rc != IDRA_OK) return fail("init", rc);
  if (!bytes) bytes = agent_arena.used; /* the static pools: what init took */
  for (int a = 0; a < 4; a++) r->q[a] = idra_div_int(idra_add(arm_lo[a], arm_hi[a]), 2);
  const idra_gaze_params *g = &d->motor.behaviors[0].gaze;
  r->yaw = g->yaw0, r->pitch = g->pitch0;
  *arena_bytes = bytes;
  return 0;
}

/* The agent's step on the frame just delivered (frame, or camera[t & 1]),
 * then the next frame goes to the other buffer. The instruction count
 * starts here. */
static int step_frame(replay *r, idra_motor_output *out) {
#ifdef REPLAY_CAMERA_ONLY
  idra_image img = idra_image_packed(camera[r->t & 1], REPLAY_W, REPLAY_H, IDRA_PIXEL_RGB565);
#else
  idra_image img = r->rgb565 ? idra_image_packed(camera[r->t & 1], REPLAY_W, REPLAY_H, IDRA_PIXEL_RGB565)
                             : idra_image_packed(frame, REPLAY_W, REPLAY_H, IDRA_PIXEL_RGB8);
#endif
  idra_agent_input in = {&img, r->q};
  clk.last = clock_now();
  int rc = idra_agent_step(&r->ag, &in, out);
  r->t++;
  return rc;
}

/* One step on world w: the frame where the head (exp1) or the arm's first
 * two joints (exp2) point, then the agent. */
static int step_on(replay *r, const replay_world *w, idra_motor_output *out) {
  int x0, y0;
  if (r->exp != 2) {
    const idra_gaze_params *g = &r->d.agent.motor.behaviors[0].gaze;
    replay_window(r->yaw, r->pitch, g->yaw_min, g->yaw_max, g->pitch_min, g->pitch_max, &x0, &y0);
  } else {
    replay_window(r->q[0], r->q[1], arm_lo[0], arm_hi[0], arm_lo[1], arm_hi[1], &x0, &y0);
  }
#ifndef REPLAY_CAMERA_ONLY
  if (!r->rgb565)
    replay_world_render(w, x0, y0, frame);
  else
#endif
    replay_world_render_rgb565(w, x0, y0, camera[r->t & 1]);
  return step_frame(r, out);
}

/* The command's effect: new head targets, or the arm where the movement ends.
 * Returns the commands checksum h updated with what was commanded. */
static uint32_t apply(replay *r, const idra_motor_output *out, uint32_t h) {
  const idra_motor_command *c = &out->commands[0];
  if (r->exp != 2) {
    r->yaw = c->targets[0], r->pitch = c->targets[1];
    return fnv(fnv(h, r->yaw), r->pitch);
  }
  h = fnv(fnv(h, c->movement), c->motor_state);
  for (uint32_t a = 0; a < c->n_actuators; a++) {
    idra_s traj[EXP2_SAMPLES];
    const idra_s *prof = c->profiles + a * c->samples;
    for (uint32_t k = 0; k < c->samples; k++) h = fnv(h, prof[k]);
    if (c->samples <= EXP2_SAMPLES &&
        idra_profile_integrate(prof, c->samples, c->stroke, r->q[c->actuators[a]], c->lo[a], c->hi[a], traj) == IDRA_OK)
      r->q[c->actuators[a]] = traj[c->samples - 1];
  }
  return h;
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
  const idra_gaze_params *g = &R.d.agent.motor.behaviors[0].gaze;
  idra_rng rng;
  idra_rng_seed(&rng, 1, 11);
  idra_motor_output out;
  for (int i = 0; !trained(&R.ag); i++) {
    if (i > 8 * REPLAY_TRAIN) return fail("training did not end", IDRA_ESTATE);
    if (R.exp != 2) { /* ICA samples at uniformly random gazes (DESIGN §6), not along the walk */
      R.yaw = idra_rng_uniform(&rng, g->yaw_min, g->yaw_max);
      R.pitch = idra_rng_uniform(&rng, g->pitch_min, g->pitch_max);
    }
    int rc = step_on(&R, &R.world[0], &out);
    if (rc != IDRA_OK && rc != IDRA_ENOCONV) return fail("training step", rc);
    if (R.exp == 2) (void)apply(&R, &out, 0);
  }
  size_t cap = idra_agent_save_bytes(&R.ag), len;
  uint8_t *blob = malloc(cap);
  const idra_persist_origin origin = {.config_hash = (uint64_t)R.exp, .tag = "agent_replay"};
  int rc = blob ? idra_agent_save(&R.ag, &origin, blob, cap, &len) : IDRA_ENOMEM;
  if (rc != IDRA_OK) return fail("save", rc);
  FILE *f = fopen(path, "wb");
  int written = f && fwrite(blob, 1, len, f) == len;
  free(blob);
  if (!f || fclose(f) != 0 || !written) {
    printf("agent_replay: cannot write %s\n", path);
    return 1;
  }
  printf("agent_replay: %s trained, %lu bytes of state in %s\n", agent_names[R.exp - 1], (unsigned long)len, path);
  return 0;
}

/* Reads a whole file (malloc'ed, with room for one more byte). */
static uint8_t *read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1u << 9, n = 0; /* small: netduinoplus2's heap is 4 KiB and more (stm32f405-layout.ld) */
  uint8_t *buf = malloc(cap);
  for (size_t got; buf && (got = fread(buf + n, 1, cap - n, f)) > 0;) {
    n += got;
    if (n == cap) buf = realloc(buf, cap *= 2);
  }
  fclose(f);
  *len = n;
  return buf;
}

/* The loaded state, kept for the process (in-place storage reads it). */
static const uint8_t *blob;

/* Reads the next len bytes of fd into dst (a frame, a step's joints): 1, or
 * 0 at the end of the file (a partial record is an end too: the file holds
 * whole ones). */
static int read_record(int fd, uint8_t *dst, size_t len) {
  size_t n = 0;
  while (n < len) {
    int got = (int)read(fd, dst + n, len - n);
    if (got <= 0) return 0;
    n += (size_t)got;
  }
  return 1;
}

/* Reads the next frame of fd (REPLAY_W x REPLAY_H RGB8) into frame, or
 * packed to RGB565 into camera[t & 1] a row at a time (a board without room
 * for the RGB8 frame), and updates *sum with the bytes read: 1, or 0 at the
 * end of the file. */
static int read_frame(replay *r, int fd, uint32_t *sum) {
  static uint8_t row[REPLAY_W * 3];
  for (int y = 0; y < REPLAY_H; y++) {
#ifdef REPLAY_CAMERA_ONLY
    uint8_t *dst = row;
#else
    uint8_t *dst = r->rgb565 ? row : frame + (size_t)y * sizeof row;
#endif
    if (!read_record(fd, dst, sizeof row)) return 0;
    for (size_t k = 0; k < sizeof row; k += 4) /* rows are whole words: the checksum of the frame's bytes */
      *sum = fnv(*sum, (int32_t)((uint32_t)dst[k] | (uint32_t)dst[k + 1] << 8 | (uint32_t)dst[k + 2] << 16 |
                                 (uint32_t)dst[k + 3] << 24));
    if (r->rgb565)
      for (int x = 0; x < REPLAY_W; x++) replay_rgb565_pack(dst + 3 * x, camera[r->t & 1] + 2 * ((size_t)y * REPLAY_W + x));
  }
  return 1;
}

/* The value after "key": in a JSON line agent_replay printed (hex or decimal). */
static int json_field(const char *json, const char *key, unsigned long *v) {
  char pat[32];
  snprintf(pat, sizeof pat, "\"%s\": ", key);
  const char *at = strstr(json, pat);
  if (!at) return 0;
  at += strlen(pat);
  if (*at == '"') at++;
  char *end;
  *v = strtoul(at, &end, 0);
  return end != at;
}

typedef struct run_opts {
  int steps;          /* 0: REPLAY_STEPS, or every frame of frames */
  int print_only;
  int in_place;
  int rgb565;         /* the camera's RGB565 double buffer */
  const char *frames; /* recorded inputs, open loop */
  const char *joints; /* exp2: the recorded arm joints of those steps */
  const char *expect; /* another platform's JSON line */
  int min_instinct;   /* steps on which the instinct must fire */
} run_opts;

static int run(const char *path, run_opts o) {
  int steps = o.steps ? o.steps : REPLAY_STEPS, print_only = o.print_only, in_place = o.in_place;
  int frames_fd = -1, joints_fd = -1;
  if (o.frames) {
    if ((R.exp == 2) != (o.joints != NULL))
      return printf("agent_replay: --frames takes --joints for exp2 (and only for exp2)\n"), 2;
    frames_fd = open(o.frames, O_RDONLY | O_BINARY);
    if (frames_fd < 0) return printf("agent_replay: no %s: skipped\n", o.frames), 77;
    if (o.joints && (joints_fd = open(o.joints, O_RDONLY | O_BINARY)) < 0)
      return printf("agent_replay: no %s: skipped\n", o.joints), 77;
    steps = o.steps ? o.steps : 1 << 30;
    print_only = 1;
  }
  R.rgb565 = o.rgb565;
#ifdef REPLAY_CAMERA_ONLY
  if (!R.rgb565) return printf("agent_replay: this image reads its frames from the camera's buffers only: --rgb565\n"), 2;
#endif
  size_t bytes, len;
#ifdef REPLAY_STATE_IN_FLASH
  if (strcmp(path, "flash") == 0) {
    blob = replay_state;
    len = (size_t)(replay_state_end - replay_state);
    in_place = 1;
  } else
#endif
  blob = read_file(path, &len); /* kept: in-place storage reads it */
  if (!blob) {
    printf("agent_replay: cannot read %s\n", path);
    return 1;
  }
  if (init_agent(&R, in_place ? IDRA_IM_STORAGE_IN_PLACE : IDRA_IM_STORAGE_RUN, 0, &bytes)) return 1;
  int rc = idra_agent_load(&R.ag, blob, len);
  if (rc != IDRA_OK) return fail("load", rc);
  if (!trained(&R.ag)) return fail("the state is not a trained agent's", IDRA_ESTATE);
  R.ag.probe = stage_done;
  R.ag.probe_ctx = &clk;
#ifdef BOARD_CPU_HZ
  /* the stack's peak so far (sizing, init, load), then painted again for the steps' own */
  const size_t stack_init = stack_peak_bytes();
  stack_paint();
#endif
  uint32_t commands = FNV_INIT, signals = FNV_INIT, inputs = FNV_INIT;
  idra_motor_output out;
  int fired = 0; /* steps whose instinct fired (> 0.5): the replay exercises learning */
  for (int t = 0; t < steps; t++) {
    if (frames_fd >= 0) {
      if (!read_frame(&R, frames_fd, &inputs)) {
        if (o.steps || t == 0) return printf("agent_replay: %s holds %d frames\n", o.frames, t), 1;
        steps = t;
        break;
      }
      if (joints_fd >= 0) {
        uint8_t le[16];
        if (!read_record(joints_fd, le, sizeof le)) return printf("agent_replay: %s holds %d steps\n", o.joints, t), 1;
        for (int a = 0; a < 4; a++) {
          const uint8_t *b = le + 4 * a;
          R.q[a] = (idra_s)(int32_t)((uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24);
          inputs = fnv(inputs, R.q[a]);
        }
      }
      rc = step_frame(&R, &out);
    } else {
      const replay_world *w = R.exp != 2 && t >= steps / 3 && t < 2 * steps / 3 ? &R.world[1] : &R.world[0];
      rc = step_on(&R, w, &out);
    }
    if (rc != IDRA_OK) return fail("step", rc);
    commands = apply(&R, &out, commands);
    idra_s phy, rel;
    idra_agent_signals(&R.ag, &phy, &rel);
    signals = fnv(fnv(signals, phy), rel);
    fired += phy > IDRA_HALF;
  }
  uint32_t categories = 0;
  for (uint32_t k = 0; k < R.ag.net.n_modules; k++) categories += R.ag.net.modules[k].kmeans.count;
  if (frames_fd >= 0) close(frames_fd);
  if (joints_fd >= 0) close(joints_fd);
  printf("{\"agent\": \"%s\", \"steps\": %d, ", agent_names[R.exp - 1], steps);
  if (frames_fd >= 0) printf("\"inputs\": \"0x%08x\", ", (unsigned)inputs);
  printf("\"commands\": \"0x%08x\", \"signals\": \"0x%08x\", \"instinct_steps\": %d, "
         "\"categories\": %u, \"arena_bytes\": %lu",
         (unsigned)commands, (unsigned)signals, fired, (unsigned)categories, (unsigned long)bytes);
#ifdef BOARD_CPU_HZ
  static const char *const names[IDRA_AGENT_STAGE_COUNT] = {"filters", "phylogenetic", "net", "motor"};
  uint64_t sum = 0;
  printf(", \"instructions_per_step\": {");
  for (int s = 0; s < IDRA_AGENT_STAGE_COUNT; s++) {
    printf("\"%s\": %lu, ", names[s], (unsigned long)(clk.total[s] / (uint64_t)steps));
    sum += clk.total[s];
  }
  printf("\"step\": %lu}", (unsigned long)(sum / (uint64_t)steps));
  if (agent_arena.next) /* where the split arena's bytes went (the first part's unused tail counted) */
    printf(", \"arena_sram_bytes\": %lu, \"arena_ccm_bytes\": %lu",
           (unsigned long)(agent_arena.used < agent_arena.size ? agent_arena.used : agent_arena.size),
           (unsigned long)(agent_arena.used > agent_arena.size ? agent_arena.used - agent_arena.size : 0));
  printf(", \"stack_bytes\": {\"init\": %lu, \"steps\": %lu}", (unsigned long)stack_init, (unsigned long)stack_peak_bytes());
#endif
  printf("}\n");
  if (o.expect) {
    size_t elen;
    char *json = (char *)read_file(o.expect, &elen);
    unsigned long e_steps, e_inputs = inputs, e_commands, e_signals, e_fired = (unsigned long)fired;
    if (json) json[elen] = 0; /* read_file leaves room */
    if (!json || !json_field(json, "steps", &e_steps) ||
        !json_field(json, "commands", &e_commands) || !json_field(json, "signals", &e_signals) ||
        (frames_fd >= 0 && !json_field(json, "inputs", &e_inputs)))
      return free(json), printf("agent_replay: no checksums in %s\n", o.expect), 1;
    (void)json_field(json, "instinct_steps", &e_fired);
    free(json);
    int same = e_steps == (unsigned long)steps && e_inputs == inputs && e_commands == commands && e_signals == signals &&
               e_fired == (unsigned long)fired;
    if (!same)
      printf("agent_replay: MISMATCH with %s: steps %lu, inputs 0x%08lx, commands 0x%08lx, signals 0x%08lx, "
             "instinct steps %lu\n", o.expect, e_steps, e_inputs, e_commands, e_signals, e_fired);
    if (fired < o.min_instinct)
      printf("agent_replay: the instinct fired on %d steps, fewer than %d\n", fired, o.min_instinct);
    return same && fired >= o.min_instinct ? 0 : 1;
  }
  if (fired < o.min_instinct) return printf("agent_replay: the instinct fired on %d steps, fewer than %d\n", fired, o.min_instinct), 1;
  if (print_only) return 0;
  const uint32_t *pin = (R.rgb565 ? pinned_rgb565 : pinned)[R.exp - 1];
  if (!pin[0] && !pin[1]) return printf("agent_replay: no pinned checksums for this replay: --print or --expect\n"), 1;
  int ok = commands == pin[0] && signals == pin[1];
  if (!ok) printf("agent_replay: MISMATCH, pinned commands 0x%08x, signals 0x%08x\n", (unsigned)pin[0], (unsigned)pin[1]);
  return ok ? 0 : 1;
}

int main(int argc, char **argv) {
  for (int k = 0; k < 3 && argc >= 2; k++)
    if (strcmp(argv[1], agent_names[k]) == 0) R.exp = k + 1;
  if (R.exp && argc >= 4 && strcmp(argv[2], "train") == 0) return train(argv[3]);
  if (R.exp && argc >= 4 && strcmp(argv[2], "run") == 0) {
    run_opts o = {0};
    int i = 4;
    for (; i < argc; i++) {
      if (strcmp(argv[i], "--print") == 0) {
        o.print_only = 1;
      } else if (strcmp(argv[i], "--in-place") == 0) {
        o.in_place = 1;
      } else if (strcmp(argv[i], "--rgb565") == 0) {
        o.rgb565 = 1;
      } else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc && atoi(argv[i + 1]) > 0) {
        o.steps = atoi(argv[++i]);
        o.print_only = 1;
      } else if (strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
        o.frames = argv[++i];
      } else if (strcmp(argv[i], "--joints") == 0 && i + 1 < argc) {
        o.joints = argv[++i];
      } else if (strcmp(argv[i], "--expect") == 0 && i + 1 < argc) {
        o.expect = argv[++i];
      } else if (strcmp(argv[i], "--min-instinct-steps") == 0 && i + 1 < argc && atoi(argv[i + 1]) > 0) {
        o.min_instinct = atoi(argv[++i]);
      } else {
        break;
      }
    }
    if (i == argc) return run(argv[3], o);
  }
  printf("usage: agent_replay exp1|exp2|exp1s train STATE | agent_replay exp1|exp2|exp1s run STATE [--print] [--steps N] "
         "[--in-place] [--rgb565] [--frames FILE [--joints JFILE]] [--expect JSON] [--min-instinct-steps N]\n");
  return 2;
}

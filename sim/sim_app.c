/* The simulator's state and per-step logic (sim_app.h), moved out of
 * idra-sim's main.c so that idra-run can drive it too. */
#define _POSIX_C_SOURCE 200809L
#include "sim_app.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "idra/primitives.h"
#include "idra/profile.h"
#include "image_io.h"
#include "scene_images.h"

double sim_app_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int64_t wall_utime(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void clear_pending(sim_pending *p) {
  if (p->kind == SIM_CMD_MOTOR) idra_motor_command_t_decode_cleanup(&p->motor);
  if (p->kind == SIM_CMD_JOINT) idra_joint_command_t_decode_cleanup(&p->joint);
  p->kind = SIM_CMD_NONE;
}

/* Realtime applies at once; lockstep keeps the first command for the
 * current step and drops the others as stale. */
static void take_command(sim_app *a, int kind, int64_t seq, void *msg) {
  a->controller_seen = true;
  bool now = a->opt.realtime;
  if (!now && (seq != sim_step_index(a->sim) || a->cmd.kind != SIM_CMD_NONE)) {
    a->stale++;
    if (kind == SIM_CMD_MOTOR) idra_motor_command_t_decode_cleanup(msg);
    else idra_joint_command_t_decode_cleanup(msg);
    return;
  }
  if (now) {
    long next = sim_step_index(a->sim); /* the frame to publish next */
    if (seq >= 0 && seq < next && next - seq <= SIM_RT_RING) {
      double d = sim_app_now() - a->rt.published_at[seq % SIM_RT_RING];
      a->rt.delay_sum += d;
      if (d > a->rt.delay_max) a->rt.delay_max = d;
      if (seq + 1 < next) a->rt.late++;
      else a->rt.on_time++;
    } else {
      a->rt.unknown++;
    }
    int rc = kind == SIM_CMD_MOTOR ? sim_apply_motor_command(a->sim, msg) : sim_apply_joint_command(a->sim, msg);
    if (rc) a->refused++;
    if (kind == SIM_CMD_MOTOR) idra_motor_command_t_decode_cleanup(msg);
    else idra_joint_command_t_decode_cleanup(msg);
    return;
  }
  a->cmd.kind = kind, a->cmd.seq = seq;
  if (kind == SIM_CMD_MOTOR) a->cmd.motor = *(idra_motor_command_t *)msg;
  else a->cmd.joint = *(idra_joint_command_t *)msg;
}

static void on_motor(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  sim_app *a = user;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_motor_command_t m;
  int rc = idra_msg_decode_motor_command(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc == IDRA_MSG_OK) take_command(a, SIM_CMD_MOTOR, m.seq, &m);
}

static void on_joint(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  sim_app *a = user;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_joint_command_t m;
  int rc = idra_msg_decode_joint_command(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc == IDRA_MSG_OK) take_command(a, SIM_CMD_JOINT, m.seq, &m);
}

static void on_scene(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  sim_app *a = user;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_scene_command_t m;
  int rc = idra_msg_decode_scene_command(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc != IDRA_MSG_OK) return;
  if (sim_apply_scene_command(a->sim, &a->scene, &m)) a->refused++;
  idra_scene_command_t_decode_cleanup(&m);
}

PROCESS_LOG_DEFINE_PUBLISH(idra_joint_state_t)
PROCESS_LOG_DEFINE_PUBLISH(idra_sim_truth_t)
PROCESS_LOG_DEFINE_PUBLISH(idra_image_t)

int sim_app_publish(sim_app *a, bool fresh) {
  sim_msgs *m = &a->msgs;
  if (fresh) {
    sim_truth truth;
    const uint8_t *rgb = sim_frame(a->sim, &truth);
    if (!rgb) {
      fprintf(stderr, "idra-sim: rendering failed\n");
      return -1;
    }
    int64_t utime = a->opt.realtime ? wall_utime() : (int64_t)(sim_time(a->sim) * 1e6 + 0.5);
    sim_msgs_fill(m, a->sim, &a->scene, rgb, &truth, utime, a->session);
    long k = sim_step_index(a->sim);
    if (a->opt.realtime) a->rt.published_at[k % SIM_RT_RING] = sim_app_now();
    if (a->opt.snapshot && k % a->opt.snapshot_every == 0) {
      char path[1200];
      snprintf(path, sizeof path, "%s/frame_%06ld.png", a->opt.snapshot, k);
      if (sim_image_write(path, rgb, a->scene.camera_width, a->scene.camera_height)) {
        fprintf(stderr, "idra-sim: cannot write %s\n", path);
        return -1;
      }
    }
  }
  if (publish_idra_joint_state_t(a->lcm, a->record, a->ch_joints, &m->joints) ||
      publish_idra_sim_truth_t(a->lcm, a->record, a->ch_truth, &m->truth) ||
      publish_idra_image_t(a->lcm, a->record, a->ch_camera, &m->image)) {
    fprintf(stderr, "idra-sim: publishing failed\n");
    return -1;
  }
  return 0;
}

/* With no controller: a random movement of the head, or of the arm when the
 * head is fixed (5 Gaussian primitives, 1 s, stroke 1 rad). */
static void babble(sim_app *a, idra_rng *rng) {
  if (!a->scene.head_fixed) {
    int joints[2] = {SIM_HEAD_YAW, SIM_HEAD_PITCH};
    double target[2], speed[2] = {0, 0};
    for (int i = 0; i < 2; i++) {
      const sim_joint_info *ji = sim_nao_joint(joints[i]);
      double lo = i == 0 ? -1.0 : ji->lo, hi = i == 0 ? 1.0 : ji->hi;
      target[i] = lo + (hi - lo) * idra_to_double(idra_rng_uniform01(rng));
    }
    (void)sim_begin_targets(a->sim, 2, joints, target, speed);
    return;
  }
  enum { S = 50, P = 5 };
  static _Alignas(16) uint8_t mem[16384];
  idra_arena arena;
  idra_primitives bank;
  idra_primitives_params pp = idra_primitives_default_params(S);
  if (idra_primitives_bytes(&pp) > sizeof mem || idra_arena_init(&arena, mem, sizeof mem) != IDRA_OK ||
      idra_primitives_init(&bank, &pp, &arena) != IDRA_OK) {
    fprintf(stderr, "idra-sim: cannot set up the babble primitives\n");
    return;
  }
  int joints[SIM_ARM_JOINTS];
  float profile[SIM_ARM_JOINTS * S];
  for (int i = 0; i < SIM_ARM_JOINTS; i++) {
    idra_s w[P], out[S];
    idra_profile_random_weights(rng, w, P);
    idra_primitives_synthesize(&bank, w, out);
    for (int k = 0; k < S; k++) profile[i * S + k] = idra_to_float(out[k]);
    joints[i] = SIM_ARM_FIRST + i;
  }
  if (sim_begin_profile(a->sim, SIM_ARM_JOINTS, joints, S, profile, 1.0, 1.0)) fprintf(stderr, "idra-sim: babble movement refused\n");
}

static int apply_pending(sim_app *a) {
  int rc = 0;
  if (a->cmd.kind == SIM_CMD_MOTOR) rc = sim_apply_motor_command(a->sim, &a->cmd.motor);
  if (a->cmd.kind == SIM_CMD_JOINT) rc = sim_apply_joint_command(a->sim, &a->cmd.joint);
  if (rc) a->refused++;
  clear_pending(&a->cmd);
  return rc;
}

int sim_app_parse_long(const char *name, const char *v, long lo, long hi, long *out) {
  char *end;
  errno = 0;
  long x = strtol(v, &end, 10);
  if (!*v || *end || errno || x < lo || x > hi) {
    fprintf(stderr, "idra-sim: %s '%s' is not an integer in %ld..%ld\n", name, v, lo, hi);
    return -1;
  }
  *out = x;
  return 0;
}

/* mkdir -p. */
static int make_dirs(const char *path) {
  char buf[1024];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) return -1;
  for (char *c = buf + 1; *c; c++) {
    if (*c != '/') continue;
    *c = 0;
    if (mkdir(buf, 0777) && errno != EEXIST) return -1;
    *c = '/';
  }
  return mkdir(buf, 0777) && errno != EEXIST ? -1 : 0;
}

static uint64_t random_session(void) {
  uint64_t v = 0;
  FILE *f = fopen("/dev/urandom", "rb");
  if (!f || fread(&v, sizeof v, 1, f) != 1) v = (uint64_t)wall_utime() ^ ((uint64_t)clock() << 32);
  if (f) fclose(f);
  return v;
}

int sim_app_parse_session(sim_app_options *o, const char *v) {
  char *end;
  errno = 0;
  o->session = strtoull(v, &end, 0);
  if (!*v || *end || errno) return fprintf(stderr, "idra-sim: --session '%s' is not a number\n", v), -1;
  o->session_given = true;
  return 0;
}

int sim_app_load(sim_app *a) {
  if (sim_scene_load(a->opt.scene, &a->scene, stderr) || sim_scene_load_images(&a->scene, stderr)) return 2;
  if (a->opt.snapshot && make_dirs(a->opt.snapshot)) {
    fprintf(stderr, "idra-sim: cannot create %s: %s\n", a->opt.snapshot, strerror(errno));
    sim_scene_free(&a->scene);
    return 2;
  }
  return 0;
}

int sim_app_create(sim_app *a) {
  char err[256];
  a->sim = sim_create(&a->scene, true, err, sizeof err);
  if (!a->sim) {
    fprintf(stderr, "idra-sim: %s\n", err);
    sim_scene_free(&a->scene);
    return 1;
  }
  return 0;
}

void sim_app_attach(sim_app *a, lcm_t *lcm) {
  a->lcm = lcm;
  a->session = (int64_t)(a->opt.session_given ? a->opt.session : random_session());
  a->limits = idra_msg_default_limits();
  const char *p = a->opt.prefix;
  snprintf(a->ch_camera, sizeof a->ch_camera, "%sCAMERA", p);
  snprintf(a->ch_joints, sizeof a->ch_joints, "%sJOINT_STATE", p);
  snprintf(a->ch_truth, sizeof a->ch_truth, "%sSIM_TRUTH", p);
  snprintf(a->ch_motor, sizeof a->ch_motor, "%sMOTOR_COMMAND", p);
  snprintf(a->ch_joint_cmd, sizeof a->ch_joint_cmd, "%sJOINT_COMMAND", p);
  snprintf(a->ch_scene, sizeof a->ch_scene, "%sSCENE_COMMAND", p);
  lcm_subscribe(lcm, a->ch_motor, on_motor, a);
  lcm_subscribe(lcm, a->ch_joint_cmd, on_joint, a);
  lcm_subscribe(lcm, a->ch_scene, on_scene, a);
}

void sim_app_step(sim_app *a, idra_rng *rng) {
  if (a->cmd.kind != SIM_CMD_NONE) apply_pending(a);
  else if (rng) babble(a, rng);
  sim_finish(a->sim);
  sim_advance(a->sim);
}

void sim_app_summary(const sim_app *a, double rate) {
  fprintf(stderr, "idra-sim: %ld steps, %llu commands accepted, %llu dropped (malformed), %llu stale, %llu refused\n",
          sim_step_index(a->sim), (unsigned long long)a->counters.accepted, (unsigned long long)a->counters.dropped,
          (unsigned long long)a->stale, (unsigned long long)a->refused);
  if (a->opt.realtime) {
    uint64_t n = a->rt.on_time + a->rt.late;
    fprintf(stderr,
            "idra-sim: realtime at %g Hz: %ld frames published, %llu commands on time, %llu late (after the next "
            "frame), %llu for no recent frame; frame to command mean %.1f ms, max %.1f ms\n",
            rate, sim_step_index(a->sim), (unsigned long long)a->rt.on_time, (unsigned long long)a->rt.late,
            (unsigned long long)a->rt.unknown, n ? 1e3 * a->rt.delay_sum / (double)n : 0.0, 1e3 * a->rt.delay_max);
  }
}

void sim_app_free(sim_app *a) {
  clear_pending(&a->cmd);
  if (a->sim) sim_destroy(a->sim);
  a->sim = NULL;
  sim_scene_free(&a->scene);
}

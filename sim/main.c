/* idra-sim: the NAO simulator over LCM. See --help and lcmtypes/README.md. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <lcm/lcm.h>

#include "idra/primitives.h"
#include "idra/profile.h"
#include "idra/rng.h"
#include "idra_msgs.h"
#include "image_io.h"
#include "lcm_url.h"
#include "scene_images.h"
#include "sim.h"
#include "sim_lcm.h"

static const char usage[] =
    "usage: idra-sim --scene FILE [options]\n"
    "  --scene FILE        scene INI file (config/scenes/*.ini)\n"
    "  --lockstep          (default) publish step k, wait for its command, simulate it, publish k+1\n"
    "  --realtime          publish sensors at --rate Hz, apply commands as they come\n"
    "  --rate HZ           realtime sensor rate (default 10)\n"
    "  --timeout-ms MS     lockstep: republish step k after MS without its command (default 500)\n"
    "  --lcm-url URL       default " IDRA_LCM_DEFAULT_URL "\n"
    "  --allow-network     accept ttl > 0 (packets may leave this host; never used by tests)\n"
    "  --prefix P          channel prefix (default IDRA_)\n"
    "  --snapshot DIR      write the camera frames as DIR/frame_NNNNNN.png; with no controller\n"
    "                      the steps advance on their own after the first timeout\n"
    "  --snapshot-every K  write every K-th step only (default 1)\n"
    "  --babble SEED       with no controller: random movements (head, or arm when the head is\n"
    "                      fixed) so free-running snapshots show something; SEED picks them\n"
    "  --steps N           stop after N steps (default: run until SIGINT/SIGTERM)\n"
    "  --session ID        session id of the messages (default: random)\n"
    "  --check             load the scene and check the URL, then exit\n"
    "  --help              this text\n"
    "Exit status: 0 done, 1 runtime failure, 2 bad arguments or scene file (nothing started).\n";

typedef struct options {
  const char *scene, *url, *prefix, *snapshot;
  bool realtime, allow_network, check;
  double rate;
  long timeout_ms, steps, snapshot_every;
  bool babble, session_given;
  uint64_t babble_seed, session;
} options;

/* A command waiting to be applied. */
typedef struct pending {
  enum { CMD_NONE, CMD_MOTOR, CMD_JOINT } kind;
  int64_t seq;
  idra_motor_command_t motor;
  idra_joint_command_t joint;
} pending;

/* Realtime: how fast the commands answer the frames. A command for frame
 * k is on time if it arrives before frame k + 1 is published, late after. */
#define RT_RING 256
typedef struct rt_stats {
  double published_at[RT_RING]; /* now_s() of frame k at [k % RT_RING] */
  uint64_t on_time, late, unknown; /* commands; unknown = for no recent frame */
  double delay_sum, delay_max;     /* frame published -> its command received (s) */
} rt_stats;

typedef struct app {
  options opt;
  sim_scene scene;
  sim *sim;
  lcm_t *lcm;
  int64_t session;
  idra_msg_limits limits;
  idra_msg_counters counters;
  uint64_t stale, refused;
  bool controller_seen;
  pending cmd;
  rt_stats rt;
  char ch_camera[96], ch_joints[96], ch_truth[96], ch_motor[96], ch_joint_cmd[96], ch_scene[96];
} app;

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int64_t wall_utime(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void clear_pending(pending *p) {
  if (p->kind == CMD_MOTOR) idra_motor_command_t_decode_cleanup(&p->motor);
  if (p->kind == CMD_JOINT) idra_joint_command_t_decode_cleanup(&p->joint);
  p->kind = CMD_NONE;
}

/* Realtime applies at once; lockstep keeps the first command for the
 * current step and drops the others as stale. */
static void take_command(app *a, int kind, int64_t seq, void *msg) {
  a->controller_seen = true;
  bool now = a->opt.realtime;
  if (!now && (seq != sim_step_index(a->sim) || a->cmd.kind != CMD_NONE)) {
    a->stale++;
    if (kind == CMD_MOTOR) idra_motor_command_t_decode_cleanup(msg);
    else idra_joint_command_t_decode_cleanup(msg);
    return;
  }
  if (now) {
    long next = sim_step_index(a->sim); /* the frame to publish next */
    if (seq >= 0 && seq < next && next - seq <= RT_RING) {
      double d = now_s() - a->rt.published_at[seq % RT_RING];
      a->rt.delay_sum += d;
      if (d > a->rt.delay_max) a->rt.delay_max = d;
      if (seq + 1 < next) a->rt.late++;
      else a->rt.on_time++;
    } else {
      a->rt.unknown++;
    }
    int rc = kind == CMD_MOTOR ? sim_apply_motor_command(a->sim, msg) : sim_apply_joint_command(a->sim, msg);
    if (rc) a->refused++;
    if (kind == CMD_MOTOR) idra_motor_command_t_decode_cleanup(msg);
    else idra_joint_command_t_decode_cleanup(msg);
    return;
  }
  a->cmd.kind = kind, a->cmd.seq = seq;
  if (kind == CMD_MOTOR) a->cmd.motor = *(idra_motor_command_t *)msg;
  else a->cmd.joint = *(idra_joint_command_t *)msg;
}

static void on_motor(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  app *a = user;
  idra_motor_command_t m;
  int rc = idra_msg_decode_motor_command(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc == IDRA_MSG_OK) take_command(a, CMD_MOTOR, m.seq, &m);
}

static void on_joint(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  app *a = user;
  idra_joint_command_t m;
  int rc = idra_msg_decode_joint_command(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc == IDRA_MSG_OK) take_command(a, CMD_JOINT, m.seq, &m);
}

static void on_scene(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  app *a = user;
  idra_scene_command_t m;
  int rc = idra_msg_decode_scene_command(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc != IDRA_MSG_OK) return;
  if (sim_apply_scene_command(a->sim, &a->scene, &m)) a->refused++;
  idra_scene_command_t_decode_cleanup(&m);
}

/* Renders, publishes and snapshots the current step; *m keeps the messages
 * for republishing. Returns 0 or -1. */
static int publish_step(app *a, sim_msgs *m, bool fresh) {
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
    if (a->opt.realtime) a->rt.published_at[k % RT_RING] = now_s();
    if (a->opt.snapshot && k % a->opt.snapshot_every == 0) {
      char path[1200];
      snprintf(path, sizeof path, "%s/frame_%06ld.png", a->opt.snapshot, k);
      if (sim_image_write(path, rgb, a->scene.camera_width, a->scene.camera_height)) {
        fprintf(stderr, "idra-sim: cannot write %s\n", path);
        return -1;
      }
    }
  }
  if (idra_joint_state_t_publish(a->lcm, a->ch_joints, &m->joints) || idra_sim_truth_t_publish(a->lcm, a->ch_truth, &m->truth) ||
      idra_image_t_publish(a->lcm, a->ch_camera, &m->image)) {
    fprintf(stderr, "idra-sim: publishing failed\n");
    return -1;
  }
  return 0;
}

/* With no controller: a random movement of the head, or of the arm when the
 * head is fixed (5 Gaussian primitives, 1 s, stroke 1 rad). */
static void babble(app *a, idra_rng *rng) {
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

static int apply_pending(app *a) {
  int rc = 0;
  if (a->cmd.kind == CMD_MOTOR) rc = sim_apply_motor_command(a->sim, &a->cmd.motor);
  if (a->cmd.kind == CMD_JOINT) rc = sim_apply_joint_command(a->sim, &a->cmd.joint);
  if (rc) a->refused++;
  clear_pending(&a->cmd);
  return rc;
}

static int run_lockstep(app *a) {
  sim_msgs m;
  idra_rng rng;
  idra_rng_seed(&rng, a->opt.babble_seed, 6);
  bool free_run = false; /* no controller spoke and --snapshot asked for frames */
  for (long done = 0; !stop_requested && (a->opt.steps < 0 || done < a->opt.steps); done++) {
    if (publish_step(a, &m, true)) return 1;
    double deadline = now_s() + a->opt.timeout_ms / 1000.0;
    while (!stop_requested && a->cmd.kind == CMD_NONE) {
      double left = free_run ? 0 : deadline - now_s();
      int rc = left > 0 ? lcm_handle_timeout(a->lcm, (int)(left * 1000) + 1) : lcm_handle_timeout(a->lcm, 0);
      if (rc < 0) {
        fprintf(stderr, "idra-sim: LCM receive failed\n");
        return 1;
      }
      if (a->cmd.kind != CMD_NONE) break;
      if (now_s() >= deadline || free_run) {
        if (a->opt.snapshot && !a->controller_seen) {
          free_run = true;
          break;
        }
        if (publish_step(a, &m, false)) return 1; /* same frame, same seq */
        deadline = now_s() + a->opt.timeout_ms / 1000.0;
      }
    }
    if (stop_requested) break;
    if (a->cmd.kind != CMD_NONE) {
      free_run = false;
      apply_pending(a);
    } else if (a->opt.babble) {
      babble(a, &rng);
    }
    sim_finish(a->sim);
    sim_advance(a->sim);
  }
  return 0;
}

static int run_realtime(app *a) {
  sim_msgs m;
  double t0 = now_s(), period = 1.0 / a->opt.rate, next_pub = t0;
  double dt = a->scene.physics.dt;
  long published = 0;
  while (!stop_requested && (a->opt.steps < 0 || published < a->opt.steps)) {
    double now = now_s();
    while (sim_time(a->sim) + dt <= now - t0) sim_tick(a->sim);
    if (now >= next_pub) {
      /* commands that came while this process was not running belong before the frame */
      int got;
      while ((got = lcm_handle_timeout(a->lcm, 0)) > 0) {
      }
      if (got < 0) {
        fprintf(stderr, "idra-sim: LCM receive failed\n");
        return 1;
      }
      if (publish_step(a, &m, true)) return 1;
      published++;
      next_pub += period;
      sim_advance(a->sim);
    }
    double wake = t0 + sim_time(a->sim) + dt;
    if (next_pub < wake) wake = next_pub;
    double left = wake - now_s();
    if (lcm_handle_timeout(a->lcm, left > 0 ? (int)(left * 1000) + 1 : 0) < 0) {
      fprintf(stderr, "idra-sim: LCM receive failed\n");
      return 1;
    }
  }
  return 0;
}

static int parse_long_arg(const char *name, const char *v, long lo, long hi, long *out) {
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

static int parse_args(int argc, char **argv, options *o) {
  static const struct option longopts[] = {
      {"scene", required_argument, 0, 's'},      {"lockstep", no_argument, 0, 'L'},
      {"realtime", no_argument, 0, 'R'},         {"rate", required_argument, 0, 'r'},
      {"timeout-ms", required_argument, 0, 't'}, {"lcm-url", required_argument, 0, 'u'},
      {"allow-network", no_argument, 0, 'N'},    {"prefix", required_argument, 0, 'p'},
      {"snapshot", required_argument, 0, 'o'},   {"snapshot-every", required_argument, 0, 'e'},
      {"babble", required_argument, 0, 'b'},     {"steps", required_argument, 0, 'n'},
      {"session", required_argument, 0, 'S'},    {"check", no_argument, 0, 'c'},
      {"help", no_argument, 0, 'h'},             {0, 0, 0, 0}};
  *o = (options){.url = IDRA_LCM_DEFAULT_URL, .prefix = "IDRA_", .rate = 10, .timeout_ms = 500, .steps = -1,
                 .snapshot_every = 1};
  int c;
  long v;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    switch (c) {
    case 's': o->scene = optarg; break;
    case 'L': o->realtime = false; break;
    case 'R': o->realtime = true; break;
    case 'r':
      if (parse_long_arg("--rate", optarg, 1, 1000, &v)) return -1;
      o->rate = (double)v;
      break;
    case 't': if (parse_long_arg("--timeout-ms", optarg, 1, 3600000, &o->timeout_ms)) return -1; break;
    case 'u': o->url = optarg; break;
    case 'N': o->allow_network = true; break;
    case 'p':
      if (strlen(optarg) > 32) return fprintf(stderr, "idra-sim: --prefix is longer than 32 characters\n"), -1;
      o->prefix = optarg;
      break;
    case 'o': o->snapshot = optarg; break;
    case 'e': if (parse_long_arg("--snapshot-every", optarg, 1, 1000000, &o->snapshot_every)) return -1; break;
    case 'b':
      if (parse_long_arg("--babble", optarg, 0, 0x7fffffffL, &v)) return -1;
      o->babble = true, o->babble_seed = (uint64_t)v;
      break;
    case 'n': if (parse_long_arg("--steps", optarg, 0, 2000000000L, &o->steps)) return -1; break;
    case 'S': {
      char *end;
      errno = 0;
      o->session = strtoull(optarg, &end, 0);
      if (!*optarg || *end || errno) return fprintf(stderr, "idra-sim: --session '%s' is not a number\n", optarg), -1;
      o->session_given = true;
      break;
    }
    case 'c': o->check = true; break;
    case 'h': fputs(usage, stdout); exit(0);
    default:
      fprintf(stderr, "idra-sim: unknown or incomplete option '%s'\n%s", argv[optind - 1], usage);
      return -1;
    }
  }
  if (optind < argc) return fprintf(stderr, "idra-sim: unexpected argument '%s'\n", argv[optind]), -1;
  if (!o->scene) return fprintf(stderr, "idra-sim: --scene is required\n%s", usage), -1;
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

int main(int argc, char **argv) {
  static app a;
  if (parse_args(argc, argv, &a.opt)) return 2;
  char err[256];
  if (idra_lcm_url_check(a.opt.url, a.opt.allow_network, err, sizeof err)) {
    fprintf(stderr, "idra-sim: --lcm-url: %s\n", err);
    return 2;
  }
  if (sim_scene_load(a.opt.scene, &a.scene, stderr) || sim_scene_load_images(&a.scene, stderr)) return 2;
  if (a.opt.snapshot && make_dirs(a.opt.snapshot)) {
    fprintf(stderr, "idra-sim: cannot create %s: %s\n", a.opt.snapshot, strerror(errno));
    sim_scene_free(&a.scene);
    return 2;
  }
  if (a.opt.check) {
    sim_scene_free(&a.scene);
    return 0;
  }
  a.sim = sim_create(&a.scene, true, err, sizeof err);
  if (!a.sim) {
    fprintf(stderr, "idra-sim: %s\n", err);
    sim_scene_free(&a.scene);
    return 1;
  }
  a.lcm = lcm_create(a.opt.url);
  if (!a.lcm) {
    fprintf(stderr, "idra-sim: cannot open LCM at %s\n", a.opt.url);
    sim_destroy(a.sim);
    sim_scene_free(&a.scene);
    return 1;
  }
  a.session = (int64_t)(a.opt.session_given ? a.opt.session : random_session());
  a.limits = idra_msg_default_limits();
  const char *p = a.opt.prefix;
  snprintf(a.ch_camera, sizeof a.ch_camera, "%sCAMERA", p);
  snprintf(a.ch_joints, sizeof a.ch_joints, "%sJOINT_STATE", p);
  snprintf(a.ch_truth, sizeof a.ch_truth, "%sSIM_TRUTH", p);
  snprintf(a.ch_motor, sizeof a.ch_motor, "%sMOTOR_COMMAND", p);
  snprintf(a.ch_joint_cmd, sizeof a.ch_joint_cmd, "%sJOINT_COMMAND", p);
  snprintf(a.ch_scene, sizeof a.ch_scene, "%sSCENE_COMMAND", p);
  lcm_subscribe(a.lcm, a.ch_motor, on_motor, &a);
  lcm_subscribe(a.lcm, a.ch_joint_cmd, on_joint, &a);
  lcm_subscribe(a.lcm, a.ch_scene, on_scene, &a);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  int rc = a.opt.realtime ? run_realtime(&a) : run_lockstep(&a);
  clear_pending(&a.cmd);
  fprintf(stderr, "idra-sim: %ld steps, %llu commands accepted, %llu dropped (malformed), %llu stale, %llu refused\n",
          sim_step_index(a.sim), (unsigned long long)a.counters.accepted, (unsigned long long)a.counters.dropped,
          (unsigned long long)a.stale, (unsigned long long)a.refused);
  if (a.opt.realtime) {
    uint64_t n = a.rt.on_time + a.rt.late;
    fprintf(stderr,
            "idra-sim: realtime at %g Hz: %ld frames published, %llu commands on time, %llu late (after the next "
            "frame), %llu for no recent frame; frame to command mean %.1f ms, max %.1f ms\n",
            a.opt.rate, sim_step_index(a.sim), (unsigned long long)a.rt.on_time, (unsigned long long)a.rt.late,
            (unsigned long long)a.rt.unknown, n ? 1e3 * a.rt.delay_sum / (double)n : 0.0, 1e3 * a.rt.delay_max);
  }
  lcm_destroy(a.lcm);
  sim_destroy(a.sim);
  sim_scene_free(&a.scene);
  return rc;
}

/* idra-sim: the NAO simulator over LCM. See --help and lcmtypes/README.md.
 * The simulator's logic is sim_app.c; this file parses the arguments and
 * runs the lockstep or realtime loop. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/lcm.h>

#include "lcm_url.h"
#include "sim_app.h"

static const char usage[] =
    "usage: idra-sim --scene FILE [options]\n"
    "  --scene FILE        scene INI file (config/scenes/*.ini)\n"
    "  --lockstep          (default) publish step k, wait for its command, simulate it, publish k+1\n"
    "  --realtime          publish sensors at --rate Hz, apply commands as they come\n"
    "  --rate HZ           realtime sensor rate (default 10)\n"
    "  --timeout-ms MS     lockstep: republish step k after MS without its command (default 500)\n"
    "  --lcm-url URL       default " IDRA_LCM_DEFAULT_URL "\n"
    "  --allow-network     accept ttl > 0 (packets may leave this host; tests: only on their private bridge)\n"
    "  --prefix P          channel prefix (default IDRA_)\n"
    "  --snapshot DIR      write the camera frames as DIR/frame_NNNNNN.png; with no controller\n"
    "                      the steps advance on their own after the first timeout\n"
    "  --snapshot-every K  write every K-th step only (default 1)\n"
    "  --babble SEED       with no controller: random movements (head, or arm when the head is\n"
    "                      fixed) so free-running snapshots show something; SEED picks them\n"
    "  --steps N           stop after N steps (default: run until SIGINT/SIGTERM)\n"
    "  --session ID        session id of the messages (default: random)\n"
    "  --log OUT.lcmlog    record the messages this process receives and sends (an LCM event log)\n"
    "  --log-channels RE   the channels --log records (a POSIX extended regex of whole names; default all)\n"
    "  --check             load the scene and check the URL, then exit\n"
    "  --help              this text\n"
    "Exit status: 0 done, 1 runtime failure, 2 bad arguments or scene file (nothing started).\n";

typedef struct options {
  sim_app_options app; /* scene, prefix, snapshot, realtime, session */
  const char *url, *log, *log_channels;
  bool allow_network, check;
  double rate;
  long timeout_ms, steps;
  bool babble;
  uint64_t babble_seed;
} options;

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

/* lcm_handle_timeout; interrupted by a signal (SIGTERM, SIGINT: stop) is not a failure. */
static int receive(sim_app *a, int ms) {
  int rc = lcm_handle_timeout(a->lcm, ms);
  if (rc < 0 && (stop_requested || errno == EINTR)) return 0;
  if (rc < 0) fprintf(stderr, "idra-sim: LCM receive failed\n");
  return rc;
}

static int run_lockstep(sim_app *a, const options *o) {
  idra_rng rng;
  idra_rng_seed(&rng, o->babble_seed, 6);
  bool free_run = false; /* no controller spoke and --snapshot asked for frames */
  for (long done = 0; !stop_requested && (o->steps < 0 || done < o->steps); done++) {
    if (sim_app_publish(a, true)) return 1;
    double deadline = sim_app_now() + o->timeout_ms / 1000.0;
    while (!stop_requested && a->cmd.kind == SIM_CMD_NONE) {
      double left = free_run ? 0 : deadline - sim_app_now();
      if (receive(a, left > 0 ? (int)(left * 1000) + 1 : 0) < 0) return 1;
      if (a->cmd.kind != SIM_CMD_NONE) break;
      if (sim_app_now() >= deadline || free_run) {
        if (a->opt.snapshot && !a->controller_seen) {
          free_run = true;
          break;
        }
        if (sim_app_publish(a, false)) return 1; /* same frame, same seq */
        deadline = sim_app_now() + o->timeout_ms / 1000.0;
      }
    }
    if (stop_requested) break;
    if (a->cmd.kind != SIM_CMD_NONE) free_run = false;
    sim_app_step(a, o->babble ? &rng : NULL);
  }
  return 0;
}

static int run_realtime(sim_app *a, const options *o) {
  double t0 = sim_app_now(), period = 1.0 / o->rate, next_pub = t0;
  double dt = a->scene.physics.dt;
  long published = 0;
  while (!stop_requested && (o->steps < 0 || published < o->steps)) {
    double now = sim_app_now();
    while (sim_time(a->sim) + dt <= now - t0) sim_tick(a->sim);
    if (now >= next_pub) {
      /* commands that came while this process was not running belong before the frame */
      int got;
      while ((got = receive(a, 0)) > 0) {
      }
      if (got < 0) return 1;
      if (sim_app_publish(a, true)) return 1;
      published++;
      next_pub += period;
      sim_advance(a->sim);
    }
    double wake = t0 + sim_time(a->sim) + dt;
    if (next_pub < wake) wake = next_pub;
    double left = wake - sim_app_now();
    if (receive(a, left > 0 ? (int)(left * 1000) + 1 : 0) < 0) return 1;
  }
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
      {"log", required_argument, 0, 'l'},        {"log-channels", required_argument, 0, 'C'},
      {"help", no_argument, 0, 'h'},             {0, 0, 0, 0}};
  *o = (options){.app = {.prefix = "IDRA_", .snapshot_every = 1}, .url = IDRA_LCM_DEFAULT_URL, .rate = 10, .timeout_ms = 500,
                 .steps = -1};
  int c;
  long v;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    switch (c) {
    case 's': o->app.scene = optarg; break;
    case 'L': o->app.realtime = false; break;
    case 'R': o->app.realtime = true; break;
    case 'r':
      if (sim_app_parse_long("--rate", optarg, 1, 1000, &v)) return -1;
      o->rate = (double)v;
      break;
    case 't': if (sim_app_parse_long("--timeout-ms", optarg, 1, 3600000, &o->timeout_ms)) return -1; break;
    case 'u': o->url = optarg; break;
    case 'N': o->allow_network = true; break;
    case 'p':
      if (strlen(optarg) > 32) return fprintf(stderr, "idra-sim: --prefix is longer than 32 characters\n"), -1;
      o->app.prefix = optarg;
      break;
    case 'o': o->app.snapshot = optarg; break;
    case 'e': if (sim_app_parse_long("--snapshot-every", optarg, 1, 1000000, &o->app.snapshot_every)) return -1; break;
    case 'b':
      if (sim_app_parse_long("--babble", optarg, 0, 0x7fffffffL, &v)) return -1;
      o->babble = true, o->babble_seed = (uint64_t)v;
      break;
    case 'n': if (sim_app_parse_long("--steps", optarg, 0, 2000000000L, &o->steps)) return -1; break;
    case 'S': if (sim_app_parse_session(&o->app, optarg)) return -1; break;
    case 'c': o->check = true; break;
    case 'l': o->log = optarg; break;
    case 'C': o->log_channels = optarg; break;
    case 'h': fputs(usage, stdout); exit(0);
    default:
      fprintf(stderr, "idra-sim: unknown or incomplete option '%s'\n%s", argv[optind - 1], usage);
      return -1;
    }
  }
  if (optind < argc) return fprintf(stderr, "idra-sim: unexpected argument '%s'\n", argv[optind]), -1;
  if (!o->app.scene) return fprintf(stderr, "idra-sim: --scene is required\n%s", usage), -1;
  if (o->log_channels && !o->log) return fprintf(stderr, "idra-sim: --log-channels needs --log\n"), -1;
  return 0;
}

int main(int argc, char **argv) {
  static sim_app a;
  options o;
  if (parse_args(argc, argv, &o)) return 2;
  char err[256];
  if (idra_lcm_url_check(o.url, o.allow_network, err, sizeof err)) {
    fprintf(stderr, "idra-sim: --lcm-url: %s\n", err);
    return 2;
  }
  a.opt = o.app;
  if (sim_app_load(&a)) return 2;
  if (o.check) {
    sim_app_free(&a);
    return 0;
  }
  if (sim_app_create(&a)) return 1;
  lcm_t *lcm = lcm_create(o.url);
  if (!lcm) {
    fprintf(stderr, "idra-sim: cannot open LCM at %s\n", o.url);
    sim_app_free(&a);
    return 1;
  }
  if (o.log && !(a.record = process_log_open(o.log, o.log_channels, err, sizeof err))) {
    fprintf(stderr, "idra-sim: --log: %s\n", err);
    sim_app_free(&a);
    lcm_destroy(lcm);
    return 2;
  }
  sim_app_attach(&a, lcm);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  int rc = o.app.realtime ? run_realtime(&a, &o) : run_lockstep(&a, &o);
  sim_app_summary(&a, o.rate);
  if (process_log_close(a.record, NULL)) rc = 1, fprintf(stderr, "idra-sim: writing %s failed\n", o.log);
  sim_app_free(&a);
  lcm_destroy(lcm);
  return rc;
}

/* idra-run: one session of the simulator (sim_app.h) and the daemon
 * (core_app.h) in one process. Both work on one memq:// LCM handle that one
 * loop drives: the simulator publishes step k, the handle delivers it to the
 * daemon, whose command and status it delivers in turn; once the queue is
 * empty the simulator applies the command, simulates and publishes k + 1.
 * A subscriber on the same handle writes every message on the selected
 * channels into an LCM event log in the order they were published: the same
 * channels and payloads that lcm-logger records of idra-sim --lockstep and
 * idra-core over udpm, with nothing lost. See --help. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "core_app.h"
#include "sim_app.h"

static const char usage[] =
    "usage: idra-run --scene S --robot R --net N --mode M [options]\n"
    "  --scene FILE        scene INI file (config/scenes/*.ini), as idra-sim's\n"
    "  --robot FILE        robot configuration, as idra-core's\n"
    "  --net FILE          network configuration, as idra-core's\n"
    "  --set S.K=V         override a configuration value (repeatable), as idra-core's\n"
    "  --seed S            the net's seed (same as --set net.seed=S)\n"
    "  --state DIR         saved state folder, as idra-core's\n"
    "  --overwrite-state   let a save replace a more trained state, as idra-core's\n"
    "  --mode M            auto, train-net, train-motor, run or random, as idra-core's\n"
    "  --steps N           stop (saving) after N agent steps (default: when the mode's training is done)\n"
    "  --session ID        the simulator's session id (default: random)\n"
    "  --log OUT.lcmlog    write the messages into this LCM event log\n"
    "  --log-channels RE   the channels to log (a POSIX/GLib regex of whole names; default .*)\n"
    "  --snapshot DIR      write the camera frames as DIR/frame_NNNNNN.png\n"
    "  --snapshot-every K  write every K-th step only (default 1)\n"
    "  --quiet             no progress output from the daemon\n"
    "  --help              this text\n"
    "The session ends when the daemon stops (the training of train-net or train-motor done, or --steps\n"
    "reached); the simulator then simulates the last command and publishes the next step, as idra-sim does.\n"
    "Signals: SIGUSR1 saves now; SIGINT/SIGTERM save and exit.\n"
    "Exit status: 0 done, 1 runtime failure, 2 bad arguments or configuration (nothing started).\n";

/* Republishing a step the daemon did not answer, like idra-sim's timeout;
 * in one process an unanswered step stays unanswered, so a few times only. */
#define RUN_MAX_REPEATS 3

typedef struct options {
  core_options core;
  sim_app_options sim;
  const char *log, *log_channels;
} options;

/* The event log and what went wrong writing it. */
typedef struct run_log {
  lcm_eventlog_t *log;
  int failed;
  long long events;
} run_log;

/* Every message on the logged channels, in the order the handle delivers
 * them (memq:// is first in, first out: the order they were published). */
static void on_logged(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  run_log *l = user;
  lcm_eventlog_event_t ev = {0};
  ev.timestamp = rbuf->recv_utime;
  ev.channellen = (int32_t)strlen(channel);
  ev.channel = (char *)channel;
  ev.datalen = (int32_t)rbuf->data_size;
  ev.data = rbuf->data;
  if (lcm_eventlog_write_event(l->log, &ev)) l->failed = 1;
  else l->events++;
}

static int parse_args(int argc, char **argv, options *o) {
  static const struct option longopts[] = {
      CORE_OPTION_ROWS,
      {"scene", required_argument, 0, 'C'},    {"session", required_argument, 0, 'I'},
      {"log", required_argument, 0, 'l'},      {"log-channels", required_argument, 0, 'L'},
      {"snapshot", required_argument, 0, 'o'}, {"snapshot-every", required_argument, 0, 'k'},
      {"help", no_argument, 0, 'h'},           {0, 0, 0, 0}};
  *o = (options){.sim = {.snapshot_every = 1}, .log_channels = ".*"};
  int c;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    int took = core_options_parse(&o->core, c, optarg);
    if (took < 0) return -1;
    if (took) continue;
    switch (c) {
    case 'C': o->sim.scene = optarg; break;
    case 'I': if (sim_app_parse_session(&o->sim, optarg)) return -1; break;
    case 'l': o->log = optarg; break;
    case 'L': o->log_channels = optarg; break;
    case 'o': o->sim.snapshot = optarg; break;
    case 'k': if (sim_app_parse_long("--snapshot-every", optarg, 1, 1000000, &o->sim.snapshot_every)) return -1; break;
    case 'h': fputs(usage, stdout); exit(0);
    default: return fprintf(stderr, "idra-run: unknown or incomplete option '%s'\n", argv[optind - 1]), -1;
    }
  }
  if (optind < argc) return fprintf(stderr, "idra-run: unexpected argument '%s'\n", argv[optind]), -1;
  if (!o->sim.scene || !o->core.robot || !o->core.net)
    return fprintf(stderr, "idra-run: --scene, --robot and --net are required\n"), -1;
  return 0;
}

/* Delivers everything queued. 0, or -1 if the handle failed. */
static int drain(lcm_t *lcm) {
  int got;
  while ((got = lcm_handle_timeout(lcm, 0)) != 0)
    if (got < 0 && errno != EINTR) return fprintf(stderr, "idra-run: lcm_handle failed\n"), -1;
  return 0;
}

/* The session: steps the simulator and the daemon until the daemon stops.
 * Returns 0 or 1. */
static int run_session(sim_app *s, core_app *c, lcm_t *lcm) {
  int repeats = 0;
  if (sim_app_publish(s, true)) return 1;
  while (!core_stop_signal && !c->stop && !c->fatal) {
    int got = lcm_handle_timeout(lcm, 0);
    if (got < 0 && errno != EINTR) return fprintf(stderr, "idra-run: lcm_handle failed\n"), 1;
    if (got != 0) continue;
    /* Nothing queued: the daemon has answered step k (or will not). */
    if (core_save_signal) {
      core_save_signal = 0;
      core_app_save(c, "SIGUSR1");
    }
    if (s->cmd.kind != SIM_CMD_NONE) {
      sim_app_step(s, NULL);
      repeats = 0;
      if (sim_app_publish(s, true)) return 1;
    } else if (++repeats > RUN_MAX_REPEATS) {
      fprintf(stderr, "idra-run: step %ld got no command after %d repeats\n", sim_step_index(s->sim), RUN_MAX_REPEATS);
      return 1;
    } else if (sim_app_publish(s, false)) {
      return 1;
    }
  }
  /* The daemon's last command and status, then (as idra-sim does once the
   * command came) the last command simulated and the next step published;
   * the daemon no longer listens. */
  core_app_detach(c);
  if (drain(lcm)) return 1;
  if (s->cmd.kind != SIM_CMD_NONE) {
    sim_app_step(s, NULL);
    if (sim_app_publish(s, true) || drain(lcm)) return 1;
  }
  return 0;
}

int main(int argc, char **argv) {
  static core_app c;
  static sim_app s;
  options o;
  if (parse_args(argc, argv, &o)) {
    fputs(usage, stderr);
    return 2;
  }
  c.opt = o.core;
  engine_sizes sz;
  if (core_app_load(&c, &sz)) return 2;
  /* The simulator speaks on the robot's channels. */
  if (strlen(c.cfg.robot.prefix) > 32) return fprintf(stderr, "idra-run: the robot's prefix is longer than 32 characters\n"), 2;
  o.sim.prefix = c.cfg.robot.prefix;
  s.opt = o.sim;
  if (sim_app_load(&s)) return 2;
  int rc = core_app_prepare(&c);
  if (rc) return rc;
  if (sim_app_create(&s)) return 1;
  lcm_t *lcm = lcm_create("memq://");
  if (!lcm) return fprintf(stderr, "idra-run: lcm_create(memq://) failed\n"), 1;
  run_log log = {0};
  if (o.log) {
    if (!lcm_subscribe(lcm, o.log_channels, on_logged, &log))
      return fprintf(stderr, "idra-run: --log-channels '%s' is not a valid regex\n", o.log_channels), 2;
    log.log = lcm_eventlog_create(o.log, "w");
    if (!log.log) return fprintf(stderr, "idra-run: cannot write %s\n", o.log), 1;
  }
  core_app_attach(&c, lcm, NULL);
  sim_app_attach(&s, lcm);

  core_signals_install();
  if (!o.core.quiet)
    fprintf(stderr, "idra-run: %s on %s in %s, session %lld, in one process (memq://)\n", c.cfg.net.name,
            c.cfg.robot.name, s.opt.scene, (long long)s.session);

  rc = run_session(&s, &c, lcm);
  int core_rc = core_app_finish(&c, core_stop_signal || c.stop);
  sim_app_summary(&s, 0);
  if (log.log) {
    lcm_eventlog_destroy(log.log);
    if (log.failed) fprintf(stderr, "idra-run: writing %s failed\n", o.log), rc = 1;
    else if (!o.core.quiet) fprintf(stderr, "idra-run: %lld messages logged to %s\n", log.events, o.log);
  }
  core_app_free(&c);
  sim_app_free(&s);
  lcm_destroy(lcm);
  return rc ? rc : core_rc;
}

/* idra-core: the IDRA daemon (thesis Chapter 4: Bind, Train, Run, Save).
 * See --help, README.md ("Configuration reference") and lcmtypes/README.md
 * for the channels and the step protocol. The daemon's logic is core_app.c;
 * this file parses the arguments and runs the lcm_handle loop. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <time.h>
#include <unistd.h>

#include "core_app.h"
#include "dump_state.h"
#include "lcm_url.h"
#include "log_reader.h"
#include "placement.h"
#include "report_net.h"

static const char usage[] =
    "usage: idra-core --robot R.ini --net N.ini [options]\n"
    "  --robot FILE        robot configuration (config/robots/*.ini)\n"
    "  --net FILE          network configuration (config/nets/*.ini)\n"
    "  --set S.K=V         override a configuration value (repeatable; named sections as kind:name,\n"
    "                      e.g. module:im1.gate=0.5), checked like the file\n"
    "  --check             bind robot and net, print the network and its memory, exit 0 (or 2)\n"
    "  --dot               print the network as Graphviz DOT and exit (a placed net: one cluster per node)\n"
    "  --node NAME         run the part of a placed net on node NAME (its modules, the phylogenetic module,\n"
    "                      the behaviors placed there); the nodes exchange link messages (README, Distribution)\n"
    "  --reference         print every configuration key (Markdown, the README's reference) and exit\n"
    "  --dump-state DIR    print the learned state saved in DIR as JSON (categories, weights, tables) and exit\n"
    "  --state DIR         saved state folder (DIR/state.bin, DIR/state.bin.prev); loaded when present\n"
    "  --overwrite-state   let a save replace a more trained state (and train-net retrain a trained net)\n"
    "  --mode M            auto (default: train what is missing, save, run), train-net (stop once the net is\n"
    "                      trained), train-motor (stop once the motor clusters are built), run, or random\n"
    "                      (the random-movement baseline: a trained state, random movements, nothing saved)\n"
    "  --lcm-url URL       default: the robot file's lcm_url (" IDRA_LCM_DEFAULT_URL ")\n"
    "  --allow-network     accept ttl > 0 (tests use it only on their private bridge: dist_bridge_test.sh)\n"
    "  --steps N           exit (saving) after N agent steps in this session (default: until SIGINT/SIGTERM)\n"
    "  --seed S            the net's seed (same as --set net.seed=S)\n"
    "  --replay LOG        read sensor messages from an LCM log as fast as possible (no network; with --node\n"
    "                      the links still go over --link-url, and each step waits for every node)\n"
    "  --link-url URL      with --node: the LCM URL of the link messages (default: the sensors' URL); live, the\n"
    "                      sensors and commands stay on --lcm-url (a node that reads no sensor joins no group there)\n"
    "  --stats FILE        write the steps, the time from the first answer to the last and (--node) the\n"
    "                      link counts as JSON at exit\n"
    "  --step-times FILE   write each answered step's seq and the CLOCK_MONOTONIC ns of its start and answer\n"
    "                      (a line a step, at exit: one clock for every process of a host)\n"
    "  --out OUT.lcmlog    with --replay: write commands and status there (time stamps from the sensors)\n"
    "  --log OUT.lcmlog    record the messages this process receives and sends (an LCM event log)\n"
    "  --log-channels RE   the channels --log records (a POSIX extended regex of whole names; default all)\n"
    "  --quiet             no progress output\n"
    "  --help              this text\n"
    "Signals: SIGUSR1 saves now; SIGINT/SIGTERM save and exit (during training too: it resumes).\n"
    "Exit status: 0 done, 1 runtime failure, 2 bad arguments or configuration (nothing started).\n";

static const char *log_path, *log_channels, *dump_dir, *link_url, *stats_path, *times_path;

static int parse_args(int argc, char **argv, core_options *o) {
  static const struct option longopts[] = {
      CORE_OPTION_ROWS,
      {"check", no_argument, 0, 'c'},         {"dot", no_argument, 0, 'd'},
      {"lcm-url", required_argument, 0, 'u'}, {"allow-network", no_argument, 0, 'A'},
      {"replay", required_argument, 0, 'R'},  {"out", required_argument, 0, 'o'},
      {"reference", no_argument, 0, 'K'},     {"help", no_argument, 0, 'h'},
      {"log", required_argument, 0, 'l'},     {"log-channels", required_argument, 0, 'L'},
      {"dump-state", required_argument, 0, 'D'}, {"node", required_argument, 0, 'P'},
      {"link-url", required_argument, 0, 'U'}, {"stats", required_argument, 0, 'T'},
      {"step-times", required_argument, 0, 'Y'},
      {0, 0, 0, 0}};
  int c;
  while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
    int took = core_options_parse(o, c, optarg);
    if (took < 0) return -1;
    if (took) continue;
    switch (c) {
    case 'c': o->check = 1; break;
    case 'd': o->dot = 1; break;
    case 'u': o->lcm_url = optarg; break;
    case 'A': o->allow_network = 1; break;
    case 'R': o->replay = optarg; break;
    case 'o': o->out = optarg; break;
    case 'l': log_path = optarg; break;
    case 'D': dump_dir = optarg; break;
    case 'P': o->node = optarg; break;
    case 'U': link_url = optarg; break;
    case 'T': stats_path = optarg; break;
    case 'Y': times_path = optarg; break;
    case 'L': log_channels = optarg; break;
    case 'h': fputs(usage, stdout); exit(0);
    case 'K': { /* the configuration reference, from the key tables (README) */
      size_t n;
      const key_table *const *t = cfg_all_tables(&n);
      keys_markdown(stdout, t, n);
      exit(0);
    }
    default: return -1;
    }
  }
  if (optind < argc) return fprintf(stderr, "idra-core: unexpected argument '%s'\n", argv[optind]), -1;
  if (!o->robot || !o->net) return fprintf(stderr, "idra-core: --robot and --net are required\n"), -1;
  if (o->out && !o->replay) return fprintf(stderr, "idra-core: --out needs --replay\n"), -1;
  if (o->replay && !o->out) return fprintf(stderr, "idra-core: --replay needs --out\n"), -1;
  if (log_channels && !log_path) return fprintf(stderr, "idra-core: --log-channels needs --log\n"), -1;
  if (dump_dir && o->state) return fprintf(stderr, "idra-core: --dump-state names the state folder: no --state\n"), -1;
  if (link_url && !o->node) return fprintf(stderr, "idra-core: --link-url needs --node\n"), -1;
  return 0;
}

/* --dump-state DIR: loads DIR's state (falling back to .prev as a run
 * would), prints it, saves nothing. */
static int dump_state(core_app *a) {
  char path[600];
  snprintf(path, sizeof path, "%s/state.bin", dump_dir);
  if (access(path, F_OK) && (snprintf(path, sizeof path, "%s/state.bin.prev", dump_dir), access(path, F_OK))) {
    cfg_free(&a->cfg);
    return fprintf(stderr, "idra-core: --dump-state: no saved state in %s\n", dump_dir), 1;
  }
  a->opt.state = dump_dir;
  a->opt.quiet = 1;
  int rc = core_app_prepare(a);
  if (rc) return rc;
  rc = dump_state_json(&a->eng, a->state_path, stdout) ? 1 : 0;
  core_app_free(a);
  return rc;
}

/* --out: the commands and status of a replay, through a 1 MiB buffer (the
 * default 4 KiB one took three writes a step; glibc ignores the size of a
 * buffer it is not given). One per process. */
static lcm_eventlog_t *open_out(const char *path) {
  static char buffer[1u << 20];
  lcm_eventlog_t *l = lcm_eventlog_create(path, "w");
  if (l) setvbuf(l->f, buffer, _IOFBF, sizeof buffer);
  return l;
}

/* Closes the replayed log, saying what of it was not an event. */
static void replay_done(log_reader *r, int quiet) {
  if (!r) return;
  const char *why;
  const size_t skipped = log_reader_skipped(r, &why);
  if (skipped && !quiet) fprintf(stderr, "idra-core: --replay: %zu bytes skipped (%s)\n", skipped, why);
  log_reader_close(r);
}

/* Waits up to ms for the links, and for the robot's sensors when they come on a URL of their own
 * (robot, else NULL), and dispatches what came: lcm_handle_timeout's result (-1 with errno). */
static int handle_links_and_robot(lcm_t *links, lcm_t *robot, int ms) {
  if (!robot) return lcm_handle_timeout(links, ms);
  const int fl = lcm_get_fileno(links), fr = lcm_get_fileno(robot);
  fd_set ready;
  FD_ZERO(&ready);
  FD_SET(fl, &ready);
  FD_SET(fr, &ready);
  struct timeval tv = {ms / 1000, (ms % 1000) * 1000};
  int n = select((fl > fr ? fl : fr) + 1, &ready, NULL, NULL, &tv);
  if (n > 0 && FD_ISSET(fl, &ready) && lcm_handle_timeout(links, 0) < 0) return -1;
  if (n > 0 && FD_ISSET(fr, &ready) && lcm_handle_timeout(robot, 0) < 0) return -1;
  return n;
}

/* --node NAME: the node's part of a placed net. Sensors come from the
 * robot's URL, or with --replay from the log, read one step at a time once
 * every other node has finished the step before (core_node.h); the link
 * messages go over --link-url. */
static int run_node(core_app *a, log_reader *sensors) {
  char why[512];
  const int network = a->opt.allow_network || a->cfg.robot.allow_network;
  const char *robot_url = a->opt.lcm_url ? a->opt.lcm_url : a->cfg.robot.lcm_url;
  const char *url = link_url ? link_url : robot_url;
  if (idra_lcm_url_check(url, network, why, sizeof why))
    return fprintf(stderr, "idra-core: %s %s: %s\n", link_url ? "--link-url" : "--lcm-url", url, why), 2;
  /* live with links of their own: the robot's sensors, commands and status stay on its URL */
  const int own_robot = !sensors && link_url && strcmp(link_url, robot_url);
  if (own_robot && idra_lcm_url_check(robot_url, network, why, sizeof why))
    return fprintf(stderr, "idra-core: --lcm-url %s: %s\n", robot_url, why), 2;
  int rc = core_app_prepare(a);
  if (rc) return rc;
  lcm_t *lcm = lcm_create(url), *robot = lcm;
  if (!lcm) return fprintf(stderr, "idra-core: lcm_create(%s) failed\n", url), 1;
  if (own_robot && !(robot = lcm_create(robot_url))) {
    lcm_destroy(lcm);
    return fprintf(stderr, "idra-core: lcm_create(%s) failed\n", robot_url), 1;
  }
  lcm_eventlog_t *outlog = NULL;
  if (a->opt.out && !(outlog = open_out(a->opt.out))) {
    lcm_destroy(lcm);
    return fprintf(stderr, "idra-core: cannot write %s\n", a->opt.out), 1;
  }
  process_log *record = NULL;
  if (log_path && !(record = process_log_open(log_path, log_channels, why, sizeof why))) {
    if (robot != lcm) lcm_destroy(robot);
    lcm_destroy(lcm);
    return fprintf(stderr, "idra-core: --log: %s\n", why), 2;
  }
  a->record = record;
  core_app_attach(a, robot, outlog); /* subscribes the sensors its part reads: none, no group joined */
  core_node_attach(a, lcm);
  core_signals_install();
  const int reads_sensors = a->need_image || a->need_joints;
  lcm_t *robot_in = robot != lcm && reads_sensors ? robot : NULL; /* a second transport to wait on */
  if (!a->opt.quiet)
    fprintf(stderr, "idra-core: node %s of %s on %s, %s, links on %s%s%s\n", a->opt.node, a->cfg.net.name,
            a->cfg.robot.name, !reads_sensors ? "no sensors (steps on its links)" : sensors ? "sensors from the log"
                                                                                            : "sensors live",
            url, robot != lcm ? ", robot on " : "", robot != lcm ? robot_url : "");
  int log_left = sensors && reads_sensors, started = 0;
  struct timespec said = {0, 0};
  while (!core_stop_signal && !a->stop && !a->fatal) {
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    if ((now.tv_sec - said.tv_sec) * 1000 + (now.tv_nsec - said.tv_nsec) / 1000000 >= 100) {
      started |= core_node_announce(a); /* the start handshake: every node subscribed before a link goes out */
      said = now;
    }
    if (!started) started = core_node_started(a); /* the last peer's READY came in: no wait for the next round */
    if (started && log_left && !core_node_busy(a) && core_node_others_done(a)) {
      log_event ev;
      if (!log_reader_next(sensors, &ev)) {
        log_left = 0;
        core_node_end(a);
        continue;
      }
      const long long before = a->steps_done;
      core_app_feed(a, ev.channel, ev.data, ev.size, ev.utime);
      /* links that came meanwhile, once a sensor set has made a step (a check after every log event,
       * most of them on channels this node does not read, cost more than the links); with link_batch
       * = B once every B steps: the peers' messages come a batch at a time */
      if (core_node_busy(a) || (a->steps_done != before && a->steps_done % a->node.batch == 0))
        while (lcm_handle_timeout(lcm, 0) > 0) {
        }
      continue;
    }
    if (sensors && reads_sensors && started && !log_left && !core_node_busy(a)) break; /* the log's last step is done */
    if (sensors && !reads_sensors && core_node_all_ended(a)) break;
    core_node_flush(a); /* about to wait: a batch's links go now */
    rc = handle_links_and_robot(lcm, robot_in, 20);
    if (rc < 0) {
      if (errno == EINTR) continue;
      fprintf(stderr, "idra-core: lcm_handle failed\n");
      a->fatal = 1;
      break;
    }
    if (!sensors) core_app_poll(a);
    core_node_poll(a);
    if (core_save_signal) {
      core_save_signal = 0;
      core_app_save(a, "SIGUSR1");
    }
  }
  core_node_flush(a); /* stopped (--steps, a signal): the peers get the steps it finished */
  rc = core_app_finish(a, core_stop_signal || a->stop);
  if (stats_path && core_node_write_stats(a, stats_path)) rc = 1, fprintf(stderr, "idra-core: writing %s failed\n", stats_path);
  if (times_path && core_app_write_step_times(a, times_path)) rc = 1, fprintf(stderr, "idra-core: writing %s failed\n", times_path);
  core_app_free(a);
  long long recorded = 0;
  if (process_log_close(record, &recorded)) rc = 1, fprintf(stderr, "idra-core: writing %s failed\n", log_path);
  if (outlog) lcm_eventlog_destroy(outlog);
  if (robot != lcm) lcm_destroy(robot);
  lcm_destroy(lcm);
  return rc;
}

/* The whole net in this process: sensors from the robot's URL, or with
 * --replay from the log (sensors). */
static int run_process(core_app *a, log_reader *sensors) {
  char why[512];
  /* --replay: the log's events are fed in order, as fast as they are taken; LCM only carries what the
   * process itself subscribes (memq://, nothing leaves it) */
  const char *url = a->opt.replay ? "memq://" : a->opt.lcm_url ? a->opt.lcm_url : a->cfg.robot.lcm_url;
  if (!a->opt.replay && idra_lcm_url_check(url, a->opt.allow_network || a->cfg.robot.allow_network, why, sizeof why))
    return fprintf(stderr, "idra-core: --lcm-url %s: %s\n", url, why), 2;
  int rc = core_app_prepare(a);
  if (rc) return rc;

  lcm_t *lcm = lcm_create(url);
  if (!lcm) return fprintf(stderr, "idra-core: lcm_create(%s) failed\n", url), 1;
  lcm_eventlog_t *outlog = NULL;
  if (a->opt.out) {
    outlog = open_out(a->opt.out);
    if (!outlog) {
      lcm_destroy(lcm);
      return fprintf(stderr, "idra-core: cannot write %s\n", a->opt.out), 1;
    }
  }
  process_log *record = NULL;
  if (log_path && !(record = process_log_open(log_path, log_channels, why, sizeof why))) {
    lcm_destroy(lcm);
    return fprintf(stderr, "idra-core: --log: %s\n", why), 2;
  }
  a->record = record;
  core_app_attach(a, lcm, outlog);

  core_signals_install();
  if (!a->opt.quiet)
    fprintf(stderr, "idra-core: %s on %s, mode %s, listening on %s\n", a->cfg.net.name, a->cfg.robot.name,
            a->opt.mode == ENGINE_RANDOM ? "random (baseline)" : a->mode == ENGINE_TRAIN_NET ? "train-net"
                                     : a->mode == ENGINE_TRAIN_MOTOR ? "train-motor" : "run", url);
  while (!core_stop_signal && !a->stop && !a->fatal) {
    log_event ev;
    if (sensors) {
      if (!log_reader_next(sensors, &ev)) break;
      core_app_feed(a, ev.channel, ev.data, ev.size, ev.utime);
    } else if (lcm_handle_timeout(lcm, 100) < 0) {
      if (errno == EINTR) continue;
      fprintf(stderr, "idra-core: lcm_handle failed\n");
      a->fatal = 1;
      break;
    }
    if (!sensors) core_app_poll(a);
    if (core_save_signal) {
      core_save_signal = 0;
      core_app_save(a, "SIGUSR1");
    }
  }
  rc = core_app_finish(a, core_stop_signal || a->stop);
  if (stats_path && core_node_write_stats(a, stats_path)) rc = 1, fprintf(stderr, "idra-core: writing %s failed\n", stats_path);
  if (times_path && core_app_write_step_times(a, times_path)) rc = 1, fprintf(stderr, "idra-core: writing %s failed\n", times_path);
  core_app_free(a);
  long long recorded = 0;
  if (process_log_close(record, &recorded)) rc = 1, fprintf(stderr, "idra-core: writing %s failed\n", log_path);
  else if (record && !a->opt.quiet) fprintf(stderr, "idra-core: %lld messages recorded in %s\n", recorded, log_path);
  if (outlog) lcm_eventlog_destroy(outlog);
  lcm_destroy(lcm);
  return rc;
}

int main(int argc, char **argv) {
  static core_app a;
  if (parse_args(argc, argv, &a.opt)) {
    fputs(usage, stderr);
    return 2;
  }
  engine_sizes sz;
  if (core_app_load(&a, &sz)) return 2;
  a.keep_times = times_path != NULL;
  char why[512];
  if (a.opt.node && placement_node(&a.cfg.net, a.opt.node) < 0) {
    char nodes[512];
    placement_node_list(&a.cfg.net, nodes, sizeof nodes);
    fprintf(stderr, "%s:0: --node %s: %s\n", a.cfg.net.file, a.opt.node,
            a.cfg.net.placement.n_nodes ? "no part of the net is placed on this node" : "the net is not placed on nodes");
    if (a.cfg.net.placement.n_nodes) fprintf(stderr, "  the net's nodes: %s\n", nodes);
    cfg_free(&a.cfg);
    return 2;
  }
  if (a.opt.check || a.opt.dot) {
    int rc = a.opt.dot ? report_net_dot(&a.cfg, stdout) : report_net_check(&a.cfg, &sz, stdout, stderr);
    cfg_free(&a.cfg);
    return rc;
  }
  if (dump_dir) return dump_state(&a);
  log_reader *sensors = NULL;
  if (a.opt.replay && !(sensors = log_reader_open(a.opt.replay, why, sizeof why))) {
    fprintf(stderr, "idra-core: --replay: %s\n", why);
    cfg_free(&a.cfg);
    return 2;
  }
  int rc = a.opt.node ? run_node(&a, sensors) : run_process(&a, sensors);
  replay_done(sensors, a.opt.quiet);
  return rc;
}

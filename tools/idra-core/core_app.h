/* The IDRA daemon as a step function on an LCM handle: the state and the
 * per-message logic of idra-core (sensor set assembly by seq and session,
 * the engine step, the command and status messages, the training-mode
 * transitions and the saved state), without a loop of its own. idra-core
 * drives it from its lcm_handle loop; idra-run drives it together with the
 * simulator (sim_app.h) on one memq:// handle. */
#ifndef IDRA_CORE_APP_H
#define IDRA_CORE_APP_H

#include <getopt.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdint.h>
#include <time.h>

#include "config.h"
#include "engine.h"
#include "idra_msgs.h"
#include "process_log.h"

/* What the caller asks of the daemon (the command-line options both
 * idra-core and idra-run take, plus idra-core's own). */
typedef struct core_options {
  const char *robot, *net, *state, *lcm_url, *replay, *out;
  const char *node;               /* --node: the part of a placed net this process runs (NULL: all of it) */
  const char *sets[CFG_MAX_SETS]; /* --set arguments (borrowed), --seed's among them */
  int n_sets;
  char seed_set[64];              /* storage of --seed's "net.seed=S" */
  int check, dot, allow_network, quiet;
  int overwrite_state;            /* --overwrite-state: a save may replace a more trained state */
  engine_mode mode;               /* what --mode asks for */
  long long steps;                /* stop after this many agent steps (0: never) */
} core_options;

/* The option rows core_options_parse understands (getopt_long codes
 * 'r' 'n' 'S' 's' 'm' 'N' 'e' 'q' 'O'); a program lists them in its table. */
#define CORE_OPTION_ROWS                                                                                         \
  {"robot", required_argument, 0, 'r'}, {"net", required_argument, 0, 'n'}, {"set", required_argument, 0, 'S'},  \
      {"state", required_argument, 0, 's'}, {"mode", required_argument, 0, 'm'},                                 \
      {"steps", required_argument, 0, 'N'}, {"seed", required_argument, 0, 'e'}, {"quiet", no_argument, 0, 'q'}, \
      {"overwrite-state", no_argument, 0, 'O'}

/* Applies one of CORE_OPTION_ROWS's options. Returns 1 if it took the code,
 * 0 if the code is not one of them, -1 on a bad value (printed). */
int core_options_parse(core_options *o, int code, const char *arg);

/* The step being assembled: one message per sensor with the same seq and session. */
typedef struct core_pending {
  int active;
  int64_t seq, session, utime;
  int have_image, have_joints;
  idra_image_t image;
  double joints[CFG_MAX_JOINTS];
  struct timespec started; /* CLOCK_MONOTONIC when the set's first message came */
  idra_image img;          /* the frame as the core reads it (core_pending_image) */
} core_pending;

#include "core_node.h"


/* One answered step's times (--step-times): CLOCK_MONOTONIC ns, one clock for every process of a host. */
typedef struct step_time {
  int64_t seq, began_ns, answered_ns;
} step_time;

/* The daemon's state; zero it, fill opt, then core_app_load, _prepare, _attach. */
typedef struct core_app {
  core_options opt;
  cfg_all cfg;
  engine eng;
  lcm_t *lcm;                /* borrowed */
  lcm_eventlog_t *outlog;    /* borrowed: when set, messages go there instead of lcm */
  lcm_subscription_t *subs[2];
  char chan_camera[96], chan_joints[96], chan_status[96], chan_joint_cmd[96], chan_motor_cmd[96];
  int need_image, need_joints, joint_sensor, camera_sensor;
  idra_msg_limits limits;
  idra_msg_counters counters;
  int64_t stale, incomplete;
  int64_t out_of_window;          /* sensor messages beyond last seq + seq_window, dropped */
  int64_t drops_in_a_row;         /* out-of-window drops since the last accepted message */
  core_pending cur;
  int64_t last_session, last_seq; /* the step answered last */
  int answered;
  uint8_t *cached_cmd;            /* encoded command of that step */
  int cached_len;
  const char *cached_chan;
  long long steps_done;
  struct timespec first_answer, last_answer; /* CLOCK_MONOTONIC of the first and last step answered (--stats) */
  struct timespec step_began;     /* CLOCK_MONOTONIC when the step being run started (a node: its part) */
  int keep_times;                 /* --step-times: keep each step's times */
  step_time *times;               /* the steps answered: seq, began, answered (ns) */
  size_t n_times, cap_times;
  int mode;                       /* engine mode now */
  char state_path[600];
  char prev_path[616];            /* state_path + ".prev" */
  idra_agent_rank on_disk;        /* how trained state.bin is (on_disk_known) */
  int on_disk_known;
  process_log *record;            /* borrowed: what this process received and sent, or NULL */
  int last_pct;
  int stop;                       /* set by a step: training done, --steps reached, or a fatal step */
  int fatal;
  int training_failed;            /* for good (same samples, same result): the exit saves nothing */
  core_node node;                 /* the part of a placed net this process runs (index -1: all of it) */
} core_app;

/* Frees a sensor set's messages and clears it. */
void core_pending_clear(core_pending *p);
/* The set's camera frame for the core (NULL when it has none); points into p. */
idra_image *core_pending_image(core_pending *p);
/* Answers step p with the engine's output: commands, status, training
 * transitions, saves, --steps; then clears p. why: a training failure's reason. */
void core_app_answer(core_app *a, core_pending *p, const engine_output *out, const char *why);
/* Steps the sensor set being assembled if it is complete (and no node step waits). */
void core_app_try_step(core_app *a);
/* Hands a sensor message read from a log (idra-core --node --replay) to its handler; other channels are ignored. */
void core_app_feed(core_app *a, const char *channel, const void *data, size_t size, int64_t utime);

/* Reads the robot and net files with the --set overrides and sizes the
 * engine into *sz. Returns 0, or 2 (printed). */
int core_app_load(core_app *a, engine_sizes *sz);
/* Loads the saved state, starts the engine and checks that --mode can run
 * on it. Returns 0, 1 (runtime failure) or 2 (bad configuration); printed. */
int core_app_prepare(core_app *a);
/* Resolves the channels and subscribes the sensors on lcm; outlog may be
 * NULL. */
void core_app_attach(core_app *a, lcm_t *lcm, lcm_eventlog_t *outlog);
/* Unsubscribes the sensors (later messages are not seen). */
void core_app_detach(core_app *a);
/* Drops a sensor set that stayed incomplete past the robot's sensor_timeout_ms. */
void core_app_poll(core_app *a);
/* Saves the state (when --state and not random); when says why. 0 or -1. */
int core_app_save(core_app *a, const char *when);
/* The saving at exit and the summary; interrupted: stopped by a signal or
 * a step rather than by the end of a replay. Returns the exit status. */
int core_app_finish(core_app *a, int interrupted);
/* Set by SIGINT/SIGTERM (stop, saving) and SIGUSR1 (save now) once
 * core_signals_install has run; the loop reads and clears them. */
extern volatile sig_atomic_t core_stop_signal, core_save_signal;
/* Installs those handlers and ignores SIGPIPE. */
void core_signals_install(void);
/* Frees what the app owns (not the LCM handle or the log). */
void core_app_free(core_app *a);
/* --step-times: "seq began_ns answered_ns" a line per answered step; -1 if the file cannot be written. */
int core_app_write_step_times(const core_app *a, const char *path);

#endif

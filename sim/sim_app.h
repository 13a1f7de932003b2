/* The simulator as a step function on an LCM handle: the state and the
 * per-message and per-step logic of idra-sim (publish step k with its
 * snapshot, take the command for it, simulate, advance; session ids; the
 * scene's phase schedule and sim_truth are the engine's), without a loop of
 * its own. idra-sim drives it in lockstep or realtime; idra-run drives it
 * together with the daemon (core_app.h) on one memq:// handle. */
#ifndef IDRA_SIM_APP_H
#define IDRA_SIM_APP_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stdint.h>

#include "idra/rng.h"
#include "idra_msgs.h"
#include "process_log.h"
#include "sim.h"
#include "sim_lcm.h"

/* What the caller asks of the simulator. */
typedef struct sim_app_options {
  const char *scene;     /* scene INI file */
  const char *prefix;    /* channel prefix, e.g. "IDRA_" (at most 32 characters) */
  const char *snapshot;  /* NULL, or the folder for frame_NNNNNN.png */
  long snapshot_every;   /* write every K-th step (>= 1) */
  bool realtime;         /* wall-clock time stamps, commands applied as they come */
  bool session_given;
  uint64_t session;      /* session id when session_given, else random */
} sim_app_options;

/* A command waiting to be applied. */
typedef struct sim_pending {
  enum { SIM_CMD_NONE, SIM_CMD_MOTOR, SIM_CMD_JOINT } kind;
  int64_t seq;
  idra_motor_command_t motor;
  idra_joint_command_t joint;
} sim_pending;

/* Realtime: how fast the commands answer the frames. A command for frame
 * k is on time if it arrives before frame k + 1 is published, late after. */
#define SIM_RT_RING 256
typedef struct sim_rt_stats {
  double published_at[SIM_RT_RING]; /* sim_app_now() of frame k at [k % SIM_RT_RING] */
  uint64_t on_time, late, unknown;  /* commands; unknown = for no recent frame */
  double delay_sum, delay_max;      /* frame published -> its command received (s) */
} sim_rt_stats;

/* The simulator's state; zero it, fill opt, then sim_app_load, _create, _attach. */
typedef struct sim_app {
  sim_app_options opt;
  sim_scene scene;
  sim *sim;
  lcm_t *lcm; /* borrowed */
  process_log *record; /* borrowed: what this process received and sent, or NULL */
  int64_t session;
  idra_msg_limits limits;
  idra_msg_counters counters;
  uint64_t stale, refused;
  bool controller_seen; /* a command came (for any step) */
  sim_pending cmd;      /* lockstep: the command for the current step */
  sim_rt_stats rt;
  sim_msgs msgs;        /* the current step's messages, for republishing */
  char ch_camera[96], ch_joints[96], ch_truth[96], ch_motor[96], ch_joint_cmd[96], ch_scene[96];
} sim_app;

/* CLOCK_MONOTONIC in seconds. */
double sim_app_now(void);
/* Parses an integer option value in lo..hi; -1 (printed) if it is not one. */
int sim_app_parse_long(const char *name, const char *v, long lo, long hi, long *out);
/* Parses --session's value into o; -1 (printed) if it is not a number. */
int sim_app_parse_session(sim_app_options *o, const char *v);

/* Loads the scene and its images, creates the snapshot folder. 0 or 2 (printed). */
int sim_app_load(sim_app *a);
/* Starts the physics and the renderer. 0 or 1 (printed). */
int sim_app_create(sim_app *a);
/* Picks the session, names the channels and subscribes the commands on lcm. */
void sim_app_attach(sim_app *a, lcm_t *lcm);
/* Publishes the current step: fresh renders it (and writes its snapshot),
 * otherwise the same messages go out again. 0 or -1 (printed). */
int sim_app_publish(sim_app *a, bool fresh);
/* Lockstep: applies the current step's command, or a babble movement when
 * there is none and babble is not NULL, then simulates the step and moves
 * to the next. */
void sim_app_step(sim_app *a, idra_rng *babble);
/* Prints the summary (steps, commands, realtime delays) to stderr. */
void sim_app_summary(const sim_app *a, double rate);
/* Frees what the app owns (not the LCM handle). */
void sim_app_free(sim_app *a);

#endif

/* The agent idra-core runs, built from a bound configuration (config.h):
 * a thin adapter that maps the parsed configuration (cfg_*) onto the
 * core's idra_agent_desc (idra/agent.h: filters -> phylogenetic -> network
 * of Intentional Modules -> Motor System) and drives idra_agent_step.
 *
 * What the adapter adds to the agent:
 *   - the experiment-1 training rule: while the network trains, the gaze
 *     looks at uniformly random points of its box (ICA samples from all
 *     over the board, DESIGN §6) instead of following the walk;
 *   - the random-movement baseline (engine_set_random): the Motor System is
 *     kept in RANDOM (a new random movement every step, no table learning);
 *   - an agent whose net is trained but that has no dynamic behavior has
 *     nothing to train in TRAIN_MOTOR: the engine reports it as RUN.
 *
 * Saved state (engine_save / engine_load): the agent's blob as
 * idra_agent_save writes it (idra/persist.h: header with format version,
 * scalar kind and CRC-32; an origin chunk with the configuration hash and
 * the tag "idra-core"; the agent's chunks), nothing around it. Loading reads
 * header and origin first (idra_persist_peek) and refuses a file that is not
 * a blob, is corrupt or truncated, has another format version, comes from
 * the other scalar build or another configuration, or one the agent refuses
 * (IDRA_ECORRUPT / IDRA_EMISMATCH), with the reason. */
#ifndef IDRA_CORE_ENGINE_H
#define IDRA_CORE_ENGINE_H

#include <stddef.h>
#include <stdint.h>

#include "config.h"
#include "idra/agent.h"
#include "idra/rng.h"

/* The daemon's one mode enum: what --mode asks for (AUTO, RANDOM too) and
 * where the agent is (engine_mode_get: TRAIN_NET, TRAIN_MOTOR, RUN). */
typedef enum engine_mode {
  ENGINE_AUTO = 0,        /* train what is missing, then run */
  ENGINE_TRAIN_NET = 1,
  ENGINE_TRAIN_MOTOR = 2,
  ENGINE_RUN = 3,
  ENGINE_RANDOM = 4,      /* the random-movement baseline */
} engine_mode;
extern const key_name engine_mode_names[]; /* --mode's names */

/* Memory of one configuration. */
typedef struct engine_sizes {
  size_t filters;   /* filter tables and outputs (included in agent) */
  size_t net_run;   /* network, run storage */
  size_t net_train; /* network, training storage (samples) */
  size_t agent;     /* the whole agent, training storage */
  size_t workspace; /* training scratch (ICA, motor batch k-means) */
  size_t total;     /* what engine_init allocates */
} engine_sizes;

/* What one step asks the robot to do. */
typedef struct engine_output {
  int has_gaze;                     /* a joint command for the gaze behavior */
  int gaze_behavior;                /* its net behavior index */
  double yaw, pitch;                /* targets, rad */
  int n_motor;                      /* dynamic behaviors' commands this step */
  int motor_behavior[IDRA_MOTOR_MAX_BEHAVIORS];                 /* net behavior index of each */
  const idra_motor_command *motor[IDRA_MOTOR_MAX_BEHAVIORS];   /* owned by the agent, valid until the next step */
  int train_status;                 /* an agent training error after this step's commands (0 = none) */
} engine_output;

typedef struct engine {
  const cfg_all *cfg;
  uint8_t *buf;          /* the arenas' memory (malloc'ed once) */
  size_t buf_size;
  idra_arena arena, ws;
  int filter_of_kind[IDRA_FILTER_KIND_COUNT]; /* robot filter index per kind the agent computes, -1 */
  idra_net_module_desc mdesc[IDRA_NET_MAX_MODULES];
  idra_agent_desc desc;
  idra_agent ag;
  int n_dynamic;                             /* dynamic behaviors */
  int net_behavior[IDRA_MOTOR_MAX_BEHAVIORS]; /* net behavior index of each motor behavior */
  int random_baseline;                       /* 1: movements stay random (engine_set_random) */
  idra_rng train_rng[IDRA_MOTOR_MAX_BEHAVIORS]; /* each gaze behavior's uniform gazes while the net trains */
  idra_motor_output out;                     /* the last step's commands */
  /* the step between engine_sense and engine_act */
  idra_s q[IDRA_JOINTS_MAX];                 /* its joint angles */
  idra_agent_input in;                       /* its inputs (the frame is the caller's until engine_act) */
  idra_gaze walks[IDRA_MOTOR_MAX_BEHAVIORS]; /* the gaze walks before it (kept while the net trains) */
  int train_net;                             /* it began in TRAIN_NET */
  uint64_t steps_before;                     /* agent steps before it */
} engine;

/* The agent description cfg builds (md receives the modules d->net points
 * to; of_kind the robot filter serving each filter kind, -1; net_behavior
 * the net behavior of each motor behavior): what engine_init passes to
 * idra_agent_init. 0, or -1 with a reason. */
int engine_desc_build(const cfg_all *cfg, idra_net_module_desc *md, idra_agent_desc *d, int of_kind[IDRA_FILTER_KIND_COUNT],
                      int net_behavior[IDRA_MOTOR_MAX_BEHAVIORS], int *n_dynamic, char *why, size_t why_size);

/* Sizes for cfg (0 on success, -1 with a reason). */
int engine_sizes_get(const cfg_all *cfg, engine_sizes *sz, char *why, size_t why_size);

/* Builds the agent (training storage, so that any missing training can
 * run). Returns 0, or -1 with a reason. */
int engine_init(engine *e, const cfg_all *cfg, char *why, size_t why_size);
void engine_free(engine *e);

/* Where the agent is (see the file comment for a net with no dynamic behavior). */
engine_mode engine_mode_get(const engine *e);

/* Random-movement baseline: the Motor System performs random movements and
 * learns nothing (the network still runs). Needs a trained net; 0 or -1. */
int engine_set_random(engine *e, char *why, size_t why_size);

/* One step on a camera frame (may be NULL if the robot has no camera) and
 * the joint angles of the joint_state sensor (indexed like its joints;
 * NULL if none). The agent trains what became due after the step.
 * Returns 0, or -1 with a reason. */
int engine_step(engine *e, const idra_image *img, const double *joints, engine_output *out, char *why,
                size_t why_size);

/* The same step in stages, for a node of a placed net (engine_place):
 * engine_sense (the filters and, if placed here, the phylogenetic signal of
 * this node's part), then in evaluation order engine_step_module for each
 * local module, idra_agent_link_set for each remote one (after
 * idra_agent_view_set for each view another node sends), then engine_act
 * (the behaviors placed here, training). engine_step is exactly these with
 * every part local. Each returns 0, or -1 with a reason. */
int engine_sense(engine *e, const idra_image *img, const double *joints, char *why, size_t why_size);
int engine_step_module(engine *e, uint32_t module, char *why, size_t why_size);
int engine_act(engine *e, engine_output *out, char *why, size_t why_size);

/* Makes the engine run only node `node`'s part of the placement (cfg's
 * net.placement). 0, or -1 with a reason. */
int engine_place(engine *e, int node, char *why, size_t why_size);

/* Node `node`'s part as the library takes it: its modules, phylogenetic
 * module and behaviors, and with [net] view_node the camera views it
 * receives (filters_in) or, on the view node, sends (filters_out). */
idra_agent_placement engine_placement(const engine *e, int node);

/* 1 when every module of the net is trained (as the agent knew it when it
 * last stepped: a node learns its remote modules' phases from their links). */
int engine_net_trained(const engine *e);

/* Training progress in [0, 1] within the current training mode (1 in RUN). */
double engine_progress(const engine *e);

/* Agent steps since the state began (saved). */
uint64_t engine_steps(const engine *e);

/* Serialises the learned state into a malloc'ed buffer (0, or -1 on failure). */
int engine_save(const engine *e, void **data, size_t *size);

/* Loads a saved state. Returns 0, or -1 with the reason (corrupt,
 * other configuration, other scalar build, refused by the agent). */
int engine_load(engine *e, const void *data, size_t size, char *why, size_t why_size);

#endif

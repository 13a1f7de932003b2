/* The agent idra-core runs, built from a bound configuration (config.h):
 * filters -> phylogenetic -> network of Intentional Modules (idra/net.h)
 * -> behaviors -> commands, in one arena sized up front.
 *
 * This is idra-core's own thin adapter over the core modules while the
 * Motor System's agent (idra/agent.h, branch motor) is being written: it
 * covers the filters, the phylogenetic module, the network and the gaze
 * behavior of experiment 1. Dynamic (motor) behaviors bind and are
 * described by --check, but engine_init refuses them until idra/agent.h is
 * merged.
 *
 * Saved state (engine_save / engine_load): magic "IDRACORE", format version,
 * scalar kind, configuration hash, sizes, then per module the ICA model, the
 * clusters (counts and sums) and the Hebbian weights, the gaze walk, and a
 * CRC-32 over everything. Loading validates all of it and refuses a file
 * from another configuration or scalar build with the reason. */
#ifndef IDRA_CORE_ENGINE_H
#define IDRA_CORE_ENGINE_H

#include <stddef.h>
#include <stdint.h>

#include "config.h"
#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/net.h"
#include "idra/phylogenetic.h"

typedef enum engine_mode { ENGINE_TRAIN_NET = 1, ENGINE_TRAIN_MOTOR = 2, ENGINE_RUN = 3 } engine_mode;

/* Memory of one configuration. */
typedef struct engine_sizes {
  size_t filters;   /* filter tables and outputs */
  size_t net_run;   /* network, run storage */
  size_t net_train; /* network, training storage (samples) */
  size_t workspace; /* ICA training scratch */
  size_t total;     /* what engine_init allocates for the mode (training storage + workspace when training) */
} engine_sizes;

/* What one step asks the robot to do. */
typedef struct engine_output {
  int has_gaze;          /* a joint command for the gaze behavior */
  double yaw, pitch;     /* targets, rad */
  int trained_now;       /* 1 when this step finished the network's training */
} engine_output;

typedef struct engine {
  const cfg_all *cfg;
  engine_mode mode;
  uint8_t *buf;          /* the arena's memory (malloc'ed once) */
  size_t buf_size;
  idra_arena arena, ws;
  int filter_of_kind[IDRA_FILTER_KIND_COUNT]; /* robot filter index per kind the agent computes, -1 */
  idra_logpolar lp;      /* shared geometry of gray/saturation */
  idra_lpspectrum sp;
  idra_jointvec jv;
  idra_s *out[IDRA_FILTER_KIND_COUNT];
  size_t out_len[IDRA_FILTER_KIND_COUNT];
  idra_phylogenetic phylo;
  idra_net_module_desc mdesc[IDRA_NET_MAX_MODULES];
  idra_net_desc ndesc;
  idra_net net;
  int gaze_behavior;     /* net behavior index of the gaze, -1 */
  int gaze_signal;       /* module whose relevant signal drives it */
  idra_gaze gaze;
  idra_rng train_rng;    /* uniform gazes while training */
  uint64_t steps;        /* agent steps since the state began (saved) */
  idra_s last_phylo;
} engine;

/* Sizes for cfg (0 on success, -1 with a reason). */
int engine_sizes_get(const cfg_all *cfg, engine_sizes *sz, char *why, size_t why_size);

/* Builds the agent for mode. Returns 0, or -1 with a reason. */
int engine_init(engine *e, const cfg_all *cfg, engine_mode mode, char *why, size_t why_size);
void engine_free(engine *e);

/* One step on a camera frame (may be NULL if the robot has no camera) and
 * the joint angles of the joint_state sensor (indexed like its joints;
 * NULL if none). Returns 0, or -1 with a reason. */
int engine_step(engine *e, const idra_image *img, const double *joints, engine_output *out, char *why,
                size_t why_size);

/* Trains the ready modules (the expensive part); 0 or -1 with a reason. */
int engine_train(engine *e, uint32_t *trained, char *why, size_t why_size);

/* 1 when every module of the net is trained. */
int engine_net_trained(const engine *e);

/* Training progress in [0, 1] over all modules' samples. */
double engine_progress(const engine *e);

/* Serialises the learned state into a malloc'ed buffer. */
int engine_save(const engine *e, void **data, size_t *size);

/* Loads a saved state. Returns 0, or -1 with the reason (corrupt,
 * other configuration, other scalar build). */
int engine_load(engine *e, const void *data, size_t size, char *why, size_t why_size);

#endif

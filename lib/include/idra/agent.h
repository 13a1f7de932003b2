/* The agent (thesis Appendix A.1 loop(), DESIGN.md §2): one call per sensor
 * step runs
 *     filters -> phylogenetic module -> network of IMs -> motor system
 * and returns the actuator commands.
 *
 * The agent is built from a plain C description (idra_agent_desc): which
 * filters to compute and their geometry, the instincts, the network
 * description (idra/net.h), the motor system (idra/motor.h: behaviors with
 * their actuators and joint limits), and the Hebbian source for every
 * module. A daemon fills it from INI files; firmware can write it as a
 * static table. Names are resolved by the host; the step touches no string.
 *
 * Modes (Appendix A.1, DESIGN.md §2), advanced by the agent itself:
 *   TRAIN_NET    the network trains layer by layer (idra/net.h: each module
 *                collects train_samples inputs once its sources are trained;
 *                idra_agent_step trains every READY module right after the
 *                step that filled it, in the training workspace); the motor
 *                system performs random movements (A.3 "Training mode,
 *                generating random weights"). When every module is trained:
 *   TRAIN_MOTOR  the trained network runs; every dynamic behavior collects
 *                its state vectors (thesis 2,000) while moving randomly;
 *                then batch k-means builds the motor clusters, and:
 *   RUN          everything learns online as in chapter 3.
 * A net with no untrained module (e.g. loaded) starts in TRAIN_MOTOR; an
 * agent whose motor clusters exist too is in RUN. idra_agent_progress tells
 * a host where training is, for a progress bar.
 *
 * State sources of the dynamic behaviors (idra_motor_behavior_params
 * .state_source): IA = the network output (idra_net_output), MODULE = the
 * category vector of module state_module, JOINTS = the joint_vector filter's
 * values of the behavior's actuators (actuators[] index the joint vector).
 * Rewards: the network's relevant signal or the phylogenetic signal.
 *
 * Hebbian source (§3.1.3 "h could be the relevant signal itself"): the
 * agent sets idra_im_params.hebbian of every module from desc.hebbian
 * (presets: idra_motor_preset.hebbian), overriding the net description.
 *
 * Memory: the agent's storage comes from one arena (idra_agent_bytes); the
 * training scratch (ICA, motor batch k-means) from a second, workspace arena
 * (idra_agent_workspace_bytes) that the caller may free once the agent is in
 * RUN. In RUN storage (IDRA_IM_STORAGE_RUN) the net holds no sample storage:
 * that is the size of an agent loaded from saved state.
 *
 * Part of an agent (distribution, DESIGN.md §8): idra_agent_place makes the
 * agent run only the modules, the phylogenetic module and the behaviors
 * placed on its node. A node's step is then
 *     idra_agent_sense      the filters its part reads, the phylogenetic
 *                           signal if placed here
 *     idra_agent_view_set   the views another node computed for it (a camera
 *                           on one node, the modules reading it on others)
 *     idra_agent_phylogenetic_set   (not placed here: its node's value)
 *     idra_agent_link_set / idra_agent_step_module   in evaluation order,
 *                           remote modules' outputs in before their readers
 *     idra_agent_act        the behaviors placed here, then the training due
 * and idra_agent_step is that sequence with everything placed here: a
 * single process and a set of nodes compute the same bits. Behaviors may
 * run on different nodes: each dynamic behavior draws from its own
 * generator (idra/motor.h). */
#ifndef IDRA_AGENT_H
#define IDRA_AGENT_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/filters.h"
#include "idra/motor.h"
#include "idra/net.h"
#include "idra/persist.h"
#include "idra/phylogenetic.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Where the agent is (see the file comment). */
typedef enum idra_agent_mode {
  IDRA_AGENT_TRAIN_NET = 0,
  IDRA_AGENT_TRAIN_MOTOR = 1,
  IDRA_AGENT_RUN = 2,
} idra_agent_mode;

/* Everything an agent is built from (a plain struct; nothing referenced
 * after init except what idra_net_desc says). */
typedef struct idra_agent_desc {
  uint32_t filters;                     /* bit k set: compute filter kind k each step (CARTESIAN_RGB is never computed) */
  idra_logpolar_params logpolar;        /* geometry of LOGPOLAR_GRAY / LOGPOLAR_SATURATION (one map for both) */
  idra_lpspectrum_params spectrum;      /* LOGPOLAR_SPECTRUM */
  uint32_t n_joints;                    /* JOINT_VECTOR: joints the sensor step delivers, 1..IDRA_JOINTS_MAX */
  idra_s joint_lo[IDRA_JOINTS_MAX];     /* their limits, rad (joint_vector scales by them) */
  idra_s joint_hi[IDRA_JOINTS_MAX];
  idra_phylogenetic_params phylogenetic; /* the instincts */
  idra_net_desc net;                    /* the network; modules[] is copied at init */
  idra_signal_source hebbian;           /* Hebbian signal of every module */
  idra_motor_params motor;              /* behaviors, primitives, motor training */
} idra_agent_desc;

/* One sensor step. */
typedef struct idra_agent_input {
  const idra_image *image; /* camera frame (needed when a camera filter is on), not owned */
  const idra_s *joints;    /* n_joints joint angles, rad (needed when JOINT_VECTOR is on) */
} idra_agent_input;

/* Where training is, for a progress bar. */
typedef struct idra_agent_progress {
  idra_agent_mode mode;
  uint32_t module;        /* TRAIN_NET: the module collecting or training (IDRA_NET_NONE otherwise) */
  uint32_t collected;     /* TRAIN_NET: its samples; TRAIN_MOTOR: state vectors collected */
  uint32_t required;      /* the number needed */
  uint32_t modules_trained, n_modules;
  uint32_t ica_iterations; /* FastICA iterations of the last module trained */
  int last_train_status;  /* status of the last training call (IDRA_ENOCONV is usable) */
} idra_agent_progress;

/* The stages of one idra_agent_step, in order (for a profiler). */
typedef enum idra_agent_stage {
  IDRA_AGENT_STAGE_FILTERS = 0,
  IDRA_AGENT_STAGE_PHYLOGENETIC = 1,
  IDRA_AGENT_STAGE_NET = 2,
  IDRA_AGENT_STAGE_MOTOR = 3, /* the motor step and any training that became due */
  IDRA_AGENT_STAGE_COUNT = 4,
} idra_agent_stage;

/* Called by idra_agent_step as each stage ends (a board reads its cycle
 * counter there: the stages cost what they cost with or without it). */
typedef void (*idra_agent_probe)(void *ctx, idra_agent_stage done);

/* An agent. Caller-owned; storage in the arenas given to init. */
typedef struct idra_agent {
  idra_agent_mode mode;
  uint32_t filters;
  idra_logpolar logpolar;
  idra_lpspectrum spectrum;
  idra_jointvec joints;
  idra_phylogenetic phylogenetic;
  idra_net_module_desc modules[IDRA_NET_MAX_MODULES]; /* the description's modules, Hebbian source applied */
  idra_net net;
  idra_motor motor;
  idra_arena *workspace;                 /* training scratch (not owned; may be NULL in RUN) */
  idra_s *gray, *sat, *spec, *jvec;      /* this step's filter outputs (arena) */
  idra_s *state[IDRA_MOTOR_MAX_BEHAVIORS]; /* JOINTS state vectors (arena), else NULL */
  idra_filter_view views[IDRA_FILTER_KIND_COUNT]; /* this step's filter views */
  idra_s phylo;                          /* this step's phylogenetic signal */
  idra_s relevant;                       /* this step's network relevant signal */
  uint32_t ica_iterations;
  int last_train_status;
  uint64_t steps;
  idra_agent_probe probe;                /* NULL (init's default), or set by the caller after init */
  void *probe_ctx;                       /* the probe's first argument */
  uint32_t sense_filters;                /* filter kinds idra_agent_sense computes (init: filters) */
  uint8_t phylogenetic_here;             /* 1: idra_agent_sense computes the phylogenetic signal (init: 1) */
  uint32_t filters_in;                   /* filter kinds another node computes (idra_agent_view_set; init: 0) */
} idra_agent;

/* What of an agent runs on one node (idra_agent_place). */
typedef struct idra_agent_placement {
  uint32_t modules;     /* bit i: net module i steps here */
  uint8_t phylogenetic; /* 1: the phylogenetic signal is computed here */
  uint32_t behaviors;   /* bit b: motor behavior b runs here (each draws from its own generator) */
  uint32_t filters_in;  /* bit k: filter kind k's view comes from another node (idra_agent_view_set), not
                           the sensors; not the phylogenetic module's (it runs in idra_agent_sense) */
  uint32_t filters_out; /* bit k: filter kind k is computed here for other nodes too */
} idra_agent_placement;

/* Arena bytes idra_agent_init takes for desc with the given net storage
 * (TRAINING for an agent that trains, RUN for one loaded from saved state,
 * IN_PLACE for one whose ICA rows stay in the blob it loads: idra/im.h). */
int idra_agent_bytes(const idra_agent_desc *desc, idra_im_storage storage, size_t *bytes) IDRA_MUST_CHECK;

/* Workspace bytes the training needs (the largest of the net's ICA scratch
 * and the motor batch k-means). */
int idra_agent_workspace_bytes(const idra_agent_desc *desc, size_t *bytes) IDRA_MUST_CHECK;

/* Checks desc and builds the agent in arena (err, may be NULL, says where a
 * bad net description is wrong); workspace is kept for training (NULL: the
 * agent cannot train, IDRA_ESTATE when it would need to). Mode TRAIN_NET.
 * IDRA_EINVAL for a bad description, IDRA_ENOMEM for a short arena (arena
 * left as it was); on failure *ag is zeroed. */
int idra_agent_init(idra_agent *ag, const idra_agent_desc *desc, idra_im_storage storage, idra_arena *arena,
                    idra_arena *workspace, idra_net_error *err) IDRA_MUST_CHECK;

/* One loop() iteration: filters, phylogenetic, net, motor; then any
 * training that became due. *out receives every behavior's command
 * (pointers owned by the agent, valid until the next step). IDRA_EINVAL for
 * a missing input, filters' and net's errors as they return them,
 * IDRA_ESTATE when training is due but there is no workspace. A training
 * error (e.g. IDRA_ERANGE: a module's samples have no variance) is returned
 * after *out holds this step's commands; the module stays READY and the
 * next step tries again. */
int idra_agent_step(idra_agent *ag, const idra_agent_input *in, idra_motor_output *out) IDRA_MUST_CHECK;

/* Training progress. */
void idra_agent_progress_get(const idra_agent *ag, idra_agent_progress *p);

/* Saved state (idra/persist.h): the caller's origin (IDRA_PERSIST_ORIGIN:
 * configuration hash, tag, library version), chunk IDRA_PERSIST_AGENT (mode, steps,
 * signals, training status), the network's chunks (idra_net_save) and chunk
 * IDRA_PERSIST_MOTOR (idra_motor_save's bytes: clusters, tables, movements,
 * generator, gaze walk, collected vectors). The net's collected samples are
 * saved too, so a save during TRAIN_NET resumes where it stopped. Not saved:
 * the last step's filter outputs. */
#define IDRA_PERSIST_AGENT IDRA_PERSIST_FOURCC('A', 'G', 'T', '1')
#define IDRA_PERSIST_MOTOR IDRA_PERSIST_FOURCC('M', 'O', 'T', '1')

/* Bytes of the whole blob idra_agent_save writes now. */
size_t idra_agent_save_bytes(const idra_agent *ag);

/* Writes the whole agent state as one blob into buf[0..cap), with the
 * caller's origin (required; idra_persist_peek reads it back); *len (may be
 * NULL) receives its length. IDRA_ENOMEM if short. */
int idra_agent_save(const idra_agent *ag, const idra_persist_origin *origin, void *buf, size_t cap, size_t *len)
    IDRA_MUST_CHECK;

/* How far an agent has learned, to order two saved states: the mode
 * (train-net < train-motor < run), then the modules trained, then the steps
 * learned. A caller keeps the more trained of two states of one agent. */
typedef struct idra_agent_rank {
  uint32_t mode;            /* idra_agent_mode */
  uint32_t modules_trained; /* modules whose ICA and categories exist */
  uint64_t steps;           /* agent steps learned */
} idra_agent_rank;

void idra_agent_rank_get(const idra_agent *ag, idra_agent_rank *r);

/* The rank of a saved agent blob, read without loading it: IDRA_OK, or
 * IDRA_ECORRUPT for a blob that idra_agent_load would refuse outright
 * (header, CRC, missing or malformed chunks). */
int idra_agent_blob_rank(const void *buf, size_t len, idra_agent_rank *r) IDRA_MUST_CHECK;

/* < 0, 0 or > 0 as a is less, as much or more trained than b. */
int idra_agent_rank_cmp(const idra_agent_rank *a, const idra_agent_rank *b);

/* Loads a blob into an agent built from the same description (either
 * storage), all or nothing: IDRA_ECORRUPT / IDRA_EMISMATCH leave the agent
 * exactly as it was. It does not judge the origin: a caller that cares
 * (another configuration's state) checks it with idra_persist_peek first. */
int idra_agent_load(idra_agent *ag, const void *buf, size_t len) IDRA_MUST_CHECK;

/* Makes the agent run only what p places here (see the file comment); the
 * filters it computes become those its part reads. Call it after init (or
 * load). IDRA_EINVAL for a module bit past the net's modules. */
int idra_agent_place(idra_agent *ag, const idra_agent_placement *p) IDRA_MUST_CHECK;

/* The filter kinds (bits) the part p reads: its modules' inputs, its
 * phylogenetic module's instincts, the joint vector where behaviors run. */
uint32_t idra_agent_filters_read(const idra_agent *ag, const idra_agent_placement *p);

/* The step's first stage: the filters of this node's part on in (those it
 * computes: not its filters_in, and its filters_out), and the phylogenetic
 * signal if it is placed here. Errors as idra_agent_step's. */
int idra_agent_sense(idra_agent *ag, const idra_agent_input *in) IDRA_MUST_CHECK;

/* This step's view of filter kind `kind`, computed on another node (a kind
 * of the placement's filters_in), after idra_agent_sense: the values are
 * copied. IDRA_EINVAL for another kind or a length other than
 * idra_agent_view_len's. */
int idra_agent_view_set(idra_agent *ag, uint32_t kind, const idra_s *values, uint32_t len) IDRA_MUST_CHECK;

/* The length of filter kind `kind`'s view (0: not a vector filter of this agent). */
uint32_t idra_agent_view_len(const idra_agent *ag, uint32_t kind);

/* This step's phylogenetic signal, computed on another node. */
void idra_agent_phylogenetic_set(idra_agent *ag, idra_s phylogenetic);

/* A remote module's outputs of this step (idra_net_link_set). */
int idra_agent_link_set(idra_agent *ag, uint32_t module, const idra_s *values, uint32_t len, idra_s relevant,
                        idra_s ontogenetic, idra_im_phase phase) IDRA_MUST_CHECK;

/* Steps local module `module` on this step's views (idra_net_step_module). */
int idra_agent_step_module(idra_agent *ag, uint32_t module) IDRA_MUST_CHECK;

/* The step's last stage: ends the net's step, runs the behaviors if they
 * are placed here (out->n_behaviors 0 otherwise; in->joints as
 * idra_agent_step reads them), then the training that became due. Errors
 * as idra_agent_step's. */
int idra_agent_act(idra_agent *ag, const idra_agent_input *in, idra_motor_output *out) IDRA_MUST_CHECK;

/* This step's phylogenetic and network relevant signals (either may be NULL). */
void idra_agent_signals(const idra_agent *ag, idra_s *phylogenetic, idra_s *relevant);

#ifdef __cplusplus
}
#endif
#endif

/* The Motor System (thesis §3.2, §4.2 OutputSynthesis, Appendix A.3
 * getMovement): turns each step's state and signals into one command per
 * behavior.
 *
 * A motor system holds up to IDRA_MOTOR_MAX_BEHAVIORS behaviors of two kinds:
 *   - DYNAMIC (§3.2.2, idra/behavior.h): a motor k-means maps the behavior's
 *     state vector to a motor state (the nearest motor cluster), a
 *     State-Action table chooses a movement, and the output is, per
 *     actuator, the activation profile a(t_k) = sum_i w_i p_i(t_k) over the
 *     bank's S samples (eq. 3.6), with the movement's duration T and stroke
 *     v_max * T (idra/profile.h says how it is executed). That is what a
 *     motor_command_t message carries.
 *   - GAZE (§5.1.3, idra/gaze.h): the experiment-1 random head walk;
 *     output: absolute HeadYaw / HeadPitch targets (a joint_command_t).
 *
 * Modes (Appendix A.1, DESIGN.md §2):
 *   RANDOM   while the network trains ("Training mode, generating random
 *            weights", A.3): every dynamic behavior performs a new random
 *            movement each step; nothing is learned.
 *   COLLECT  train-motor: the trained network runs, each dynamic behavior
 *            stores its state vectors (train_samples of them, thesis 2,000)
 *            and keeps moving randomly (there are no motor states yet);
 *            idra_motor_fit() then builds the motor clusters by batch
 *            k-means (idra/kmeans.h, k-means++ from the behavior's generator,
 *            thesis 100 clusters) and switches to RUN.
 *   RUN      chapter 3: motor state -> State-Action table -> movement.
 * The gaze walk runs the same in every mode (it learns nothing).
 *
 * Choices the thesis leaves open, decided here:
 *   - the thesis has one motor k-means for the whole OutputSynthesis (every
 *     behavior reads the IA state). Since the state source is a per-behavior
 *     option here (IA state, another module's output, the behavior's joint
 *     vector), each dynamic behavior owns its clusters; with one behavior,
 *     or several reading the IA state, that is the thesis's arrangement;
 *   - every dynamic behavior draws from a generator of its own (its
 *     random movements, table choices and k-means++ seeds): the thesis's
 *     one generator would tie behaviors that run on different nodes of a
 *     placed net (idra_motor_set_local) to each other's draws. The first
 *     dynamic behavior's stream is the one the motor had when it had one;
 *   - motor clusters are fixed after the batch run (the thesis computes them
 *     once too); the nearest cluster is the exact nearest centroid;
 *   - the reward of a behavior is the network's relevant signal (thesis) or
 *     the phylogenetic signal, chosen per behavior;
 *   - the caller resolves the state source: the motor system reads whatever
 *     state_dim-element vector the caller passes for each behavior (the
 *     agent, idra/agent.h, wires the options to the network's outputs);
 *   - a movement that did not move the arm is a failed movement: when the
 *     caller passes the joint readings, and none of the behavior's
 *     actuators moved by more than still_tolerance between the command and
 *     the next step, the table is credited with reward 0 for it instead of
 *     the signal of the unchanged view. The thesis (§3.2.2) assumes every
 *     chosen movement is performed; with the experiment-2 clearance rule
 *     (DESIGN.md §6: a movement stops at contact) a movement can be refused
 *     at its first sub-step. Crediting the unchanged view's signal then
 *     scores "stay where the reward already is" as the movement's outcome:
 *     the state recurs, the movement is chosen again and the arm freezes
 *     wherever that signal clears the exploit threshold (measured: `best`
 *     froze at phylogenetic 0.5 in 4 of 5 seeds). Without joint readings
 *     every movement is credited with its signal, as the thesis says.
 *
 * Memory: everything comes from the arena given to init and is sized by
 * idra_motor_bytes(); the collected samples (train_samples x state_dim per
 * dynamic behavior) stay allocated after training so that a reset to
 * COLLECT needs no new storage. idra_motor_fit() takes its batch scratch from
 * a separate workspace arena (idra_motor_fit_bytes()) and gives it back.
 * Bounded: at most IDRA_MOTOR_MAX_BEHAVIORS behaviors, IDRA_MOTOR_MAX_STATE_DIM
 * state elements, IDRA_MOTOR_MAX_TRAIN_SAMPLES collected vectors; a table's
 * bounds are idra/behavior.h's (a full movement list replaces its least
 * visited movement).
 *
 * Saving: idra_motor_save() writes the whole learned state (mode, generator,
 * clusters, tables, movements, gaze walk, collected samples) as a
 * little-endian byte string, identical on every platform in the fixed
 * build; idra_motor_load() checks every field against the motor's params
 * and fails with IDRA_ECORRUPT or IDRA_EMISMATCH without changing the motor. */
#ifndef IDRA_MOTOR_H
#define IDRA_MOTOR_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/behavior.h"
#include "idra/gaze.h"
#include "idra/kmeans.h"
#include "idra/primitives.h"
#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_MOTOR_MAX_BEHAVIORS
#define IDRA_MOTOR_MAX_BEHAVIORS 4
#endif
#ifndef IDRA_MOTOR_MAX_STATE_DIM
#define IDRA_MOTOR_MAX_STATE_DIM 1024 /* elements of a behavior's state vector */
#endif
#ifndef IDRA_MOTOR_MAX_TRAIN_SAMPLES
#define IDRA_MOTOR_MAX_TRAIN_SAMPLES 65536 /* state vectors collected per behavior */
#endif

/* What a behavior produces. */
typedef enum idra_motor_behavior_kind {
  IDRA_MOTOR_DYNAMIC = 0, /* §3.2.2: movements from primitives, learned */
  IDRA_MOTOR_GAZE = 1,    /* §5.1.3: random head walk, absolute targets */
} idra_motor_behavior_kind;

/* The Motor System's mode (see the file comment). */
typedef enum idra_motor_mode {
  IDRA_MOTOR_RANDOM = 0,  /* network training: random movements */
  IDRA_MOTOR_COLLECT = 1, /* motor training: collect state vectors, random movements */
  IDRA_MOTOR_RUN = 2,     /* motor state -> table -> movement */
} idra_motor_mode;

/* One behavior. */
typedef struct idra_motor_behavior_params {
  idra_motor_behavior_kind kind;
  uint32_t n_actuators;                          /* DYNAMIC: 1..IDRA_BEHAVIOR_MAX_ACTUATORS; GAZE: 2 (yaw, pitch) */
  uint32_t actuators[IDRA_BEHAVIOR_MAX_ACTUATORS]; /* the robot's actuator indices, in command order */
  idra_s lo[IDRA_BEHAVIOR_MAX_ACTUATORS];        /* joint limits, rad, lo < hi (the executor clamps to them) */
  idra_s hi[IDRA_BEHAVIOR_MAX_ACTUATORS];
  idra_state_source state_source;                /* DYNAMIC: what the caller feeds as state (informative here) */
  uint32_t state_module;                         /* IDRA_STATE_MODULE: the network module whose output is the state */
  uint32_t state_dim;                            /* DYNAMIC: elements of the state vector, 1..IDRA_MOTOR_MAX_STATE_DIM */
  uint32_t n_clusters;                           /* DYNAMIC: motor clusters = table rows (thesis 100) */
  idra_signal_source reward;                     /* DYNAMIC: relevant (thesis) or phylogenetic */
  idra_behavior_params policy;                   /* DYNAMIC: table policy; n_actuators, n_primitives and
                                                    max_states are set from the fields above at init */
  idra_s duration;                               /* DYNAMIC: movement duration T, s, > 0 */
  idra_s still_tolerance;                        /* DYNAMIC: rad, >= 0; a movement after which no actuator
                                                    moved by more than this is credited reward 0 (needs the
                                                    joint readings; default 0.001 rad) */
  idra_gaze_params gaze;                         /* GAZE: the walk's constants and box */
} idra_motor_behavior_params;

/* The Motor System. */
typedef struct idra_motor_params {
  uint32_t n_behaviors;                                         /* 1..IDRA_MOTOR_MAX_BEHAVIORS */
  idra_motor_behavior_params behaviors[IDRA_MOTOR_MAX_BEHAVIORS];
  idra_primitives_params primitives;                            /* the bank every dynamic behavior uses */
  uint32_t train_samples;                                       /* state vectors collected per behavior, >= 1 (thesis 2,000) */
  uint32_t kmeans_max_iter;                                     /* Lloyd passes of the batch run, >= 1 */
  uint64_t seed;                                                /* the motor's generator (movements, k-means++, gaze) */
} idra_motor_params;

/* A dynamic behavior: arrays point into the arena. */
typedef struct idra_motor_slot {
  idra_kmeans clusters;   /* motor clusters (empty until fitted) */
  idra_behavior table;    /* State-Action table and movements */
  idra_gaze gaze;         /* GAZE behaviors only */
  idra_s *samples;        /* train_samples x state_dim collected state vectors */
  uint32_t collected;     /* vectors in samples */
  idra_s *weights;        /* n_actuators x P weights of the last movement performed */
  idra_s *profiles;       /* n_actuators x S activation profiles of the last command */
  int32_t state;          /* motor state of the last step, -1 = none */
  int32_t movement;       /* table column of the last step, -1 = random movement */
  idra_pick_kind pick;    /* why that column (valid when movement >= 0) */
  idra_s q_command[IDRA_BEHAVIOR_MAX_ACTUATORS]; /* actuator readings when the last RUN movement was chosen, rad */
  uint8_t q_valid;        /* q_command holds the readings of a RUN movement still to be credited */
  uint32_t stills;        /* RUN movements credited 0 because the arm did not move */
  idra_rng rng;           /* DYNAMIC: its movements, choices and k-means++ draws */
} idra_motor_slot;

typedef struct idra_motor {
  idra_motor_params params;  /* as given, with each policy's sizes filled in */
  idra_motor_mode mode;
  uint32_t local;            /* bit i: behavior i steps here (idra_motor_set_local; init: every one) */
  idra_primitives bank;      /* primitive table (arena) */
  idra_motor_slot slots[IDRA_MOTOR_MAX_BEHAVIORS];
  uint64_t steps;            /* idra_motor_step calls since init */
} idra_motor;

/* One step's inputs. */
typedef struct idra_motor_input {
  const idra_s *state[IDRA_MOTOR_MAX_BEHAVIORS]; /* DYNAMIC behavior b: state_dim elements (not owned); GAZE: unused */
  idra_s relevant;                               /* the network's relevant signal, [0, 1] */
  idra_s phylogenetic;                           /* the phylogenetic signal, [0, 1] */
  const idra_s *joints;                          /* joint readings, rad, indexed by actuator index (not owned),
                                                    or NULL: every movement is then credited with its signal */
  uint32_t n_joints;                             /* elements of joints */
  idra_s learned;                                /* the output module's ontogenetic signal, [0, 1] (gaze return) */
} idra_motor_input;

/* One behavior's command (pointers owned by the motor, valid until the next step). */
typedef struct idra_motor_command {
  idra_motor_behavior_kind kind;
  uint32_t n_actuators;
  const uint32_t *actuators;  /* the robot's actuator indices */
  const idra_s *lo, *hi;      /* their joint limits, rad */
  uint32_t samples;           /* DYNAMIC: S */
  const idra_s *profiles;     /* DYNAMIC: profiles[a * S + k] = a(t_k) of actuator a, fraction of v_max */
  idra_s duration;            /* DYNAMIC: T, s */
  idra_s stroke;              /* DYNAMIC: v_max * T, rad */
  idra_s targets[2];          /* GAZE: absolute HeadYaw, HeadPitch targets, rad */
  int32_t motor_state;        /* DYNAMIC in RUN: the motor state, else -1 */
  int32_t movement;           /* DYNAMIC in RUN: table column, else -1 (random movement) */
  idra_pick_kind pick;        /* DYNAMIC in RUN: why the column was chosen */
  uint8_t here;               /* 1: stepped; 0: the behavior runs elsewhere (idra_motor_set_local), no command */
} idra_motor_command;

typedef struct idra_motor_output {
  uint32_t n_behaviors;
  idra_motor_command commands[IDRA_MOTOR_MAX_BEHAVIORS];
} idra_motor_output;

/* A dynamic behavior of n_actuators joints with the thesis's table policy
 * (idra_behavior_default_params, max_movements movements), duration 1 s,
 * state_dim-element IA state, n_clusters motor clusters, reward relevant. */
idra_motor_behavior_params idra_motor_dynamic_params(uint32_t n_actuators, const idra_s *lo, const idra_s *hi,
                                                     uint32_t state_dim, uint32_t n_clusters,
                                                     uint32_t max_movements);

/* Sets a dynamic behavior's state source, cluster count, reward and table
 * policy from a preset (idra_motor_preset_get); state_dim is the caller's. */
void idra_motor_apply_preset(idra_motor_behavior_params *b, const idra_motor_preset *preset);

/* One behavior, the thesis bank (5 Gaussians, sigma 6.7) over `samples`
 * samples, 2,000 training vectors, 100 Lloyd passes. */
idra_motor_params idra_motor_default_params(const idra_motor_behavior_params *behavior, uint32_t samples,
                                            uint64_t seed);

/* Arena bytes idra_motor_init needs (0 for invalid params). */
size_t idra_motor_bytes(const idra_motor_params *params);

/* Checks params, builds the bank and empty tables; mode RANDOM.
 * IDRA_EINVAL for bad params, IDRA_ENOMEM (arena unchanged) when short. */
int idra_motor_init(idra_motor *m, const idra_motor_params *params, idra_arena *arena) IDRA_MUST_CHECK;

/* Switches mode. RANDOM and COLLECT may be entered any time (COLLECT drops
 * what was collected); RUN needs fitted clusters (IDRA_ESTATE otherwise).
 * Every table forgets its previous choice (no credit across a mode change). */
int idra_motor_set_mode(idra_motor *m, idra_motor_mode mode) IDRA_MUST_CHECK;

/* The behaviors this motor steps (bit i: behavior i), for a node of a
 * placed net that runs some of them: the others are left as they are, and
 * training waits for the dynamic behaviors here only. IDRA_EINVAL for a bit
 * beyond n_behaviors, IDRA_ESTATE for a running motor and a dynamic
 * behavior without clusters (it ran on another node). Set it before
 * idra_motor_load of a part's state: a running part holds clusters only
 * for its own dynamic behaviors. */
int idra_motor_set_local(idra_motor *m, uint32_t behaviors) IDRA_MUST_CHECK;

/* 1 when behavior i steps here. */
int idra_motor_here(const idra_motor *m, uint32_t i);

/* 1 when some behavior steps elsewhere (the motor is a placed net's part). */
int idra_motor_placed(const idra_motor *m);

/* 1 when a dynamic behavior steps here. */
int idra_motor_dynamic_here(const idra_motor *m);

/* One step (Appendix A.3 getMovement): commands for every behavior into
 * *out. IDRA_EINVAL for NULL pointers or a missing state vector of a
 * dynamic behavior (in COLLECT and RUN). */
int idra_motor_step(idra_motor *m, const idra_motor_input *in, idra_motor_output *out) IDRA_MUST_CHECK;

/* Training progress: vectors collected and required, over the dynamic
 * behaviors here (the smallest behavior's count; required = train_samples). */
void idra_motor_progress(const idra_motor *m, uint32_t *collected, uint32_t *required);

/* 1 when every dynamic behavior here has collected train_samples vectors. */
int idra_motor_collect_done(const idra_motor *m);

/* Workspace bytes idra_motor_fit needs. */
size_t idra_motor_fit_bytes(const idra_motor_params *params);

/* Batch k-means of every dynamic behavior's (here) collected vectors into its
 * n_clusters motor clusters (fewer if fewer vectors were collected), then
 * mode RUN. IDRA_ESTATE with nothing collected, IDRA_ENOMEM for a short
 * workspace (motor unchanged). A batch run that stopped at kmeans_max_iter
 * is used as it is (IDRA_OK). */
int idra_motor_fit(idra_motor *m, idra_arena *workspace) IDRA_MUST_CHECK;

/* Bytes idra_motor_save writes for this motor (depends on the state). */
size_t idra_motor_save_bytes(const idra_motor *m);

/* Writes the whole learned state into buf[0..size); *written (may be NULL)
 * receives the length. IDRA_ENOMEM if size is short (nothing promised in buf). */
int idra_motor_save(const idra_motor *m, uint8_t *buf, size_t size, size_t *written) IDRA_MUST_CHECK;

/* Loads what idra_motor_save wrote into a motor initialised with the same
 * params. IDRA_EMISMATCH for a state of other sizes or another scalar
 * build, IDRA_ECORRUPT for a truncated or inconsistent one; the motor is
 * unchanged on error. */
int idra_motor_load(idra_motor *m, const uint8_t *buf, size_t size) IDRA_MUST_CHECK;

/* Checks a saved state as idra_motor_load would, changing nothing. */
int idra_motor_check(const idra_motor *m, const uint8_t *buf, size_t size) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif

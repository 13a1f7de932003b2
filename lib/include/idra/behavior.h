/* Dynamic Behavior (thesis §3.2.2, Fig. 3.8, Appendix A.3
 * getBehaviourMovements): a State-Action table that learns which movement to
 * perform from which motor state.
 *
 * Rows are motor states (the index of the nearest motor cluster, computed by
 * the caller, see idra/motor.h), columns are movements (one list shared by
 * all rows; a movement is P primitive weights per actuator, drawn as
 * idra/profile.h defines), and a cell holds the reward observed after
 * performing that movement from that state, with a visit count; a cell never
 * visited is "untried".
 *
 * One step (idra_behavior_step), as in Appendix A.3:
 *   1. update the PREVIOUS state's cell for the movement performed then with
 *      the CURRENT reward (it is this step's sensing that shows the outcome);
 *   2. choose a movement for the current state by the exploration rule;
 *   3. remember (state, movement) for the next step's update.
 * idra_behavior_forget_previous() drops step 1 once, for a restart of the
 * robot side (no update across a gap).
 *
 * Choices the thesis leaves open, decided here:
 *   - "above the selection threshold" is strict (> threshold).
 *   - Every rule first exploits a cell above select_threshold when the row
 *     has one (the thesis's first rule), except the Appendix D order, which
 *     tries untried movements first.
 *   - capped: a row explores until it has tried K movements (untried ones,
 *     else a new one); then it exploits its best cell if that is >=
 *     capped_threshold, else explores again.
 *   - epsilon: epsilon-greedy over the thesis rule (the "best cell
 *     above the threshold, else / with probability epsilon explore"): a row
 *     with a cell above select_threshold exploits the best such cell with
 *     probability 1 - epsilon and explores with probability epsilon; a row
 *     without one explores. One uniform draw per step with a good cell, none
 *     otherwise. Cells below the threshold are never exploited (§3.2.2).
 *     Synthetic experiment 2, preset faithful, seeds 0-4, >= 2x random in
 *     (fixed/float build): this reading 4/5 and 5/5; never leaving a good cell
 *     and exploiting the best cell below the threshold otherwise 3/5 and 3/5
 *     (a row whose cell stays above 0.8 holds the arm for good); plain
 *     epsilon-greedy (exploit the best tried cell whatever its value) 3/5 and
 *     3/5.
 *   - counted (exploration that fades): a row tries K movements first;
 *     then, while none of its cells is above select_threshold, one more
 *     whenever it has tried fewer than K + growth * sqrt(N), N its visits;
 *     every other pick is the tried cell with the highest value + bonus *
 *     sqrt(ln N / n), n the cell's visits (UCB1; ties drawn uniformly, so a
 *     row of equal cells is walked like a random policy rather than stuck
 *     on one). The untried share of a row falls as growth / (2 sqrt N) and
 *     the bonus as sqrt(ln N / n): the table converges whatever
 *     max_movements is, and a full list is never rewritten (its rows use
 *     what they have). Experiment 2, seeds 0-14: README, issue 14.
 *     With unrewarded = always, a row whose tried cells are all 0 (nothing
 *     learned there: exploiting it is a random walk anyway) tries at every
 *     visit; its first cell above 0 puts it on the schedule.
 *   - discount gamma: a cell's target is (1 - gamma) * reward + gamma * the
 *     best tried cell of the state reached (0: the reward alone). Values stay
 *     in [0, 1] and a movement that leads towards rewarded states is worth
 *     something before the reward itself is reached.
 *   - "explore" takes an untried movement of the row (the first in list order
 *     or a random one, by untried_order) and adds a new random movement only
 *     when the row has tried them all.
 *   - When the movement list is full (every rule but counted), a new
 *     movement replaces the least visited one (fewest visits over all rows;
 *     ties: the oldest), whose cells become untried in every row.
 * Every reward is stored as given; rewards are expected in [0, 1]. */
#ifndef IDRA_BEHAVIOR_H
#define IDRA_BEHAVIOR_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/primitives.h"
#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/signal.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_BEHAVIOR_MAX_ACTUATORS
#define IDRA_BEHAVIOR_MAX_ACTUATORS 16
#endif
#ifndef IDRA_BEHAVIOR_MAX_STATES
#define IDRA_BEHAVIOR_MAX_STATES 1024
#endif
#ifndef IDRA_BEHAVIOR_MAX_MOVEMENTS
#define IDRA_BEHAVIOR_MAX_MOVEMENTS 1024
#endif

/* Columns (movements) a table keeps when a caller has no reason to choose. */
#ifndef IDRA_BEHAVIOR_DEFAULT_MAX_MOVEMENTS
#define IDRA_BEHAVIOR_DEFAULT_MAX_MOVEMENTS 256
#endif

/* What a cell keeps of the rewards observed. */
typedef enum idra_cell_rule {
  IDRA_CELL_LATEST = 0, /* the latest reward overwrites the cell (thesis) */
  IDRA_CELL_MEAN = 1,   /* running mean of every reward seen */
} idra_cell_rule;

/* How a row chooses when no cell is above the selection threshold. */
typedef enum idra_explore_rule {
  IDRA_EXPLORE_THESIS = 0,      /* §3.2.2: best above threshold, else untried, else new */
  IDRA_EXPLORE_APPENDIX_D = 1,  /* Appendix D: untried, else best above threshold, else new */
  IDRA_EXPLORE_CAPPED = 2,      /* explore at most K movements per row, then exploit */
  IDRA_EXPLORE_EPSILON = 3,     /* epsilon-greedy */
  IDRA_EXPLORE_COUNTED = 4,     /* exploration that fades with visit counts; converges by construction */
} idra_explore_rule;

/* Which untried movement exploration takes. */
/* Counted: how a row none of whose tried cells is above 0 (nothing learned
 * there yet) tries movements. */
typedef enum idra_unrewarded_rule {
  IDRA_UNREWARDED_SCHEDULE = 0, /* like any row: K, then growth * sqrt(N) */
  IDRA_UNREWARDED_ALWAYS = 1,   /* at every visit, while the row has untried movements or the list has room */
} idra_unrewarded_rule;

typedef enum idra_untried_order {
  IDRA_UNTRIED_FIRST = 0,  /* the first in list order (thesis) */
  IDRA_UNTRIED_RANDOM = 1, /* uniformly among the row's untried movements */
} idra_untried_order;

/* Why a movement was chosen. */
typedef enum idra_pick_kind {
  IDRA_PICK_BEST = 0,    /* exploited a tried cell */
  IDRA_PICK_UNTRIED = 1, /* an existing movement this row had not tried */
  IDRA_PICK_NEW = 2,     /* a new random movement added to the list */
  IDRA_PICK_KINDS = 3,
} idra_pick_kind;

/* Parameters of one Dynamic Behavior. */
typedef struct idra_behavior_params {
  uint32_t n_actuators;      /* joints driven, 1..IDRA_BEHAVIOR_MAX_ACTUATORS */
  uint32_t n_primitives;     /* P weights per actuator, 1..IDRA_PRIMITIVES_MAX_COUNT */
  uint32_t max_states;       /* rows: motor states are 0..max_states-1 */
  uint32_t max_movements;    /* columns kept at most */
  idra_cell_rule cell_rule;
  idra_explore_rule explore;
  idra_untried_order untried_order;
  idra_s select_threshold;   /* exploit a cell above this (thesis 0.8) */
  uint32_t capped_k;         /* capped: movements a row explores before exploiting (K); counted: the first K */
  idra_s capped_threshold;   /* capped: lowest best cell worth exploiting */
  idra_s epsilon;            /* epsilon rule: exploration probability in [0, 1] */
  idra_s bonus;              /* counted: weight c of the count bonus c * sqrt(ln N / n) */
  idra_s growth;             /* counted: a row tries at most K + growth * sqrt(N) movements, N its visits */
  idra_s discount;           /* share gamma in [0, 1) of a cell's target taken from the next state's best cell */
  idra_unrewarded_rule unrewarded; /* counted: how a row with nothing learned yet tries */
  idra_s stroke;             /* v_max * T of the movements, radians (default 1) */
} idra_behavior_params;

/* The behavior: the table and the movement list live in the arena. */
typedef struct idra_behavior {
  idra_behavior_params params;
  uint32_t n_movements;    /* columns in use */
  uint32_t n_states_seen;  /* rows that have been visited at least once */
  idra_s *weights;         /* max_movements x n_actuators x n_primitives */
  idra_s *cell_value;      /* max_states x max_movements: reward kept */
  uint32_t *cell_visits;   /* max_states x max_movements: 0 = untried */
  uint32_t *move_visits;   /* max_movements: visits over all rows */
  uint8_t *state_seen;     /* max_states flags */
  int32_t prev_state;      /* state of the last choice, -1 = none */
  int32_t prev_movement;   /* movement of the last choice, -1 = none */
  uint32_t picks[IDRA_PICK_KINDS]; /* choices made, by kind */
} idra_behavior;

/* The result of one step. */
typedef struct idra_behavior_choice {
  uint32_t movement;     /* column chosen */
  idra_pick_kind kind;   /* why */
  const idra_s *weights; /* n_actuators x n_primitives weights of that movement (owned by the behavior) */
} idra_behavior_choice;

/* The thesis's values: threshold 0.8, cells latest, thesis exploration
 * (first untried), no discount; for the other rules capped K 5 / 0.3,
 * epsilon 0.1, counted bonus 0.1 and growth 1; stroke 1 rad. */
idra_behavior_params idra_behavior_default_params(uint32_t n_actuators, uint32_t n_primitives,
                                                  uint32_t max_states, uint32_t max_movements);

/* Arena bytes idra_behavior_init needs (0 for invalid params). */
size_t idra_behavior_bytes(const idra_behavior_params *params);

/* Checks params and allocates an empty table. */
int idra_behavior_init(idra_behavior *b, const idra_behavior_params *params, idra_arena *arena) IDRA_MUST_CHECK;

/* One step: credits the previous choice with reward, then chooses for state.
 * IDRA_EINVAL when state >= max_states. */
int idra_behavior_step(idra_behavior *b, uint32_t state, idra_s reward, idra_rng *rng,
                       idra_behavior_choice *out) IDRA_MUST_CHECK;

/* Forgets the previous choice, so the next step updates no cell. */
void idra_behavior_forget_previous(idra_behavior *b);

/* Cell of (state, movement): its reward and visit count (0 = untried). */
idra_s idra_behavior_cell(const idra_behavior *b, uint32_t state, uint32_t movement, uint32_t *visits);

/* Weights of a movement (n_actuators x n_primitives), or NULL if unused. */
const idra_s *idra_behavior_movement(const idra_behavior *b, uint32_t movement);

/* Activation profiles of a movement: out[a * S + k] for actuator a, sample k,
 * with S = bank->params.samples; the bank must have n_primitives primitives. */
int idra_behavior_profiles(const idra_behavior *b, const idra_primitives *bank, uint32_t movement,
                           idra_s *out) IDRA_MUST_CHECK;

/* ----- Presets of the Motor System (issue: experiment 2) ----- */

/* Which vector the motor clusters see. */
typedef enum idra_state_source {
  IDRA_STATE_IA = 0,     /* the network output (last module's categories), thesis */
  IDRA_STATE_MODULE = 1, /* another module's category vector */
  IDRA_STATE_JOINTS = 2, /* the behavior's own joint vector */
} idra_state_source;

/* Which signal rewards a movement, and which drives Hebbian learning: idra/signal.h. */

/* Named presets: what experiments and tests say they ran. */
typedef enum idra_motor_preset_id {
  IDRA_PRESET_THESIS = 0,   /* IA state, 100 clusters, reward relevant, cells latest, thesis rule, h relevant */
  IDRA_PRESET_FAITHFUL = 1, /* IA state, 25 clusters, reward relevant, latest, epsilon 0.1 random untried, h phylogenetic */
  IDRA_PRESET_BEST = 2,     /* joints, 25 clusters, reward phylogenetic, mean, counted K 5 growth 1 bonus 0.1 discount 0.3
                             * unrewarded always, h relevant */
  IDRA_PRESET_COUNT = 3,
} idra_motor_preset_id;

/* A preset: the behavior's policy plus the motor-system choices around it. */
typedef struct idra_motor_preset {
  const char *name;               /* "thesis", "faithful", "best" */
  idra_state_source state_source;
  uint32_t n_clusters;            /* motor clusters = table rows */
  idra_signal_source reward;
  idra_signal_source hebbian;
  idra_cell_rule cell_rule;
  idra_explore_rule explore;
  idra_untried_order untried_order;
  idra_s select_threshold;
  uint32_t capped_k;
  idra_s capped_threshold;
  idra_s epsilon;
  idra_s bonus;
  idra_s growth;
  idra_s discount;
  idra_unrewarded_rule unrewarded;
} idra_motor_preset;

/* The preset's values, or NULL for an unknown id. */
const idra_motor_preset *idra_motor_preset_get(idra_motor_preset_id id);

/* Applies a preset's policy fields to behavior params (sizes untouched). */
void idra_behavior_apply_preset(idra_behavior_params *params, const idra_motor_preset *preset);

#ifdef __cplusplus
}
#endif
#endif

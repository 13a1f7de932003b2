#include "idra/behavior.h"

#include <string.h>

#include "idra/profile.h"

idra_behavior_params idra_behavior_default_params(uint32_t n_actuators, uint32_t n_primitives,
                                                  uint32_t max_states, uint32_t max_movements) {
  idra_behavior_params p;
  memset(&p, 0, sizeof p);
  p.n_actuators = n_actuators;
  p.n_primitives = n_primitives;
  p.max_states = max_states;
  p.max_movements = max_movements;
  p.cell_rule = IDRA_CELL_LATEST;
  p.explore = IDRA_EXPLORE_THESIS;
  p.untried_order = IDRA_UNTRIED_FIRST;
  p.select_threshold = IDRA_C(0.8);
  p.capped_k = 5;
  p.capped_threshold = IDRA_C(0.3);
  p.epsilon = IDRA_C(0.1);
  p.bonus = IDRA_C(0.1);
  p.growth = IDRA_C(1);
  p.discount = 0;
  p.stroke = IDRA_C(1.0);
  return p;
}

static int params_valid(const idra_behavior_params *p) {
  return p && p->n_actuators >= 1 && p->n_actuators <= IDRA_BEHAVIOR_MAX_ACTUATORS && p->n_primitives >= 1 &&
         p->n_primitives <= IDRA_PRIMITIVES_MAX_COUNT && p->max_states >= 1 &&
         p->max_states <= IDRA_BEHAVIOR_MAX_STATES && p->max_movements >= 1 &&
         p->max_movements <= IDRA_BEHAVIOR_MAX_MOVEMENTS && (unsigned)p->cell_rule <= IDRA_CELL_MEAN &&
         (unsigned)p->explore <= IDRA_EXPLORE_COUNTED && (unsigned)p->untried_order <= IDRA_UNTRIED_RANDOM &&
         (p->explore != IDRA_EXPLORE_CAPPED || p->capped_k >= 1) && p->epsilon >= 0 && p->epsilon <= IDRA_ONE &&
         p->bonus >= 0 && p->growth >= 0 && p->discount >= 0 && p->discount < IDRA_ONE &&
         (unsigned)p->unrewarded <= IDRA_UNREWARDED_ALWAYS;
}

/* The five arrays, in allocation order. */
static size_t weights_count(const idra_behavior_params *p) {
  return (size_t)p->max_movements * p->n_actuators * p->n_primitives;
}
static size_t cells_count(const idra_behavior_params *p) { return (size_t)p->max_states * p->max_movements; }

size_t idra_behavior_bytes(const idra_behavior_params *params) {
  if (!params_valid(params)) return 0;
  size_t total = 0;
  if (idra_arena_size_add(&total, sizeof(idra_s) * weights_count(params), 0) ||
      idra_arena_size_add(&total, sizeof(idra_s) * cells_count(params), 0) ||
      idra_arena_size_add(&total, sizeof(uint32_t) * cells_count(params), 0) ||
      idra_arena_size_add(&total, sizeof(uint32_t) * params->max_movements, 0) ||
      idra_arena_size_add(&total, params->max_states, 0))
    return 0;
  return total;
}

int idra_behavior_init(idra_behavior *b, const idra_behavior_params *params, idra_arena *arena) {
  if (!b || !arena || !params_valid(params)) return IDRA_EINVAL;
  idra_arena_mark_t mark = idra_arena_mark(arena);
  idra_s *weights = idra_arena_zalloc(arena, sizeof(idra_s) * weights_count(params), 0);
  idra_s *value = idra_arena_zalloc(arena, sizeof(idra_s) * cells_count(params), 0);
  uint32_t *visits = idra_arena_zalloc(arena, sizeof(uint32_t) * cells_count(params), 0);
  uint32_t *move_visits = idra_arena_zalloc(arena, sizeof(uint32_t) * params->max_movements, 0);
  uint8_t *seen = idra_arena_zalloc(arena, params->max_states, 0);
  if (!weights || !value || !visits || !move_visits || !seen) {
    idra_arena_reset(arena, mark);
    return IDRA_ENOMEM;
  }
  memset(b, 0, sizeof *b);
  b->params = *params;
  b->weights = weights;
  b->cell_value = value;
  b->cell_visits = visits;
  b->move_visits = move_visits;
  b->state_seen = seen;
  b->prev_state = -1;
  b->prev_movement = -1;
  return IDRA_OK;
}

void idra_behavior_forget_previous(idra_behavior *b) {
  b->prev_state = -1;
  b->prev_movement = -1;
}

static size_t cell_index(const idra_behavior *b, uint32_t state, uint32_t movement) {
  return (size_t)state * b->params.max_movements + movement;
}

idra_s idra_behavior_cell(const idra_behavior *b, uint32_t state, uint32_t movement, uint32_t *visits) {
  if (state >= b->params.max_states || movement >= b->n_movements) {
    if (visits) *visits = 0;
    return 0;
  }
  size_t c = cell_index(b, state, movement);
  if (visits) *visits = b->cell_visits[c];
  return b->cell_value[c];
}

const idra_s *idra_behavior_movement(const idra_behavior *b, uint32_t movement) {
  if (movement >= b->n_movements) return NULL;
  return b->weights + (size_t)movement * b->params.n_actuators * b->params.n_primitives;
}

/* Step 1: the reward observed now belongs to the previous choice; with a
 * discount, blended with the value of the state it led to. */
static void credit_previous(idra_behavior *b, idra_s reward, idra_s next_value) {
  if (b->prev_state < 0 || b->prev_movement < 0) return;
  if (b->params.discount > 0)
    reward = idra_add(idra_mul(idra_sub(IDRA_ONE, b->params.discount), reward), idra_mul(b->params.discount, next_value));
  size_t c = cell_index(b, (uint32_t)b->prev_state, (uint32_t)b->prev_movement);
  /* Counts saturate; past 2^31 visits the mean just keeps that weight. */
  if (b->cell_visits[c] < UINT32_MAX) b->cell_visits[c]++;
  uint32_t n = b->cell_visits[c];
  if (b->params.cell_rule == IDRA_CELL_LATEST || n == 1) {
    b->cell_value[c] = reward;
  } else {
    int32_t weight = n > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)n;
    /* running mean: v += (r - v) / n */
    b->cell_value[c] = idra_add(b->cell_value[c], idra_div_int(idra_sub(reward, b->cell_value[c]), weight));
  }
  if (b->move_visits[b->prev_movement] < UINT32_MAX) b->move_visits[b->prev_movement]++;
}

/* The row's best tried cell: its movement or -1, how many cells are tried
 * and (if visits is not NULL) the row's visits over all its cells. */
static int32_t best_tried(const idra_behavior *b, uint32_t state, idra_s *best_value, uint32_t *n_tried,
                          uint64_t *visits) {
  int32_t best = -1;
  uint32_t tried = 0;
  uint64_t sum = 0;
  idra_s v = 0;
  for (uint32_t m = 0; m < b->n_movements; m++) {
    size_t c = cell_index(b, state, m);
    if (!b->cell_visits[c]) continue;
    tried++;
    sum += b->cell_visits[c];
    if (best < 0 || b->cell_value[c] > v) {
      best = (int32_t)m;
      v = b->cell_value[c];
    }
  }
  *best_value = v;
  *n_tried = tried;
  if (visits) *visits = sum;
  return best;
}

static int32_t pick_untried(const idra_behavior *b, uint32_t state, uint32_t n_untried, idra_rng *rng) {
  if (n_untried == 0) return -1;
  uint32_t skip = b->params.untried_order == IDRA_UNTRIED_RANDOM ? idra_rng_below(rng, n_untried) : 0;
  for (uint32_t m = 0; m < b->n_movements; m++) {
    if (b->cell_visits[cell_index(b, state, m)]) continue;
    if (skip-- == 0) return (int32_t)m;
  }
  return -1;
}

/* Adds a random movement, replacing the least visited one when full. */
static uint32_t add_movement(idra_behavior *b, idra_rng *rng) {
  uint32_t m;
  if (b->n_movements < b->params.max_movements) {
    m = b->n_movements++;
  } else {
    m = 0;
    for (uint32_t i = 1; i < b->n_movements; i++)
      if (b->move_visits[i] < b->move_visits[m]) m = i;
    for (uint32_t s = 0; s < b->params.max_states; s++) {
      size_t c = cell_index(b, s, m);
      b->cell_visits[c] = 0;
      b->cell_value[c] = 0;
    }
    b->move_visits[m] = 0;
  }
  size_t per = (size_t)b->params.n_actuators * b->params.n_primitives;
  idra_profile_random_weights(rng, b->weights + (size_t)m * per, per);
  return m;
}

/* Explore: an untried movement of the row, else a new one. */
static uint32_t explore(idra_behavior *b, uint32_t state, uint32_t n_tried, idra_rng *rng, idra_pick_kind *kind) {
  int32_t m = pick_untried(b, state, b->n_movements - n_tried, rng);
  if (m >= 0) {
    *kind = IDRA_PICK_UNTRIED;
    return (uint32_t)m;
  }
  *kind = IDRA_PICK_NEW;
  return add_movement(b, rng);
}

/* ln n of a visit count, within Q16.16's range for any count (ln 2^64 = 44). */
static idra_s log_count(uint64_t n) {
  int halvings = 0;
  while (n > 16384) {
    n >>= 1;
    halvings++;
  }
  return idra_add(idra_log(idra_from_int((int32_t)n)), idra_mul_int(IDRA_C(0.693147), halvings));
}

/* The tried cell of the row with the highest value + bonus * sqrt(ln N / n)
 * and that score; ties drawn uniformly when rng is given, else the first. */
static int32_t ucb_best(const idra_behavior *b, uint32_t state, uint64_t visits, idra_rng *rng, idra_s *best_score) {
  idra_s log_n = log_count(visits);
  int32_t best = -1;
  uint32_t ties = 0;
  *best_score = 0;
  for (uint32_t m = 0; m < b->n_movements; m++) {
    size_t c = cell_index(b, state, m);
    uint32_t n = b->cell_visits[c];
    if (!n) continue;
    int32_t weight = n > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)n;
    idra_s score = idra_add(b->cell_value[c], idra_mul(b->params.bonus, idra_sqrt(idra_div_int(log_n, weight))));
    if (best < 0 || score > *best_score) {
      best = (int32_t)m;
      *best_score = score;
      ties = 1;
    } else if (rng && score == *best_score && idra_rng_below(rng, ++ties) == 0) {
      best = (int32_t)m; /* reservoir draw: each of the tied cells with probability 1 / ties */
    }
  }
  return best;
}

/* What reaching a state is worth to the cell that led there: its best tried cell. */
static idra_s state_value(const idra_behavior *b, uint32_t state) {
  idra_s v;
  uint32_t n_tried;
  (void)best_tried(b, state, &v, &n_tried, NULL);
  return v;
}

/* Counted: the first K movements; then, while the row has no cell above the
 * selection threshold, one more each time sqrt(N) grows by 1 / growth (a new
 * one only while the list has room); else UCB1 over the tried cells. */
static uint32_t choose_counted(idra_behavior *b, uint32_t state, uint32_t n_tried, uint64_t visits,
                               idra_s best_value, int has_good, idra_rng *rng, idra_pick_kind *kind) {
  const idra_behavior_params *p = &b->params;
  /* n_tried < K + floor(growth sqrt(N)), squared into integers:
   * 16 (n_tried - K + 1)^2 <= 16 growth^2 N */
  uint64_t g16 = (uint64_t)idra_to_int(idra_mul(p->growth, idra_mul(p->growth, IDRA_C(16))));
  uint64_t over = n_tried >= p->capped_k ? (uint64_t)(n_tried - p->capped_k) + 1 : 0;
  int nothing_learned = p->unrewarded == IDRA_UNREWARDED_ALWAYS && best_value <= 0;
  if (n_tried < p->capped_k || nothing_learned || (!has_good && 16 * over * over <= g16 * visits)) {
    int32_t m = pick_untried(b, state, b->n_movements - n_tried, rng);
    if (m >= 0) {
      *kind = IDRA_PICK_UNTRIED;
      return (uint32_t)m;
    }
    if (b->n_movements < p->max_movements) {
      *kind = IDRA_PICK_NEW;
      return add_movement(b, rng);
    }
  }
  idra_s score;
  *kind = IDRA_PICK_BEST;
  return (uint32_t)ucb_best(b, state, visits, rng, &score);
}

static uint32_t choose(idra_behavior *b, uint32_t state, idra_rng *rng, idra_pick_kind *kind) {
  const idra_behavior_params *p = &b->params;
  idra_s best_value;
  uint32_t n_tried;
  uint64_t visits;
  int32_t best = best_tried(b, state, &best_value, &n_tried, &visits);
  int has_good = best >= 0 && best_value > p->select_threshold;
  *kind = IDRA_PICK_BEST;
  switch (p->explore) {
  case IDRA_EXPLORE_APPENDIX_D:
    if (n_tried < b->n_movements) return explore(b, state, n_tried, rng, kind);
    if (has_good) return (uint32_t)best;
    return explore(b, state, n_tried, rng, kind);
  case IDRA_EXPLORE_CAPPED:
    if (has_good) return (uint32_t)best;
    if (n_tried >= p->capped_k && best_value >= p->capped_threshold) return (uint32_t)best;
    return explore(b, state, n_tried, rng, kind);
  case IDRA_EXPLORE_EPSILON:
    /* epsilon-greedy over the thesis rule (issue 5: "best cell above the
     * threshold, else / with probability epsilon explore"): the §3.2.2 rule
     * with its first line taken with probability 1 - epsilon only. A good
     * cell is left with probability epsilon, so a cell that stays above the
     * threshold after its movement stopped paying (cells keep the latest
     * reward and are only rewritten when chosen again) cannot hold its row
     * for good; a row with no good cell explores, as in §3.2.2. */
    if (has_good && idra_rng_uniform01(rng) >= p->epsilon) return (uint32_t)best;
    return explore(b, state, n_tried, rng, kind);
  case IDRA_EXPLORE_COUNTED:
    return choose_counted(b, state, n_tried, visits, best_value, has_good, rng, kind);
  case IDRA_EXPLORE_THESIS:
  default:
    if (has_good) return (uint32_t)best;
    return explore(b, state, n_tried, rng, kind);
  }
}

int idra_behavior_step(idra_behavior *b, uint32_t state, idra_s reward, idra_rng *rng, idra_behavior_choice *out) {
  if (!b || !rng || !out || state >= b->params.max_states) return IDRA_EINVAL;
  credit_previous(b, reward, b->params.discount > 0 ? state_value(b, state) : 0);
  if (!b->state_seen[state]) {
    b->state_seen[state] = 1;
    b->n_states_seen++;
  }
  idra_pick_kind kind;
  uint32_t m = choose(b, state, rng, &kind);
  b->picks[kind]++;
  b->prev_state = (int32_t)state;
  b->prev_movement = (int32_t)m;
  out->movement = m;
  out->kind = kind;
  out->weights = idra_behavior_movement(b, m);
  return IDRA_OK;
}

int idra_behavior_profiles(const idra_behavior *b, const idra_primitives *bank, uint32_t movement, idra_s *out) {
  if (!b || !bank || !out || bank->params.count != b->params.n_primitives) return IDRA_EINVAL;
  const idra_s *w = idra_behavior_movement(b, movement);
  if (!w) return IDRA_EINVAL;
  for (uint32_t a = 0; a < b->params.n_actuators; a++)
    idra_primitives_synthesize(bank, w + (size_t)a * b->params.n_primitives, out + (size_t)a * bank->params.samples);
  return IDRA_OK;
}

static const idra_motor_preset presets[IDRA_PRESET_COUNT] = {
  [IDRA_PRESET_THESIS] = {"thesis", IDRA_STATE_IA, 100, IDRA_SIGNAL_RELEVANT, IDRA_SIGNAL_RELEVANT, IDRA_CELL_LATEST,
                          IDRA_EXPLORE_THESIS, IDRA_UNTRIED_FIRST, IDRA_C(0.8), 5, IDRA_C(0.3), IDRA_C(0.1), IDRA_C(0.1), IDRA_C(1), 0,
                          IDRA_UNREWARDED_SCHEDULE},
  [IDRA_PRESET_FAITHFUL] = {"faithful", IDRA_STATE_IA, 25, IDRA_SIGNAL_RELEVANT, IDRA_SIGNAL_PHYLOGENETIC,
                            IDRA_CELL_LATEST, IDRA_EXPLORE_EPSILON, IDRA_UNTRIED_RANDOM, IDRA_C(0.8), 5, IDRA_C(0.3),
                            IDRA_C(0.1), IDRA_C(0.1), IDRA_C(1), 0, IDRA_UNREWARDED_SCHEDULE},
  /* counted exploration, rows with nothing learned trying at every visit: chosen on experiment 2's
   * seeds 0-14 (README, issue 14) */
  [IDRA_PRESET_BEST] = {"best", IDRA_STATE_JOINTS, 25, IDRA_SIGNAL_PHYLOGENETIC, IDRA_SIGNAL_RELEVANT, IDRA_CELL_MEAN,
                        IDRA_EXPLORE_COUNTED, IDRA_UNTRIED_RANDOM, IDRA_C(0.8), 5, IDRA_C(0.3), IDRA_C(0.1), IDRA_C(0.1),
                        IDRA_C(1), IDRA_C(0.3), IDRA_UNREWARDED_ALWAYS},
};

const idra_motor_preset *idra_motor_preset_get(idra_motor_preset_id id) {
  if ((unsigned)id >= IDRA_PRESET_COUNT) return NULL;
  return &presets[id];
}

void idra_behavior_apply_preset(idra_behavior_params *params, const idra_motor_preset *preset) {
  params->cell_rule = preset->cell_rule;
  params->explore = preset->explore;
  params->untried_order = preset->untried_order;
  params->select_threshold = preset->select_threshold;
  params->capped_k = preset->capped_k;
  params->capped_threshold = preset->capped_threshold;
  params->epsilon = preset->epsilon;
  params->bonus = preset->bonus;
  params->growth = preset->growth;
  params->discount = preset->discount;
  params->unrewarded = preset->unrewarded;
}

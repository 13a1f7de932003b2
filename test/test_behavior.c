/* Dynamic Behavior: the previous-state update rule, both cell rules and the
 * discount, every branch of every exploration rule, capacities when full,
 * presets. */
#include "test_util.h"

#include "idra/behavior.h"

static _Alignas(16) uint8_t arena_buf[1 << 20];

typedef struct fixture {
  idra_arena arena;
  idra_behavior b;
  idra_rng rng;
} fixture;

static fixture fx;

static void make(idra_explore_rule rule, idra_cell_rule cells, idra_untried_order order, uint32_t states,
                 uint32_t movements) {
  assert_int_equal(idra_arena_init(&fx.arena, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_behavior_params p = idra_behavior_default_params(2, 5, states, movements);
  p.explore = rule;
  p.cell_rule = cells;
  p.untried_order = order;
  assert_true(idra_behavior_bytes(&p) > 0);
  assert_int_equal(idra_behavior_init(&fx.b, &p, &fx.arena), IDRA_OK);
  idra_rng_seed(&fx.rng, 17, 0);
}

/* One step; returns the movement chosen and checks its kind. */
static uint32_t step(uint32_t state, double reward, idra_pick_kind want_kind) {
  idra_behavior_choice c;
  assert_int_equal(idra_behavior_step(&fx.b, state, S(reward), &fx.rng, &c), IDRA_OK);
  if (c.kind != want_kind) fail_msg("state %u: pick kind %d, expected %d", state, c.kind, want_kind);
  assert_ptr_equal(c.weights, idra_behavior_movement(&fx.b, c.movement));
  return c.movement;
}

static double cell(uint32_t s, uint32_t m, uint32_t *visits) { return D(idra_behavior_cell(&fx.b, s, m, visits)); }

static void the_previous_states_cell_gets_the_current_reward(void **state) {
  (void)state;
  make(IDRA_EXPLORE_THESIS, IDRA_CELL_LATEST, IDRA_UNTRIED_FIRST, 4, 8);
  uint32_t m0 = step(0, 0.9, IDRA_PICK_NEW); /* the reward of a first step credits nothing */
  uint32_t v;
  cell(0, m0, &v);
  assert_int_equal(v, 0);
  uint32_t m1 = step(1, 0.25, IDRA_PICK_UNTRIED); /* state 1 tries movement 0 */
  assert_int_equal(m1, m0);
  assert_close(cell(0, m0, &v), 0.25, 0);
  assert_int_equal(v, 1);
  cell(1, m1, &v);
  assert_int_equal(v, 0); /* the current state's cell waits for the next step */
  step(2, 0.5, IDRA_PICK_UNTRIED);
  assert_close(cell(1, m1, &v), 0.5, 0);
  assert_int_equal(fx.b.n_states_seen, 3);
  /* After a restart nothing is credited across the gap. */
  idra_behavior_forget_previous(&fx.b);
  step(3, 0.75, IDRA_PICK_UNTRIED);
  assert_close(cell(2, 0, &v), 0, 0);
  assert_int_equal(v, 0);
}

/* The cell rules, step by step on one cell. */
static void running_mean_and_latest_values(void **state) {
  (void)state;
  for (int rule = 0; rule < 2; rule++) {
    make(IDRA_EXPLORE_APPENDIX_D, rule ? IDRA_CELL_MEAN : IDRA_CELL_LATEST, IDRA_UNTRIED_FIRST, 1, 1);
    fx.b.params.select_threshold = 0; /* every reward below is "good": the one movement is kept */
    const double rewards[] = {0.2, 0.6, 0.1, 0.7};
    double sum = 0;
    step(0, 0, IDRA_PICK_NEW);
    for (int i = 0; i < 4; i++) {
      idra_behavior_choice c;
      assert_int_equal(idra_behavior_step(&fx.b, 0, S(rewards[i]), &fx.rng, &c), IDRA_OK);
      sum += rewards[i];
      uint32_t v;
      double want = rule ? sum / (i + 1) : rewards[i];
      assert_close(cell(0, 0, &v), want, PER_BUILD(2 * FIXED_LSB, 1e-6));
      assert_int_equal(v, (uint32_t)i + 1);
    }
  }
}

static void thesis_rule_best_else_untried_else_new(void **state) {
  (void)state;
  make(IDRA_EXPLORE_THESIS, IDRA_CELL_LATEST, IDRA_UNTRIED_FIRST, 3, 8);
  /* state 0: new m0; credit 0.3 */
  uint32_t a = step(0, 0, IDRA_PICK_NEW);
  step(1, 0.3, IDRA_PICK_UNTRIED);  /* state 1 takes m0 (untried for it) */
  uint32_t b = step(0, 0.1, IDRA_PICK_NEW); /* state 0 tried m0 (0.3 <= 0.8): a new one */
  assert_true(b != a);
  step(2, 0.95, IDRA_PICK_UNTRIED); /* credits (0, b) with 0.95; state 2 takes m0 */
  uint32_t c = step(0, 0.2, IDRA_PICK_BEST); /* (0, b) = 0.95 > 0.8: exploit */
  assert_int_equal(c, b);
  /* exactly at the threshold is not above it */
  step(1, 0.8, IDRA_PICK_UNTRIED); /* (0,b) = 0.8 now; state 1 takes the first untried: b */
  step(0, 0.0, IDRA_PICK_NEW);     /* state 0: m0 0.3, b 0.8: nothing above, all tried */
  assert_int_equal(fx.b.n_movements, 3);
  assert_int_equal(fx.b.picks[IDRA_PICK_BEST], 1);
}

static void appendix_d_tries_untried_movements_first(void **state) {
  (void)state;
  make(IDRA_EXPLORE_APPENDIX_D, IDRA_CELL_LATEST, IDRA_UNTRIED_FIRST, 2, 8);
  step(0, 0, IDRA_PICK_NEW);         /* m0 */
  step(1, 0.9, IDRA_PICK_UNTRIED);   /* (0,m0)=0.9; state 1 takes m0 */
  step(1, 0.1, IDRA_PICK_NEW);       /* (1,m0)=0.1; state 1 all tried, none good: m1 */
  /* state 0 has a good cell (m0 0.9) but m1 is untried: Appendix D tries m1 */
  assert_int_equal(step(0, 0.2, IDRA_PICK_UNTRIED), 1);
  assert_int_equal(step(0, 0.1, IDRA_PICK_BEST), 0); /* all tried: the good one */
}

static void capped_explores_k_then_exploits(void **state) {
  (void)state;
  make(IDRA_EXPLORE_CAPPED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 2, 16);
  fx.b.params.capped_k = 3;
  /* State 0 explores 3 movements, rewards 0.4, 0.5, 0.35 (all < 0.8) */
  const double r[] = {0.4, 0.5, 0.35};
  uint32_t moves[3];
  moves[0] = step(0, 0, IDRA_PICK_NEW);
  moves[1] = step(0, r[0], IDRA_PICK_NEW);
  moves[2] = step(0, r[1], IDRA_PICK_NEW);
  uint32_t best = step(0, r[2], IDRA_PICK_BEST); /* 3 tried, best 0.5 >= 0.3 */
  assert_int_equal(best, moves[1]);
  /* If the best falls below the lower threshold the row explores again. */
  step(0, 0.0, IDRA_PICK_BEST);     /* mean of moves[1] is now 0.25: best is moves[0] 0.4 */
  step(0, 0.0, IDRA_PICK_BEST);     /* (0,moves[0]) mean 0.2: best is moves[2] 0.35 */
  step(0, 0.0, IDRA_PICK_NEW);      /* all means < 0.3 now: explore, no untried: new */
  /* A good cell is exploited even before K are tried. */
  make(IDRA_EXPLORE_CAPPED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 2, 16);
  uint32_t m = step(0, 0, IDRA_PICK_NEW);
  assert_int_equal(step(0, 0.9, IDRA_PICK_BEST), m);
}

/* Counted (behavior.h): K movements first, then one more each time
 * floor(growth * sqrt(N)) grows (N the row's credited visits), while the row
 * has no cell above the threshold; the rest are UCB picks of tried cells. */
static void counted_tries_k_then_one_more_per_sqrt_visits(void **state) {
  (void)state;
  make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 1, 256);
  fx.b.params.capped_k = 3;
  uint32_t tried = 0, explored_late = 0;
  for (uint32_t i = 0; i < 900; i++) {
    uint32_t root = 0;
    while ((root + 1) * (root + 1) <= i) root++;
    int explore = tried < 3 + root; /* i visits credited before this choice */
    step(0, 0.25, explore ? IDRA_PICK_NEW : IDRA_PICK_BEST);
    tried += explore;
    if (i >= 800) explored_late += explore;
  }
  assert_int_equal(fx.b.n_movements, 3 + 29); /* floor(sqrt(899)) = 29 */
  assert_true(explored_late <= 2);           /* growth / (2 sqrt N): ~1.7 % near N = 850 */
  /* growth 2: twice as many by the same count */
  make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 1, 256);
  fx.b.params.capped_k = 3;
  fx.b.params.growth = S(2);
  for (uint32_t i = 0; i < 900; i++) {
    idra_behavior_choice c;
    assert_int_equal(idra_behavior_step(&fx.b, 0, S(0.25), &fx.rng, &c), IDRA_OK);
  }
  assert_int_equal(fx.b.n_movements, 3 + 59); /* floor(2 sqrt(899)) = 59 */
}

/* unrewarded = always: a row whose tried cells are all 0 tries at every
 * visit while the list has room, then walks its movements; its first cell
 * above 0 puts it on the growth schedule. */
static void counted_unrewarded_rows_try_at_every_visit(void **state) {
  (void)state;
  for (int r = 0; r < 2; r++) { /* schedule: 3 + floor(sqrt(39)) = 9 movements in 40 visits; always: 40 */
    make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 2, 40);
    fx.b.params.capped_k = 3;
    fx.b.params.unrewarded = r ? IDRA_UNREWARDED_ALWAYS : IDRA_UNREWARDED_SCHEDULE;
    for (int i = 0; i < 40; i++) {
      idra_behavior_choice c;
      assert_int_equal(idra_behavior_step(&fx.b, 0, 0, &fx.rng, &c), IDRA_OK);
    }
    assert_int_equal(fx.b.n_movements, r ? 40 : 9);
  }
  for (int i = 0; i < 20; i++) step(0, 0, IDRA_PICK_BEST); /* the list is full: the row walks what it has */
  /* row 1: once a cell is above 0, the schedule (K 3 + floor(sqrt(N)), N the credited visits) */
  make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 2, 256);
  fx.b.params.capped_k = 3;
  fx.b.params.unrewarded = IDRA_UNREWARDED_ALWAYS;
  for (int i = 0; i < 4; i++) step(1, 0, IDRA_PICK_NEW); /* K, then one more: all cells still 0 */
  step(1, 0.25, IDRA_PICK_NEW);  /* a cell of 0.25; 4 tried < 3 + floor(sqrt(4)) */
  step(1, 0, IDRA_PICK_BEST);    /* 5 tried = 3 + floor(sqrt(5)) */
  step(1, 0, IDRA_PICK_BEST);
  step(1, 0, IDRA_PICK_BEST);
  step(1, 0, IDRA_PICK_BEST);    /* N = 8 */
  step(1, 0, IDRA_PICK_NEW);     /* N = 9: 5 < 3 + 3 */
}

static void counted_stops_trying_once_a_cell_is_above_the_threshold(void **state) {
  (void)state;
  make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 1, 256);
  fx.b.params.capped_k = 2;
  uint32_t good = step(0, 0, IDRA_PICK_NEW);
  step(0, 0.9, IDRA_PICK_NEW); /* (0, good) = 0.9; K = 2 still wants a second */
  step(0, 0.0, IDRA_PICK_BEST);
  for (int i = 0; i < 500; i++) {
    /* the good cell keeps paying, the other never: only UCB picks, no new ones */
    uint32_t m = step(0, fx.b.prev_movement == (int32_t)good ? 0.9 : 0.0, IDRA_PICK_BEST);
    (void)m;
  }
  assert_int_equal(fx.b.n_movements, 2);
  uint32_t v_good, v_other;
  cell(0, good, &v_good);
  cell(0, 1 - good, &v_other);
  assert_true(v_good > 480 && v_other < 20); /* bonus 0.1 * sqrt(ln N / n) leaves a 0 cell rarely */
}

static void counted_never_rewrites_a_full_list(void **state) {
  (void)state;
  make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 2, 3);
  for (int i = 0; i < 3; i++) step(0, 0.1, IDRA_PICK_NEW);
  const idra_s *w = idra_behavior_movement(&fx.b, 0);
  idra_s before[10];
  memcpy(before, w, sizeof before);
  for (int i = 0; i < 50; i++) step(0, 0.1, IDRA_PICK_BEST); /* the budget wants 5: no room, no rewrite */
  assert_int_equal(fx.b.n_movements, 3);
  assert_memory_equal(before, idra_behavior_movement(&fx.b, 0), sizeof before);
  uint32_t total = 0, v;
  for (uint32_t m = 0; m < 3; m++) {
    cell(0, m, &v);
    total += v;
  }
  assert_int_equal(total, 52);
  /* another row still takes the list's movements as untried ones */
  step(1, 0.1, IDRA_PICK_UNTRIED);
}

/* Equal cells: UCB visits the least visited, ties drawn at random, so a row
 * with nothing learned walks its movements in a changing order. */
static void counted_draws_ties_between_equal_cells(void **state) {
  (void)state;
  make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_RANDOM, 1, 64);
  fx.b.params.capped_k = 4;
  fx.b.params.growth = 0;
  for (int i = 0; i < 4; i++) step(0, 0, IDRA_PICK_NEW);
  uint32_t first_of_round[40];
  for (int round = 0; round < 40; round++) {
    uint32_t seen = 0;
    for (int k = 0; k < 4; k++) {
      uint32_t m = step(0, 0, IDRA_PICK_BEST);
      if (k == 0) first_of_round[round] = m;
      seen |= 1u << m;
    }
    assert_int_equal(seen, 0xf); /* every round visits each movement once */
  }
  uint32_t firsts = 0;
  for (int round = 0; round < 40; round++) firsts |= 1u << first_of_round[round];
  assert_true(firsts != (1u << first_of_round[0])); /* not one fixed order */
}

/* discount gamma: target = (1 - gamma) reward + gamma * best tried cell of
 * the state reached, read before this step's update. */
static void discount_blends_the_best_cell_of_the_state_reached(void **state) {
  (void)state;
  make(IDRA_EXPLORE_COUNTED, IDRA_CELL_MEAN, IDRA_UNTRIED_FIRST, 2, 8);
  fx.b.params.discount = S(0.5);
  uint32_t a = step(0, 0, IDRA_PICK_NEW);
  step(1, 0.4, IDRA_PICK_UNTRIED); /* (0,a) = 0.5 * 0.4 + 0.5 * 0 (row 1 untried) */
  uint32_t b = step(1, 0.6, IDRA_PICK_NEW); /* (1,a) = 0.3: row 1 had no tried cell yet */
  step(0, 0.8, IDRA_PICK_UNTRIED); /* (1,b) = 0.5 * 0.8 + 0.5 * (0,a) */
  double tol = PER_BUILD(4 * FIXED_LSB, 1e-6);
  assert_close(cell(0, a, NULL), 0.2, tol);
  assert_close(cell(1, a, NULL), 0.3, tol);
  assert_close(cell(1, b, NULL), 0.5, tol);
}

/* Epsilon (behavior.h): a row with a cell above the threshold exploits the
 * best such cell with probability 1 - epsilon, else explores; a row without
 * one (no tried cell, or every cell <= the threshold) always explores. */
static void epsilon_explores_with_probability_epsilon(void **state) {
  (void)state;
  for (int e = 0; e <= 2; e++) {
    make(IDRA_EXPLORE_EPSILON, IDRA_CELL_LATEST, IDRA_UNTRIED_RANDOM, 1, 1024);
    fx.b.params.epsilon = e == 0 ? 0 : e == 1 ? IDRA_ONE : IDRA_C(0.25);
    step(0, 0, IDRA_PICK_NEW); /* no tried cell: explore whatever epsilon */
    int explored = 0;
    const int n = 400;
    for (int i = 0; i < n; i++) {
      idra_behavior_choice c;
      assert_int_equal(idra_behavior_step(&fx.b, 0, S(0.9), &fx.rng, &c), IDRA_OK); /* every cell good */
      explored += c.kind != IDRA_PICK_BEST;
    }
    if (e == 0) assert_int_equal(explored, 0);
    if (e == 1) assert_int_equal(explored, n);
    if (e == 2) assert_true(explored > n * 0.15 && explored < n * 0.35);
  }
}

static void epsilon_never_exploits_a_cell_at_or_below_the_threshold(void **state) {
  (void)state;
  make(IDRA_EXPLORE_EPSILON, IDRA_CELL_LATEST, IDRA_UNTRIED_FIRST, 2, 64);
  fx.b.params.epsilon = 0; /* no chance draw: only the threshold decides */
  step(0, 0, IDRA_PICK_NEW);                    /* m0 */
  step(0, 0.8, IDRA_PICK_NEW);                  /* (0,m0) = 0.8, not above: m1 */
  step(0, 0.5, IDRA_PICK_NEW);                  /* (0,m1) = 0.5: m2 */
  /* state 1 has m0..m2 untried: the first of them, no draw made */
  idra_rng before = fx.rng;
  assert_int_equal(step(1, 0.3, IDRA_PICK_UNTRIED), 0);
  assert_memory_equal(&before, &fx.rng, sizeof before);
  assert_int_equal(step(1, 0.7, IDRA_PICK_UNTRIED), 1); /* (1,m0) = 0.7 */
}

static void epsilon_leaves_a_good_cell_for_an_untried_then_a_new_movement(void **state) {
  (void)state;
  for (int e = 0; e <= 1; e++) {
    make(IDRA_EXPLORE_EPSILON, IDRA_CELL_LATEST, IDRA_UNTRIED_RANDOM, 2, 64);
    fx.b.params.epsilon = e ? IDRA_ONE : 0;
    step(1, 0, IDRA_PICK_NEW);                    /* state 1 makes m0, m1, m2 */
    step(1, 0, IDRA_PICK_NEW);
    step(1, 0, IDRA_PICK_NEW);
    uint32_t good = step(0, 0, IDRA_PICK_UNTRIED); /* state 0: nothing tried yet */
    idra_behavior_choice c;
    if (!e) {
      /* epsilon 0: the good cell every time, one uniform draw per step */
      for (int i = 0; i < 3; i++) {
        idra_rng want = fx.rng;
        (void)idra_rng_uniform01(&want);
        assert_int_equal(idra_behavior_step(&fx.b, 0, S(0.9), &fx.rng, &c), IDRA_OK);
        assert_int_equal(c.kind, IDRA_PICK_BEST);
        assert_int_equal(c.movement, good);
        assert_memory_equal(&want, &fx.rng, sizeof want);
      }
      continue;
    }
    /* epsilon 1: the two untried movements, then new ones, though (0,good) = 0.9 */
    uint32_t a = step(0, 0.9, IDRA_PICK_UNTRIED), b = step(0, 0.95, IDRA_PICK_UNTRIED);
    assert_true(a != good && b != good && a != b && a < 3 && b < 3);
    assert_int_equal(step(0, 0.85, IDRA_PICK_NEW), 3);
    assert_int_equal(step(0, 0.9, IDRA_PICK_NEW), 4);
    assert_close(cell(0, good, NULL), D(S(0.9)), 0);
    assert_close(cell(0, a, NULL), D(S(0.95)), 0);
    assert_close(cell(0, b, NULL), D(S(0.85)), 0);
  }
}

static void random_untried_spreads_first_untried_does_not(void **state) {
  (void)state;
  for (int order = 0; order < 2; order++) {
    make(IDRA_EXPLORE_THESIS, IDRA_CELL_LATEST, order ? IDRA_UNTRIED_RANDOM : IDRA_UNTRIED_FIRST, 64, 16);
    for (int i = 0; i < 6; i++) step(0, 0, IDRA_PICK_NEW); /* state 0 makes 6 movements */
    int first = 0;
    for (uint32_t s = 1; s < 61; s++) {
      idra_behavior_choice c;
      assert_int_equal(idra_behavior_step(&fx.b, s, 0, &fx.rng, &c), IDRA_OK);
      assert_int_equal(c.kind, IDRA_PICK_UNTRIED);
      first += c.movement == 0;
    }
    if (order == 0) assert_int_equal(first, 60);
    else assert_true(first < 25);
  }
}

static void a_full_movement_list_replaces_the_least_visited(void **state) {
  (void)state;
  make(IDRA_EXPLORE_THESIS, IDRA_CELL_LATEST, IDRA_UNTRIED_FIRST, 4, 3);
  step(0, 0, IDRA_PICK_NEW);   /* m0 */
  step(0, 0.1, IDRA_PICK_NEW); /* m1, (0,m0) visited */
  step(0, 0.1, IDRA_PICK_NEW); /* m2, (0,m1) visited */
  step(1, 0.1, IDRA_PICK_UNTRIED); /* (0,m2) visited; state 1 takes m0 */
  step(1, 0.1, IDRA_PICK_UNTRIED); /* (1,m0); m1 */
  /* visits: m0 2, m1 1 (+ pending), m2 1 */
  const idra_s *old = idra_behavior_movement(&fx.b, 2);
  idra_s before[10];
  memcpy(before, old, sizeof before);
  step(0, 0.1, IDRA_PICK_NEW); /* (1,m1) -> m1 2; state 0 tried all 3: new, list full */
  assert_int_equal(fx.b.n_movements, 3);
  /* m2 (1 visit, the least) was replaced: new weights, its cells untried */
  assert_true(memcmp(before, idra_behavior_movement(&fx.b, 2), sizeof before) != 0);
  uint32_t v;
  cell(0, 2, &v);
  assert_int_equal(v, 0);
  cell(0, 0, &v);
  assert_int_equal(v, 1);
}

static void profiles_synthesize_every_actuator(void **state) {
  (void)state;
  make(IDRA_EXPLORE_THESIS, IDRA_CELL_LATEST, IDRA_UNTRIED_FIRST, 1, 4);
  uint32_t m = step(0, 0, IDRA_PICK_NEW);
  idra_primitives bank;
  idra_primitives_params pp = idra_primitives_default_params(50);
  assert_int_equal(idra_primitives_init(&bank, &pp, &fx.arena), IDRA_OK);
  idra_s out[2 * 50 + 1];
  out[100] = S(9);
  assert_int_equal(idra_behavior_profiles(&fx.b, &bank, m, out), IDRA_OK);
  const idra_s *w = idra_behavior_movement(&fx.b, m);
  for (int a = 0; a < 2; a++) {
    idra_s want[50];
    idra_primitives_synthesize(&bank, w + a * 5, want);
    for (int k = 0; k < 50; k++) assert_true(out[a * 50 + k] == want[k]);
    for (int i = 0; i < 5; i++) assert_true(w[a * 5 + i] >= S(-1) && w[a * 5 + i] <= S(1));
  }
  assert_int_equal(out[100], S(9));
  assert_int_equal(idra_behavior_profiles(&fx.b, &bank, 3, out), IDRA_EINVAL);
  idra_primitives_params p3 = {IDRA_PRIMITIVE_GAUSSIAN, 3, 50, S(6.7)};
  assert_int_equal(idra_primitives_init(&bank, &p3, &fx.arena), IDRA_OK);
  assert_int_equal(idra_behavior_profiles(&fx.b, &bank, m, out), IDRA_EINVAL);
}

static void bad_parameters_states_and_arenas_are_refused(void **state) {
  (void)state;
  idra_arena a;
  idra_behavior b;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_behavior_params good = idra_behavior_default_params(4, 5, 25, 64);
  idra_behavior_params bad[9];
  for (int i = 0; i < 9; i++) bad[i] = good;
  bad[0].n_actuators = 0;
  bad[1].n_primitives = 0;
  bad[2].max_states = IDRA_BEHAVIOR_MAX_STATES + 1;
  bad[3].max_movements = 0;
  bad[4].epsilon = S(1.5);
  bad[5].explore = IDRA_EXPLORE_CAPPED;
  bad[5].capped_k = 0;
  bad[6].bonus = S(-0.1);
  bad[7].growth = S(-1);
  bad[8].discount = S(1);
  for (int i = 0; i < 9; i++) {
    assert_int_equal(idra_behavior_bytes(&bad[i]), 0);
    assert_int_equal(idra_behavior_init(&b, &bad[i], &a), IDRA_EINVAL);
  }
  assert_int_equal(idra_arena_init(&a, arena_buf, idra_behavior_bytes(&good) / 2), IDRA_OK);
  assert_int_equal(idra_behavior_init(&b, &good, &a), IDRA_ENOMEM);
  assert_int_equal(a.used, 0); /* nothing kept from a failed init */
  assert_int_equal(idra_arena_init(&a, arena_buf + 3, idra_behavior_bytes(&good)), IDRA_OK);
  assert_int_equal(idra_behavior_init(&b, &good, &a), IDRA_OK);
  idra_rng r;
  idra_rng_seed(&r, 1, 1);
  idra_behavior_choice c;
  assert_int_equal(idra_behavior_step(&b, 25, 0, &r, &c), IDRA_EINVAL);
  assert_int_equal(idra_behavior_step(&b, 24, 0, &r, &c), IDRA_OK);
  assert_null(idra_behavior_movement(&b, 1));
  uint32_t v = 7;
  assert_close(D(idra_behavior_cell(&b, 99, 0, &v)), 0, 0);
  assert_int_equal(v, 0);
}

static void presets_have_their_documented_values(void **state) {
  (void)state;
  const idra_motor_preset *t = idra_motor_preset_get(IDRA_PRESET_THESIS);
  const idra_motor_preset *f = idra_motor_preset_get(IDRA_PRESET_FAITHFUL);
  const idra_motor_preset *b = idra_motor_preset_get(IDRA_PRESET_BEST);
  assert_null(idra_motor_preset_get(IDRA_PRESET_COUNT));
  assert_string_equal(t->name, "thesis");
  assert_true(t->state_source == IDRA_STATE_IA && t->n_clusters == 100 && t->reward == IDRA_SIGNAL_RELEVANT &&
              t->cell_rule == IDRA_CELL_LATEST && t->explore == IDRA_EXPLORE_THESIS &&
              t->untried_order == IDRA_UNTRIED_FIRST && t->hebbian == IDRA_SIGNAL_RELEVANT);
  assert_string_equal(f->name, "faithful");
  assert_true(f->state_source == IDRA_STATE_IA && f->n_clusters == 25 && f->reward == IDRA_SIGNAL_RELEVANT &&
              f->cell_rule == IDRA_CELL_LATEST && f->explore == IDRA_EXPLORE_EPSILON &&
              f->untried_order == IDRA_UNTRIED_RANDOM && f->hebbian == IDRA_SIGNAL_PHYLOGENETIC &&
              f->epsilon == S(0.1));
  assert_string_equal(b->name, "best");
  assert_true(b->state_source == IDRA_STATE_JOINTS && b->n_clusters == 25 && b->reward == IDRA_SIGNAL_PHYLOGENETIC &&
              b->cell_rule == IDRA_CELL_MEAN && b->explore == IDRA_EXPLORE_COUNTED && b->capped_k == 5 &&
              b->growth == S(1) && b->bonus == S(0.1) && b->discount == S(0.3) &&
              b->untried_order == IDRA_UNTRIED_RANDOM && b->hebbian == IDRA_SIGNAL_RELEVANT &&
              b->select_threshold == S(0.8) && b->unrewarded == IDRA_UNREWARDED_ALWAYS);
  assert_true(t->discount == 0 && f->discount == 0); /* the thesis's cells keep the reward alone */
  assert_true(t->unrewarded == IDRA_UNREWARDED_SCHEDULE && f->unrewarded == IDRA_UNREWARDED_SCHEDULE);
  idra_behavior_params p = idra_behavior_default_params(4, 5, 25, 64);
  idra_behavior_apply_preset(&p, b);
  assert_true(p.explore == IDRA_EXPLORE_COUNTED && p.cell_rule == IDRA_CELL_MEAN && p.max_states == 25 &&
              p.discount == S(0.3) && p.bonus == S(0.1) && p.growth == S(1) &&
              p.unrewarded == IDRA_UNREWARDED_ALWAYS);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(the_previous_states_cell_gets_the_current_reward),
    cmocka_unit_test(running_mean_and_latest_values),
    cmocka_unit_test(thesis_rule_best_else_untried_else_new),
    cmocka_unit_test(appendix_d_tries_untried_movements_first),
    cmocka_unit_test(capped_explores_k_then_exploits),
    cmocka_unit_test(counted_tries_k_then_one_more_per_sqrt_visits),
    cmocka_unit_test(counted_stops_trying_once_a_cell_is_above_the_threshold),
    cmocka_unit_test(counted_never_rewrites_a_full_list),
    cmocka_unit_test(counted_draws_ties_between_equal_cells),
    cmocka_unit_test(counted_unrewarded_rows_try_at_every_visit),
    cmocka_unit_test(discount_blends_the_best_cell_of_the_state_reached),
    cmocka_unit_test(epsilon_explores_with_probability_epsilon),
    cmocka_unit_test(epsilon_never_exploits_a_cell_at_or_below_the_threshold),
    cmocka_unit_test(epsilon_leaves_a_good_cell_for_an_untried_then_a_new_movement),
    cmocka_unit_test(random_untried_spreads_first_untried_does_not),
    cmocka_unit_test(a_full_movement_list_replaces_the_least_visited),
    cmocka_unit_test(profiles_synthesize_every_actuator),
    cmocka_unit_test(bad_parameters_states_and_arenas_are_refused),
    cmocka_unit_test(presets_have_their_documented_values),
  };
  return cmocka_run_group_tests_name("behavior_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

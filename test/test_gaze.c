/* The experiment-1 gaze walk: each step against the thesis code evaluated in
 * double precision on the same three uniform draws, determinism by seed,
 * the step size against the relevant signal, clamping, and errors; the
 * returning walk (return_gain): the thesis walk when nothing is learned or
 * the instinct fires, the Metropolis step on its draws, and that it dwells
 * where the learned signal is high. */
#include "test_util.h"

#include "idra/gaze.h"
#include "idra/rng.h"

/* A box the walk never reaches in these runs: no clamping. */
static idra_gaze_params open_params(void) {
  idra_gaze_params p = idra_gaze_default_params();
  p.yaw_min = p.pitch_min = S(-1000);
  p.yaw_max = p.pitch_max = S(1000);
  return p;
}

static void defaults_are_the_thesis_constants(void **state) {
  (void)state;
  idra_gaze_params p = idra_gaze_default_params();
  assert_close(D(p.c1), 0.05, FIXED_LSB);
  assert_close(D(p.c2), 15, 0);
  assert_close(D(p.c3), 0.5, 0);
  assert_close(D(p.yaw_min), -2.0857, FIXED_LSB);
  assert_close(D(p.pitch_max), 0.5149, FIXED_LSB);
  /* delta = c3 / (c2 r + 2): 0.25 rad when nothing is relevant, 1/34 at 1. */
  const double r[] = {0, 0.1, 0.5, 1};
  for (int k = 0; k < 4; k++) assert_close(D(idra_gaze_delta(&p, S(r[k]))), 0.5 / (15 * r[k] + 2), PER_BUILD(2 * FIXED_LSB, 1e-7));
  /* The relevant signal is clamped to [0, 1]. */
  assert_true(idra_gaze_delta(&p, S(-3)) == idra_gaze_delta(&p, 0));
  assert_true(idra_gaze_delta(&p, S(4)) == idra_gaze_delta(&p, IDRA_ONE));
}

/* The thesis code, line by line, in double on the same draws. */
static void each_step_is_the_thesis_code(void **state) {
  (void)state;
  idra_gaze_params p = open_params();
  idra_gaze g;
  assert_int_equal(idra_gaze_init(&g, &p, 77), IDRA_OK);
  idra_rng twin = g.rng; /* the same stream, drawn here by hand */
  double yaw = 0, pitch = 0, worst = 0;
  for (int t = 0; t < 2000; t++) {
    double relevant = (t % 7) / 6.0;
    double u1 = D(idra_rng_uniform01(&twin)), u2 = D(idra_rng_uniform01(&twin)), u3 = D(idra_rng_uniform01(&twin));
    double delta = 0.5 / (relevant * 15 + 2);
    double amp = sqrt(-2.0 * log(u1 * (1 - 0.05) + 0.05)) * sin(2.0 * M_PI * u2);
    double angle = u3 * 2 * M_PI;
    yaw += delta * cos(angle) * amp;
    pitch += delta * sin(angle) * amp;
    idra_s gy, gp;
    assert_int_equal(idra_gaze_step(&g, S(relevant), &gy, &gp), IDRA_OK);
    /* Compare the step, so the fixed build's rounding does not accumulate. */
    worst = fmax(worst, fmax(fabs(D(gy) - yaw), fabs(D(gp) - pitch)));
    yaw = D(gy);
    pitch = D(gp);
  }
  print_message("  largest per-step difference from the double-precision thesis code: %.2e rad\n", worst);
  assert_true(worst < PER_BUILD(3e-4, 1e-5));
}

static void same_seed_same_walk(void **state) {
  (void)state;
  idra_gaze_params p = idra_gaze_default_params();
  idra_gaze a, b, c;
  assert_int_equal(idra_gaze_init(&a, &p, 5), IDRA_OK);
  assert_int_equal(idra_gaze_init(&b, &p, 5), IDRA_OK);
  assert_int_equal(idra_gaze_init(&c, &p, 6), IDRA_OK);
  int differ = 0;
  for (int t = 0; t < 1000; t++) {
    idra_s r = S((t % 10) / 9.0), ay, ap, by, bp, cy, cp;
    assert_int_equal(idra_gaze_step(&a, r, &ay, &ap), IDRA_OK);
    assert_int_equal(idra_gaze_step(&b, r, &by, &bp), IDRA_OK);
    assert_int_equal(idra_gaze_step(&c, r, &cy, &cp), IDRA_OK);
    assert_true(ay == by && ap == bp);
    differ += ay != cy || ap != cp;
  }
  assert_true(differ > 990);
}

/* E|amp| = E[sqrt(-2 ln x)] * E|sin 2 pi u| with x ~ U[c1, 1). */
static double mean_abs_amp(double c1) {
  double sum = 0;
  const int n = 200000;
  for (int i = 0; i < n; i++) {
    double x = c1 + (1 - c1) * (i + 0.5) / n;
    sum += sqrt(-2 * log(x));
  }
  return sum / n * 2 / M_PI;
}

static void step_shrinks_as_the_signal_grows(void **state) {
  (void)state;
  idra_gaze_params p = open_params();
  const double want_amp = mean_abs_amp(0.05);
  const double relevant[] = {0, 0.3, 1};
  double mean_step[3];
  for (int k = 0; k < 3; k++) {
    idra_gaze g;
    assert_int_equal(idra_gaze_init(&g, &p, 100 + (uint64_t)k), IDRA_OK);
    double sum = 0, sum_dy = 0;
    const int n = 20000;
    idra_s y0 = g.yaw, p0 = g.pitch;
    for (int t = 0; t < n; t++) {
      idra_s y, pt;
      assert_int_equal(idra_gaze_step(&g, S(relevant[k]), &y, &pt), IDRA_OK);
      double dy = D(y) - D(y0), dp = D(pt) - D(p0);
      sum += sqrt(dy * dy + dp * dp);
      sum_dy += dy;
      y0 = y, p0 = pt;
    }
    mean_step[k] = sum / n;
    double delta = 0.5 / (15 * relevant[k] + 2);
    print_message("  relevant %.1f: mean step %.5f rad, expected delta * E|amp| = %.5f\n", relevant[k], mean_step[k],
                  delta * want_amp);
    assert_close(mean_step[k], delta * want_amp, 0.03 * delta * want_amp);
    assert_true(fabs(sum_dy / n) < 0.03 * delta); /* no drift */
  }
  assert_close(mean_step[0] / mean_step[2], 17.0 / 2.0, 0.5);
  assert_true(mean_step[0] > mean_step[1] && mean_step[1] > mean_step[2]);
}

static void targets_stay_in_the_box(void **state) {
  (void)state;
  idra_gaze_params p = idra_gaze_default_params();
  p.yaw_min = S(-0.3), p.yaw_max = S(0.2), p.pitch_min = S(-0.1), p.pitch_max = S(0.15);
  p.yaw0 = S(5), p.pitch0 = S(-5); /* outside: clamped at init */
  idra_gaze g;
  assert_int_equal(idra_gaze_init(&g, &p, 9), IDRA_OK);
  assert_true(g.yaw == p.yaw_max && g.pitch == p.pitch_min);
  int at_bound = 0;
  for (int t = 0; t < 3000; t++) {
    idra_s y, pt;
    assert_int_equal(idra_gaze_step(&g, 0, &y, &pt), IDRA_OK);
    assert_true(y >= p.yaw_min && y <= p.yaw_max && pt >= p.pitch_min && pt <= p.pitch_max);
    assert_true(y == g.yaw && pt == g.pitch);
    at_bound += y == p.yaw_min || y == p.yaw_max || pt == p.pitch_min || pt == p.pitch_max;
  }
  assert_true(at_bound > 100); /* steps of ~0.2 rad in a 0.5 x 0.25 rad box hit the walls */
  idra_gaze_set(&g, S(-9), S(0.1));
  assert_true(g.yaw == p.yaw_min && g.pitch == S(0.1));
  idra_gaze_set(NULL, 0, 0); /* ignored */
  /* A degenerate box pins the gaze. */
  p.yaw_min = p.yaw_max = S(0.1);
  p.pitch_min = p.pitch_max = 0;
  assert_int_equal(idra_gaze_init(&g, &p, 1), IDRA_OK);
  idra_s y, pt;
  assert_int_equal(idra_gaze_step(&g, 0, &y, &pt), IDRA_OK);
  assert_true(y == S(0.1) && pt == 0);
}

static void bad_parameters_are_refused(void **state) {
  (void)state;
  idra_gaze g;
  idra_gaze_params good = idra_gaze_default_params(), bad[6];
  for (int i = 0; i < 6; i++) bad[i] = good;
  bad[0].c1 = S(1);
  bad[1].c2 = S(-1);
  bad[2].c3 = S(-0.5);
  bad[3].yaw_min = S(1), bad[3].yaw_max = S(0);
  bad[4].pitch_min = S(1), bad[4].pitch_max = S(0);
  bad[5].return_gain = S(-1);
  for (int i = 0; i < 6; i++) assert_int_equal(idra_gaze_init(&g, &bad[i], 0), IDRA_EINVAL);
  assert_int_equal(idra_gaze_init(NULL, &good, 0), IDRA_EINVAL);
  assert_int_equal(idra_gaze_init(&g, NULL, 0), IDRA_EINVAL);
  assert_int_equal(idra_gaze_init(&g, &good, 0), IDRA_OK);
  idra_s y;
  assert_int_equal(idra_gaze_step(&g, 0, &y, NULL), IDRA_EINVAL);
  assert_int_equal(idra_gaze_step(NULL, 0, &y, &y), IDRA_EINVAL);
  assert_int_equal(idra_gaze_step_goal(&g, 0, 0, 0, NULL, &y), IDRA_EINVAL);
}

/* A learned signal over the (yaw, pitch) plane: a disk of radius 0.1 rad
 * at (0.3, -0.2) where it is `level`, nothing elsewhere. */
static idra_s disk_signal(idra_s yaw, idra_s pitch, double level) {
  double dy = D(yaw) - 0.3, dp = D(pitch) + 0.2;
  return dy * dy + dp * dp < 0.01 ? S(level) : 0;
}

/* The returning walk draws and moves exactly as the thesis walk with
 * nothing learned (case 0), with the instinct firing at every view (1), and
 * with it firing every 100 steps when return_after is 150 (2); with
 * return_after 50 (3) it returns and differs. */
static void returning_walk_is_the_thesis_walk_without_a_learned_goal(void **state) {
  (void)state;
  idra_gaze_params p = idra_gaze_default_params();
  for (int c = 0; c < 4; c++) {
    idra_gaze_params q = p;
    q.return_gain = S(3);
    q.return_after = c == 3 ? 50 : 150;
    idra_gaze thesis, returning;
    assert_int_equal(idra_gaze_init(&thesis, &p, 11), IDRA_OK);
    assert_int_equal(idra_gaze_init(&returning, &q, 11), IDRA_OK);
    int differ = 0;
    for (int t = 0; t < 3000; t++) {
      idra_s r = S((t % 5) / 4.0), learned = c ? disk_signal(returning.yaw, returning.pitch, 0.9) : 0;
      idra_s instinct = c == 1 || (c >= 2 && t % 100 == 0) ? S(0.2) : 0;
      idra_s ty, tp, ry, rp;
      assert_int_equal(idra_gaze_step(&thesis, r, &ty, &tp), IDRA_OK);
      assert_int_equal(idra_gaze_step_goal(&returning, r, learned, instinct, &ry, &rp), IDRA_OK);
      differ += ty != ry || tp != rp;
    }
    if (c < 3) assert_int_equal(differ, 0);
    else assert_true(differ > 0);
  }
}

/* One step by hand: a view of lower learned signal is kept when u0 <
 * exp(g (l - l_kept)), else the walk steps from the kept view with the
 * kept view's step scale. */
static void lower_view_is_kept_with_the_metropolis_probability(void **state) {
  (void)state;
  idra_gaze_params p = open_params();
  p.return_gain = S(2);
  int kept = 0, returned = 0;
  for (uint64_t seed = 0; seed < 400; seed++) {
    idra_gaze g;
    assert_int_equal(idra_gaze_init(&g, &p, seed), IDRA_OK);
    idra_s start_yaw = g.yaw, start_pitch = g.pitch, y0, p0, y1, p1;
    assert_int_equal(idra_gaze_step_goal(&g, S(0.8), S(0.8), 0, &y0, &p0), IDRA_OK); /* keeps the start view */
    idra_rng twin = g.rng;
    idra_s u0 = idra_rng_uniform01(&twin);
    int keep = D(u0) < exp(2 * (0.1 - 0.8));
    assert_int_equal(idra_gaze_step_goal(&g, S(0.1), S(0.1), 0, &y1, &p1), IDRA_OK);
    /* kept: the step left (y0, p0) at its own scale; returned: it left the
     * start view again, at the start view's scale */
    double scale = keep ? 0.5 / (15 * 0.1 + 2) : 0.5 / (15 * 0.8 + 2);
    assert_close(D(g.delta), scale, PER_BUILD(2 * FIXED_LSB, 1e-7));
    if (keep) assert_true(g.kept_yaw == y0 && g.kept_pitch == p0);
    else assert_true(g.kept_yaw == start_yaw && g.kept_pitch == start_pitch);
    if (keep) kept++;
    else returned++;
    (void)y1, (void)p1;
  }
  /* exp(-1.4) = 0.247 of 400 */
  print_message("  kept %d, returned %d of 400\n", kept, returned);
  assert_true(kept > 60 && kept < 140 && returned > 260);
}

/* On a learned disk the returning walk stays; the thesis walk, whose step
 * only shrinks there, leaves at the first view off the disk. */
static void returning_walk_dwells_where_the_learned_signal_is(void **state) {
  (void)state;
  double share[2];
  for (int k = 0; k < 2; k++) {
    idra_gaze_params p = idra_gaze_default_params();
    p.yaw_min = S(-1.1), p.yaw_max = S(1.1), p.pitch_min = S(-0.6), p.pitch_max = S(0.5);
    p.return_gain = k ? S(3) : 0;
    int inside = 0, steps = 0;
    for (uint64_t seed = 0; seed < 20; seed++) {
      idra_gaze g;
      assert_int_equal(idra_gaze_init(&g, &p, seed), IDRA_OK);
      idra_s learned = 0, yaw, pitch;
      for (int t = 0; t < 2000; t++) {
        assert_int_equal(idra_gaze_step_goal(&g, learned, learned, 0, &yaw, &pitch), IDRA_OK);
        learned = disk_signal(yaw, pitch, 0.9);
        inside += learned > 0;
        steps++;
      }
    }
    share[k] = (double)inside / steps;
  }
  print_message("  share of steps on the disk: thesis walk %.4f, returning walk %.4f\n", share[0], share[1]);
  assert_true(share[1] > 3 * share[0]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(defaults_are_the_thesis_constants),
    cmocka_unit_test(each_step_is_the_thesis_code),
    cmocka_unit_test(same_seed_same_walk),
    cmocka_unit_test(step_shrinks_as_the_signal_grows),
    cmocka_unit_test(targets_stay_in_the_box),
    cmocka_unit_test(bad_parameters_are_refused),
    cmocka_unit_test(returning_walk_is_the_thesis_walk_without_a_learned_goal),
    cmocka_unit_test(lower_view_is_kept_with_the_metropolis_probability),
    cmocka_unit_test(returning_walk_dwells_where_the_learned_signal_is),
  };
  return cmocka_run_group_tests_name("gaze_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

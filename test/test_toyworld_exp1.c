/* The experiment-1 toy world, and the measurement groundwork for the
 * synthetic experiment 1: views rendered along the gaze walk of §5.1.3 go
 * through logpolar_gray/logpolar_saturation and the saturation_fraction
 * instinct, and the phylogenetic signal is summarised on board A (black
 * shapes: must be 0) and board B (colour stars: high when a star is at the
 * fovea). This checks the instinct design of DESIGN.md §7 (log-polar share
 * x 16) before any Intentional Module exists: the walk, driven by the
 * phylogenetic signal alone (what the relevant signal is before anything is
 * learned), already dwells on the colour stars. */
#include "test_util.h"

#include <stdlib.h>

#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/phylogenetic.h"
#include "toy_walk.h"
#include "toyworld_exp1.h"

static _Alignas(16) uint8_t arena_buf[64 * 1024];
static uint8_t view[TOY_VIEW_W * TOY_VIEW_H * 3];
static idra_s gray[1024], sat[1024];

/* Is board point (bx, by) (px) on the board? */
static int on_board(const toy_world *w, double bx, double by) {
  return fabs(bx) <= w->canvas_w / 2.0 && fabs(by) <= w->canvas_h / 2.0;
}

static void geometry_follows_design(void **state) {
  (void)state;
  toy_world w;
  assert_int_equal(toy_world_init(&w, TOY_BOARD_A), 0);
  /* DESIGN.md §6 / exp1.ini: the board is 4 x 3.7 views at 1.5 m, shapes 1/3 of the view height. */
  assert_close(w.f, 80 / tan(60.9 / 2 * M_PI / 180), 1e-6);
  assert_close(w.px_per_m, w.f / 1.5, 1e-9);
  assert_close((double)w.canvas_w / TOY_VIEW_W, 4.0, 0.01);
  assert_close((double)w.canvas_h / TOY_VIEW_H, 3.7, 0.01);
  assert_close(w.shapes[0].size / TOY_VIEW_H, 1 / 3.0, 0.005);
  assert_int_equal(w.count, 5);
  /* Straight ahead: the axis meets the board centre's column, a little below
   * its centre (CameraTop is tilted 1.2 deg down). */
  double bx, by;
  toy_world_view_centre(&w, 0, 0, &bx, &by);
  assert_true(fabs(bx) < 1e-9 && by < 0 && by > -5);
  /* Yaw > 0 turns left, pitch > 0 looks down (NAO). */
  toy_world_view_centre(&w, 0.3, 0.2, &bx, &by);
  assert_true(bx < 0 && by < 0);
  /* nao_sim.ini's gaze box keeps the view centre on the board: its corners
   * and edge midpoints (the farthest points it reaches). */
  const double yaws[3] = {TOY_YAW_MIN, 0, TOY_YAW_MAX}, pitches[3] = {TOY_PITCH_MIN, 0, TOY_PITCH_MAX};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      toy_world_view_centre(&w, yaws[i], pitches[j], &bx, &by);
      assert_true(on_board(&w, bx, by));
    }
  /* Every shape is on the board, reachable within the gaze box, more than two
   * fovea radii from the others (at most one shape at the fovea), and
   * toy_world_look_at inverts toy_world_view_centre. */
  for (int i = 0; i < w.count; i++) {
    assert_true(on_board(&w, w.shapes[i].cx, w.shapes[i].cy));
    double yaw, pitch;
    toy_world_look_at(&w, w.shapes[i].cx, w.shapes[i].cy, &yaw, &pitch);
    assert_true(yaw > TOY_YAW_MIN && yaw < TOY_YAW_MAX && pitch > TOY_PITCH_MIN && pitch < TOY_PITCH_MAX);
    toy_world_view_centre(&w, yaw, pitch, &bx, &by);
    assert_close(bx, w.shapes[i].cx, 1e-6);
    assert_close(by, w.shapes[i].cy, 1e-6);
    for (int j = 0; j < i; j++)
      assert_true(hypot(w.shapes[i].cx - w.shapes[j].cx, w.shapes[i].cy - w.shapes[j].cy) > 2 * TOY_FOVEA_RADIUS);
  }
  toy_world_free(&w);
  assert_int_equal(toy_world_init(&w, TOY_BOARD_B), 0);
  assert_int_equal(w.count, 3);
  for (int i = 0; i < 3; i++) assert_int_equal(w.shapes[i].kind, SIM_SHAPE_STAR);
  toy_world_free(&w);
}

static int is_wall_or_board(const uint8_t *c) {
  return (c[0] == 255 && c[1] == 255 && c[2] == 255) ||
         (c[0] == TOY_WALL_GREY && c[1] == TOY_WALL_GREY && c[2] == TOY_WALL_GREY);
}

static void views_show_what_the_gaze_points_at(void **state) {
  (void)state;
  for (int b = 0; b < 2; b++) {
    toy_world w;
    assert_int_equal(toy_world_init(&w, (toy_board_kind)b), 0);
    for (int k = 0; k < w.count; k++) {
      double yaw, pitch;
      toy_world_look_at(&w, w.shapes[k].cx, w.shapes[k].cy, &yaw, &pitch);
      assert_int_equal(toy_world_fovea_shape(&w, yaw, pitch), k);
      toy_world_render(&w, yaw, pitch, view);
      /* The shape's centre is at the image centre, in its colour; 1.2 shape
       * radii to the side is the white board or the grey wall (never
       * another shape: they are more than a view's half width apart). */
      const uint8_t *c = view + 3 * (TOY_VIEW_H / 2 * TOY_VIEW_W + TOY_VIEW_W / 2);
      assert_memory_equal(c, w.shapes[k].rgb, 3);
      assert_true(is_wall_or_board(c + 3 * (int)(0.6 * w.shapes[k].size)));
      /* The fovea radius is in image pixels: turning the head by 2 px less
       * than it keeps the shape at the fovea, by 2 px more does not. */
      assert_int_equal(toy_world_fovea_shape(&w, yaw + (TOY_FOVEA_RADIUS - 2) / w.f, pitch), k);
      assert_int_equal(toy_world_fovea_shape(&w, yaw + (TOY_FOVEA_RADIUS + 2) / w.f, pitch), -1);
      assert_int_equal(toy_world_fovea_shape(&w, yaw, pitch - (TOY_FOVEA_RADIUS + 2) / w.f), -1);
    }
    /* The shape moves with the gaze: yaw to the left moves the view left, so
     * the shape appears further right in the image. */
    double yaw, pitch;
    toy_world_look_at(&w, w.shapes[0].cx, w.shapes[0].cy, &yaw, &pitch);
    toy_world_render(&w, yaw + 10 / w.f, pitch, view);
    const uint8_t *right = view + 3 * (TOY_VIEW_H / 2 * TOY_VIEW_W + TOY_VIEW_W / 2 + 10);
    assert_memory_equal(right, w.shapes[0].rgb, 3);
    /* The gaze box's top-left corner: the view centre is on the board, the
     * image's top-left corner shows the grey wall beyond it (as the simulator). */
    toy_world_render(&w, TOY_YAW_MAX, TOY_PITCH_MIN, view);
    const uint8_t *mid = view + 3 * (TOY_VIEW_H / 2 * TOY_VIEW_W + TOY_VIEW_W / 2);
    assert_true(mid[0] == 255 && view[0] == TOY_WALL_GREY);
    toy_world_free(&w);
  }
}

/* One step of the experiment-1 front end on the current gaze. */
typedef struct front_end {
  idra_logpolar lp;
  idra_phylogenetic phylo;
} front_end;

static void front_end_init(front_end *fe) {
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  idra_logpolar_params lpp = idra_logpolar_default_params(TOY_VIEW_W, TOY_VIEW_H);
  assert_int_equal(idra_logpolar_init(&fe->lp, &lpp, &a), IDRA_OK);
  idra_phylogenetic_params pp = idra_phylogenetic_default_params();
  assert_int_equal(idra_phylogenetic_init(&fe->phylo, &pp), IDRA_OK);
}

static idra_s front_end_step(front_end *fe, const toy_world *w, double yaw, double pitch) {
  toy_world_render(w, yaw, pitch, view);
  idra_image img = idra_image_packed(view, TOY_VIEW_W, TOY_VIEW_H, IDRA_PIXEL_RGB8);
  assert_int_equal(idra_logpolar_gray_saturation(&fe->lp, &img, gray, sat), IDRA_OK);
  idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0}};
  views[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){gray, 1024};
  views[IDRA_FILTER_LOGPOLAR_SATURATION] = (idra_filter_view){sat, 1024};
  idra_s signal;
  assert_int_equal(idra_phylogenetic_step(&fe->phylo, views, &signal), IDRA_OK);
  return signal;
}

/* The walk of eq. 5.1 in nao_sim.ini's gaze box. */
typedef struct walk_stats {
  int steps, at_fovea;
  double sum_fovea, sum_else, max_all, above_gate;
} walk_stats;

/* The gaze walk with relevant = this step's phylogenetic signal (thesis: the
 * previous step's relevant signal sets this step's move). */
static walk_stats walk(front_end *fe, const toy_world *w, uint64_t seed, int steps) {
  idra_gaze g;
  idra_gaze_params gp = toy_gaze_params();
  assert_int_equal(idra_gaze_init(&g, &gp, seed), IDRA_OK);
  walk_stats st = {0};
  idra_s relevant = 0, yaw = g.yaw, pitch = g.pitch;
  for (int t = 0; t < steps; t++) {
    assert_int_equal(idra_gaze_step(&g, relevant, &yaw, &pitch), IDRA_OK);
    idra_s phylo = front_end_step(fe, w, D(yaw), D(pitch));
    int fovea = toy_world_fovea_shape(w, D(yaw), D(pitch)) >= 0;
    st.steps++;
    st.at_fovea += fovea;
    if (fovea)
      st.sum_fovea += D(phylo);
    else
      st.sum_else += D(phylo);
    st.max_all = fmax(st.max_all, D(phylo));
    st.above_gate += D(phylo) > 0.6;
    relevant = phylo;
  }
  return st;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void phylogenetic_signal_on_boards_a_and_b(void **state) {
  (void)state;
  front_end fe;
  front_end_init(&fe);
  toy_world a, b;
  assert_int_equal(toy_world_init(&a, TOY_BOARD_A), 0);
  assert_int_equal(toy_world_init(&b, TOY_BOARD_B), 0);

  /* Random gazes on board B, half of them near a star: the instinct against
   * the distance from the view centre to the nearest star's centre. */
  idra_rng r;
  idra_rng_seed(&r, 99, 4);
  enum { BINS = 8 };
  const double bin_px = 5; /* 0-5, 5-10, ..., 35-40 px, then the rest */
  int n_bin[BINS + 1] = {0}, gate_bin[BINS + 1] = {0};
  double s_bin[BINS + 1] = {0};
  int n_fov = 0, gate_fov = 0;
  double s_fov = 0;
  for (int i = 0; i < 4000; i++) {
    double yaw = TOY_YAW_MIN + (TOY_YAW_MAX - TOY_YAW_MIN) * D(idra_rng_uniform01(&r));
    double pitch = TOY_PITCH_MIN + (TOY_PITCH_MAX - TOY_PITCH_MIN) * D(idra_rng_uniform01(&r));
    if (i % 2) {
      const sim_shape *s = &b.shapes[idra_rng_below(&r, (uint32_t)b.count)];
      double rr = 40 * sqrt(D(idra_rng_uniform01(&r))), ang = 2 * M_PI * D(idra_rng_uniform01(&r));
      toy_world_look_at(&b, s->cx + rr * cos(ang), s->cy + rr * sin(ang), &yaw, &pitch);
    }
    double phylo = D(front_end_step(&fe, &b, yaw, pitch)), bx, by, d = 1e9;
    toy_world_view_centre(&b, yaw, pitch, &bx, &by);
    for (int k = 0; k < b.count; k++) d = fmin(d, hypot(b.shapes[k].cx - bx, b.shapes[k].cy - by));
    int bin = d < BINS * bin_px ? (int)(d / bin_px) : BINS;
    n_bin[bin]++, s_bin[bin] += phylo, gate_bin[bin] += phylo > 0.6;
    if (toy_world_fovea_shape(&b, yaw, pitch) >= 0) n_fov++, s_fov += phylo, gate_fov += phylo > 0.6;
  }
  print_message("  board B, random gazes: phylogenetic signal by distance of the nearest star centre (px):\n");
  for (int k = 0; k <= BINS; k++)
    print_message("    %s%2.0f-%2.0f: n %4d, mean %.3f, > 0.6 in %5.1f%%\n", k == BINS ? ">" : " ", k * bin_px,
                  k == BINS ? 999 : (k + 1) * bin_px, n_bin[k], n_bin[k] ? s_bin[k] / n_bin[k] : 0.0,
                  n_bin[k] ? 100.0 * gate_bin[k] / n_bin[k] : 0.0);
  print_message("    at the fovea (< %.1f px): n %d, mean %.3f, > 0.6 in %.1f%%\n", TOY_FOVEA_RADIUS, n_fov, s_fov / n_fov,
                100.0 * gate_fov / n_fov);
  /* A star under the view centre saturates the instinct; at the fovea (26 px
   * in the image, more than the star's 20 px radius seen straight on) it
   * still counts for much, less than straight on because a star to the side
   * is farther and foreshortened (the simulator's flat wall: a star at
   * yaw 0.9 rad is 2.4 m away); a star beyond 40 px counts for little. */
  assert_true(s_bin[0] / n_bin[0] > 0.99 && s_bin[1] / n_bin[1] > 0.99);
  assert_true(s_fov / n_fov > 0.5 && (double)gate_fov / n_fov > 0.33);
  assert_true(s_bin[BINS] / n_bin[BINS] < 0.1);

  /* The walk, seeds 0-4, 1,000 steps per board (a thesis phase). */
  print_message("  seed | A: max phylo | B: at fovea walk / baseline = ratio | mean phylo fovea / else | > 0.6\n");
  double ratios[5];
  for (uint64_t seed = 0; seed < 5; seed++) {
    walk_stats sa = walk(&fe, &a, seed, 1000), sb = walk(&fe, &b, seed, 1000);
    double base = toy_walk_share(&b, -1, seed + 1000, 100000);
    double share = (double)sb.at_fovea / sb.steps;
    ratios[seed] = share / base;
    print_message("  %4d | %12.4f | %6.3f / %6.4f = %5.1f | %5.3f / %5.3f | %5.1f%%\n", (int)seed, sa.max_all, share, base,
                  ratios[seed], sb.at_fovea ? sb.sum_fovea / sb.at_fovea : 0.0,
                  sb.sum_else / (sb.steps - sb.at_fovea), 100.0 * sb.above_gate / sb.steps);
    /* Board A: black shapes on white have no saturation at all. */
    assert_true(sa.max_all == 0);
    assert_true(sb.max_all == 1.0);
    assert_true(sb.at_fovea > 0);
  }
  qsort(ratios, 5, sizeof ratios[0], cmp_double);
  print_message("  board B dwell on the colour stars, walk driven by the instinct alone: median %.1fx the relevant-0 walk\n",
                ratios[2]);
  assert_true(ratios[2] > 2.0);
  toy_world_free(&a);
  toy_world_free(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(geometry_follows_design),
    cmocka_unit_test(views_show_what_the_gaze_points_at),
    cmocka_unit_test(phylogenetic_signal_on_boards_a_and_b),
  };
  return cmocka_run_group_tests_name("toyworld_exp1_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

/* The variant suite of experiment 1 (issue 13) on the toy world: for every
 * variant scene of config/scenes/variants/split.ini of one split, the
 * synthetic experiment 1 of test/exp1_rig (ICA on 2,000 views of board A,
 * then phases A, B, A of 1,000 steps, R2's baseline a 100,000-step
 * relevant = 0 walk on the variant's own board A) for seeds 0-4, with the
 * variant's target kind as "the star" and R4 over board A's other shapes.
 * The simulator suite runs the same scenes through idra-sim; this one needs
 * neither ODE nor OSMesa and takes minutes, not hours. A seed's training
 * depends only on the feed, the seed and board A, so variants whose board A
 * equals an earlier one's (other targets and colours on the thesis's board
 * A, the moved pairs) run their phases from that variant's saved trainings:
 * the same bits as training again (test_experiment1_synthetic goes through
 * the same save and load), a third less time.
 *
 * Usage: test_experiment1_variants SOURCE_ROOT SPLIT (development or
 * held-out; meson runs the two splits as two tests in parallel). Prints one
 * row per variant (medians over the seeds, min-max) and the medians of the
 * per-variant medians over the split. Asserted for every variant and seed:
 * no categories in phase 1, phylogenetic ~ 0 on board A, categories in
 * phase 2; over the held-out split: the targets below. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "exp1_rig.h"
#include "idra/im.h"
#include "ini_values.h"
#include "scene.h"

/* The feed under test, in one place. These values must equal
 * config/robots/nao_sim.ini's [filter spectrum] and
 * config/nets/exp1_spectrum.ini's [module im1], which the simulator suite runs. */
static exp1_feed toy_feed_default(void) {
  exp1_feed f;
  memset(&f, 0, sizeof f);
  f.filter = IDRA_FILTER_LOGPOLAR_SPECTRUM; /* inputs = spectrum */
  /* nao_sim.ini [filter spectrum] */
  f.spectrum = idra_lpspectrum_default_params(TOY_VIEW_W, TOY_VIEW_H);
  f.spectrum.geometry.rings = 32;
  f.spectrum.geometry.wedges = 32;
  f.spectrum.sigma = IDRA_C(3.0);
  f.spectrum.harmonics = 9;
  f.spectrum.gain = IDRA_C(10.0);
  f.spectrum.channel = IDRA_SPECTRUM_MIN_RGB;
  f.spectrum.recentre = IDRA_C(30.0);
  f.spectrum.size_rings = 24;
  f.spectrum.size_inside = 18;
  f.spectrum.affine_max = IDRA_ONE;
  /* exp1_spectrum.ini [module im1] (train_samples = 2000 is the rig's EXP1_TRAIN_VIEWS) */
  f.im = idra_im_default_params(0);
  f.im.ica.max_components = 32;
  f.im.ica.max_iter = 200;
  f.im.ica.tol = IDRA_ICA_FRAC(1e-5);
  f.im.ica.eig_threshold = IDRA_ICA_FRAC(1e-4);
  f.im.ica.method = IDRA_ICA_SYMMETRIC;
  f.im.normalise = IDRA_IM_NORM_L2;
  f.im.kmeans.max_clusters = 128;
  f.im.kmeans.threshold = IDRA_C(0.3);
  f.im.kmeans.metric = IDRA_KMEANS_EUCLIDEAN;
  f.im.kmeans.activation = IDRA_KMEANS_GAUSSIAN;
  f.im.kmeans.width = IDRA_C(0.4);
  f.im.kmeans.min_centroid_distance = 0;
  f.im.kmeans.max_points = 0;
  f.im.creation_gate = IDRA_C(0.6);
  f.im.ontogenetic.learning_rate = IDRA_C(0.1);
  f.im.ontogenetic.fix_threshold = IDRA_C(0.8);
  f.im.hebbian = IDRA_SIGNAL_RELEVANT;
  /* exp1_spectrum.ini [behavior gaze] */
  f.return_gain = IDRA_C(3.0);
  f.return_after = 20;
  return f;
}

/* Targets over the held-out split (median of the per-variant medians). */
#define HELD_OUT_R1_MIN 4.0
#define HELD_OUT_R2_MIN 1.5
#define HELD_OUT_R3_MIN 1.5
/* "Phylogenetic ~ 0 on board A", as test_experiment1_synthetic. */
#define BOARD_A_PHYLO_MAX 0.01

enum { SEEDS = 5, MAX_VARIANTS = 64, N_METRICS = 4, VIEW_CHECKS = 300 };

static const char *source_root, *split_name;

/* One [variant NAME] section of split.ini. */
typedef struct variant {
  const char *name, *scene, *split, *klass, *target_name;
  sim_shape_kind target;
} variant;

/* Reads the source tree's config/scenes/variants/split.ini into v (strings
 * point into doc). Returns the count; fails the test on any error. */
static int read_split(ini_doc *doc, variant *v) {
  char path[1024];
  snprintf(path, sizeof path, "%s/config/scenes/variants/split.ini", source_root);
  ini_errors errs = {0};
  int n = 0;
  if (ini_doc_load(doc, path, &errs) == 0) {
    ini_section *s;
    for (size_t i = 0; (s = ini_doc_nth(doc, "variant", i)) && n < MAX_VARIANTS; i++) {
      variant *x = &v[n++];
      x->name = s->name;
      ini_get_string(s, "scene", INI_REQUIRED, &x->scene, &errs);
      ini_get_string(s, "split", INI_REQUIRED, &x->split, &errs);
      ini_get_string(s, "class", INI_REQUIRED, &x->klass, &errs);
      if (ini_get_string(s, "target", INI_REQUIRED, &x->target_name, &errs) == 0 &&
          !sim_shape_kind_from_name(x->target_name, &x->target))
        ini_errorf(&errs, s->file, s->line, s, "target", "'%s' is not a shape kind", x->target_name);
    }
  } else {
    ini_errorf(&errs, path, 0, NULL, NULL, "cannot read");
  }
  ini_errors_print(&errs, stderr);
  int ok = errs.count == 0;
  ini_errors_free(&errs);
  assert_true(ok);
  return n;
}

/* Loads a scene and builds the toy worlds of its boards A and B. */
static void load_worlds(const char *path, toy_world *a, toy_world *b) {
  static sim_scene sc; /* large: not on the stack */
  assert_int_equal(sim_scene_load(path, &sc, stderr), 0);
  int ia = sim_scene_board(&sc, "A"), ib = sim_scene_board(&sc, "B");
  assert_true(ia >= 0 && ib >= 0);
  assert_int_equal(toy_world_from_scene(a, &sc, ia), 0);
  assert_int_equal(toy_world_from_scene(b, &sc, ib), 0);
  sim_scene_free(&sc);
}

/* Two toy worlds are equal and render alike. */
static void assert_same_world(const toy_world *x, const toy_world *y) {
  assert_true(toy_world_equal(x, y));
  static uint8_t vx[TOY_VIEW_W * TOY_VIEW_H * 3], vy[sizeof vx];
  const double gazes[3][2] = {{0, 0}, {TOY_YAW_MIN, TOY_PITCH_MAX}, {TOY_YAW_MAX, TOY_PITCH_MIN}};
  for (int g = 0; g < 3; g++) {
    toy_world_render(x, gazes[g][0], gazes[g][1], vx);
    toy_world_render(y, gazes[g][0], gazes[g][1], vy);
    assert_memory_equal(vx, vy, sizeof vx);
  }
}

/* toy_world_init's built-in thesis boards are exp1.ini's, and the thesis
 * variant is exp1.ini: the synthetic test and this suite see one scene. */
static void thesis_boards_match_scenes(void **state) {
  (void)state;
  char path[1024];
  const char *scenes[2] = {"config/scenes/exp1.ini", "config/scenes/variants/thesis.ini"};
  for (int s = 0; s < 2; s++) {
    snprintf(path, sizeof path, "%s/%s", source_root, scenes[s]);
    toy_world a, b, ta, tb;
    load_worlds(path, &a, &b);
    assert_int_equal(toy_world_init(&ta, TOY_BOARD_A), 0);
    assert_int_equal(toy_world_init(&tb, TOY_BOARD_B), 0);
    assert_same_world(&a, &ta);
    assert_same_world(&b, &tb);
    toy_world_free(&a), toy_world_free(&b), toy_world_free(&ta), toy_world_free(&tb);
  }
}

/* The one-colour blocks of toy_world_render give exactly the per-pixel
 * views on both boards of every variant of the split, at random gazes of
 * a box wider than the gaze box (so that views reach past the board and
 * rays run nearly parallel to the wall). */
static void views_match_per_pixel_path(void **state) {
  (void)state;
  char path[1024];
  static variant v[MAX_VARIANTS];
  ini_doc doc = {0};
  int n_all = read_split(&doc, v), boards = 0;
  static uint8_t fast[TOY_VIEW_W * TOY_VIEW_H * 3], ref[sizeof fast];
  srand(13);
  for (int i = 0; i < n_all; i++) {
    if (strcmp(v[i].split, split_name) != 0) continue;
    snprintf(path, sizeof path, "%s/config/scenes/variants/%s", source_root, v[i].scene);
    toy_world w[2];
    load_worlds(path, &w[0], &w[1]);
    for (int b = 0; b < 2; b++, boards++) {
      for (int g = 0; g < VIEW_CHECKS; g++) {
        double yaw = 1.2 * (TOY_YAW_MIN + (TOY_YAW_MAX - TOY_YAW_MIN) * rand() / (double)RAND_MAX);
        double pitch = 1.2 * (TOY_PITCH_MIN + (TOY_PITCH_MAX - TOY_PITCH_MIN) * rand() / (double)RAND_MAX);
        toy_world_render(&w[b], yaw, pitch, fast);
        toy_world_render_per_pixel(&w[b], yaw, pitch, ref);
        if (memcmp(fast, ref, sizeof fast) != 0)
          fail_msg("%s board %c: views differ at yaw %.6f pitch %.6f", v[i].name, "AB"[b], yaw, pitch);
      }
      toy_world_free(&w[b]);
    }
  }
  ini_doc_free(&doc);
  assert_true(boards > 0);
}

/* Every shape can be looked at within the gaze box and is then the one at
 * the fovea (what the metrics count). */
static int shapes_reachable(const toy_world *w) {
  for (int k = 0; k < w->count; k++) {
    double yaw, pitch;
    toy_world_look_at(w, w->shapes[k].cx, w->shapes[k].cy, &yaw, &pitch);
    if (!(yaw > TOY_YAW_MIN && yaw < TOY_YAW_MAX && pitch > TOY_PITCH_MIN && pitch < TOY_PITCH_MAX)) return 0;
    if (toy_world_fovea_shape(w, yaw, pitch) != k) return 0;
  }
  return 1;
}

/* "median (min-max)" of n values into buf. */
static const char *spread(char *buf, size_t cap, const double *v, int n) {
  double lo = v[0], hi = v[0];
  for (int i = 1; i < n; i++) lo = fmin(lo, v[i]), hi = fmax(hi, v[i]);
  snprintf(buf, cap, "%6.2f (%6.2f-%6.2f)", exp1_median(v, (size_t)n), lo, hi);
  return buf;
}

static double now_s(void) {
  struct timespec t;
  timespec_get(&t, TIME_UTC);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A variant's worlds and, when it trained them itself, its trainings. */
typedef struct variant_run {
  const char *name;
  toy_world a, b;
  int trained_by; /* index of the run whose trainings it uses (itself, or an earlier one with the same board A) */
  exp1_training training[SEEDS];
} variant_run;

static void variants_of_split(void **state) {
  (void)state;
  char path[1024];
  static variant v[MAX_VARIANTS];
  ini_doc doc = {0};
  int n_all = read_split(&doc, v);
  exp1_feed feed = toy_feed_default();
  static variant_run run[MAX_VARIANTS];
  static double med[MAX_VARIANTS][N_METRICS]; /* per-variant medians of R1-R4 */
  int n = 0, all_sane = 1;
  double t_all = now_s();
  print_message("  %s variants on the toy world (%s build), seeds 0-%d, logpolar_spectrum feed:\n", split_name,
                IDRA_SCALAR_NAME, SEEDS - 1);
  print_message("  %-24s %-11s %-20s %-8s | %-22s | %-22s | %-22s | %-22s | %-6s | %-22s | s\n", "variant", "split",
                "class", "target", "R1 median (min-max)", "R2", "R3", "R4", "sanity", "ICA trained on board A of");
  for (int i = 0; i < n_all; i++) {
    if (strcmp(v[i].split, split_name) != 0) continue;
    double t0 = now_s();
    variant_run *x = &run[n];
    snprintf(path, sizeof path, "%s/config/scenes/variants/%s", source_root, v[i].scene);
    load_worlds(path, &x->a, &x->b);
    int sane = shapes_reachable(&x->a) && shapes_reachable(&x->b);
    /* The trainings depend only on the feed, the seed and board A: a board A seen before reuses them. */
    x->trained_by = n;
    for (int j = 0; j < n && x->trained_by == n; j++)
      if (run[j].trained_by == j && toy_world_equal(&run[j].a, &x->a)) x->trained_by = j;
    double r[N_METRICS][SEEDS];
    for (int s = 0; s < SEEDS; s++) {
      if (x->trained_by == n) x->training[s] = exp1_train(&feed, (uint64_t)s, &x->a);
      exp1_seed_result res =
          exp1_run_phases(&feed, (uint64_t)s, &run[x->trained_by].training[s], &x->a, &x->b, v[i].target);
      sane &= res.m.categories_created[0] == 0;          /* nothing is relevant on the black board */
      sane &= res.max_phylogenetic_a < BOARD_A_PHYLO_MAX; /* phylogenetic ~ 0 in phases 1 and 3 */
      sane &= res.m.categories_created[1] > 0;            /* the colour shapes make categories */
      r[0][s] = res.m.r1, r[1][s] = res.m.r2, r[2][s] = res.m.r3, r[3][s] = res.m.r4;
    }
    char c[N_METRICS][48];
    for (int k = 0; k < N_METRICS; k++) {
      spread(c[k], sizeof c[k], r[k], SEEDS);
      med[n][k] = exp1_median(r[k], SEEDS);
    }
    print_message("  %-24s %-11s %-20s %-8s | %s | %s | %s | %s | %-6s | %-22s | %.0f\n", v[i].name, v[i].split,
                  v[i].klass, v[i].target_name, c[0], c[1], c[2], c[3], sane ? "ok" : "FAILED",
                  x->trained_by == n ? "its own" : run[x->trained_by].name, now_s() - t0);
    x->name = v[i].name;
    all_sane &= sane;
    if (x->trained_by != n) toy_world_free(&x->a); /* only boards A that others may share stay */
    toy_world_free(&x->b);
    n++;
  }
  assert_true(n > 0);
  double col[N_METRICS][MAX_VARIANTS], m[N_METRICS];
  char c[N_METRICS][48];
  for (int k = 0; k < N_METRICS; k++) {
    for (int i = 0; i < n; i++) col[k][i] = med[i][k];
    spread(c[k], sizeof c[k], col[k], n);
    m[k] = exp1_median(col[k], (size_t)n);
  }
  int held_out = strcmp(split_name, "held-out") == 0;
  int met = m[0] >= HELD_OUT_R1_MIN && m[1] >= HELD_OUT_R2_MIN && m[2] >= HELD_OUT_R3_MIN;
  print_message("  %-24s %-11s %-20s %-8s | %s | %s | %s | %s | %-6s | %-22s | %.0f\n", "median of the medians",
                split_name, "", "", c[0], c[1], c[2], c[3], all_sane ? "ok" : "FAILED", "", now_s() - t_all);
  print_message("  targets (held-out): R1 >= %.1f, R2 >= %.1f, R3 >= %.1f: %s%s\n", HELD_OUT_R1_MIN, HELD_OUT_R2_MIN,
                HELD_OUT_R3_MIN, met ? "met" : "MISSED", held_out ? "" : " (not asserted on the development split)");
  for (int i = 0; i < n; i++)
    if (run[i].trained_by == i) {
      toy_world_free(&run[i].a);
      for (int s = 0; s < SEEDS; s++) exp1_training_free(&run[i].training[s]);
    }
  ini_doc_free(&doc);
  assert_true(all_sane);
  if (held_out) {
    assert_true(m[0] >= HELD_OUT_R1_MIN);
    assert_true(m[1] >= HELD_OUT_R2_MIN);
    assert_true(m[2] >= HELD_OUT_R3_MIN);
  }
}

int main(int argc, char **argv) {
  if (argc != 3 || (strcmp(argv[2], "development") != 0 && strcmp(argv[2], "held-out") != 0)) {
    fprintf(stderr, "usage: %s SOURCE_ROOT development|held-out\n", argv[0]);
    return 2;
  }
  source_root = argv[1], split_name = argv[2];
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(thesis_boards_match_scenes),
    cmocka_unit_test(views_match_per_pixel_path),
    cmocka_unit_test(variants_of_split),
  };
  return cmocka_run_group_tests_name("experiment1_variants", tests, NULL, NULL);
}

#include "scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ini_repeat.h"
#include "ini_values.h"

/* Every key of the format goes through an ini_get_* getter, present or not,
 * so that ini_doc_report_unused knows what each section would accept. */

/* Section kinds that repeat under one header (any number of each). */
static const char *const repeated_kinds[] = {"shape", "phase", NULL};

/* The key's entry (already taken by a getter), for the line of a later diagnostic. */
static ini_entry *entry(ini_section *s, const char *key) { return ini_section_take(s, key); }

/* A number in (lo, hi]: the open lower end keeps 0 (or the lower bound)
 * out, which ini_get_real's closed ranges cannot. what and unit name the
 * quantity in the message. *out keeps its default when the key is absent
 * or bad. */
static int get_above(ini_section *s, const char *key, ini_presence p, double lo, double hi, const char *what,
                     const char *unit, double *out, ini_errors *errs) {
  double v = *out;
  if (ini_get_real(s, key, p, -HUGE_VAL, HUGE_VAL, &v, errs)) return -1;
  ini_entry *e = entry(s, key);
  if (!e) return 0;
  if (!(v > lo && v <= hi)) {
    ini_errorf(errs, e->file, e->line, s, key, "'%s' is not %s in (%g, %g] %s", e->value, what, lo, hi, unit);
    return -1;
  }
  *out = v;
  return 0;
}

/* Exactly n numbers (separated by spaces or commas) into out; what says what
 * they are in the message. Returns 1 when the key was given and valid, 0
 * when absent (out untouched), -1 when bad (reported). */
static int get_reals(ini_section *s, const char *key, ini_presence p, int n, const char *what, double *out,
                     ini_errors *errs) {
  double v[8];
  int count = 0;
  if (ini_get_real_list(s, key, p, v, n, &count, errs)) return -1;
  ini_entry *e = entry(s, key);
  if (!e) return 0;
  if (count != n) {
    ini_errorf(errs, e->file, e->line, s, key, "'%s' is not %s", e->value, what);
    return -1;
  }
  memcpy(out, v, (size_t)n * sizeof *v);
  return 1;
}

/* R G B in 0..255 (whole numbers). */
static int get_colour(ini_section *s, const char *key, uint8_t rgb[3], ini_errors *errs) {
  double v[3];
  int rc = get_reals(s, key, INI_OPTIONAL, 3, "R G B in 0..255", v, errs);
  if (rc <= 0) return rc;
  for (int i = 0; i < 3; i++)
    if (v[i] < 0 || v[i] > 255 || v[i] != floor(v[i])) {
      ini_entry *e = entry(s, key);
      ini_errorf(errs, e->file, e->line, s, key, "'%s' is not R G B in 0..255", e->value);
      return -1;
    }
  for (int i = 0; i < 3; i++) rgb[i] = (uint8_t)v[i];
  return 1;
}

/* n initial joint angles from joint first on, each within its limits. */
static void get_joints(ini_section *s, const char *key, int first, int n, const char *what, double *initial,
                       ini_errors *errs) {
  double q[4];
  if (get_reals(s, key, INI_OPTIONAL, n, what, q, errs) <= 0) return;
  for (int i = 0; i < n; i++) {
    const sim_joint_info *j = sim_nao_joint(first + i);
    if (q[i] < j->lo || q[i] > j->hi) {
      ini_entry *e = entry(s, key);
      ini_errorf(errs, e->file, e->line, s, key, "%s %g is outside [%g, %g]", j->name, q[i], j->lo, j->hi);
      return;
    }
  }
  memcpy(initial + first, q, (size_t)n * sizeof *q);
}

static void load_scene(sim_scene *sc, ini_section *s, ini_errors *errs) {
  get_colour(s, "background", sc->background, errs);
  get_above(s, "wall_distance", INI_REQUIRED, 0.3, 100, "a distance", "m", &sc->wall_distance, errs);
  long w = sc->camera_width, h = sc->camera_height;
  if (ini_get_int(s, "camera_width", INI_OPTIONAL, 8, 1024, &w, errs) == 0) sc->camera_width = (int)w;
  if (ini_get_int(s, "camera_height", INI_OPTIONAL, 8, 1024, &h, errs) == 0) sc->camera_height = (int)h;
  get_joints(s, "head", SIM_HEAD_YAW, 2, "two angles (rad)", sc->initial, errs);
  int fixed = sc->head_fixed;
  if (ini_get_bool(s, "head_fixed", INI_OPTIONAL, &fixed, errs) == 0) sc->head_fixed = fixed;
  get_joints(s, "arm", SIM_ARM_FIRST, 4, "four angles (rad)", sc->initial, errs);
}

static void load_physics(sim_physics *ph, ini_section *s, ini_errors *errs) {
  get_above(s, "dt", INI_OPTIONAL, 1e-5, 0.05, "a step", "s", &ph->dt, errs);
  get_above(s, "kp", INI_OPTIONAL, 0, 1000, "a gain", "1/s", &ph->kp, errs);
  get_above(s, "effort", INI_OPTIONAL, 0, 1000, "a torque", "N m", &ph->effort, errs);
  get_above(s, "settle_tol", INI_OPTIONAL, 1e-6, 0.5, "an angle", "rad", &ph->settle_tol, errs);
  get_above(s, "settle_limit", INI_OPTIONAL, 0, 60, "a time", "s", &ph->settle_limit, errs);
  get_above(s, "gravity", INI_OPTIONAL, -1, 100, "an acceleration", "m/s^2", &ph->gravity, errs);
}

static void load_ball(sim_scene *sc, ini_section *s, ini_errors *errs) {
  sc->ball = true; /* the section alone adds the ball */
  get_colour(s, "colour", sc->ball_rgb, errs);
  get_above(s, "radius", INI_OPTIONAL, 0.005, 0.2, "a radius", "m", &sc->ball_radius, errs);
  get_above(s, "mass", INI_OPTIONAL, 0, 1, "a mass", "kg", &sc->ball_mass, errs);
  double o[3];
  if (get_reals(s, "offset", INI_OPTIONAL, 3, "x y z in the hand frame (m)", o, errs) > 0) {
    if (fabs(o[0]) > 0.2 || fabs(o[1]) > 0.2 || fabs(o[2]) > 0.2) {
      ini_entry *e = entry(s, "offset");
      ini_errorf(errs, e->file, e->line, s, "offset", "'%s' is not x y z in the hand frame within 0.2 m", e->value);
    } else {
      memcpy(sc->ball_offset, o, sizeof o);
    }
  }
}

/* The folder of path with its trailing slash ("" if none), for image paths. */
static void folder_of(const char *path, char *dir, size_t cap) {
  const char *slash = strrchr(path, '/');
  size_t n = slash ? (size_t)(slash - path + 1) : 0;
  if (n >= cap) n = 0;
  memcpy(dir, path, n);
  dir[n] = '\0';
}

/* A board's keys into *b (a scratch board when its header was refused, so
 * that its keys are still checked). */
static void load_board(sim_board *b, ini_section *s, const char *dir, ini_errors *errs) {
  b->rgb[0] = b->rgb[1] = b->rgb[2] = 255;
  double v[2];
  if (get_reals(s, "size", INI_REQUIRED, 2, "a width and height in (0, 1000] m", v, errs) > 0) {
    if (!(v[0] > 0) || !(v[1] > 0) || v[0] > 1000 || v[1] > 1000) {
      ini_entry *e = entry(s, "size");
      ini_errorf(errs, e->file, e->line, s, "size", "'%s' is not a width and height in (0, 1000] m", e->value);
    } else {
      b->width = v[0], b->height = v[1];
    }
  }
  if (get_reals(s, "centre", INI_OPTIONAL, 2, "two wall coordinates (m)", v, errs) > 0) b->cx = v[0], b->cy = v[1];
  get_colour(s, "colour", b->rgb, errs);
  const char *image = NULL;
  if (ini_get_string(s, "image", INI_OPTIONAL, &image, errs) == 0 && image) {
    ini_entry *e = entry(s, "image");
    int n = snprintf(b->image_path, sizeof b->image_path, "%s%s", image[0] == '/' ? "" : dir, image);
    if (n < 0 || (size_t)n >= sizeof b->image_path) {
      ini_errorf(errs, e->file, e->line, s, "image", "path longer than %d characters", SIM_SCENE_PATH_MAX - 1);
      b->image_path[0] = '\0';
    }
    b->image_line = e->line;
  }
}

static void load_boards(sim_scene *sc, ini_doc *doc, const char *dir, ini_errors *errs) {
  ini_section *s;
  for (size_t i = 0; (s = ini_doc_nth(doc, "board", i)); i++) {
    sim_board scratch, *b = &scratch;
    if (!s->name[0]) {
      ini_errorf(errs, s->file, s->line, s, NULL, "needs a name: [board NAME]");
    } else if (strlen(s->name) >= SIM_SCENE_NAME_MAX || !strcmp(s->name, "none")) {
      ini_errorf(errs, s->file, s->line, s, NULL, "name '%s' is too long or reserved", s->name);
    } else if (sc->n_boards >= SIM_SCENE_MAX_BOARDS) {
      ini_errorf(errs, s->file, s->line, s, NULL, "more than %d boards", SIM_SCENE_MAX_BOARDS);
    } else {
      b = &sc->boards[sc->n_boards++];
      snprintf(b->name, sizeof b->name, "%s", s->name);
    }
    if (b == &scratch) memset(b, 0, sizeof *b);
    load_board(b, s, dir, errs);
  }
}

/* A shape's keys into *sh; reports a shape that reaches beyond board bd (NULL: no board to check). */
static void load_shape(sim_shape *sh, const sim_board *bd, int number, ini_section *s, ini_errors *errs) {
  memset(sh, 0, sizeof *sh);
  const char *kind = NULL;
  if (ini_get_string(s, "kind", INI_REQUIRED, &kind, errs) == 0 && !sim_shape_kind_from_name(kind, &sh->kind)) {
    ini_entry *e = entry(s, "kind");
    ini_errorf(errs, e->file, e->line, s, "kind", "'%s' is not a shape (star, triangle, square, circle, cross, hexagon)",
               kind);
  }
  get_colour(s, "colour", sh->rgb, errs);
  double c[2];
  int centred = get_reals(s, "centre", INI_REQUIRED, 2, "two board coordinates (m)", c, errs);
  if (centred > 0) sh->cx = c[0], sh->cy = c[1];
  get_above(s, "size", INI_REQUIRED, 0, 100, "a size", "m", &sh->size, errs);
  ini_get_real(s, "rotation", INI_OPTIONAL, -360, 360, &sh->rotation, errs);
  double r = sim_shape_radius(sh);
  if (bd && sh->size > 0 &&
      (fabs(sh->cx) + r > bd->width / 2 + 1e-9 || fabs(sh->cy) + r > bd->height / 2 + 1e-9)) {
    ini_entry *e = entry(s, "centre");
    ini_errorf(errs, e ? e->file : s->file, e ? e->line : s->line, s, "centre",
               "shape %d of board '%s' reaches beyond the board", number, bd->name);
  }
}

static void load_shapes(sim_scene *sc, ini_repeat *doc, ini_errors *errs) {
  ini_section *s;
  for (size_t i = 0; (s = ini_repeat_nth(doc, "shape", i)); i++) {
    sim_shape scratch, *sh = &scratch;
    const sim_board *bd = NULL;
    int b = s->name[0] ? sim_scene_board(sc, s->name) : -1;
    const ini_section *bs = b >= 0 ? ini_doc_find(&doc->main, "board", s->name) : NULL;
    if (!s->name[0]) {
      ini_errorf(errs, s->file, s->line, s, NULL, "needs a board name: [shape BOARD]");
    } else if (!bs || bs->line > s->line) {
      ini_errorf(errs, s->file, s->line, s, NULL, "board '%s' is not defined above", s->name);
    } else if (sc->boards[b].n_shapes >= SIM_SCENE_MAX_SHAPES) {
      ini_errorf(errs, s->file, s->line, s, NULL, "more than %d shapes on board '%s'", SIM_SCENE_MAX_SHAPES, s->name);
    } else {
      bd = &sc->boards[b];
      sh = &sc->boards[b].shapes[sc->boards[b].n_shapes++];
    }
    load_shape(sh, bd, bd ? bd->n_shapes : 0, s, errs);
  }
}

static void load_phases(sim_scene *sc, ini_repeat *doc, ini_errors *errs) {
  ini_section *s;
  for (size_t i = 0; (s = ini_repeat_nth(doc, "phase", i)); i++) {
    sim_phase scratch, *ph = &scratch;
    int k = -1; /* index of the phase, -1 = refused (its keys are still checked) */
    if (s->name[0]) {
      ini_errorf(errs, s->file, s->line, s, NULL, "takes no name: [phase]");
    } else if (sc->n_phases >= SIM_SCENE_MAX_PHASES) {
      ini_errorf(errs, s->file, s->line, s, NULL, "more than %d phases", SIM_SCENE_MAX_PHASES);
    } else {
      k = sc->n_phases++;
      ph = &sc->phases[k];
    }
    ph->from_step = 0, ph->board = -1;
    if (ini_get_int(s, "from_step", INI_REQUIRED, 0, 1000000000L, &ph->from_step, errs) == 0) {
      ini_entry *e = entry(s, "from_step");
      if (k == 0 && ph->from_step != 0)
        ini_errorf(errs, e->file, e->line, s, "from_step", "the first phase must start at step 0");
      if (k > 0 && ph->from_step <= sc->phases[k - 1].from_step)
        ini_errorf(errs, e->file, e->line, s, "from_step", "phases must start at increasing steps");
    }
    const char *board = NULL;
    if (ini_get_string(s, "board", INI_REQUIRED, &board, errs) == 0 && strcmp(board, "none") != 0) {
      ph->board = sim_scene_board(sc, board);
      ini_entry *e = entry(s, "board");
      if (ph->board < 0) ini_errorf(errs, e->file, e->line, s, "board", "board '%s' is not defined", board);
    }
  }
  if (sc->n_phases == 0) { /* one phase showing the first board */
    sc->n_phases = 1;
    sc->phases[0].from_step = 0;
    sc->phases[0].board = sc->n_boards ? 0 : -1;
  }
}

int sim_scene_load(const char *path, sim_scene *sc, FILE *errors) {
  memset(sc, 0, sizeof *sc);
  snprintf(sc->path, sizeof sc->path, "%s", path);
  /* Defaults (README.md of config/scenes). */
  sc->background[0] = sc->background[1] = sc->background[2] = 128;
  sc->camera_width = 160, sc->camera_height = 120;
  const double arm_rest[4] = {1.5, -0.1, 0.0, 0.0349};
  for (int i = 0; i < 4; i++) sc->initial[SIM_ARM_FIRST + i] = arm_rest[i];
  sc->ball_rgb[0] = 255, sc->ball_radius = 0.04, sc->ball_mass = 0.02;
  sc->ball_offset[0] = SIM_BALL_OFFSET_X;
  sc->physics = (sim_physics){0.005, 10.0, 5.0, 0.001, 1.0, 9.81};

  ini_errors errs = {0};
  ini_repeat doc;
  if (ini_repeat_load(&doc, path, repeated_kinds, &errs) == 0) {
    ini_section *s = ini_doc_find(&doc.main, "scene", "");
    if (s) load_scene(sc, s, &errs);
    else ini_errorf(&errs, path, 0, NULL, NULL, "no [scene] section (required)");
    if ((s = ini_doc_find(&doc.main, "physics", ""))) load_physics(&sc->physics, s, &errs);
    if ((s = ini_doc_find(&doc.main, "ball", ""))) load_ball(sc, s, &errs);
    char dir[SIM_SCENE_PATH_MAX];
    folder_of(path, dir, sizeof dir);
    load_boards(sc, &doc.main, dir, &errs);
    load_shapes(sc, &doc, &errs);
    load_phases(sc, &doc, &errs);
    ini_repeat_report_unused(&doc, &errs);
  }
  ini_repeat_free(&doc);
  int n = (int)errs.count;
  if (errors) ini_errors_print(&errs, errors);
  ini_errors_free(&errs);
  if (n) sim_scene_free(sc);
  return n;
}

void sim_scene_free(sim_scene *sc) {
  for (int b = 0; b < sc->n_boards; b++) {
    free(sc->boards[b].image);
    sc->boards[b].image = NULL;
  }
}

int sim_scene_phase_at(const sim_scene *sc, long step) {
  int ph = 0;
  for (int i = 0; i < sc->n_phases; i++)
    if (sc->phases[i].from_step <= step) ph = i;
  return ph;
}

int sim_scene_board(const sim_scene *sc, const char *name) {
  for (int b = 0; b < sc->n_boards; b++)
    if (strcmp(sc->boards[b].name, name) == 0) return b;
  return -1;
}

#include "scene.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* Debian builds inih with INI_HANDLER_LINENO=1 (NOTES.md): match its ABI.
 * The line number used here comes from our own reader either way. */
#define INI_HANDLER_LINENO 1
#include <ini.h>

#include "image_io.h"

enum section_kind { SEC_NONE, SEC_SCENE, SEC_PHYSICS, SEC_BOARD, SEC_SHAPE, SEC_BALL, SEC_PHASE, SEC_BAD };

#define MAX_KEYS 8

/* Keys of each section kind; `required` must appear once per section. */
typedef struct key_spec {
  const char *name;
  bool required;
} key_spec;

static const key_spec scene_keys[] = {{"background", false}, {"wall_distance", true}, {"camera_width", false},
                                      {"camera_height", false}, {"head", false}, {"head_fixed", false},
                                      {"arm", false}, {NULL, false}};
static const key_spec physics_keys[] = {{"dt", false}, {"kp", false}, {"effort", false}, {"settle_tol", false},
                                        {"settle_limit", false}, {"gravity", false}, {NULL, false}};
static const key_spec board_keys[] = {{"size", true}, {"centre", false}, {"colour", false}, {"image", false}, {NULL, false}};
static const key_spec shape_keys[] = {{"kind", true}, {"colour", false}, {"centre", true}, {"size", true},
                                      {"rotation", false}, {NULL, false}};
static const key_spec ball_keys[] = {{"colour", false}, {"radius", false}, {"mass", false}, {"offset", false}, {NULL, false}};
static const key_spec phase_keys[] = {{"from_step", true}, {"board", true}, {NULL, false}};

typedef struct parser {
  sim_scene *sc;
  const char *path;
  char dir[512];
  FILE *err, *f;
  int errors;
  int line;           /* lines read so far (the current line's number) */
  bool at_line_start; /* the next fgets starts a new line */
  /* The section being filled. */
  enum section_kind kind;
  int section_line;
  int index;          /* board, shape or phase index */
  int board;          /* board of a [shape] */
  unsigned seen;      /* keys seen, bit per key_spec entry */
  const key_spec *keys;
  bool seen_scene, seen_physics, seen_ball;
  char phase_board[SIM_SCENE_MAX_PHASES][SIM_SCENE_NAME_MAX];
  int phase_line[SIM_SCENE_MAX_PHASES];
  int shape_line[SIM_SCENE_MAX_BOARDS][SIM_SCENE_MAX_SHAPES];
} parser;

static void vreport(parser *p, int line, const char *key, const char *fmt, va_list ap) {
  p->errors++;
  if (!p->err) return;
  fprintf(p->err, "%s:%d: %s: ", p->path, line, key);
  vfprintf(p->err, fmt, ap);
  fputc('\n', p->err);
}

/* One error line "path:line: key: reason". */
static void report(parser *p, int line, const char *key, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vreport(p, line, key, fmt, ap);
  va_end(ap);
}

static void close_section(parser *p) {
  if (p->keys && p->kind != SEC_BAD) {
    for (int i = 0; p->keys[i].name; i++)
      if (p->keys[i].required && !(p->seen & (1u << i))) report(p, p->section_line, p->keys[i].name, "missing");
  }
  p->kind = SEC_NONE, p->keys = NULL, p->seen = 0;
}

static void trim(char *s) {
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1])) s[--n] = 0;
  size_t i = 0;
  while (s[i] && isspace((unsigned char)s[i])) i++;
  memmove(s, s + i, n - i + 1);
}

/* A section header seen by the reader: opens the new section. */
static void open_section(parser *p, char *header) {
  close_section(p);
  p->section_line = p->line;
  char *end = strchr(header, ']');
  if (!end) return; /* inih reports the syntax error */
  *end = 0;
  char name[256];
  snprintf(name, sizeof name, "%.250s", header + 1);
  trim(name);
  char *arg = strchr(name, ' ');
  if (arg) {
    *arg++ = 0;
    trim(arg);
  }
  sim_scene *sc = p->sc;
  p->kind = SEC_BAD;
  if (strcmp(name, "scene") == 0 && !arg) {
    if (p->seen_scene) report(p, p->line, "[scene]", "section given twice");
    p->seen_scene = true, p->kind = SEC_SCENE, p->keys = scene_keys;
  } else if (strcmp(name, "physics") == 0 && !arg) {
    if (p->seen_physics) report(p, p->line, "[physics]", "section given twice");
    p->seen_physics = true, p->kind = SEC_PHYSICS, p->keys = physics_keys;
  } else if (strcmp(name, "ball") == 0 && !arg) {
    if (p->seen_ball) report(p, p->line, "[ball]", "section given twice");
    p->seen_ball = true, sc->ball = true, p->kind = SEC_BALL, p->keys = ball_keys;
  } else if (strcmp(name, "board") == 0 && arg && *arg) {
    if (strlen(arg) >= SIM_SCENE_NAME_MAX || strcmp(arg, "none") == 0) {
      report(p, p->line, "[board]", "name '%s' is too long or reserved", arg);
    } else if (sim_scene_board(sc, arg) >= 0) {
      report(p, p->line, "[board]", "board '%s' defined twice", arg);
    } else if (sc->n_boards >= SIM_SCENE_MAX_BOARDS) {
      report(p, p->line, "[board]", "more than %d boards", SIM_SCENE_MAX_BOARDS);
    } else {
      p->index = sc->n_boards++;
      sim_board *b = &sc->boards[p->index];
      snprintf(b->name, sizeof b->name, "%s", arg);
      b->rgb[0] = b->rgb[1] = b->rgb[2] = 255;
      p->kind = SEC_BOARD, p->keys = board_keys;
    }
  } else if (strcmp(name, "shape") == 0 && arg && *arg) {
    int b = sim_scene_board(sc, arg);
    if (b < 0) {
      report(p, p->line, "[shape]", "board '%s' is not defined above", arg);
    } else if (sc->boards[b].n_shapes >= SIM_SCENE_MAX_SHAPES) {
      report(p, p->line, "[shape]", "more than %d shapes on board '%s'", SIM_SCENE_MAX_SHAPES, arg);
    } else {
      p->board = b, p->index = sc->boards[b].n_shapes++;
      p->shape_line[b][p->index] = p->line;
      sim_shape *s = &sc->boards[b].shapes[p->index];
      memset(s, 0, sizeof *s);
      p->kind = SEC_SHAPE, p->keys = shape_keys;
    }
  } else if (strcmp(name, "phase") == 0 && !arg) {
    if (sc->n_phases >= SIM_SCENE_MAX_PHASES) {
      report(p, p->line, "[phase]", "more than %d phases", SIM_SCENE_MAX_PHASES);
    } else {
      p->index = sc->n_phases++;
      p->phase_line[p->index] = p->line;
      p->kind = SEC_PHASE, p->keys = phase_keys;
    }
  } else {
    report(p, p->line, header + 1, "unknown section (scene, physics, ball, board NAME, shape BOARD, phase)");
  }
}

/* fgets-style reader that counts lines, opens sections and refuses long
 * lines (inih r55 would split them silently). */
static char *reader(char *str, int num, void *stream) {
  parser *p = stream;
  if (!fgets(str, num, p->f)) return NULL;
  size_t n = strlen(str);
  bool complete = n && str[n - 1] == '\n';
  p->line++;
  if (!complete && !feof(p->f)) {
    report(p, p->line, "line", "longer than %d characters", num - 2);
    int c;
    while ((c = fgetc(p->f)) != EOF && c != '\n') {}
    strcpy(str, ";\n");
    return str;
  }
  char *s = str;
  while (isspace((unsigned char)*s)) s++;
  if (*s == '[') {
    char copy[256];
    snprintf(copy, sizeof copy, "%s", s);
    open_section(p, copy);
  }
  return str;
}

/* Value parsers: the whole value must be consumed. Commas count as spaces. */
static int parse_doubles(const char *value, double *out, int n) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", value);
  for (char *c = buf; *c; c++)
    if (*c == ',') *c = ' ';
  char *s = buf;
  for (int i = 0; i < n; i++) {
    char *end;
    errno = 0;
    out[i] = strtod(s, &end);
    if (end == s || errno || !isfinite(out[i])) return -1;
    s = end;
  }
  while (isspace((unsigned char)*s)) s++;
  return *s ? -1 : 0;
}

static int parse_colour(const char *value, uint8_t rgb[3]) {
  double v[3];
  if (parse_doubles(value, v, 3)) return -1;
  for (int i = 0; i < 3; i++) {
    if (v[i] < 0 || v[i] > 255 || v[i] != floor(v[i])) return -1;
    rgb[i] = (uint8_t)v[i];
  }
  return 0;
}

static int parse_bool(const char *value, bool *out) {
  if (!strcmp(value, "true") || !strcmp(value, "yes") || !strcmp(value, "1")) return *out = true, 0;
  if (!strcmp(value, "false") || !strcmp(value, "no") || !strcmp(value, "0")) return *out = false, 0;
  return -1;
}

static int parse_long(const char *value, long lo, long hi, long *out) {
  char *end;
  errno = 0;
  long v = strtol(value, &end, 10);
  if (!*value || *end || errno || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

/* One positive finite number within (lo, hi]. */
static int parse_range(const char *value, double lo, double hi, double *out) {
  double v;
  if (parse_doubles(value, &v, 1) || !(v > lo && v <= hi)) return -1;
  *out = v;
  return 0;
}

/* Reports a bad value of key name on the current line; returns 1. */
static int bad(parser *p, const char *name, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vreport(p, p->line, name, fmt, ap);
  va_end(ap);
  return 1;
}

static int scene_key(parser *p, int key, const char *name, const char *value) {
  sim_scene *sc = p->sc;
  long l;
  switch (key) {
  case 0: return parse_colour(value, sc->background) ? bad(p, name, "'%s' is not R G B in 0..255", value) : 0;
  case 1: return parse_range(value, 0.3, 100, &sc->wall_distance) ? bad(p, name, "'%s' is not a distance in (0.3, 100] m", value) : 0;
  case 2:
  case 3:
    if (parse_long(value, 8, 1024, &l)) return bad(p, name, "'%s' is not a pixel count in 8..1024", value);
    *(key == 2 ? &sc->camera_width : &sc->camera_height) = (int)l;
    return 0;
  case 4: {
    double q[2];
    if (parse_doubles(value, q, 2)) return bad(p, name, "'%s' is not two angles (rad)", value);
    for (int i = 0; i < 2; i++) {
      const sim_joint_info *j = sim_nao_joint(SIM_HEAD_YAW + i);
      if (q[i] < j->lo || q[i] > j->hi) return bad(p, name, "%s %g is outside [%g, %g]", j->name, q[i], j->lo, j->hi);
      sc->initial[SIM_HEAD_YAW + i] = q[i];
    }
    return 0;
  }
  case 5: return parse_bool(value, &sc->head_fixed) ? bad(p, name, "'%s' is not true or false", value) : 0;
  case 6: {
    double q[4];
    if (parse_doubles(value, q, 4)) return bad(p, name, "'%s' is not four angles (rad)", value);
    for (int i = 0; i < 4; i++) {
      const sim_joint_info *j = sim_nao_joint(SIM_ARM_FIRST + i);
      if (q[i] < j->lo || q[i] > j->hi) return bad(p, name, "%s %g is outside [%g, %g]", j->name, q[i], j->lo, j->hi);
      sc->initial[SIM_ARM_FIRST + i] = q[i];
    }
    return 0;
  }
  }
  return 0;
}

static int physics_key(parser *p, int key, const char *name, const char *value) {
  sim_physics *ph = &p->sc->physics;
  static const double lo[] = {1e-5, 0, 0, 1e-6, 0, -1}, hi[] = {0.05, 1000, 1000, 0.5, 60, 100};
  double *dst[] = {&ph->dt, &ph->kp, &ph->effort, &ph->settle_tol, &ph->settle_limit, &ph->gravity};
  if (parse_range(value, lo[key], hi[key], dst[key])) return bad(p, name, "'%s' is not in (%g, %g]", value, lo[key], hi[key]);
  return 0;
}

static int board_key(parser *p, int key, const char *name, const char *value) {
  sim_board *b = &p->sc->boards[p->index];
  double v[2];
  switch (key) {
  case 0:
    if (parse_doubles(value, v, 2) || !(v[0] > 0) || !(v[1] > 0) || v[0] > 1000 || v[1] > 1000)
      return bad(p, name, "'%s' is not a width and height in (0, 1000] m", value);
    b->width = v[0], b->height = v[1];
    return 0;
  case 1:
    if (parse_doubles(value, v, 2)) return bad(p, name, "'%s' is not two wall coordinates (m)", value);
    b->cx = v[0], b->cy = v[1];
    return 0;
  case 2: return parse_colour(value, b->rgb) ? bad(p, name, "'%s' is not R G B in 0..255", value) : 0;
  case 3: {
    char full[1024];
    if (value[0] == '/') snprintf(full, sizeof full, "%s", value);
    else snprintf(full, sizeof full, "%s%s", p->dir, value);
    if (sim_image_read(full, &b->image, &b->image_width, &b->image_height))
      return bad(p, name, "cannot read image '%s'", full);
    return 0;
  }
  }
  return 0;
}

static int shape_key(parser *p, int key, const char *name, const char *value) {
  sim_shape *s = &p->sc->boards[p->board].shapes[p->index];
  double v[2];
  switch (key) {
  case 0:
    return sim_shape_kind_from_name(value, &s->kind)
               ? 0
               : bad(p, name, "'%s' is not a shape (star, triangle, square, circle, cross, hexagon)", value);
  case 1: return parse_colour(value, s->rgb) ? bad(p, name, "'%s' is not R G B in 0..255", value) : 0;
  case 2:
    if (parse_doubles(value, v, 2)) return bad(p, name, "'%s' is not two board coordinates (m)", value);
    s->cx = v[0], s->cy = v[1];
    return 0;
  case 3: return parse_range(value, 0, 100, &s->size) ? bad(p, name, "'%s' is not a size in (0, 100] m", value) : 0;
  case 4:
    if (parse_doubles(value, v, 1) || fabs(v[0]) > 360) return bad(p, name, "'%s' is not an angle in [-360, 360] degrees", value);
    s->rotation = v[0];
    return 0;
  }
  return 0;
}

static int ball_key(parser *p, int key, const char *name, const char *value) {
  sim_scene *sc = p->sc;
  switch (key) {
  case 0: return parse_colour(value, sc->ball_rgb) ? bad(p, name, "'%s' is not R G B in 0..255", value) : 0;
  case 1: return parse_range(value, 0.005, 0.2, &sc->ball_radius) ? bad(p, name, "'%s' is not a radius in (0.005, 0.2] m", value) : 0;
  case 2: return parse_range(value, 0, 1, &sc->ball_mass) ? bad(p, name, "'%s' is not a mass in (0, 1] kg", value) : 0;
  case 3:
    if (parse_doubles(value, sc->ball_offset, 3) || fabs(sc->ball_offset[0]) > 0.2 || fabs(sc->ball_offset[1]) > 0.2 ||
        fabs(sc->ball_offset[2]) > 0.2)
      return bad(p, name, "'%s' is not x y z in the hand frame within 0.2 m", value);
    return 0;
  }
  return 0;
}

static int phase_key(parser *p, int key, const char *name, const char *value) {
  if (key == 0) {
    long l;
    if (parse_long(value, 0, 1000000000L, &l)) return bad(p, name, "'%s' is not a step number", value);
    p->sc->phases[p->index].from_step = l;
  } else {
    if (strlen(value) >= SIM_SCENE_NAME_MAX || !*value) return bad(p, name, "'%s' is not a board name", value);
    snprintf(p->phase_board[p->index], SIM_SCENE_NAME_MAX, "%s", value);
  }
  return 0;
}

static int handler(void *user, const char *section, const char *name, const char *value, int lineno) {
  (void)section, (void)lineno;
  parser *p = user;
  if (!name) return 1; /* a build that announces new sections */
  if (p->kind == SEC_BAD) return 1; /* already reported */
  if (p->kind == SEC_NONE) {
    report(p, p->line, name, "key outside any section");
    return 1;
  }
  int key = -1;
  for (int i = 0; p->keys[i].name; i++)
    if (strcmp(p->keys[i].name, name) == 0) key = i;
  if (key < 0) {
    report(p, p->line, name, "unknown key in this section");
    return 1;
  }
  if (p->seen & (1u << key)) {
    report(p, p->line, name, "given twice in this section");
    return 1;
  }
  p->seen |= 1u << key;
  switch (p->kind) {
  case SEC_SCENE: scene_key(p, key, name, value); break;
  case SEC_PHYSICS: physics_key(p, key, name, value); break;
  case SEC_BOARD: board_key(p, key, name, value); break;
  case SEC_SHAPE: shape_key(p, key, name, value); break;
  case SEC_BALL: ball_key(p, key, name, value); break;
  case SEC_PHASE: phase_key(p, key, name, value); break;
  default: break;
  }
  return 1;
}

/* Cross-section checks once everything is read. */
static void finish(parser *p) {
  sim_scene *sc = p->sc;
  for (int b = 0; b < sc->n_boards; b++) {
    const sim_board *bd = &sc->boards[b];
    for (int i = 0; i < bd->n_shapes; i++) {
      const sim_shape *s = &bd->shapes[i];
      double r = sim_shape_radius(s);
      if (s->size > 0 && (fabs(s->cx) + r > bd->width / 2 + 1e-9 || fabs(s->cy) + r > bd->height / 2 + 1e-9))
        report(p, p->shape_line[b][i], "centre", "shape %d of board '%s' reaches beyond the board", i + 1, bd->name);
    }
  }
  for (int i = 0; i < sc->n_phases; i++) {
    const char *bn = p->phase_board[i];
    sc->phases[i].board = -1;
    if (bn[0] && strcmp(bn, "none") != 0) {
      sc->phases[i].board = sim_scene_board(sc, bn);
      if (sc->phases[i].board < 0) report(p, p->phase_line[i], "board", "board '%s' is not defined", bn);
    }
    if (i == 0 && sc->phases[i].from_step != 0) report(p, p->phase_line[i], "from_step", "the first phase must start at step 0");
    if (i > 0 && sc->phases[i].from_step <= sc->phases[i - 1].from_step)
      report(p, p->phase_line[i], "from_step", "phases must start at increasing steps");
  }
  if (sc->n_phases == 0) {
    sc->n_phases = 1;
    sc->phases[0].from_step = 0;
    sc->phases[0].board = sc->n_boards ? 0 : -1;
  }
  if (!p->seen_scene) report(p, 1, "[scene]", "missing");
}

int sim_scene_load(const char *path, sim_scene *sc, FILE *errors) {
  memset(sc, 0, sizeof *sc);
  parser p = {.sc = sc, .path = path, .err = errors};
  snprintf(sc->path, sizeof sc->path, "%s", path);
  const char *slash = strrchr(path, '/');
  if (slash && (size_t)(slash - path + 1) < sizeof p.dir) memcpy(p.dir, path, (size_t)(slash - path + 1));
  /* Defaults (README.md of config/scenes). */
  sc->background[0] = sc->background[1] = sc->background[2] = 128;
  sc->camera_width = 160, sc->camera_height = 120;
  const double arm_rest[4] = {1.5, -0.1, 0.0, 0.0349};
  for (int i = 0; i < 4; i++) sc->initial[SIM_ARM_FIRST + i] = arm_rest[i];
  sc->ball_rgb[0] = 255, sc->ball_radius = 0.04, sc->ball_mass = 0.02;
  sc->ball_offset[0] = SIM_BALL_OFFSET_X;
  sc->physics = (sim_physics){0.005, 10.0, 5.0, 0.001, 1.0, 9.81};

  p.f = fopen(path, "r");
  if (!p.f) {
    report(&p, 0, "file", "cannot open: %s", strerror(errno));
    return p.errors;
  }
  int rc = ini_parse_stream(reader, &p, handler, &p);
  close_section(&p);
  fclose(p.f);
  if (rc > 0) report(&p, rc, "syntax", "not [section], key = value, or a comment");
  else if (rc < 0) report(&p, 0, "file", "read error");
  finish(&p);
  if (p.errors) sim_scene_free(sc);
  return p.errors;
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

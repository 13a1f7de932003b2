#define _XOPEN_SOURCE 700 /* realpath */
#include "experiment.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "ini_values.h"
#include "shapes.h"

const key_name experiment_kind_names[] = {
    {"new_goals", EXPERIMENT_NEW_GOALS}, {"new_movements", EXPERIMENT_NEW_MOVEMENTS}, {NULL, 0}};

#define BIT(k) (1u << (k))
#define GOALS BIT(EXPERIMENT_NEW_GOALS)
#define MOVES BIT(EXPERIMENT_NEW_MOVEMENTS)

static void defaults(void *p) {
  experiment *x = p;
  x->seeds_text = "0 1 2 3 4";
  x->phases_text = "A B A";
  strcpy(x->train_board, "A");
  x->instinct_phase = 2, x->test_phase = 3;
  x->phase_steps = 1000, x->short_phase_steps = 400, x->short_train_samples = 500;
  x->run_steps = 5000, x->short_run_steps = 2000, x->last = 1000;
}

#define EX(f) KEY_FIELD(experiment, f)
static const key_def experiment_rows[] = {
    {"name", EX(name), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "the experiment's name (output folders, reports)", NULL},
    {"kind", EX(kind), KEY_ENUM, 0, 0, experiment_kind_names, 0, KEY_REQUIRED | KEY_EARLY, NULL,
     "which protocol and metrics: new goals (thesis §5.1) or new movements (§5.2)", NULL},
    {"robot", EX(robot_text), KEY_TEXT, 0, 0, NULL, 0, KEY_REQUIRED, NULL, "robot file, relative to this file", NULL},
    {"net", EX(net_text), KEY_TEXT, 0, 0, NULL, 0, KEY_REQUIRED, NULL, "net file, relative to this file", NULL},
    {"scene", EX(scene_text), KEY_TEXT, 0, 0, NULL, 0, KEY_REQUIRED, NULL, "scene file, relative to this file", NULL},
    {"seeds", EX(seeds_text), KEY_TEXT, 0, 0, NULL, 0, 0, NULL, "the seeds run and reported", NULL},
    {"target", EX(target_text), KEY_TEXT, 0, 0, NULL, GOALS, 0, NULL,
     "shape kind of the goal the instinct should teach", "the one shape kind on the instinct phase's board"},
    {"split", EX(split), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "a variant's subset: development or held-out", NULL},
    {"class", EX(class_name), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "a variant's class (what it changes)", NULL},
};
static const key_table experiment_keys = KEY_TABLE("experiment", "an experiment file's subject", experiment_rows,
                                                   experiment, defaults, experiment_kind_names, 0);

static const key_def protocol_rows[] = {
    {"train_board", EX(train_board), KEY_CHARS, 0, 0, NULL, GOALS, 0, NULL,
     "board shown while the network trains (views at uniformly random gazes)", NULL},
    {"phases", EX(phases_text), KEY_TEXT, 0, 0, NULL, GOALS, 0, NULL, "boards of the run's phases, in order", NULL},
    {"instinct_phase", EX(instinct_phase), KEY_INT, 1, EXPERIMENT_MAX_PHASES, NULL, GOALS, 0, NULL,
     "the phase whose board triggers the instinct (holds the target's saturated twins)", NULL},
    {"test_phase", EX(test_phase), KEY_INT, 1, EXPERIMENT_MAX_PHASES, NULL, GOALS, 0, NULL,
     "the phase R1-R4 score (the instinct is silent there)", NULL},
    {"phase_steps", EX(phase_steps), KEY_INT, 1, 10000000, NULL, GOALS, 0, NULL, "steps per phase", NULL},
    {"short_phase_steps", EX(short_phase_steps), KEY_INT, 1, 10000000, NULL, GOALS, 0, NULL, "steps per phase with --short",
     NULL},
    {"short_train_samples", EX(short_train_samples), KEY_INT, 2, 10000000, NULL, GOALS, 0, NULL,
     "ICA samples of the modules with --short", NULL},
    {"run_steps", EX(run_steps), KEY_INT, 1, 10000000, NULL, MOVES, 0, NULL,
     "iterations of the run and of the random-movement baseline", NULL},
    {"short_run_steps", EX(short_run_steps), KEY_INT, 1, 10000000, NULL, MOVES, 0, NULL, "the same with --short", NULL},
    {"last", EX(last), KEY_INT, 1, 10000000, NULL, MOVES, 0, NULL, "iterations measured at the end of each run", NULL},
};
static const key_table protocol_keys = KEY_TABLE("protocol", "an experiment file's protocol", protocol_rows, experiment,
                                                 NULL, experiment_kind_names, 0);

const key_table *const *experiment_tables(size_t *n) {
  static const key_table *const t[] = {&experiment_keys, &protocol_keys};
  *n = 2;
  return t;
}

/* dir of `from` + rel (rel as is when absolute). */
static void resolve(const char *from, const char *rel, char *out, size_t n) {
  const char *slash = strrchr(from, '/');
  if (rel[0] == '/' || !slash) snprintf(out, n, "%s", rel);
  else snprintf(out, n, "%.*s/%s", (int)(slash - from), from, rel);
}

/* Splits text into words (ini_split_words); the count, or -1. */
static int words(const char *text, char (*out)[32], int max) {
  int n = ini_split_words(text, out[0], sizeof out[0], max, NULL, NULL);
  return n < 0 ? -1 : n;
}

/* The one shape kind of a board, or -1 (none or several). */
static int single_kind(const sim_board *b) {
  int kind = -1;
  for (int i = 0; i < b->n_shapes; i++) {
    if (kind >= 0 && (int)b->shapes[i].kind != kind) return -1;
    kind = (int)b->shapes[i].kind;
  }
  return kind;
}

static void check_scene(experiment *x, ini_section *proto, ini_section *ex, ini_errors *errs) {
  static sim_scene sc;
  if (sim_scene_load(x->scene, &sc, stderr)) { /* its own file:line errors are printed above */
    ini_entry *e = keys_find(&experiment_rows[4], ex);
    ini_errorf(errs, e ? e->file : x->file, e ? e->line : 0, ex, "scene", "%s does not load", x->scene);
    return;
  }
  ini_section *where = proto ? proto : ex;
  if (sim_scene_board(&sc, x->train_board) < 0)
    ini_errorf(errs, where->file, where->line, where, "train_board", "no board %s in %s", x->train_board, x->scene);
  for (int i = 0; i < x->n_phases; i++)
    if (sim_scene_board(&sc, x->phases[i]) < 0)
      ini_errorf(errs, where->file, where->line, where, "phases", "no board %s in %s", x->phases[i], x->scene);
  if (x->instinct_phase > x->n_phases || x->test_phase > x->n_phases) {
    ini_errorf(errs, where->file, where->line, where, "test_phase", "the protocol has %d phases", x->n_phases);
    sim_scene_free(&sc);
    return;
  }
  int ib = sim_scene_board(&sc, x->phases[x->instinct_phase - 1]), tb = sim_scene_board(&sc, x->phases[x->test_phase - 1]);
  if (ib < 0 || tb < 0) {
    sim_scene_free(&sc);
    return;
  }
  if (x->target_text) {
    sim_shape_kind k;
    ini_entry *e = ini_section_take(ex, "target");
    if (!sim_shape_kind_from_name(x->target_text, &k)) {
      ini_errorf(errs, e->file, e->line, ex, "target", "'%s' is not a shape kind", x->target_text);
    } else {
      x->target = (int)k;
    }
  } else {
    x->target = single_kind(&sc.boards[ib]);
    if (x->target < 0)
      ini_errorf(errs, ex->file, ex->line, ex, "target",
                 "missing (required): board %s of the instinct phase holds %s; name the target kind",
                 sc.boards[ib].name, sc.boards[ib].n_shapes ? "several shape kinds" : "no shape");
  }
  if (x->target >= 0) {
    int on_test = 0;
    for (int i = 0; i < sc.boards[tb].n_shapes; i++) on_test += (int)sc.boards[tb].shapes[i].kind == x->target;
    if (!on_test)
      ini_errorf(errs, ex->file, ex->line, ex, "target", "no %s on board %s of the test phase",
                 sim_shape_kind_name((sim_shape_kind)x->target), sc.boards[tb].name);
  }
  sim_scene_free(&sc);
}

int experiment_load(const char *path, experiment *x, ini_errors *errs) {
  memset(x, 0, sizeof *x);
  defaults(x);
  x->target = -1;
  snprintf(x->file, sizeof x->file, "%s", path);
  size_t before = errs->count;
  ini_doc doc = {0};
  if (ini_doc_load(&doc, path, errs) != 0) return (int)(errs->count - before);
  ini_section *ex = ini_doc_find(&doc, "experiment", "");
  ini_section *proto = ini_doc_find(&doc, "protocol", "");
  if (!ex) {
    ini_errorf(errs, path, 0, NULL, NULL, "no [experiment] section (is this an experiment file?)");
  } else if (keys_read(&experiment_keys, "kind", ex, x, errs) == 1) {
    keys_apply(&experiment_keys, ex, x, x->kind, errs, NULL);
    if (proto) keys_apply(&protocol_keys, proto, x, x->kind, errs, NULL);
    if (x->robot_text) resolve(path, x->robot_text, x->robot, sizeof x->robot);
    if (x->net_text) resolve(path, x->net_text, x->net, sizeof x->net);
    if (x->scene_text) resolve(path, x->scene_text, x->scene, sizeof x->scene);
    char w[EXPERIMENT_MAX_SEEDS][32];
    int n = words(x->seeds_text, w, EXPERIMENT_MAX_SEEDS);
    for (int i = 0; i < n; i++) {
      char *end;
      x->seeds[i] = strtol(w[i], &end, 10);
      if (*end || x->seeds[i] < 0) n = -1;
    }
    if (n <= 0) ini_errorf(errs, ex->file, ex->line, ex, "seeds", "'%s' is not a list of seeds >= 0", x->seeds_text);
    x->n_seeds = n < 0 ? 0 : n;
    if (x->kind == EXPERIMENT_NEW_GOALS) {
      x->n_phases = words(x->phases_text, x->phases, EXPERIMENT_MAX_PHASES);
      if (x->n_phases <= 0) {
        ini_section *w2 = proto ? proto : ex;
        ini_errorf(errs, w2->file, w2->line, w2, "phases", "'%s' is not 1..%d board names", x->phases_text,
                   EXPERIMENT_MAX_PHASES);
        x->n_phases = 0;
      } else if (x->scene_text) {
        check_scene(x, proto, ex, errs);
      }
    }
    if (x->kind == EXPERIMENT_NEW_MOVEMENTS && x->last > x->run_steps)
      ini_errorf(errs, proto ? proto->file : ex->file, proto ? proto->line : ex->line, proto ? proto : ex, "last",
                 "%d exceeds run_steps %d", x->last, x->run_steps);
  }
  if (proto) proto->used = 1;
  ini_doc_report_unused(&doc, errs);
  ini_doc_free(&doc);
  return (int)(errs->count - before);
}

const char *experiment_get(const experiment *x, const char *key, char *buf, size_t n) {
  if (!strcmp(key, "robot")) return x->robot;
  if (!strcmp(key, "net")) return x->net;
  if (!strcmp(key, "scene")) return x->scene;
  if (!strcmp(key, "target")) return x->target >= 0 ? sim_shape_kind_name((sim_shape_kind)x->target) : "";
  if (!strcmp(key, "phases")) {
    buf[0] = '\0';
    for (int i = 0; i < x->n_phases; i++) snprintf(buf + strlen(buf), n - strlen(buf), "%s%s", i ? " " : "", x->phases[i]);
    return buf;
  }
  if (!strcmp(key, "seeds")) {
    buf[0] = '\0';
    for (int i = 0; i < x->n_seeds; i++) snprintf(buf + strlen(buf), n - strlen(buf), "%s%ld", i ? " " : "", x->seeds[i]);
    return buf;
  }
  for (size_t t = 0; t < 2; t++) {
    const key_table *tab = t ? &protocol_keys : &experiment_keys;
    const key_def *k = keys_row(tab, key);
    if (k && k->type != KEY_TEXT) return keys_format(k, x, buf, n), buf;
  }
  return NULL;
}

void experiment_print(const experiment *x, FILE *out) {
  /* a loadable experiment file: paths made absolute, the target resolved */
  static const char *const keys[] = {"name", "kind", "robot", "net", "scene", "seeds", "target", "split", "class", NULL,
                                     "train_board", "phases", "instinct_phase", "test_phase", "phase_steps",
                                     "short_phase_steps", "short_train_samples", "run_steps", "short_run_steps", "last"};
  fprintf(out, "; %s, resolved by idra-report experiment\n[experiment]\n", x->file);
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    if (!keys[i]) {
      fprintf(out, "[protocol]\n");
      continue;
    }
    const key_def *k = keys_row(&protocol_keys, keys[i]);
    const key_table *t = &protocol_keys;
    if (!k) k = keys_row(&experiment_keys, keys[i]), t = &experiment_keys;
    if (k && !keys_applies(t, k, x->kind)) continue; /* a key of the other kind */
    char buf[EXPERIMENT_PATH_MAX];
    const char *v = experiment_get(x, keys[i], buf, sizeof buf);
    if (!v || !v[0]) continue;
    char abs[PATH_MAX];
    if ((!strcmp(keys[i], "robot") || !strcmp(keys[i], "net") || !strcmp(keys[i], "scene")) && realpath(v, abs)) v = abs;
    fprintf(out, "%s = %s\n", keys[i], v);
  }
}

/* Copies the scene without its [phase] sections, then appends the given
 * schedule: board boards[i] from step i * len on. */
static int write_scene(const experiment *x, const char *path, char (*boards)[32], int n, long len) {
  FILE *in = fopen(x->scene, "r"), *out = fopen(path, "w");
  if (!in || !out) {
    if (in) fclose(in);
    if (out) fclose(out);
    return -1;
  }
  /* (short lines: the scene reader refuses lines over ~200 characters) */
  fprintf(out, "; written by idra-report experiment: the scene with the experiment's phases\n");
  char line[1024];
  int in_phase = 0;
  while (fgets(line, sizeof line, in)) {
    const char *c = line + strspn(line, " \t");
    if (*c == '[') in_phase = !strncmp(c, "[phase]", 7);
    if (!in_phase) fputs(line, out);
  }
  for (int i = 0; i < n; i++) fprintf(out, "\n[phase]\nfrom_step = %ld\nboard = %s\n", (long)i * len, boards[i]);
  fclose(in);
  return fclose(out) == 0 ? 0 : -1;
}

int experiment_write_scenes(const experiment *x, const char *dir, int short_run) {
  char path[EXPERIMENT_PATH_MAX + 32];
  char train[1][32];
  snprintf(train[0], sizeof train[0], "%s", x->train_board);
  snprintf(path, sizeof path, "%s/scene_train.ini", dir);
  if (write_scene(x, path, train, 1, 0)) return -1;
  snprintf(path, sizeof path, "%s/scene_run.ini", dir);
  char phases[EXPERIMENT_MAX_PHASES][32];
  memcpy(phases, x->phases, sizeof phases);
  return write_scene(x, path, phases, x->n_phases, short_run ? x->short_phase_steps : x->phase_steps);
}

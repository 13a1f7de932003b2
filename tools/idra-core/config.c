#include "config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ini_values.h"

/* NAO H25 V5 head limits (NOTES.md), the gaze box's default. */
#define NAO_YAW_LIMIT 2.0857
#define NAO_PITCH_MIN -0.6720
#define NAO_PITCH_MAX 0.5149

static const char *const FILTER_KINDS[] = {"logpolar_gray", "logpolar_saturation", "logpolar_spectrum",
                                           "cartesian_rgb", "joint_vector", NULL};
static const char *const SENSOR_TYPES[] = {"camera", "joint_state", NULL};
static const char *const INSTINCT_KINDS[] = {"saturation_fraction", "fraction_above", "mean", NULL};
static const char *const BEHAVIOR_KINDS[] = {"gaze", "dynamic", NULL};
static const char *const COMBINE[] = {"max", "mean", "probsum", NULL};
static const char *const SIGNALS[] = {"relevant", "phylogenetic", NULL};
static const char *const PRESETS[] = {"thesis", "faithful", "best", NULL};
static const char *const EXPLORE[] = {"thesis", "appendix_d", "capped", "epsilon", NULL};
static const char *const UNTRIED[] = {"first", "random", NULL};
static const char *const CELLS[] = {"latest", "mean", NULL};
static const char *const NORMALISE[] = {"none", "l2", NULL};
static const char *const WHEN_FULL[] = {"join", "stop", NULL};
static const char *const METRICS[] = {"euclidean", "rms", NULL};
static const char *const ACTIVATIONS[] = {"gaussian", "linear", NULL};
static const char *const CONTRAST[] = {"none", "minmax", NULL};
static const char *const ICA_METHODS[] = {"symmetric", "deflation", NULL};

const char *cfg_filter_kind_name(cfg_filter_kind k) { return k < CFG_FILTER_KINDS ? FILTER_KINDS[k] : "?"; }

size_t cfg_filter_len(const cfg_filter *f, const cfg_sensor *s) {
  switch (f->kind) {
  case CFG_FILTER_LOGPOLAR_GRAY:
  case CFG_FILTER_LOGPOLAR_SATURATION: return (size_t)f->rings * (size_t)f->wedges;
  case CFG_FILTER_LOGPOLAR_SPECTRUM: return (size_t)f->rings * (size_t)f->harmonics;
  case CFG_FILTER_CARTESIAN_RGB: return s ? (size_t)s->width * (size_t)s->height * 3 : 0;
  case CFG_FILTER_JOINT_VECTOR: return (size_t)f->n_joints;
  default: return 0;
  }
}

/* ---- small helpers ---- */

/* Splits a list "a b, c" into at most max names; returns the count, or -1
 * (error recorded) when there are too many or one is too long. */
static int name_list(ini_section *s, ini_entry *e, char names[][CFG_NAME_MAX], int max, ini_errors *errs) {
  int n = 0;
  const char *c = e->value;
  while (*c) {
    while (*c == ' ' || *c == '\t' || *c == ',') c++;
    if (!*c) break;
    size_t len = strcspn(c, " \t,");
    if (n == max) {
      ini_errorf(errs, e->file, e->line, s, e->key, "more than %d names", max);
      return -1;
    }
    if (len >= CFG_NAME_MAX) {
      ini_errorf(errs, e->file, e->line, s, e->key, "name '%.*s' longer than %d characters", (int)len, c,
                 CFG_NAME_MAX - 1);
      return -1;
    }
    memcpy(names[n], c, len);
    names[n][len] = '\0';
    n++;
    c += len;
  }
  return n;
}

static int copy_name(char *dst, size_t cap, const char *src, ini_section *s, ini_errors *errs) {
  if (!*src) {
    ini_errorf(errs, s->file, s->line, s, NULL, "needs a name: [%s NAME]", s->kind);
    return -1;
  }
  if (strlen(src) >= cap) {
    ini_errorf(errs, s->file, s->line, s, NULL, "name longer than %zu characters", cap - 1);
    return -1;
  }
  strcpy(dst, src);
  return 0;
}

static int copy_string(ini_section *s, const char *key, char *dst, size_t cap, ini_errors *errs) {
  ini_entry *e = ini_section_take(s, key);
  if (!e) return 0;
  if (strlen(e->value) >= cap || !*e->value) {
    ini_errorf(errs, e->file, e->line, s, key, "must be 1..%zu characters", cap - 1);
    return -1;
  }
  strcpy(dst, e->value);
  return 0;
}

static int get_enum(ini_section *s, const char *key, const char *const *choices, int *out, ini_errors *errs) {
  return ini_get_enum(s, key, INI_OPTIONAL, choices, out, errs);
}

static int get_int(ini_section *s, const char *key, long lo, long hi, int *out, ini_errors *errs) {
  long v = *out;
  int rc = ini_get_int(s, key, INI_OPTIONAL, lo, hi, &v, errs);
  *out = (int)v;
  return rc;
}

/* Index of the element called nm in an array of structs whose first member
 * is their name, or -1. */
static int find_name(const void *arr, size_t stride, int n, const char *nm) {
  for (int i = 0; i < n; i++)
    if (!strcmp((const char *)arr + (size_t)i * stride, nm)) return i;
  return -1;
}
#define FIND(arr, n, nm) find_name((arr), sizeof (arr)[0], (n), (nm))

static int find_filter(const cfg_robot *r, const char *n) { return FIND(r->filters, r->n_filters, n); }
static int find_sensor(const cfg_robot *r, const char *n) { return FIND(r->sensors, r->n_sensors, n); }
static int find_actuator(const cfg_robot *r, const char *n) { return FIND(r->actuators, r->n_actuators, n); }
static int find_instinct(const cfg_robot *r, const char *n) { return FIND(r->instincts, r->n_instincts, n); }
static int find_rbehavior(const cfg_robot *r, const char *n) { return FIND(r->behaviors, r->n_behaviors, n); }
static int find_module(const cfg_net *n, const char *nm) { return FIND(n->modules, n->n_modules, nm); }

/* Counts the sections of a kind and refuses more than max. */
static int count_kind(ini_doc *doc, const char *kind, int max, ini_errors *errs) {
  int n = 0;
  ini_section *s;
  while ((s = ini_doc_nth(doc, kind, (size_t)n))) {
    if (n == max) ini_errorf(errs, s->file, s->line, s, NULL, "more than %d [%s] sections", max, kind);
    n++;
  }
  return n > max ? max : n;
}

/* ---- robot ---- */

static void load_sensor(cfg_robot *r, ini_section *s, ini_errors *errs) {
  cfg_sensor *x = &r->sensors[r->n_sensors];
  memset(x, 0, sizeof *x);
  if (copy_name(x->name, sizeof x->name, s->name, s, errs)) return;
  int type = 0;
  if (ini_get_enum(s, "type", INI_REQUIRED, SENSOR_TYPES, &type, errs)) return;
  x->type = (cfg_sensor_type)type;
  strcpy(x->channel, type == CFG_SENSOR_CAMERA ? "CAMERA" : "JOINT_STATE");
  copy_string(s, "channel", x->channel, sizeof x->channel, errs);
  if (x->type == CFG_SENSOR_CAMERA) {
    x->width = 160, x->height = 120;
    get_int(s, "width", 2, 4096, &x->width, errs);
    get_int(s, "height", 2, 4096, &x->height, errs);
  } else {
    ini_entry *e = ini_section_take(s, "joints");
    if (!e) {
      ini_errorf(errs, s->file, s->line, s, "joints", "missing (required)");
      return;
    }
    int n = name_list(s, e, x->joints, CFG_MAX_JOINTS, errs);
    if (n == 0) ini_errorf(errs, e->file, e->line, s, "joints", "empty list");
    for (int i = 0; i < n; i++)
      for (int j = 0; j < i; j++)
        if (!strcmp(x->joints[i], x->joints[j]))
          ini_errorf(errs, e->file, e->line, s, "joints", "'%s' listed twice", x->joints[i]);
    x->n_joints = n < 0 ? 0 : n;
  }
  r->n_sensors++;
}

static void load_filter(cfg_robot *r, ini_section *s, ini_errors *errs) {
  cfg_filter *f = &r->filters[r->n_filters];
  memset(f, 0, sizeof *f);
  f->sensor = -1;
  f->rings = 32, f->wedges = 32, f->r_inner = 1, f->r_outer = 0, f->contrast_floor = 0.1;
  f->sigma = 3, f->harmonics = 9, f->gain = 10;
  if (copy_name(f->name, sizeof f->name, s->name, s, errs)) return;
  int kind = 0, bad = 0;
  if (ini_get_enum(s, "kind", INI_REQUIRED, FILTER_KINDS, &kind, errs)) bad = 1;
  f->kind = (cfg_filter_kind)kind;
  const char *sensor = NULL;
  if (ini_get_string(s, "sensor", INI_REQUIRED, &sensor, errs) == 0 && sensor) {
    f->sensor = find_sensor(r, sensor);
    ini_entry *e = ini_section_take(s, "sensor");
    if (f->sensor < 0) {
      ini_errorf(errs, e ? e->file : s->file, e ? e->line : s->line, s, "sensor", "no [sensor %s] in the robot", sensor);
      bad = 1;
    }
  } else {
    bad = 1;
  }
  const cfg_sensor *sn = f->sensor >= 0 ? &r->sensors[f->sensor] : NULL;
  int logpolar = kind <= CFG_FILTER_LOGPOLAR_SPECTRUM;
  if (!bad && logpolar != (sn->type == CFG_SENSOR_CAMERA) && kind != CFG_FILTER_CARTESIAN_RGB) {
    ini_errorf(errs, s->file, s->line, s, "sensor", "a %s filter needs a %s sensor, [sensor %s] is %s",
               FILTER_KINDS[kind], logpolar ? "camera" : "joint_state", sn->name, SENSOR_TYPES[sn->type]);
    bad = 1;
  }
  if (!bad && kind == CFG_FILTER_CARTESIAN_RGB && sn->type != CFG_SENSOR_CAMERA) {
    ini_errorf(errs, s->file, s->line, s, "sensor", "cartesian_rgb needs a camera sensor");
    bad = 1;
  }
  if (logpolar) {
    get_int(s, "rings", 1, 1024, &f->rings, errs);
    get_int(s, "wedges", 1, 1024, &f->wedges, errs);
    ini_get_real(s, "r_inner", INI_OPTIONAL, 0.01, 4096, &f->r_inner, errs);
    ini_get_real(s, "r_outer", INI_OPTIONAL, 0, 4096, &f->r_outer, errs);
    if (f->rings * f->wedges > 16384)
      ini_errorf(errs, s->file, s->line, s, "rings", "rings x wedges = %d exceeds 16384", f->rings * f->wedges);
    if (sn && f->r_outer == 0) f->r_outer = sn->height / 2.0;
    if (f->r_outer > 0 && f->r_outer < f->r_inner)
      ini_errorf(errs, s->file, s->line, s, "r_outer", "%g is below r_inner %g", f->r_outer, f->r_inner);
  }
  if (kind == CFG_FILTER_LOGPOLAR_GRAY) {
    get_enum(s, "contrast", CONTRAST, &f->contrast_minmax, errs);
    ini_get_real(s, "contrast_floor", INI_OPTIONAL, 1e-6, 1, &f->contrast_floor, errs);
  }
  if (kind == CFG_FILTER_LOGPOLAR_SPECTRUM) {
    ini_get_real(s, "sigma", INI_OPTIONAL, 1.5, 6, &f->sigma, errs);
    get_int(s, "harmonics", 1, 64, &f->harmonics, errs);
    ini_get_real(s, "gain", INI_OPTIONAL, 1e-6, 1e6, &f->gain, errs);
    if (f->harmonics > f->wedges / 2 + 1)
      ini_errorf(errs, s->file, s->line, s, "harmonics", "%d exceeds wedges / 2 + 1 = %d", f->harmonics,
                 f->wedges / 2 + 1);
  }
  if (kind == CFG_FILTER_JOINT_VECTOR) {
    ini_entry *e = ini_section_take(s, "joints");
    char names[CFG_MAX_JOINTS][CFG_NAME_MAX];
    int n = e ? name_list(s, e, names, CFG_MAX_JOINTS, errs) : -1;
    if (!e) ini_errorf(errs, s->file, s->line, s, "joints", "missing (required)");
    else if (n == 0) ini_errorf(errs, e->file, e->line, s, "joints", "empty list");
    for (int i = 0; i < n; i++) {
      int j = -1;
      if (sn)
        for (int k = 0; k < sn->n_joints; k++)
          if (!strcmp(sn->joints[k], names[i])) j = k;
      if (sn && j < 0) ini_errorf(errs, e->file, e->line, s, "joints", "'%s' is not a joint of [sensor %s]", names[i], sn->name);
      f->joints[i] = j;
      f->joint_actuator[i] = -1;
    }
    f->n_joints = n < 0 ? 0 : n;
  }
  f->len = cfg_filter_len(f, sn);
  r->n_filters++;
}

static void load_instinct(cfg_robot *r, ini_section *s, ini_errors *errs) {
  cfg_instinct *x = &r->instincts[r->n_instincts];
  memset(x, 0, sizeof *x);
  x->threshold = 0.5, x->gain = 16; /* DESIGN §7; see idra/phylogenetic.h */
  if (copy_name(x->name, sizeof x->name, s->name, s, errs)) return;
  int kind = 0;
  ini_get_enum(s, "kind", INI_REQUIRED, INSTINCT_KINDS, &kind, errs);
  x->kind = (cfg_instinct_kind)kind;
  x->filter = -1;
  ini_entry *e = ini_section_take(s, "filter");
  if (!e) {
    ini_errorf(errs, s->file, s->line, s, "filter", "missing (required)");
  } else {
    x->filter = find_filter(r, e->value);
    if (x->filter < 0) {
      ini_errorf(errs, e->file, e->line, s, "filter", "no [filter %s] in the robot", e->value);
    } else {
      const cfg_filter *f = &r->filters[x->filter];
      if (f->kind == CFG_FILTER_CARTESIAN_RGB)
        ini_errorf(errs, e->file, e->line, s, "filter", "[filter %s] is cartesian_rgb (bytes for viewers, no values)", f->name);
      else if (kind == CFG_INSTINCT_SATURATION_FRACTION && f->kind != CFG_FILTER_LOGPOLAR_SATURATION)
        ini_errorf(errs, e->file, e->line, s, "filter", "saturation_fraction reads a logpolar_saturation filter, [filter %s] is %s",
                   f->name, FILTER_KINDS[f->kind]);
    }
  }
  ini_get_real(s, "threshold", INI_OPTIONAL, -1e6, 1e6, &x->threshold, errs);
  ini_get_real(s, "gain", INI_OPTIONAL, 0, 1e6, &x->gain, errs);
  r->n_instincts++;
}

static void load_actuator(cfg_robot *r, ini_section *s, ini_errors *errs) {
  cfg_actuator *a = &r->actuators[r->n_actuators];
  memset(a, 0, sizeof *a);
  if (copy_name(a->name, sizeof a->name, s->name, s, errs)) return;
  int ok = ini_get_real(s, "min", INI_REQUIRED, -10, 10, &a->lo, errs) == 0;
  ok &= ini_get_real(s, "max", INI_REQUIRED, -10, 10, &a->hi, errs) == 0;
  a->vmax = 1;
  ini_get_real(s, "vmax", INI_REQUIRED, 1e-3, 100, &a->vmax, errs);
  if (ok && a->lo >= a->hi) ini_errorf(errs, s->file, s->line, s, "max", "%g is not above min %g", a->hi, a->lo);
  r->n_actuators++;
}

static void load_rbehavior(cfg_robot *r, ini_section *s, ini_errors *errs) {
  cfg_robot_behavior *b = &r->behaviors[r->n_behaviors];
  memset(b, 0, sizeof *b);
  if (copy_name(b->name, sizeof b->name, s->name, s, errs)) return;
  int kind = 0;
  ini_get_enum(s, "kind", INI_REQUIRED, BEHAVIOR_KINDS, &kind, errs);
  b->kind = (cfg_behavior_kind)kind;
  strcpy(b->channel, kind == CFG_BEHAVIOR_GAZE ? "JOINT_COMMAND" : "MOTOR_COMMAND");
  copy_string(s, "channel", b->channel, sizeof b->channel, errs);
  ini_entry *e = ini_section_take(s, "actuators");
  char names[CFG_MAX_ACTUATORS][CFG_NAME_MAX];
  int n = e ? name_list(s, e, names, CFG_MAX_ACTUATORS, errs) : -1;
  if (!e) ini_errorf(errs, s->file, s->line, s, "actuators", "missing (required)");
  else if (n == 0) ini_errorf(errs, e->file, e->line, s, "actuators", "empty list");
  for (int i = 0; i < n; i++) {
    b->actuators[i] = find_actuator(r, names[i]);
    if (b->actuators[i] < 0) ini_errorf(errs, e->file, e->line, s, "actuators", "no [actuator %s] in the robot", names[i]);
    for (int j = 0; j < i; j++)
      if (!strcmp(names[i], names[j])) ini_errorf(errs, e->file, e->line, s, "actuators", "'%s' listed twice", names[i]);
  }
  b->n_actuators = n < 0 ? 0 : n;
  /* gaze: thesis constants (§5.1.3 code), the head's joint limits as the box */
  b->c1 = 0.05, b->c2 = 15, b->c3 = 0.5;
  b->yaw_min = -NAO_YAW_LIMIT, b->yaw_max = NAO_YAW_LIMIT, b->pitch_min = NAO_PITCH_MIN, b->pitch_max = NAO_PITCH_MAX;
  /* dynamic: §5.2.2 primitives, DESIGN §2 stroke */
  b->joints_filter = -1, b->primitives = 5, b->sigma = 6.7, b->samples = 20, b->duration = 1.0, b->stroke = 1.0;
  if (kind == CFG_BEHAVIOR_GAZE) {
    if (n >= 0 && n != 2 && e)
      ini_errorf(errs, e->file, e->line, s, "actuators", "a gaze behavior drives 2 actuators (yaw, pitch), not %d", n);
    ini_get_real(s, "c1", INI_OPTIONAL, 0, 0.999, &b->c1, errs);
    ini_get_real(s, "c2", INI_OPTIONAL, 0, 1e3, &b->c2, errs);
    ini_get_real(s, "c3", INI_OPTIONAL, 0, 10, &b->c3, errs);
    ini_get_real(s, "yaw_min", INI_OPTIONAL, -10, 10, &b->yaw_min, errs);
    ini_get_real(s, "yaw_max", INI_OPTIONAL, -10, 10, &b->yaw_max, errs);
    ini_get_real(s, "pitch_min", INI_OPTIONAL, -10, 10, &b->pitch_min, errs);
    ini_get_real(s, "pitch_max", INI_OPTIONAL, -10, 10, &b->pitch_max, errs);
    ini_get_real(s, "max_speed", INI_OPTIONAL, 0, 100, &b->max_speed, errs);
    if (b->yaw_min > b->yaw_max) ini_errorf(errs, s->file, s->line, s, "yaw_max", "below yaw_min");
    if (b->pitch_min > b->pitch_max) ini_errorf(errs, s->file, s->line, s, "pitch_max", "below pitch_min");
    for (int i = 0; i < b->n_actuators && i < 2; i++) {
      if (b->actuators[i] < 0) continue;
      const cfg_actuator *a = &r->actuators[b->actuators[i]];
      double lo = i ? b->pitch_min : b->yaw_min, hi = i ? b->pitch_max : b->yaw_max;
      if (lo < a->lo - 1e-9 || hi > a->hi + 1e-9)
        ini_errorf(errs, s->file, s->line, s, i ? "pitch_min" : "yaw_min",
                   "box [%g, %g] leaves [actuator %s]'s limits [%g, %g]", lo, hi, a->name, a->lo, a->hi);
    }
  } else {
    ini_entry *jf = ini_section_take(s, "joints_filter");
    if (jf) {
      b->joints_filter = find_filter(r, jf->value);
      if (b->joints_filter < 0) ini_errorf(errs, jf->file, jf->line, s, "joints_filter", "no [filter %s] in the robot", jf->value);
      else if (r->filters[b->joints_filter].kind != CFG_FILTER_JOINT_VECTOR)
        ini_errorf(errs, jf->file, jf->line, s, "joints_filter", "[filter %s] is not a joint_vector", jf->value);
    }
    get_int(s, "primitives", 1, 32, &b->primitives, errs);
    ini_get_real(s, "sigma", INI_OPTIONAL, 0.1, 100, &b->sigma, errs);
    get_int(s, "samples", 1, 1024, &b->samples, errs);
    ini_get_real(s, "duration", INI_OPTIONAL, 0.01, 60, &b->duration, errs);
    ini_get_real(s, "stroke", INI_OPTIONAL, 0, 10, &b->stroke, errs);
  }
  r->n_behaviors++;
}

/* Loads every [KIND NAME] section of doc, in file order, with load. */
static void load_kind(cfg_robot *r, ini_doc *doc, const char *kind, int max,
                      void (*load)(cfg_robot *, ini_section *, ini_errors *), ini_errors *errs) {
  int n = count_kind(doc, kind, max, errs);
  for (int i = 0; i < n; i++) {
    ini_section *x = ini_doc_nth(doc, kind, (size_t)i);
    x->used = 1;
    load(r, x, errs);
  }
}

static void load_robot(cfg_robot *r, ini_doc *doc, ini_errors *errs) {
  ini_section *s = ini_doc_find(doc, "robot", "");
  strcpy(r->name, "robot");
  strcpy(r->lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  strcpy(r->prefix, "IDRA_");
  r->sensor_timeout_ms = 1000;
  if (!s) {
    ini_errorf(errs, r->file, 0, NULL, NULL, "no [robot] section (is this a robot file?)");
  } else {
    s->used = 1;
    copy_string(s, "name", r->name, sizeof r->name, errs);
    copy_string(s, "lcm_url", r->lcm_url, sizeof r->lcm_url, errs);
    copy_string(s, "prefix", r->prefix, sizeof r->prefix, errs);
    get_int(s, "sensor_timeout_ms", 1, 600000, &r->sensor_timeout_ms, errs);
  }
  /* Kinds in dependency order: sensors, filters, actuators, instincts, behaviors. */
  load_kind(r, doc, "sensor", CFG_MAX_SENSORS, load_sensor, errs);
  load_kind(r, doc, "filter", CFG_MAX_FILTERS, load_filter, errs);
  load_kind(r, doc, "actuator", CFG_MAX_ACTUATORS, load_actuator, errs);
  load_kind(r, doc, "instinct", CFG_MAX_INSTINCTS, load_instinct, errs);
  load_kind(r, doc, "behavior", CFG_MAX_BEHAVIORS, load_rbehavior, errs);
  /* joint_vector filters take their limits from the actuators of the same name. */
  for (int i = 0; i < r->n_filters; i++) {
    cfg_filter *f = &r->filters[i];
    if (f->kind != CFG_FILTER_JOINT_VECTOR || f->sensor < 0) continue;
    for (int j = 0; j < f->n_joints; j++) {
      if (f->joints[j] < 0) continue;
      const char *jn = r->sensors[f->sensor].joints[f->joints[j]];
      f->joint_actuator[j] = find_actuator(r, jn);
      if (f->joint_actuator[j] < 0) {
        ini_section *x = ini_doc_find(doc, "filter", f->name);
        ini_errorf(errs, x->file, x->line, x, "joints", "joint '%s' has no [actuator %s] giving its limits", jn, jn);
      }
    }
  }
}

/* ---- net ---- */

/* Inputs of a module: filters of the robot or modules of the net (names of
 * every module are known before any module is parsed). */
static void parse_inputs(const cfg_net *net, const cfg_robot *r, ini_section *s, const char *key, int feedback,
                         cfg_module *m, ini_errors *errs) {
  ini_entry *e = ini_section_take(s, key);
  if (!e) return;
  char names[CFG_MAX_INPUTS][CFG_NAME_MAX];
  int n = name_list(s, e, names, CFG_MAX_INPUTS - m->n_inputs, errs);
  for (int i = 0; i < n; i++) {
    cfg_input in = {0, -1, feedback, 0};
    int f = find_filter(r, names[i]), mod = find_module(net, names[i]);
    if (f >= 0) {
      in.index = f;
      in.len = r->filters[f].len;
      if (r->filters[f].kind == CFG_FILTER_CARTESIAN_RGB) {
        ini_errorf(errs, e->file, e->line, s, key, "[filter %s] is cartesian_rgb (bytes for viewers, not a module input)",
                   names[i]);
        continue;
      }
      if (feedback) {
        ini_errorf(errs, e->file, e->line, s, key, "'%s' is a filter: only modules make feedback links", names[i]);
        continue;
      }
    } else if (mod >= 0) {
      if (!strcmp(net->modules[mod].name, m->name) && !feedback) {
        ini_errorf(errs, e->file, e->line, s, key, "a module cannot read itself except through feedback");
        continue;
      }
      in.is_module = 1;
      in.index = mod;
    } else {
      ini_errorf(errs, e->file, e->line, s, key, "'%s' is neither a filter of the robot (%s) nor a module of the net",
                 names[i], r->file);
      continue;
    }
    for (int k = 0; k < m->n_inputs; k++)
      if (m->inputs[k].is_module == in.is_module && m->inputs[k].index == in.index)
        ini_errorf(errs, e->file, e->line, s, key, "'%s' is an input twice", names[i]);
    m->inputs[m->n_inputs++] = in;
  }
}

/* Signal links (A.2 linkSigList): other modules' relevant signals. */
static void parse_signals(const cfg_net *net, ini_section *s, const char *key, int feedback, cfg_module *m,
                          ini_errors *errs) {
  ini_entry *e = ini_section_take(s, key);
  if (!e) return;
  char names[CFG_MAX_INPUTS][CFG_NAME_MAX];
  int n = name_list(s, e, names, CFG_MAX_INPUTS - m->n_signals, errs);
  for (int i = 0; i < n; i++) {
    int mod = find_module(net, names[i]);
    if (mod < 0) {
      ini_errorf(errs, e->file, e->line, s, key, "no [module %s] in the net", names[i]);
      continue;
    }
    if (!strcmp(names[i], m->name) && !feedback) {
      ini_errorf(errs, e->file, e->line, s, key, "a module cannot read its own signal except through feedback");
      continue;
    }
    m->signal_feedback[m->n_signals] = feedback;
    m->signals[m->n_signals++] = mod;
  }
}

static void load_module(cfg_net *net, const cfg_robot *r, ini_section *s, cfg_module *m, ini_errors *errs) {
  m->file = s->file, m->line = s->line;
  /* Thesis values (§5.1.2, §5.1.3): ICA list, 0.6 thresholds, 128 categories, 0.8 / 0.1 Hebbian. */
  m->layer = 1;
  m->ica_samples = 2000, m->ica_components = 32, m->ica_max_iter = 200, m->ica_tol = 1e-5, m->ica_eig_threshold = 1e-4;
  m->normalise_l2 = 0, m->full_stop = 0, m->max_categories = 128, m->join_threshold = 0.6, m->width = 0.5, m->gate = 0.6;
  m->learning_rate = 0.1, m->fix_threshold = 0.8, m->hebbian = CFG_SIGNAL_RELEVANT;
  get_int(s, "layer", 1, CFG_MAX_LAYERS, &m->layer, errs);
  parse_inputs(net, r, s, "inputs", 0, m, errs);
  parse_inputs(net, r, s, "feedback", 1, m, errs);
  parse_signals(net, s, "signals", 0, m, errs);
  parse_signals(net, s, "feedback_signals", 1, m, errs);
  if (m->n_inputs == 0 && !ini_section_take(s, "inputs"))
    ini_errorf(errs, s->file, s->line, s, "inputs", "missing (required)");
  ini_get_uint32(s, "ica_samples", INI_OPTIONAL, 2, 1u << 24, &m->ica_samples, errs);
  ini_get_uint32(s, "ica_components", INI_OPTIONAL, 1, 256, &m->ica_components, errs);
  ini_get_uint32(s, "ica_max_iter", INI_OPTIONAL, 1, 100000, &m->ica_max_iter, errs);
  ini_get_real(s, "ica_tol", INI_OPTIONAL, 1e-9, 0.5, &m->ica_tol, errs);
  ini_get_real(s, "ica_eig_threshold", INI_OPTIONAL, 0, 0.5, &m->ica_eig_threshold, errs);
  get_enum(s, "ica_method", ICA_METHODS, &m->ica_deflation, errs);
  get_enum(s, "normalise", NORMALISE, &m->normalise_l2, errs);
  ini_get_uint32(s, "max_categories", INI_OPTIONAL, 1, 4096, &m->max_categories, errs);
  ini_get_real(s, "join_threshold", INI_OPTIONAL, 1e-6, 1e3, &m->join_threshold, errs);
  ini_get_real(s, "min_centroid_distance", INI_OPTIONAL, 0, 1e3, &m->min_centroid_distance, errs);
  ini_get_uint32(s, "max_points", INI_OPTIONAL, 0, UINT32_MAX / 2, &m->max_points, errs);
  get_enum(s, "metric", METRICS, &m->metric_rms, errs);
  get_enum(s, "activation", ACTIVATIONS, &m->activation_linear, errs);
  ini_get_real(s, "width", INI_OPTIONAL, 1e-6, 1e3, &m->width, errs);
  ini_get_real(s, "gate", INI_OPTIONAL, 0, 1, &m->gate, errs);
  get_enum(s, "when_full", WHEN_FULL, &m->full_stop, errs);
  ini_get_real(s, "learning_rate", INI_OPTIONAL, 1e-6, 1, &m->learning_rate, errs);
  ini_get_real(s, "fix_threshold", INI_OPTIONAL, 1e-6, 2, &m->fix_threshold, errs);
  int h = (int)m->hebbian;
  for (size_t k = 0; k < s->n_entries; k++)
    if (!strcmp(s->entries[k].key, "hebbian")) m->hebbian_set = 1;
  if (get_enum(s, "hebbian", SIGNALS, &h, errs) == 0) m->hebbian = (cfg_signal)h;
}

static void load_nbehavior(cfg_net *net, const cfg_robot *r, ini_section *s, ini_errors *errs) {
  cfg_net_behavior *b = &net->behaviors[net->n_behaviors];
  memset(b, 0, sizeof *b);
  if (copy_name(b->name, sizeof b->name, s->name, s, errs)) return;
  b->robot_behavior = find_rbehavior(r, b->name);
  if (b->robot_behavior < 0) {
    ini_errorf(errs, s->file, s->line, s, NULL, "the robot (%s) has no [behavior %s]", r->file, b->name);
    return;
  }
  const cfg_robot_behavior *rb = &r->behaviors[b->robot_behavior];
  b->signal_module = net->output, b->state_module = -1;
  ini_entry *e = ini_section_take(s, "signal");
  if (e) {
    b->signal_module = find_module(net, e->value);
    if (b->signal_module < 0) ini_errorf(errs, e->file, e->line, s, "signal", "no [module %s] in the net", e->value);
  }
  if (rb->kind == CFG_BEHAVIOR_DYNAMIC) {
    int preset = 0;
    get_enum(s, "preset", PRESETS, &preset, errs);
    b->preset = preset;
    /* Preset values (idra/behavior.h idra_motor_preset_get), overridable key by key. */
    static const struct {
      int state, clusters, reward, hebbian, cell_mean, explore, untried_random;
      double select, capped_thr, eps;
      int k;
    } P[3] = {
      {CFG_STATE_NETWORK, 100, CFG_SIGNAL_RELEVANT, CFG_SIGNAL_RELEVANT, 0, 0, 0, 0.8, 0.3, 0.1, 5},
      {CFG_STATE_NETWORK, 25, CFG_SIGNAL_RELEVANT, CFG_SIGNAL_PHYLOGENETIC, 0, 3, 1, 0.8, 0.3, 0.1, 5},
      {CFG_STATE_JOINTS, 25, CFG_SIGNAL_PHYLOGENETIC, CFG_SIGNAL_RELEVANT, 1, 2, 1, 0.8, 0.3, 0.1, 5},
    };
    b->state = (cfg_state_source)P[preset].state;
    b->clusters = (uint32_t)P[preset].clusters;
    b->reward = (cfg_signal)P[preset].reward, b->hebbian = (cfg_signal)P[preset].hebbian;
    b->cell_mean = P[preset].cell_mean, b->explore = P[preset].explore, b->untried_random = P[preset].untried_random;
    b->select_threshold = P[preset].select, b->capped_threshold = P[preset].capped_thr, b->epsilon = P[preset].eps;
    b->capped_k = (uint32_t)P[preset].k;
    b->motor_samples = 2000, b->kmeans_max_iter = 100, b->max_movements = 256;
    ini_entry *st = ini_section_take(s, "state");
    if (st) {
      if (!strcmp(st->value, "network")) b->state = CFG_STATE_NETWORK;
      else if (!strcmp(st->value, "joints")) b->state = CFG_STATE_JOINTS;
      else if ((b->state_module = find_module(net, st->value)) >= 0) b->state = CFG_STATE_MODULE;
      else ini_errorf(errs, st->file, st->line, s, "state", "'%s' is not network, joints or a module of the net", st->value);
    }
    ini_get_uint32(s, "clusters", INI_OPTIONAL, 1, 1024, &b->clusters, errs);
    ini_get_uint32(s, "motor_samples", INI_OPTIONAL, 1, 1u << 20, &b->motor_samples, errs);
    ini_get_uint32(s, "kmeans_max_iter", INI_OPTIONAL, 1, 100000, &b->kmeans_max_iter, errs);
    ini_get_uint32(s, "max_movements", INI_OPTIONAL, 1, 1024, &b->max_movements, errs);
    int v = (int)b->reward;
    if (get_enum(s, "reward", SIGNALS, &v, errs) == 0) b->reward = (cfg_signal)v;
    v = (int)b->hebbian;
    if (get_enum(s, "hebbian", SIGNALS, &v, errs) == 0) b->hebbian = (cfg_signal)v;
    get_enum(s, "cells", CELLS, &b->cell_mean, errs);
    get_enum(s, "explore", EXPLORE, &b->explore, errs);
    get_enum(s, "untried", UNTRIED, &b->untried_random, errs);
    ini_get_real(s, "select_threshold", INI_OPTIONAL, 0, 1, &b->select_threshold, errs);
    ini_get_real(s, "capped_threshold", INI_OPTIONAL, 0, 1, &b->capped_threshold, errs);
    ini_get_real(s, "epsilon", INI_OPTIONAL, 0, 1, &b->epsilon, errs);
    ini_get_uint32(s, "capped_k", INI_OPTIONAL, 1, 1024, &b->capped_k, errs);
    if (b->clusters >= b->motor_samples)
      ini_errorf(errs, s->file, s->line, s, "clusters", "%u clusters need more than %u motor_samples", b->clusters,
                 b->motor_samples);
    if (b->state == CFG_STATE_JOINTS && rb->joints_filter < 0)
      ini_errorf(errs, s->file, s->line, s, "state", "joints needs the robot's [behavior %s] to name a joints_filter", b->name);
  }
  net->n_behaviors++;
}

/* Evaluation order: by layer, then so that every forward input comes first. */
static void order_modules(cfg_net *net, ini_errors *errs) {
  int done[CFG_MAX_MODULES] = {0}, n = 0;
  while (n < net->n_modules) {
    int progress = 0;
    for (int layer = 1; layer <= CFG_MAX_LAYERS && !progress; layer++)
      for (int i = 0; i < net->n_modules; i++) {
        cfg_module *m = &net->modules[i];
        if (done[i] || m->layer != layer) continue;
        int ready = 1;
        for (int k = 0; k < m->n_inputs; k++)
          if (m->inputs[k].is_module && !m->inputs[k].feedback && !done[m->inputs[k].index]) ready = 0;
        if (!ready) continue;
        done[i] = 1, net->order[n++] = i, progress = 1;
        break;
      }
    if (!progress) {
      for (int i = 0; i < net->n_modules; i++)
        if (!done[i])
          ini_errorf(errs, net->modules[i].file, net->modules[i].line, NULL, NULL,
                     "[module %s] is in a cycle of forward links (mark one link as feedback)", net->modules[i].name);
      return;
    }
  }
}

static void load_net(cfg_net *net, const cfg_robot *r, ini_doc *doc, ini_errors *errs) {
  strcpy(net->name, "net");
  net->seed = 1, net->output = -1, net->arena_mb = 512, net->combine = 0;
  ini_section *s = ini_doc_find(doc, "net", "");
  const char *output = NULL;
  ini_entry *oe = NULL;
  if (!s) {
    ini_errorf(errs, net->file, 0, NULL, NULL, "no [net] section (is this a net file?)");
  } else {
    s->used = 1;
    copy_string(s, "name", net->name, sizeof net->name, errs);
    long seed = 1;
    if (ini_get_int(s, "seed", INI_OPTIONAL, 0, 0x7fffffffL, &seed, errs) == 0) net->seed = (uint64_t)seed;
    ini_get_uint32(s, "save_every", INI_OPTIONAL, 0, UINT32_MAX, &net->save_every, errs);
    ini_get_real(s, "arena_mb", INI_OPTIONAL, 0.001, 65536, &net->arena_mb, errs);
    oe = ini_section_take(s, "output");
    output = oe ? oe->value : NULL;
  }
  ini_section *ph = ini_doc_find(doc, "phylogenetic", "");
  if (ph) {
    ph->used = 1;
    ini_entry *e = ini_section_take(ph, "instincts");
    char names[CFG_MAX_INSTINCTS][CFG_NAME_MAX];
    int n = e ? name_list(ph, e, names, CFG_MAX_INSTINCTS, errs) : 0;
    for (int i = 0; i < n; i++) {
      int k = find_instinct(r, names[i]);
      if (k < 0) ini_errorf(errs, e->file, e->line, ph, "instincts", "no [instinct %s] in the robot (%s)", names[i], r->file);
      else net->instincts[net->n_instincts++] = k;
    }
    get_enum(ph, "combine", COMBINE, &net->combine, errs);
  }
  /* Module names first, so inputs may name any module. */
  int n = count_kind(doc, "module", CFG_MAX_MODULES, errs);
  for (int i = 0; i < n; i++) {
    ini_section *x = ini_doc_nth(doc, "module", (size_t)i);
    x->used = 1;
    if (copy_name(net->modules[net->n_modules].name, CFG_NAME_MAX, x->name, x, errs)) continue;
    if (find_filter(r, x->name) >= 0)
      ini_errorf(errs, x->file, x->line, x, NULL, "name '%s' is also a filter of the robot", x->name);
    net->n_modules++;
  }
  int k = 0;
  for (int i = 0; i < n; i++) {
    ini_section *x = ini_doc_nth(doc, "module", (size_t)i);
    if (k < net->n_modules && !strcmp(net->modules[k].name, x->name)) load_module(net, r, x, &net->modules[k++], errs);
  }
  if (net->n_modules == 0) ini_errorf(errs, net->file, 0, NULL, NULL, "no [module NAME] section: the net has no Intentional Module");
  for (int i = 0; i < net->n_modules; i++) {
    cfg_module *m = &net->modules[i];
    for (int j = 0; j < m->n_inputs; j++) {
      cfg_input *in = &m->inputs[j];
      if (!in->is_module) continue;
      const cfg_module *src = &net->modules[in->index];
      in->len = src->max_categories;
      if (!in->feedback && src->layer >= m->layer)
        ini_errorf(errs, m->file, m->line, NULL, NULL,
                   "[module %s] inputs: '%s' is in layer %d, not below layer %d (a forward link goes up; mark it feedback)",
                   m->name, src->name, src->layer, m->layer);
    }
    m->dim = 0;
    for (int j = 0; j < m->n_inputs; j++) m->dim += m->inputs[j].len;
    if (m->dim > 65536)
      ini_errorf(errs, m->file, m->line, NULL, NULL, "[module %s] inputs: dimension %zu exceeds 65536", m->name, m->dim);
  }
  if (net->n_modules) {
    if (output) {
      net->output = find_module(net, output);
      if (net->output < 0) ini_errorf(errs, oe->file, oe->line, s, "output", "no [module %s] in the net", output);
    } else {
      int top = 0;
      for (int i = 0; i < net->n_modules; i++)
        if (net->modules[i].layer > net->modules[top].layer) top = i;
      net->output = top;
    }
    for (int i = 0; i < net->n_modules; i++)
      if (net->modules[i].layer > net->n_layers) net->n_layers = net->modules[i].layer;
    order_modules(net, errs);
  }
  n = count_kind(doc, "behavior", CFG_MAX_BEHAVIORS, errs);
  for (int i = 0; i < n; i++) {
    ini_section *x = ini_doc_nth(doc, "behavior", (size_t)i);
    x->used = 1;
    load_nbehavior(net, r, x, errs);
  }
  /* Hebbian signal: a module without its own takes the dynamic behavior's preset. */
  for (int i = 0; i < net->n_behaviors; i++) {
    cfg_net_behavior *b = &net->behaviors[i];
    const cfg_robot_behavior *rb = &r->behaviors[b->robot_behavior];
    if (rb->kind != CFG_BEHAVIOR_DYNAMIC) continue;
    for (int j = 0; j < net->n_modules; j++)
      if (!net->modules[j].hebbian_set) net->modules[j].hebbian = b->hebbian;
    switch (b->state) {
    case CFG_STATE_NETWORK: b->state_dim = net->output >= 0 ? net->modules[net->output].max_categories : 0; break;
    case CFG_STATE_MODULE: b->state_dim = net->modules[b->state_module].max_categories; break;
    case CFG_STATE_JOINTS: b->state_dim = rb->joints_filter >= 0 ? r->filters[rb->joints_filter].len : 0; break;
    }
    if (b->state_dim > 1024) {
      ini_section *x = ini_doc_find(doc, "behavior", b->name);
      ini_errorf(errs, x->file, x->line, x, "state", "motor state dimension %zu exceeds 1024", b->state_dim);
    }
  }
}

/* ---- the effective configuration, its hash ---- */

static void append(char **buf, size_t *len, size_t *cap, const char *s) {
  size_t n = strlen(s);
  if (*len + n + 1 > *cap) {
    *cap = (*len + n + 1) * 2;
    *buf = realloc(*buf, *cap);
    if (!*buf) abort();
  }
  memcpy(*buf + *len, s, n + 1);
  *len += n;
}

static void canonical_doc(const ini_doc *doc, const char *title, char **buf, size_t *len, size_t *cap) {
  append(buf, len, cap, title);
  for (size_t i = 0; i < doc->n_sections; i++) {
    const ini_section *s = &doc->sections[i];
    append(buf, len, cap, "[");
    append(buf, len, cap, s->kind);
    if (s->name[0]) append(buf, len, cap, " "), append(buf, len, cap, s->name);
    append(buf, len, cap, "]\n");
    for (size_t j = 0; j < s->n_entries; j++) {
      append(buf, len, cap, s->entries[j].key);
      append(buf, len, cap, " = ");
      append(buf, len, cap, s->entries[j].value);
      append(buf, len, cap, "\n");
    }
  }
}

static int apply_set(cfg_all *cfg, const char *set, ini_errors *errs) {
  const char *eq = strchr(set, '=');
  const char *last_dot = NULL;
  for (const char *p = set; eq && p < eq; p++)
    if (*p == '.') last_dot = p;
  if (last_dot) {
    char sect[256];
    size_t sl = (size_t)(last_dot - set);
    if (sl < sizeof sect) {
      memcpy(sect, set, sl);
      sect[sl] = '\0';
      char *colon = strchr(sect, ':');
      const char *name = "";
      if (colon) *colon = '\0', name = colon + 1;
      if (!ini_doc_find(&cfg->net_doc, sect, name) && ini_doc_find(&cfg->robot_doc, sect, name))
        return ini_doc_override(&cfg->robot_doc, set, errs);
    }
  }
  return ini_doc_override(&cfg->net_doc, set, errs);
}

int cfg_load(cfg_all *cfg, const char *robot_path, const char *net_path, const char *const *sets, int n_sets,
             ini_errors *errs) {
  memset(cfg, 0, sizeof *cfg);
  size_t before = errs->count;
  snprintf(cfg->robot.file, sizeof cfg->robot.file, "%s", robot_path);
  snprintf(cfg->net.file, sizeof cfg->net.file, "%s", net_path);
  int rr = ini_doc_load(&cfg->robot_doc, robot_path, errs);
  int rn = ini_doc_load(&cfg->net_doc, net_path, errs);
  if (rr != 0) ini_errorf(errs, robot_path, 0, NULL, NULL, "cannot read the robot file");
  if (rn != 0) ini_errorf(errs, net_path, 0, NULL, NULL, "cannot read the net file");
  if (rr != 0 || rn != 0) return (int)(errs->count - before);
  for (int i = 0; i < n_sets; i++) apply_set(cfg, sets[i], errs);
  load_robot(&cfg->robot, &cfg->robot_doc, errs);
  load_net(&cfg->net, &cfg->robot, &cfg->net_doc, errs);
  ini_doc_report_unused(&cfg->robot_doc, errs);
  ini_doc_report_unused(&cfg->net_doc, errs);
  size_t len = 0, cap = 0;
  canonical_doc(&cfg->robot_doc, "# robot\n", &cfg->canonical, &len, &cap);
  canonical_doc(&cfg->net_doc, "# net\n", &cfg->canonical, &len, &cap);
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < len; i++) h = (h ^ (uint8_t)cfg->canonical[i]) * 1099511628211ull;
  cfg->hash = h;
  return (int)(errs->count - before);
}

void cfg_free(cfg_all *cfg) {
  free(cfg->canonical);
  ini_doc_free(&cfg->robot_doc);
  ini_doc_free(&cfg->net_doc);
  memset(cfg, 0, sizeof *cfg);
}

#include "config.h"
#include "placement.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ini_values.h"
#include "keys.h"

const key_name cfg_sensor_type_names[] = {
    {"camera", CFG_SENSOR_CAMERA}, {"joint_state", CFG_SENSOR_JOINT_STATE}, {NULL, 0}};

#define BIT(k) (1u << (k))

/* ---- the host-only key tables (names, links, channels, limits) ---- */

static void robot_defaults(void *p) {
  cfg_robot *r = p;
  strcpy(r->name, "robot");
  strcpy(r->lcm_url, "udpm://239.255.76.67:7667?ttl=0");
  strcpy(r->prefix, "IDRA_");
  r->sensor_timeout_ms = 1000;
  r->seq_window = 1000;
  r->seq_resync = 16;
}
static const key_name bool_names[] = {{"false", 0}, {"true", 1}, {NULL, 0}};
static const key_name link_mode_names[] = {{"sync", CFG_LINKS_SYNC}, {"async", CFG_LINKS_ASYNC}, {NULL, 0}};
static const key_name link_messages_names[] = {
    {"module", CFG_LINK_MESSAGES_MODULE}, {"node", CFG_LINK_MESSAGES_NODE}, {NULL, 0}};
#define RB(f) KEY_FIELD(cfg_robot, f)
static const key_def robot_rows[] = {
    {"name", RB(name), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "the robot's name", NULL},
    {"lcm_url", RB(lcm_url), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "LCM provider URL (ttl=0 keeps traffic on the host)", NULL},
    {"allow_network", RB(allow_network), KEY_ENUM, 0, 0, bool_names, 0, 0, NULL,
     "accept an lcm_url with ttl > 0, whose packets may leave this host (as --allow-network)", NULL},
    {"prefix", RB(prefix), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "channel prefix", NULL},
    {"sensor_timeout_ms", RB(sensor_timeout_ms), KEY_INT, 1, 600000, NULL, 0, 0, NULL,
     "an incomplete set of sensor messages is dropped after this, ms", NULL},
    {"seq_window", RB(seq_window), KEY_INT, 1, 1000000000, NULL, 0, 0, NULL,
     "a sensor message of the running session is accepted if its seq is the last step's or in (last, last + this]",
     NULL},
    {"seq_resync", RB(seq_resync), KEY_INT, 1, 1000000, NULL, 0, 0, NULL,
     "after this many sensor messages in a row outside the window, the next one is accepted (a robot that jumped)",
     NULL},
};
static const key_table robot_keys = KEY_TABLE("robot", "the robot", robot_rows, cfg_robot, robot_defaults, NULL, 0);

static void sensor_defaults(void *p) {
  cfg_sensor *x = p;
  x->width = 160, x->height = 120;
}
#define SN(f) KEY_FIELD(cfg_sensor, f)
static const key_def sensor_rows[] = {
    {"type", SN(type), KEY_ENUM, 0, 0, cfg_sensor_type_names, 0, KEY_REQUIRED | KEY_EARLY, NULL, "what it publishes", NULL},
    {"channel", SN(channel), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "LCM channel without the prefix", "CAMERA or JOINT_STATE"},
    {"width", SN(width), KEY_INT, 2, IDRA_IMAGE_MAX_SIDE, NULL, BIT(CFG_SENSOR_CAMERA), 0, NULL, "frame width, px", NULL},
    {"height", SN(height), KEY_INT, 2, IDRA_IMAGE_MAX_SIDE, NULL, BIT(CFG_SENSOR_CAMERA), 0, NULL, "frame height, px", NULL},
    {"joints", SN(joints_text), KEY_TEXT, 0, 0, NULL, BIT(CFG_SENSOR_JOINT_STATE), KEY_REQUIRED, NULL,
     "names of the joints it reports", NULL},
};
static const key_table sensor_keys =
    KEY_TABLE("sensor", "a sensor of the robot", sensor_rows, cfg_sensor, sensor_defaults, cfg_sensor_type_names, 0);

#define FL(f) KEY_FIELD(cfg_filter, f)
static const key_def filter_rows[] = {
    {"kind", FL(kind), KEY_ENUM, 0, 0, idra_filter_kind_names, 0, KEY_REQUIRED | KEY_EARLY, NULL, "what it computes", NULL},
    {"sensor", FL(sensor_text), KEY_TEXT, 0, 0, NULL, 0, KEY_REQUIRED | KEY_EARLY, NULL, "the sensor it reads", NULL},
    {"joints", FL(joints_text), KEY_TEXT, 0, 0, NULL, BIT(IDRA_FILTER_JOINT_VECTOR), KEY_REQUIRED, NULL,
     "joints of the sensor, each with an [actuator] of the same name for the limits", NULL},
};
static const key_table filter_keys =
    KEY_TABLE("filter", "a filter of the robot", filter_rows, cfg_filter, NULL, idra_filter_kind_names, 0);

#define IN(f) KEY_FIELD(cfg_instinct, f)
static const key_def instinct_rows[] = {
    {"filter", IN(filter_text), KEY_TEXT, 0, 0, NULL, 0, KEY_REQUIRED, NULL,
     "the filter it reads (saturation_fraction: a logpolar_saturation filter)", NULL},
};
static const key_table instinct_keys = KEY_TABLE("instinct", "an instinct's input", instinct_rows, cfg_instinct, NULL, NULL, 0);

#define AC(f) KEY_FIELD(cfg_actuator, f)
static const key_def actuator_rows[] = {
    {"min", AC(min), KEY_REAL, -10, 10, NULL, 0, KEY_REQUIRED, NULL, "lower joint limit, rad", NULL},
    {"max", AC(max), KEY_REAL, -10, 10, NULL, 0, KEY_REQUIRED, NULL, "upper joint limit, rad", NULL},
    {"vmax", AC(vmax), KEY_REAL, 1e-3, 100, NULL, 0, KEY_REQUIRED, NULL, "top speed, rad/s", NULL},
};
static const key_table actuator_keys = KEY_TABLE("actuator", "a joint the robot moves", actuator_rows, cfg_actuator, NULL, NULL, 0);

#define RBH(f) KEY_FIELD(cfg_robot_behavior, f)
static const key_def rbehavior_rows[] = {
    {"kind", RBH(kind), KEY_ENUM, 0, 0, param_behavior_kind_names, 0, KEY_REQUIRED | KEY_EARLY, NULL,
     "gaze walk (experiment 1) or dynamic behavior (§3.2)", NULL},
    {"actuators", RBH(actuators_text), KEY_TEXT, 0, 0, NULL, 0, KEY_REQUIRED, NULL,
     "actuators it drives (gaze: yaw then pitch)", NULL},
    {"channel", RBH(channel), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "command channel without the prefix",
     "JOINT_COMMAND or MOTOR_COMMAND"},
    {"max_speed", RBH(max_speed), KEY_REAL, 0, 100, NULL, BIT(PARAM_BEHAVIOR_GAZE), 0, NULL,
     "speed of the joint command, rad/s; 0 = the joints' vmax", NULL},
    {"joints_filter", RBH(joints_filter_text), KEY_TEXT, 0, 0, NULL, BIT(PARAM_BEHAVIOR_DYNAMIC), 0, NULL,
     "joint_vector filter of its joints (state, still-movement rule)", NULL},
};
static const key_table rbehavior_keys = KEY_TABLE("behavior", "a behavior of the robot", rbehavior_rows,
                                                  cfg_robot_behavior, NULL, param_behavior_kind_names, 0);

static void net_defaults(void *p) {
  cfg_net *n = p;
  strcpy(n->name, "net");
  n->seed = 1, n->arena_mb = 512, n->link_timeout_ms = 2000, n->link_batch = 1;
}
#define NT(f) KEY_FIELD(cfg_net, f)
static const key_def net_rows[] = {
    {"name", NT(name), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "the net's name", NULL},
    {"seed", NT(seed), KEY_U64, 0, 2147483647.0, NULL, 0, 0, NULL, "seeds the ICA, k-means, gaze and movement draws", NULL},
    {"output", NT(output_text), KEY_TEXT, 0, 0, NULL, 0, 0, NULL, "the module whose output is the network's",
     "the highest layer's module"},
    {"save_every", NT(save_every), KEY_U32, 0, UINT32_MAX, NULL, 0, 0, NULL, "steps between periodic saves; 0 = off", NULL},
    {"arena_mb", NT(arena_mb), KEY_REAL, 0.001, 65536, NULL, 0, 0, NULL, "most memory the agent may take, MB", NULL},
    {"link_timeout_ms", NT(link_timeout_ms), KEY_U32, 10, 3600000, NULL, 0, 0, NULL,
     "a node of a placed net reports a link message it waits for, or a node it has not heard from, after this, ms",
     NULL},
    {"link_mode", NT(link_mode), KEY_ENUM, 0, 0, link_mode_names, 0, 0, NULL,
     "a placed node steps when the links of its step are in (sync: the single process's bits) or on the newest it has "
     "(async: never waits)",
     NULL},
    {"link_messages", NT(link_messages), KEY_ENUM, 0, 0, link_messages_names, 0, 0, NULL,
     "a placed node sends a message per module on the module's channel (module), or one per step with all its "
     "modules on the node's channel (node: fewer datagrams, faster)",
     NULL},
    {"link_batch", NT(link_batch), KEY_U32, 1, CFG_LINK_BATCH_MAX, NULL, 0, 0, NULL,
     "with link_messages = node: a node's message carries up to this many finished steps, sent when it is full or "
     "before the node waits (for a link, a sensor or a slower node): a node that runs ahead, as in a replay, sends "
     "fewer datagrams; a node that waits for every sensor frame still sends each step at once",
     NULL},
    {"view_node", NT(view_node), KEY_CHARS, 0, 0, NULL, 0, 0, NULL,
     "of a placed net: the node that reads the camera and sends the other nodes the camera views their modules read "
     "(gray, saturation, spectrum; 4 bytes a value), so that they read no frames; a phylogenetic module elsewhere "
     "still filters its own",
     "each node filters the sensors for its part"},
};
static const key_table net_keys = KEY_TABLE("net", "the net", net_rows, cfg_net, net_defaults, NULL, 0);

static const key_def phylo_rows[] = {
    {"instincts", NT(instincts_text), KEY_TEXT, 0, 0, NULL, 0, 0, NULL, "the robot's instincts it combines", NULL},
    {"node", NT(phylogenetic_node), KEY_CHARS, 0, 0, NULL, 0, 0, NULL,
     "the node that computes it (idra-core --node NAME); placing one part places every part", "not placed: one process"},
};
static const key_table phylo_keys = KEY_TABLE("phylogenetic", "the instincts used", phylo_rows, cfg_net, NULL, NULL, 0);

static void module_defaults(void *p) { ((cfg_module *)p)->layer = 1; }
#define MD(f) KEY_FIELD(cfg_module, f)
static const key_def module_rows[] = {
    {"layer", MD(layer), KEY_INT, 1, CFG_MAX_LAYERS, NULL, 0, 0, NULL, "layer of the network", NULL},
    {"inputs", MD(inputs_text), KEY_TEXT, 0, 0, NULL, 0, KEY_REQUIRED, NULL,
     "robot filters and/or lower-layer modules, concatenated", NULL},
    {"feedback", MD(feedback_text), KEY_TEXT, 0, 0, NULL, 0, 0, NULL, "modules read at the previous step", NULL},
    {"signals", MD(signals_text), KEY_TEXT, 0, 0, NULL, 0, 0, NULL,
     "modules whose relevant signal joins the phylogenetic input", NULL},
    {"feedback_signals", MD(feedback_signals_text), KEY_TEXT, 0, 0, NULL, 0, 0, NULL, "the same, previous step's", NULL},
    {"node", MD(node), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "the node it runs on (with the filters it reads)",
     "not placed: one process"},
};
static const key_table module_keys =
    KEY_TABLE("module", "an Intentional Module's links", module_rows, cfg_module, module_defaults, NULL, 0);

#define NB(f) KEY_FIELD(cfg_net_behavior, f)
static const key_def nbehavior_rows[] = {
    {"signal", NB(signal_text), KEY_TEXT, 0, 0, NULL, 0, 0, NULL, "module whose relevant signal drives it",
     "the output module"},
    {"preset", NB(preset), KEY_ENUM, 0, 0, idra_motor_preset_names, BIT(PARAM_BEHAVIOR_DYNAMIC), KEY_EARLY, NULL,
     "the library's motor preset (idra_motor_preset_get); keys below override it", NULL},
    {"state", NB(state_text), KEY_TEXT, 0, 0, NULL, BIT(PARAM_BEHAVIOR_DYNAMIC), 0, NULL,
     "what the motor clusters see: network, joints or a module", "the preset's"},
    {"node", NB(node), KEY_CHARS, 0, 0, NULL, 0, 0, NULL, "the node it runs on (every behavior on one node)",
     "not placed: one process"},
};
static const key_table nbehavior_keys = KEY_TABLE("behavior", "a robot behavior the net uses", nbehavior_rows,
                                                  cfg_net_behavior, NULL, param_behavior_kind_names, 0);

static const cfg_section_tables SECTIONS[] = {
    {"robot", 1, {&robot_keys}, 1},
    {"sensor", 1, {&sensor_keys}, 1},
    {"filter", 1, {&filter_keys, &param_logpolar_keys}, 2},
    {"instinct", 1, {&instinct_keys, &param_instinct_keys}, 2},
    {"actuator", 1, {&actuator_keys}, 1},
    {"behavior", 1, {&rbehavior_keys, &param_gaze_keys, &param_motor_robot_keys, &param_primitives_keys}, 4},
    {"net", 0, {&net_keys, &param_agent_keys}, 2},
    {"phylogenetic", 0, {&phylo_keys, &param_phylogenetic_keys}, 2},
    {"module", 0, {&module_keys, &param_im_keys}, 2},
    {"behavior", 0, {&nbehavior_keys, &param_gaze_net_keys, &param_motor_net_keys, &param_motor_training_keys}, 4},
};
#define N_SECTIONS (sizeof SECTIONS / sizeof SECTIONS[0])

const cfg_section_tables *cfg_sections(size_t *n) {
  *n = N_SECTIONS;
  return SECTIONS;
}

const key_table *const *cfg_all_tables(size_t *n) {
  static const key_table *all[32];
  static size_t count;
  if (!count)
    for (size_t i = 0; i < N_SECTIONS; i++)
      for (size_t j = 0; j < SECTIONS[i].n; j++) all[count++] = SECTIONS[i].tables[j];
  *n = count;
  return all;
}

static const cfg_section_tables *section_tables(const char *kind, int robot) {
  for (size_t i = 0; i < N_SECTIONS; i++)
    if (SECTIONS[i].robot == robot && !strcmp(SECTIONS[i].kind, kind)) return &SECTIONS[i];
  return NULL;
}

void *cfg_table_base(cfg_all *cfg, const key_table *t, int i) {
  cfg_robot *r = &cfg->robot;
  cfg_net *n = &cfg->net;
  if (t == &robot_keys) return r;
  if (t == &sensor_keys) return &r->sensors[i];
  if (t == &filter_keys) return &r->filters[i];
  if (t == &param_logpolar_keys) return &r->filters[i].lp;
  if (t == &instinct_keys) return &r->instincts[i];
  if (t == &param_instinct_keys) return &r->instincts[i].p;
  if (t == &actuator_keys) return &r->actuators[i];
  if (t == &rbehavior_keys) return &r->behaviors[i];
  if (t == &param_gaze_keys) return &r->behaviors[i].gaze;
  if (t == &param_motor_robot_keys) return &r->behaviors[i].motor;
  if (t == &param_primitives_keys) return &r->behaviors[i].primitives;
  if (t == &net_keys || t == &phylo_keys) return n;
  if (t == &param_agent_keys) return &n->agent;
  if (t == &param_phylogenetic_keys) return &n->phylogenetic;
  if (t == &module_keys) return &n->modules[i];
  if (t == &param_im_keys) return &n->modules[i].p;
  if (t == &nbehavior_keys) return &n->behaviors[i];
  if (t == &param_gaze_net_keys) return &n->behaviors[i].gaze;
  if (t == &param_motor_net_keys) return &n->behaviors[i].motor;
  if (t == &param_motor_training_keys) return &n->behaviors[i].training;
  return NULL;
}

/* Reads the keys of every table of section s (section i of its kind, of
 * kind `kind`) but the KEY_EARLY ones. */
static void apply_tables(cfg_all *cfg, int robot, ini_section *s, int i, int kind, ini_errors *errs) {
  const cfg_section_tables *st = section_tables(s->kind, robot);
  for (size_t j = 0; st && j < st->n; j++)
    keys_apply(st->tables[j], s, cfg_table_base(cfg, st->tables[j], i), kind, errs, &cfg->notes);
}

const char *cfg_filter_kind_name(int k) { return key_value_name(idra_filter_kind_names, k); }

size_t cfg_filter_len(const cfg_filter *f, const cfg_sensor *s) {
  switch (f->kind) {
  case IDRA_FILTER_LOGPOLAR_GRAY:
  case IDRA_FILTER_LOGPOLAR_SATURATION: return (size_t)f->lp.geometry.rings * (size_t)f->lp.geometry.wedges;
  case IDRA_FILTER_LOGPOLAR_SPECTRUM: return idra_lpspectrum_params_len(&f->lp);
  case IDRA_FILTER_CARTESIAN_RGB: return s ? (size_t)s->width * (size_t)s->height * 3 : 0;
  case IDRA_FILTER_JOINT_VECTOR: return (size_t)f->n_joints;
  default: return 0;
  }
}

/* ---- small helpers ---- */

/* The entry a text row read (for file:line of a later check). */
static ini_entry *entry_of(ini_section *s, const char *key) { return ini_section_take(s, key); }

/* Splits a list "a b, c" (the value of key in s) into at most max names;
 * returns the count, or -1 (error recorded) when there are too many or one
 * is too long. */
static int name_list(ini_section *s, const char *key, const char *text, char names[][CFG_NAME_MAX], int max,
                     ini_errors *errs) {
  ini_entry *e = entry_of(s, key);
  const char *bad = NULL;
  size_t len = 0;
  int n = ini_split_words(text, names[0], CFG_NAME_MAX, max, &bad, &len);
  if (n == -1) ini_errorf(errs, e->file, e->line, s, key, "more than %d names", max);
  if (n == -2) ini_errorf(errs, e->file, e->line, s, key, "name '%.*s' longer than %d characters", (int)len, bad, CFG_NAME_MAX - 1);
  return n < 0 ? -1 : n;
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

static void load_sensor(cfg_all *cfg, ini_section *s, ini_errors *errs) {
  cfg_robot *r = &cfg->robot;
  cfg_sensor *x = &r->sensors[r->n_sensors];
  memset(x, 0, sizeof *x);
  if (copy_name(x->name, sizeof x->name, s->name, s, errs)) return;
  sensor_defaults(x);
  if (keys_read(&sensor_keys, "type", s, x, errs) != 1) return;
  strcpy(x->channel, x->type == CFG_SENSOR_CAMERA ? "CAMERA" : "JOINT_STATE");
  apply_tables(cfg, 1, s, r->n_sensors, x->type, errs);
  if (x->type == CFG_SENSOR_JOINT_STATE && x->joints_text) {
    int n = name_list(s, "joints", x->joints_text, x->joints, CFG_MAX_JOINTS, errs);
    ini_entry *e = entry_of(s, "joints");
    if (n == 0) ini_errorf(errs, e->file, e->line, s, "joints", "empty list");
    for (int i = 0; i < n; i++)
      for (int j = 0; j < i; j++)
        if (!strcmp(x->joints[i], x->joints[j]))
          ini_errorf(errs, e->file, e->line, s, "joints", "'%s' listed twice", x->joints[i]);
    x->n_joints = n < 0 ? 0 : n;
  }
  r->n_sensors++;
}

static void load_filter(cfg_all *cfg, ini_section *s, ini_errors *errs) {
  cfg_robot *r = &cfg->robot;
  cfg_filter *f = &r->filters[r->n_filters];
  memset(f, 0, sizeof *f);
  f->sensor = -1;
  if (copy_name(f->name, sizeof f->name, s->name, s, errs)) return;
  int bad = keys_read(&filter_keys, "kind", s, f, errs) != 1;
  int kind = f->kind;
  if (keys_read(&filter_keys, "sensor", s, f, errs) == 1) {
    f->sensor = find_sensor(r, f->sensor_text);
    if (f->sensor < 0) {
      ini_entry *e = entry_of(s, "sensor");
      ini_errorf(errs, e->file, e->line, s, "sensor", "no [sensor %s] in the robot", f->sensor_text);
      bad = 1;
    }
  } else {
    bad = 1;
  }
  const cfg_sensor *sn = f->sensor >= 0 ? &r->sensors[f->sensor] : NULL;
  int logpolar = kind <= IDRA_FILTER_LOGPOLAR_SPECTRUM;
  if (!bad && logpolar != (sn->type == CFG_SENSOR_CAMERA) && kind != IDRA_FILTER_CARTESIAN_RGB) {
    ini_errorf(errs, s->file, s->line, s, "sensor", "a %s filter needs a %s sensor, [sensor %s] is %s",
               cfg_filter_kind_name(kind), logpolar ? "camera" : "joint_state", sn->name,
               key_value_name(cfg_sensor_type_names, sn->type));
    bad = 1;
  }
  if (!bad && kind == IDRA_FILTER_CARTESIAN_RGB && sn->type != CFG_SENSOR_CAMERA) {
    ini_errorf(errs, s->file, s->line, s, "sensor", "cartesian_rgb needs a camera sensor");
    bad = 1;
  }
  /* the library's map for this camera, then the keys */
  f->lp = idra_lpspectrum_default_params((uint16_t)(sn && sn->type == CFG_SENSOR_CAMERA ? sn->width : 160),
                                         (uint16_t)(sn && sn->type == CFG_SENSOR_CAMERA ? sn->height : 120));
  apply_tables(cfg, 1, s, r->n_filters, bad ? -1 : kind, errs);
  const idra_logpolar_params *g = &f->lp.geometry;
  if (logpolar) {
    if ((unsigned)g->rings * g->wedges > IDRA_LOGPOLAR_MAX_CELLS)
      ini_errorf(errs, s->file, s->line, s, "rings", "rings x wedges = %u exceeds %u", (unsigned)g->rings * g->wedges,
                 (unsigned)IDRA_LOGPOLAR_MAX_CELLS);
    if (g->r_outer < g->r_inner)
      ini_errorf(errs, s->file, s->line, s, "r_outer", "%g is below r_inner %g", idra_to_double(g->r_outer),
                 idra_to_double(g->r_inner));
  }
  if (kind == IDRA_FILTER_LOGPOLAR_SPECTRUM && f->lp.skip_low > 0 && f->lp.skip_low + 1u >= f->lp.harmonics)
    ini_errorf(errs, s->file, s->line, s, "skip_low", "%u leaves no harmonic above 0 of %u", (unsigned)f->lp.skip_low,
               (unsigned)f->lp.harmonics);
  if (kind == IDRA_FILTER_LOGPOLAR_SPECTRUM && f->lp.size_rings > g->rings)
    ini_errorf(errs, s->file, s->line, s, "size_rings", "%u exceeds rings %u", (unsigned)f->lp.size_rings,
               (unsigned)g->rings);
  if (kind == IDRA_FILTER_LOGPOLAR_SPECTRUM && f->lp.size_rings > 0 && f->lp.size_inside >= f->lp.size_rings)
    ini_errorf(errs, s->file, s->line, s, "size_inside", "%u is not below size_rings %u", (unsigned)f->lp.size_inside,
               (unsigned)f->lp.size_rings);
  if (kind == IDRA_FILTER_LOGPOLAR_SPECTRUM && f->lp.size_rings == 0 && f->lp.size_inside > 0)
    ini_errorf(errs, s->file, s->line, s, "size_inside", "needs size_rings");
  if (kind == IDRA_FILTER_LOGPOLAR_SPECTRUM && f->lp.recentre > g->r_outer)
    ini_errorf(errs, s->file, s->line, s, "recentre", "%g is beyond r_outer %g", idra_to_double(f->lp.recentre),
               idra_to_double(g->r_outer));
  if (kind == IDRA_FILTER_LOGPOLAR_SPECTRUM && f->lp.harmonics > g->wedges / 2 + 1)
    ini_errorf(errs, s->file, s->line, s, "harmonics", "%u exceeds wedges / 2 + 1 = %u", (unsigned)f->lp.harmonics,
               (unsigned)(g->wedges / 2 + 1));
  if (kind == IDRA_FILTER_JOINT_VECTOR && f->joints_text) {
    ini_entry *e = entry_of(s, "joints");
    char names[CFG_MAX_JOINTS][CFG_NAME_MAX];
    int n = name_list(s, "joints", f->joints_text, names, CFG_MAX_JOINTS, errs);
    if (n == 0) ini_errorf(errs, e->file, e->line, s, "joints", "empty list");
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

static void load_instinct(cfg_all *cfg, ini_section *s, ini_errors *errs) {
  cfg_robot *r = &cfg->robot;
  cfg_instinct *x = &r->instincts[r->n_instincts];
  memset(x, 0, sizeof *x);
  if (copy_name(x->name, sizeof x->name, s->name, s, errs)) return;
  x->p = idra_instinct_saturation_fraction();
  x->filter = -1;
  apply_tables(cfg, 1, s, r->n_instincts, -1, errs);
  if (x->filter_text) {
    ini_entry *e = entry_of(s, "filter");
    x->filter = find_filter(r, x->filter_text);
    if (x->filter < 0) {
      ini_errorf(errs, e->file, e->line, s, "filter", "no [filter %s] in the robot", x->filter_text);
    } else {
      const cfg_filter *f = &r->filters[x->filter];
      if (f->kind == IDRA_FILTER_CARTESIAN_RGB)
        ini_errorf(errs, e->file, e->line, s, "filter", "[filter %s] is cartesian_rgb (bytes for viewers, no values)", f->name);
      else if (x->p.kind == IDRA_INSTINCT_SATURATION_FRACTION && f->kind != IDRA_FILTER_LOGPOLAR_SATURATION)
        ini_errorf(errs, e->file, e->line, s, "filter", "saturation_fraction reads a logpolar_saturation filter, [filter %s] is %s",
                   f->name, cfg_filter_kind_name(f->kind));
      x->p.filter = (idra_filter_kind)f->kind;
      x->p.expected_len = f->len;
    }
  }
  r->n_instincts++;
}

static void load_actuator(cfg_all *cfg, ini_section *s, ini_errors *errs) {
  cfg_robot *r = &cfg->robot;
  cfg_actuator *a = &r->actuators[r->n_actuators];
  memset(a, 0, sizeof *a);
  if (copy_name(a->name, sizeof a->name, s->name, s, errs)) return;
  a->vmax = 1;
  size_t before = errs->count;
  apply_tables(cfg, 1, s, r->n_actuators, -1, errs);
  if (errs->count == before && a->min >= a->max)
    ini_errorf(errs, s->file, s->line, s, "max", "%g is not above min %g", a->max, a->min);
  r->n_actuators++;
}

static void load_rbehavior(cfg_all *cfg, ini_section *s, ini_errors *errs) {
  cfg_robot *r = &cfg->robot;
  cfg_robot_behavior *b = &r->behaviors[r->n_behaviors];
  memset(b, 0, sizeof *b);
  if (copy_name(b->name, sizeof b->name, s->name, s, errs)) return;
  int kind_ok = keys_read(&rbehavior_keys, "kind", s, b, errs) == 1;
  strcpy(b->channel, b->kind == PARAM_BEHAVIOR_GAZE ? "JOINT_COMMAND" : "MOTOR_COMMAND");
  b->gaze = idra_gaze_default_params();
  b->joints_filter = -1;
  b->motor = param_motor_behavior_defaults(1);
  b->primitives = idra_primitives_default_params(IDRA_PRIMITIVES_DEFAULT_SAMPLES);
  apply_tables(cfg, 1, s, r->n_behaviors, kind_ok ? b->kind : -1, errs);
  char names[CFG_MAX_ACTUATORS][CFG_NAME_MAX];
  ini_entry *e = entry_of(s, "actuators");
  int n = b->actuators_text ? name_list(s, "actuators", b->actuators_text, names, CFG_MAX_ACTUATORS, errs) : -1;
  if (n == 0) ini_errorf(errs, e->file, e->line, s, "actuators", "empty list");
  for (int i = 0; i < n; i++) {
    b->actuators[i] = find_actuator(r, names[i]);
    if (b->actuators[i] < 0) ini_errorf(errs, e->file, e->line, s, "actuators", "no [actuator %s] in the robot", names[i]);
    for (int j = 0; j < i; j++)
      if (!strcmp(names[i], names[j])) ini_errorf(errs, e->file, e->line, s, "actuators", "'%s' listed twice", names[i]);
  }
  b->n_actuators = n < 0 ? 0 : n;
  if (b->kind == PARAM_BEHAVIOR_GAZE) {
    const idra_gaze_params *g = &b->gaze;
    if (n >= 0 && n != 2 && e)
      ini_errorf(errs, e->file, e->line, s, "actuators", "a gaze behavior drives 2 actuators (yaw, pitch), not %d", n);
    if (g->yaw_min > g->yaw_max) ini_errorf(errs, s->file, s->line, s, "yaw_max", "below yaw_min");
    if (g->pitch_min > g->pitch_max) ini_errorf(errs, s->file, s->line, s, "pitch_max", "below pitch_min");
    for (int i = 0; i < b->n_actuators && i < 2; i++) {
      if (b->actuators[i] < 0) continue;
      const cfg_actuator *a = &r->actuators[b->actuators[i]];
      double lo = idra_to_double(i ? g->pitch_min : g->yaw_min), hi = idra_to_double(i ? g->pitch_max : g->yaw_max);
      if (lo < a->min - 1e-4 || hi > a->max + 1e-4)
        ini_errorf(errs, s->file, s->line, s, i ? "pitch_min" : "yaw_min",
                   "box [%g, %g] leaves [actuator %s]'s limits [%g, %g]", lo, hi, a->name, a->min, a->max);
    }
  } else if (b->joints_filter_text) {
    ini_entry *jf = entry_of(s, "joints_filter");
    b->joints_filter = find_filter(r, b->joints_filter_text);
    if (b->joints_filter < 0)
      ini_errorf(errs, jf->file, jf->line, s, "joints_filter", "no [filter %s] in the robot", b->joints_filter_text);
    else if (r->filters[b->joints_filter].kind != IDRA_FILTER_JOINT_VECTOR)
      ini_errorf(errs, jf->file, jf->line, s, "joints_filter", "[filter %s] is not a joint_vector", b->joints_filter_text);
  }
  r->n_behaviors++;
}

/* Loads every [KIND NAME] section of doc, in file order, with load. */
static void load_kind(cfg_all *cfg, ini_doc *doc, const char *kind, int max,
                      void (*load)(cfg_all *, ini_section *, ini_errors *), ini_errors *errs) {
  int n = count_kind(doc, kind, max, errs);
  for (int i = 0; i < n; i++) {
    ini_section *x = ini_doc_nth(doc, kind, (size_t)i);
    x->used = 1;
    load(cfg, x, errs);
  }
}

static void load_robot(cfg_all *cfg, ini_doc *doc, ini_errors *errs) {
  cfg_robot *r = &cfg->robot;
  ini_section *s = ini_doc_find(doc, "robot", "");
  robot_defaults(r);
  if (!s) {
    ini_errorf(errs, r->file, 0, NULL, NULL, "no [robot] section (is this a robot file?)");
  } else {
    s->used = 1;
    apply_tables(cfg, 1, s, 0, -1, errs);
  }
  /* Kinds in dependency order: sensors, filters, actuators, instincts, behaviors. */
  load_kind(cfg, doc, "sensor", CFG_MAX_SENSORS, load_sensor, errs);
  load_kind(cfg, doc, "filter", CFG_MAX_FILTERS, load_filter, errs);
  load_kind(cfg, doc, "actuator", CFG_MAX_ACTUATORS, load_actuator, errs);
  load_kind(cfg, doc, "instinct", CFG_MAX_INSTINCTS, load_instinct, errs);
  load_kind(cfg, doc, "behavior", CFG_MAX_BEHAVIORS, load_rbehavior, errs);
  /* joint_vector filters take their limits from the actuators of the same name. */
  for (int i = 0; i < r->n_filters; i++) {
    cfg_filter *f = &r->filters[i];
    if (f->kind != IDRA_FILTER_JOINT_VECTOR || f->sensor < 0) continue;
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
static void parse_inputs(const cfg_net *net, const cfg_robot *r, ini_section *s, const char *key, const char *text,
                         int feedback, cfg_module *m, ini_errors *errs) {
  if (!text) return;
  ini_entry *e = entry_of(s, key);
  char names[CFG_MAX_INPUTS][CFG_NAME_MAX];
  int n = name_list(s, key, text, names, CFG_MAX_INPUTS - m->n_inputs, errs);
  for (int i = 0; i < n; i++) {
    cfg_input in = {0, -1, feedback, 0};
    int f = find_filter(r, names[i]), mod = find_module(net, names[i]);
    if (f >= 0) {
      in.index = f;
      in.len = r->filters[f].len;
      if (r->filters[f].kind == IDRA_FILTER_CARTESIAN_RGB) {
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
static void parse_signals(const cfg_net *net, ini_section *s, const char *key, const char *text, int feedback,
                          cfg_module *m, ini_errors *errs) {
  if (!text) return;
  ini_entry *e = entry_of(s, key);
  char names[CFG_MAX_SIGNALS][CFG_NAME_MAX];
  int n = name_list(s, key, text, names, CFG_MAX_SIGNALS - m->n_signals, errs);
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

/* A key that moved to another section: refused with where it went. */
static void moved_key(ini_section *s, const char *key, const char *where, ini_errors *errs) {
  ini_entry *e = ini_section_take(s, key);
  if (e) ini_errorf(errs, e->file, e->line, s, key, "set once for every module, in %s", where);
}

static void load_module(cfg_all *cfg, ini_section *s, int index, ini_errors *errs) {
  cfg_net *net = &cfg->net;
  const cfg_robot *r = &cfg->robot;
  cfg_module *m = &net->modules[index];
  m->file = s->file, m->line = s->line;
  module_defaults(m);
  m->p = idra_im_default_params(1);
  apply_tables(cfg, 0, s, index, -1, errs);
  parse_inputs(net, r, s, "inputs", m->inputs_text, 0, m, errs);
  parse_inputs(net, r, s, "feedback", m->feedback_text, 1, m, errs);
  parse_signals(net, s, "signals", m->signals_text, 0, m, errs);
  parse_signals(net, s, "feedback_signals", m->feedback_signals_text, 1, m, errs);
  moved_key(s, "hebbian", "[net] hebbian", errs);
}

/* Bytes of an idra_motor_behavior_params that applying a preset writes:
 * what a preset decides (the same fields for every preset). */
static int preset_sets(size_t offset, size_t size) {
  idra_motor_behavior_params a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0xff, sizeof b);
  const idra_motor_preset *p = idra_motor_preset_get(IDRA_PRESET_THESIS);
  idra_motor_apply_preset(&a, p);
  idra_motor_apply_preset(&b, p);
  return offset + size <= sizeof a && !memcmp((char *)&a + offset, (char *)&b + offset, size);
}

int cfg_key_from_preset(const key_table *t, const key_def *k) { return t == &param_motor_net_keys && preset_sets(k->offset, k->size); }

static void load_nbehavior(cfg_all *cfg, ini_section *s, ini_errors *errs) {
  cfg_net *net = &cfg->net;
  const cfg_robot *r = &cfg->robot;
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
  /* the robot's movement execution, the library's preset, then this section's keys */
  b->motor = rb->motor;
  b->gaze = rb->gaze;
  b->training = idra_motor_default_params(NULL, 1, 0);
  if (rb->kind == PARAM_BEHAVIOR_DYNAMIC) {
    keys_read(&nbehavior_keys, "preset", s, b, errs);
    idra_motor_apply_preset(&b->motor, idra_motor_preset_get((idra_motor_preset_id)b->preset));
  } else {
    ini_entry *e = ini_section_take(s, "preset");
    if (e) ini_errorf(errs, e->file, e->line, s, "preset", "only for dynamic behavior sections");
  }
  apply_tables(cfg, 0, s, net->n_behaviors, rb->kind, errs);
  if (b->signal_text) {
    ini_entry *e = entry_of(s, "signal");
    b->signal_module = find_module(net, b->signal_text);
    if (b->signal_module < 0) ini_errorf(errs, e->file, e->line, s, "signal", "no [module %s] in the net", b->signal_text);
  }
  moved_key(s, "hebbian", "[net] hebbian (a preset sets it when [net] does not)", errs);
  if (rb->kind == PARAM_BEHAVIOR_DYNAMIC) {
    if (b->state_text) {
      ini_entry *st = entry_of(s, "state");
      if (!strcmp(b->state_text, "network")) b->motor.state_source = IDRA_STATE_IA;
      else if (!strcmp(b->state_text, "joints")) b->motor.state_source = IDRA_STATE_JOINTS;
      else if ((b->state_module = find_module(net, b->state_text)) >= 0) b->motor.state_source = IDRA_STATE_MODULE;
      else ini_errorf(errs, st->file, st->line, s, "state", "'%s' is not network, joints or a module of the net", b->state_text);
    }
    if (b->motor.n_clusters >= b->training.train_samples)
      ini_errorf(errs, s->file, s->line, s, "n_clusters", "%u clusters need more than %u train_samples",
                 b->motor.n_clusters, b->training.train_samples);
    if (b->motor.state_source == IDRA_STATE_JOINTS && rb->joints_filter < 0)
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

static void load_net(cfg_all *cfg, ini_doc *doc, ini_errors *errs) {
  cfg_net *net = &cfg->net;
  const cfg_robot *r = &cfg->robot;
  net_defaults(net);
  net->output = -1;
  param_agent_keys.defaults(&net->agent);
  net->phylogenetic = idra_phylogenetic_default_params();
  ini_section *s = ini_doc_find(doc, "net", "");
  int hebbian_given = 0;
  if (!s) {
    ini_errorf(errs, net->file, 0, NULL, NULL, "no [net] section (is this a net file?)");
  } else {
    s->used = 1;
    apply_tables(cfg, 0, s, 0, -1, errs);
    hebbian_given = entry_of(s, "hebbian") != NULL;
  }
  ini_section *ph = ini_doc_find(doc, "phylogenetic", "");
  if (ph) {
    ph->used = 1;
    apply_tables(cfg, 0, ph, 0, -1, errs);
    char names[CFG_MAX_INSTINCTS][CFG_NAME_MAX];
    int n = net->instincts_text ? name_list(ph, "instincts", net->instincts_text, names, CFG_MAX_INSTINCTS, errs) : 0;
    ini_entry *e = entry_of(ph, "instincts");
    for (int i = 0; i < n; i++) {
      int k = find_instinct(r, names[i]);
      if (k < 0) ini_errorf(errs, e->file, e->line, ph, "instincts", "no [instinct %s] in the robot (%s)", names[i], r->file);
      else net->instincts[net->n_instincts++] = k;
    }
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
    if (k < net->n_modules && !strcmp(net->modules[k].name, x->name)) load_module(cfg, x, k++, errs);
  }
  if (net->n_modules == 0) ini_errorf(errs, net->file, 0, NULL, NULL, "no [module NAME] section: the net has no Intentional Module");
  for (int i = 0; i < net->n_modules; i++) {
    cfg_module *m = &net->modules[i];
    for (int j = 0; j < m->n_inputs; j++) {
      cfg_input *in = &m->inputs[j];
      if (!in->is_module) continue;
      const cfg_module *src = &net->modules[in->index];
      in->len = src->p.kmeans.max_clusters;
      if (!in->feedback && src->layer >= m->layer)
        ini_errorf(errs, m->file, m->line, NULL, NULL,
                   "[module %s] inputs: '%s' is in layer %d, not below layer %d (a forward link goes up; mark it feedback)",
                   m->name, src->name, src->layer, m->layer);
    }
    m->dim = 0;
    for (int j = 0; j < m->n_inputs; j++) m->dim += m->inputs[j].len;
    if (m->dim > IDRA_ICA_MAX_DIM)
      ini_errorf(errs, m->file, m->line, NULL, NULL, "[module %s] inputs: dimension %zu exceeds %u", m->name, m->dim,
                 (unsigned)IDRA_ICA_MAX_DIM);
    m->p.input_dim = (uint32_t)m->dim;
  }
  if (net->n_modules) {
    if (net->output_text) {
      ini_entry *oe = entry_of(s, "output");
      net->output = find_module(net, net->output_text);
      if (net->output < 0) ini_errorf(errs, oe->file, oe->line, s, "output", "no [module %s] in the net", net->output_text);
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
    load_nbehavior(cfg, x, errs);
  }
  placement_resolve(net, doc, errs);
  /* The Hebbian source: [net] hebbian, else the first dynamic behavior's preset. */
  for (int i = 0; i < net->n_behaviors; i++) {
    cfg_net_behavior *b = &net->behaviors[i];
    const cfg_robot_behavior *rb = &r->behaviors[b->robot_behavior];
    if (rb->kind != PARAM_BEHAVIOR_DYNAMIC) continue;
    if (!hebbian_given && !net->hebbian_from) {
      net->agent.hebbian = idra_motor_preset_get((idra_motor_preset_id)b->preset)->hebbian;
      net->hebbian_from = key_value_name(idra_motor_preset_names, b->preset);
    }
    switch (b->motor.state_source) {
    case IDRA_STATE_IA: b->state_dim = net->output >= 0 ? net->modules[net->output].p.kmeans.max_clusters : 0; break;
    case IDRA_STATE_MODULE: b->state_dim = net->modules[b->state_module].p.kmeans.max_clusters; break;
    case IDRA_STATE_JOINTS: b->state_dim = rb->joints_filter >= 0 ? r->filters[rb->joints_filter].len : 0; break;
    }
    if (b->state_dim > IDRA_MOTOR_MAX_STATE_DIM) {
      ini_section *x = ini_doc_find(doc, "behavior", b->name);
      ini_errorf(errs, x->file, x->line, x, "state", "motor state dimension %zu exceeds %u", b->state_dim,
                 (unsigned)IDRA_MOTOR_MAX_STATE_DIM);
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

/* Keys that say where and how the parts of a net run, not what they learn:
 * left out of the configuration hash, so that every node of a placed net,
 * and the single process, load one another's saved states. */
static int placement_key(const ini_section *s, const char *key) {
  if (!strcmp(s->kind, "net")) return !strcmp(key, "link_timeout_ms") || !strcmp(key, "link_mode") || !strcmp(key, "link_messages") ||
                                      !strcmp(key, "link_batch") || !strcmp(key, "view_node");
  return !strcmp(key, "node") && (!strcmp(s->kind, "module") || !strcmp(s->kind, "phylogenetic") || !strcmp(s->kind, "behavior"));
}

static void canonical_doc(const ini_doc *doc, const char *title, int net, char **buf, size_t *len, size_t *cap) {
  append(buf, len, cap, title);
  for (size_t i = 0; i < doc->n_sections; i++) {
    const ini_section *s = &doc->sections[i];
    append(buf, len, cap, "[");
    append(buf, len, cap, s->kind);
    if (s->name[0]) append(buf, len, cap, " "), append(buf, len, cap, s->name);
    append(buf, len, cap, "]\n");
    for (size_t j = 0; j < s->n_entries; j++) {
      if (net && placement_key(s, s->entries[j].key)) continue;
      append(buf, len, cap, s->entries[j].key);
      append(buf, len, cap, " = ");
      append(buf, len, cap, s->entries[j].value);
      append(buf, len, cap, "\n");
    }
  }
}

/* The new name of key in a section of this kind when key is a deprecated alias, else NULL. */
static const char *alias_target(const char *kind, int robot, const char *key) {
  const cfg_section_tables *st = section_tables(kind, robot);
  for (size_t t = 0; st && t < st->n; t++)
    for (size_t k = 0; k < st->tables[t]->n_keys; k++) {
      const key_def *row = &st->tables[t]->keys[k];
      if (row->alias && !strcmp(row->alias, key)) return row->name;
    }
  return NULL;
}

/* 1 when key (or an old name of it) is a key of [kind] sections of that file. */
static int is_key_of(const char *kind, int robot, const char *key) {
  const cfg_section_tables *st = section_tables(kind, robot);
  for (size_t t = 0; st && t < st->n; t++)
    for (size_t k = 0; k < st->tables[t]->n_keys; k++) {
      const key_def *row = &st->tables[t]->keys[k];
      if (!strcmp(row->name, key) || (row->alias && !strcmp(row->alias, key))) return 1;
    }
  return 0;
}

/* Applies one --set to the net file's section, else the robot file's (a
 * section both files have, e.g. [behavior gaze], takes the key in the file
 * whose tables know it); an old key name is applied under its new name
 * (and noted as deprecated). */
static int apply_set(cfg_all *cfg, const char *set, ini_errors *errs) {
  const char *eq = strchr(set, '=');
  const char *last_dot = NULL;
  for (const char *p = set; eq && p < eq; p++)
    if (*p == '.') last_dot = p;
  ini_doc *doc = &cfg->net_doc;
  int robot = 0;
  char sect[256] = "", key[128] = "";
  const char *name = "";
  if (last_dot && (size_t)(last_dot - set) < sizeof sect && (size_t)(eq - last_dot - 1) < sizeof key) {
    memcpy(sect, set, (size_t)(last_dot - set));
    sect[last_dot - set] = '\0';
    memcpy(key, last_dot + 1, (size_t)(eq - last_dot - 1));
    key[eq - last_dot - 1] = '\0';
    char *colon = strchr(sect, ':');
    if (colon) *colon = '\0', name = colon + 1;
    int in_net = ini_doc_find(&cfg->net_doc, sect, name) != NULL;
    int in_robot = ini_doc_find(&cfg->robot_doc, sect, name) != NULL;
    if (in_robot && (!in_net || (!is_key_of(sect, 0, key) && is_key_of(sect, 1, key)))) doc = &cfg->robot_doc, robot = 1;
  }
  const char *to = key[0] ? alias_target(sect, robot, key) : NULL;
  if (!to) return ini_doc_override(doc, set, errs);
  char renamed[512];
  snprintf(renamed, sizeof renamed, "%.*s%s%s", (int)(last_dot + 1 - set), set, to, eq);
  ini_errorf(&cfg->notes, "--set", 0, NULL, key, "deprecated name in --set %s: use %s", set, to);
  return ini_doc_override_as(doc, renamed, set, errs);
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
  load_robot(cfg, &cfg->robot_doc, errs);
  load_net(cfg, &cfg->net_doc, errs);
  ini_doc_report_unused(&cfg->robot_doc, errs);
  ini_doc_report_unused(&cfg->net_doc, errs);
  size_t len = 0, cap = 0;
  canonical_doc(&cfg->robot_doc, "# robot\n", 0, &cfg->canonical, &len, &cap);
  canonical_doc(&cfg->net_doc, "# net\n", 1, &cfg->canonical, &len, &cap);
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < len; i++) h = (h ^ (uint8_t)cfg->canonical[i]) * 1099511628211ull;
  cfg->hash = h;
  return (int)(errs->count - before);
}

void cfg_free(cfg_all *cfg) {
  free(cfg->canonical);
  ini_doc_free(&cfg->robot_doc);
  ini_doc_free(&cfg->net_doc);
  ini_errors_free(&cfg->notes);
  memset(cfg, 0, sizeof *cfg);
}

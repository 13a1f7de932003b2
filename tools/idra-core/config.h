/* idra-core's configuration (thesis §4.2 robot and net XML files, as INI):
 * config/robots/NAME.ini describes what a robot provides (sensors, filters,
 * instincts, actuators, behaviors), config/nets/NAME.ini the Intentional
 * Architecture that runs on it (phylogenetic module, Intentional Modules in
 * layers with their links, the behaviors used and their options, every
 * training parameter). The format is documented key by key in README.md
 * ("Configuration reference") and in the shipped files.
 *
 * cfg_load() reads both files, applies the --set overrides, validates every
 * key (type, range, unknown sections/keys, duplicate names, dangling links)
 * and then binds them (§4.3 Bind: every filter the net uses exists in the
 * robot, every behavior's actuators exist, dimensions agree, memory fits).
 * Every problem is one line `file:line: [section] key: what is wrong`, all
 * of them are reported. Names are resolved to indices here once: nothing
 * downstream looks up a string.
 *
 * Values are kept in host doubles; the agent builder converts them to the
 * core's idra_s parameters. The defaults in cfg_*_defaults() are the
 * thesis's values (Chapter 5); the shipped experiment files carry the values
 * that reproduce the experiments, each difference commented. */
#ifndef IDRA_CORE_CONFIG_H
#define IDRA_CORE_CONFIG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "ini_doc.h"

#define CFG_NAME_MAX 32
#define CFG_MAX_SENSORS 8
#define CFG_MAX_FILTERS 16
#define CFG_MAX_INSTINCTS 8
#define CFG_MAX_ACTUATORS 16
#define CFG_MAX_BEHAVIORS 8
#define CFG_MAX_MODULES 16
#define CFG_MAX_INPUTS 8
#define CFG_MAX_JOINTS 16
#define CFG_MAX_LAYERS 8

typedef enum cfg_sensor_type { CFG_SENSOR_CAMERA = 0, CFG_SENSOR_JOINT_STATE = 1 } cfg_sensor_type;

/* [sensor NAME]: one LCM channel the robot publishes each step. */
typedef struct cfg_sensor {
  char name[CFG_NAME_MAX];
  cfg_sensor_type type;
  char channel[64];              /* without the prefix */
  int width, height;             /* camera: frame size, px */
  int n_joints;                  /* joint_state: joints the net may use */
  char joints[CFG_MAX_JOINTS][CFG_NAME_MAX];
} cfg_sensor;

/* Filter kinds of idra/filters.h, same order as idra_filter_kind. */
typedef enum cfg_filter_kind {
  CFG_FILTER_LOGPOLAR_GRAY = 0,
  CFG_FILTER_LOGPOLAR_SATURATION = 1,
  CFG_FILTER_LOGPOLAR_SPECTRUM = 2,
  CFG_FILTER_CARTESIAN_RGB = 3,
  CFG_FILTER_JOINT_VECTOR = 4,
  CFG_FILTER_KINDS
} cfg_filter_kind;

/* [filter NAME] */
typedef struct cfg_filter {
  char name[CFG_NAME_MAX];
  cfg_filter_kind kind;
  int sensor;                    /* index into robot sensors */
  int rings, wedges;             /* log-polar */
  double r_inner, r_outer;       /* px; r_outer 0 = height / 2 */
  int contrast_minmax;           /* gray: per-frame min-max contrast normalisation */
  double contrast_floor;
  double sigma;                  /* spectrum: blur, px */
  int harmonics;                 /* spectrum */
  double gain;                   /* spectrum */
  int n_joints;                  /* joint_vector: joints (indices into the sensor's joints) */
  int joints[CFG_MAX_JOINTS];
  int joint_actuator[CFG_MAX_JOINTS]; /* joint_vector: actuator of the same name (limits) */
  size_t len;                    /* output values per step (bytes for cartesian_rgb) */
} cfg_filter;

typedef enum cfg_instinct_kind {
  CFG_INSTINCT_SATURATION_FRACTION = 0,
  CFG_INSTINCT_FRACTION_ABOVE = 1,
  CFG_INSTINCT_MEAN = 2,
} cfg_instinct_kind;

/* [instinct NAME] */
typedef struct cfg_instinct {
  char name[CFG_NAME_MAX];
  cfg_instinct_kind kind;
  int filter;                    /* index into robot filters */
  double threshold, gain;
} cfg_instinct;

/* [actuator NAME]: a joint the robot can move. */
typedef struct cfg_actuator {
  char name[CFG_NAME_MAX];
  double lo, hi;                 /* rad */
  double vmax;                   /* rad/s */
} cfg_actuator;

typedef enum cfg_behavior_kind { CFG_BEHAVIOR_GAZE = 0, CFG_BEHAVIOR_DYNAMIC = 1 } cfg_behavior_kind;

/* [behavior NAME] of the robot: what a behavior drives and how it moves. */
typedef struct cfg_robot_behavior {
  char name[CFG_NAME_MAX];
  cfg_behavior_kind kind;
  int n_actuators;
  int actuators[CFG_MAX_ACTUATORS]; /* indices into robot actuators */
  char channel[64];                 /* command channel without prefix */
  /* gaze (eq. 5.1): constants and the clamp box (rad) */
  double c1, c2, c3;
  double yaw_min, yaw_max, pitch_min, pitch_max;
  double max_speed;                 /* rad/s of the joint command, 0 = the joint's v_max */
  /* dynamic (§3.2): primitives and movement execution */
  int joints_filter;                /* joint_vector filter giving this behavior's joints, -1 = none */
  int primitives;                   /* P */
  double sigma;                     /* primitive width on 0..100 */
  int samples;                      /* S profile samples */
  double duration;                  /* T, s */
  double stroke;                    /* v_max * T, rad */
} cfg_robot_behavior;

/* A robot file. */
typedef struct cfg_robot {
  char file[512];
  char name[CFG_NAME_MAX];
  char lcm_url[256];
  char prefix[32];
  int sensor_timeout_ms;           /* an incomplete sensor set is dropped after this */
  int n_sensors, n_filters, n_instincts, n_actuators, n_behaviors;
  cfg_sensor sensors[CFG_MAX_SENSORS];
  cfg_filter filters[CFG_MAX_FILTERS];
  cfg_instinct instincts[CFG_MAX_INSTINCTS];
  cfg_actuator actuators[CFG_MAX_ACTUATORS];
  cfg_robot_behavior behaviors[CFG_MAX_BEHAVIORS];
} cfg_robot;

/* One input of a module: a filter's vector or a module's category vector. */
typedef struct cfg_input {
  int is_module;                   /* 0: robot filter, 1: module */
  int index;                       /* filter or module index */
  int feedback;                    /* 1: the previous step's value (a feedback link, §3.1) */
  size_t len;                      /* values it contributes */
} cfg_input;

typedef enum cfg_signal { CFG_SIGNAL_RELEVANT = 0, CFG_SIGNAL_PHYLOGENETIC = 1 } cfg_signal;

/* [module NAME]: one Intentional Module (§3.1.3). */
typedef struct cfg_module {
  char name[CFG_NAME_MAX];
  const char *file;                /* where it was defined (owned by the document) */
  int line;
  int layer;                       /* 1..CFG_MAX_LAYERS */
  int n_inputs;
  cfg_input inputs[CFG_MAX_INPUTS];
  size_t dim;                      /* sum of the input lengths */
  int n_signals;                   /* signal links: modules whose relevant signal feeds this one's phylogenetic input */
  int signals[CFG_MAX_INPUTS];
  int signal_feedback[CFG_MAX_INPUTS]; /* 1: previous step's value */
  /* ICA training (§5.1.3 list) */
  uint32_t ica_samples, ica_components, ica_max_iter;
  double ica_tol, ica_eig_threshold;
  int ica_deflation;
  /* categorisation */
  int normalise_l2;                /* L2-normalise projections before clustering (DESIGN §7) */
  uint32_t max_categories;
  double join_threshold;           /* k-means join radius */
  double min_centroid_distance;
  uint32_t max_points;
  int metric_rms;                  /* 0 Euclidean, 1 RMS */
  int activation_linear;           /* 0 Gaussian, 1 linear */
  double width;                    /* activation width */
  double gate;                     /* categorise only when relevant > gate */
  int full_stop;                   /* when_full: 0 join, 1 stop categorising once full (App. A.2.1) */
  /* ontogenetic */
  double learning_rate, fix_threshold;
  cfg_signal hebbian;
  int hebbian_set;                 /* given in the file (else a behavior preset may set it) */
} cfg_module;

typedef enum cfg_state_source { CFG_STATE_NETWORK = 0, CFG_STATE_MODULE = 1, CFG_STATE_JOINTS = 2 } cfg_state_source;

/* [behavior NAME] of the net: a robot behavior the net uses. */
typedef struct cfg_net_behavior {
  char name[CFG_NAME_MAX];
  int robot_behavior;              /* index into robot behaviors (same name) */
  int signal_module;               /* whose relevant signal drives it (gaze) */
  /* dynamic only */
  int preset;                      /* idra_motor_preset_id */
  cfg_state_source state;
  int state_module;                /* CFG_STATE_MODULE: module index */
  uint32_t clusters;               /* motor clusters = table rows */
  uint32_t motor_samples;          /* network outputs collected for the motor clusters */
  uint32_t kmeans_max_iter;
  uint32_t max_movements;
  cfg_signal reward;
  cfg_signal hebbian;
  int cell_mean;                   /* 0 latest, 1 running mean */
  int explore;                     /* idra_explore_rule */
  int untried_random;
  double select_threshold, capped_threshold, epsilon;
  uint32_t capped_k;
  size_t state_dim;                /* dimension the motor clusters see */
} cfg_net_behavior;

/* A net file. */
typedef struct cfg_net {
  char file[512];
  char name[CFG_NAME_MAX];
  uint64_t seed;                   /* ICA, k-means, gaze and movement draws */
  int output;                      /* module index of the network output */
  uint32_t save_every;             /* steps between periodic saves, 0 = only at the end of training and on signals */
  double arena_mb;                 /* most memory the agent may take */
  int n_instincts;
  int instincts[CFG_MAX_INSTINCTS]; /* robot instinct indices */
  int combine;                     /* idra_phylo_combine */
  int n_modules, n_behaviors, n_layers;
  cfg_module modules[CFG_MAX_MODULES];
  cfg_net_behavior behaviors[CFG_MAX_BEHAVIORS];
  int order[CFG_MAX_MODULES];      /* evaluation order (layer, then forward links) */
} cfg_net;

/* Everything idra-core was configured with. */
typedef struct cfg_all {
  cfg_robot robot;
  cfg_net net;
  uint64_t hash;                   /* FNV-1a of the effective configuration (after --set) */
  char *canonical;                 /* the effective configuration as text (malloc'ed) */
  ini_doc robot_doc, net_doc;      /* kept for file/line of late diagnostics */
} cfg_all;

/* Reads robot_path and net_path, applies the n_sets "section.key=value"
 * overrides (a section of the net file, else of the robot file; "kind:name"
 * for named sections, e.g. "module:im1.gate=0.5"), validates and binds.
 * Returns the number of problems (0 = usable); every one is in errs. */
int cfg_load(cfg_all *cfg, const char *robot_path, const char *net_path, const char *const *sets, int n_sets,
             ini_errors *errs);

/* Frees what cfg_load allocated. */
void cfg_free(cfg_all *cfg);

/* Names for printing. */
const char *cfg_filter_kind_name(cfg_filter_kind k);

/* Output length of a filter (values; cartesian_rgb: bytes). */
size_t cfg_filter_len(const cfg_filter *f, const cfg_sensor *s);

#endif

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
 * Keys parse straight into the library's parameter structs through the key
 * tables (keys.h, param_keys.h for the library's structs, config.c for the
 * host-only ones); the defaults are the library's (*_default_params(),
 * the motor presets). The shipped experiment files carry the values that
 * reproduce the experiments, each difference commented. */
#ifndef IDRA_CORE_CONFIG_H
#define IDRA_CORE_CONFIG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "ini_doc.h"

#include "idra/agent.h"
#include "param_keys.h"

/* Capacities: the library's where the library holds the thing. */
#define CFG_NAME_MAX 32
#define CFG_CHANNEL_MAX 64
#define CFG_MAX_SENSORS 8
#define CFG_MAX_FILTERS 16
#define CFG_MAX_INSTINCTS IDRA_PHYLO_MAX_INSTINCTS
#define CFG_MAX_ACTUATORS 16
#define CFG_MAX_BEHAVIORS IDRA_MOTOR_MAX_BEHAVIORS
#define CFG_MAX_MODULES IDRA_NET_MAX_MODULES
#define CFG_MAX_INPUTS IDRA_NET_MAX_INPUTS
#define CFG_MAX_SIGNALS IDRA_NET_MAX_SIGNALS
#define CFG_MAX_JOINTS IDRA_JOINTS_MAX
#define CFG_MAX_LAYERS IDRA_NET_MAX_LAYERS
#define CFG_MAX_SETS 64 /* --set arguments one command line may give */
#define CFG_MAX_NODES IDRA_NET_MAX_MODULES /* nodes a net is placed on: at most one module each is useful */

typedef enum cfg_sensor_type { CFG_SENSOR_CAMERA = 0, CFG_SENSOR_JOINT_STATE = 1 } cfg_sensor_type;
extern const key_name cfg_sensor_type_names[];

/* [sensor NAME]: one LCM channel the robot publishes each step. */
typedef struct cfg_sensor {
  char name[CFG_NAME_MAX];
  int type;                      /* cfg_sensor_type */
  char channel[CFG_CHANNEL_MAX]; /* without the prefix */
  int width, height;             /* camera: frame size, px */
  const char *joints_text;       /* joint_state: the joints' names (document text) */
  int n_joints;                  /* joint_state: joints the net may use */
  char joints[CFG_MAX_JOINTS][CFG_NAME_MAX];
} cfg_sensor;

/* [filter NAME] */
typedef struct cfg_filter {
  char name[CFG_NAME_MAX];
  int kind;                      /* idra_filter_kind */
  const char *sensor_text;
  int sensor;                    /* index into robot sensors */
  idra_lpspectrum_params lp;     /* log-polar kinds: geometry (gray, saturation) and the spectrum's fields */
  const char *joints_text;
  int n_joints;                  /* joint_vector: joints (indices into the sensor's joints) */
  int joints[CFG_MAX_JOINTS];
  int joint_actuator[CFG_MAX_JOINTS]; /* joint_vector: actuator of the same name (limits) */
  size_t len;                    /* output values per step (bytes for cartesian_rgb) */
} cfg_filter;

/* [instinct NAME] */
typedef struct cfg_instinct {
  char name[CFG_NAME_MAX];
  const char *filter_text;
  int filter;                    /* index into robot filters */
  idra_instinct_params p;        /* kind, threshold, gain (filter kind and length filled at bind) */
} cfg_instinct;

/* [actuator NAME]: a joint the robot can move. */
typedef struct cfg_actuator {
  char name[CFG_NAME_MAX];
  double min, max;               /* rad */
  double vmax;                   /* rad/s */
} cfg_actuator;

/* [behavior NAME] of the robot: what a behavior drives and how it moves. */
typedef struct cfg_robot_behavior {
  char name[CFG_NAME_MAX];
  int kind;                         /* param_behavior_kind */
  const char *actuators_text;
  int n_actuators;
  int actuators[CFG_MAX_ACTUATORS]; /* indices into robot actuators */
  char channel[CFG_CHANNEL_MAX];    /* command channel without prefix */
  double max_speed;                 /* gaze: rad/s of the joint command, 0 = the joint's v_max */
  idra_gaze_params gaze;            /* gaze (eq. 5.1): constants and the clamp box */
  const char *joints_filter_text;
  int joints_filter;                /* dynamic: joint_vector filter giving this behavior's joints, -1 = none */
  idra_motor_behavior_params motor; /* dynamic: duration, stroke (the net's [behavior] adds the table) */
  idra_primitives_params primitives; /* dynamic: P, sigma, S */
} cfg_robot_behavior;

/* A robot file. */
typedef struct cfg_robot {
  char file[512];
  char name[CFG_NAME_MAX];
  char lcm_url[256];
  char prefix[32];
  int sensor_timeout_ms;           /* an incomplete sensor set is dropped after this */
  int allow_network;               /* an lcm_url with ttl > 0 is accepted (opt-in) */
  int seq_window;                  /* a step's seq is accepted in (last, last + seq_window] */
  int seq_resync;                  /* after this many messages in a row outside it, the next one is */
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

/* [module NAME]: one Intentional Module (§3.1.3). */
typedef struct cfg_module {
  char name[CFG_NAME_MAX];
  const char *file;                /* where it was defined (owned by the document) */
  int line;
  int layer;                       /* 1..CFG_MAX_LAYERS */
  const char *inputs_text, *feedback_text, *signals_text, *feedback_signals_text;
  int n_inputs;
  cfg_input inputs[CFG_MAX_INPUTS];
  size_t dim;                      /* sum of the input lengths */
  int n_signals;                   /* signal links: modules whose relevant signal feeds this one's phylogenetic input */
  int signals[CFG_MAX_SIGNALS];
  int signal_feedback[CFG_MAX_SIGNALS]; /* 1: previous step's value */
  idra_im_params p;                /* ICA, categories, Hebbian (input_dim, seed and hebbian filled by engine_desc_build) */
  char node[CFG_NAME_MAX];         /* the node it runs on ("": not placed) */
} cfg_module;

typedef enum cfg_state { CFG_STATE_NETWORK = 0, CFG_STATE_MODULE = 1, CFG_STATE_JOINTS = 2 } cfg_state;

/* [behavior NAME] of the net: a robot behavior the net uses. */
typedef struct cfg_net_behavior {
  char name[CFG_NAME_MAX];
  int robot_behavior;              /* index into robot behaviors (same name) */
  const char *signal_text;
  int signal_module;               /* whose relevant signal drives it (gaze) */
  idra_gaze_params gaze;           /* gaze only: the robot's walk, then the net's keys */
  /* dynamic only */
  int preset;                      /* idra_motor_preset_id */
  const char *state_text;          /* network, joints or a module's name */
  int state_module;                /* IDRA_STATE_MODULE: module index */
  idra_motor_behavior_params motor; /* the robot's execution, the preset, then the net's keys */
  idra_motor_params training;      /* train_samples, kmeans_max_iter */
  size_t state_dim;                /* dimension the motor clusters see */
  char node[CFG_NAME_MAX];         /* the node it runs on ("": not placed) */
} cfg_net_behavior;

/* How the nodes of a placed net use their link messages (core_node.h). */
typedef enum cfg_link_mode {
  CFG_LINKS_SYNC = 0,  /* a step waits for the links of its seq */
  CFG_LINKS_ASYNC = 1, /* a step takes the newest link message of each source, never waits */
} cfg_link_mode;

/* What a placed node sends its link values in (core_node.h). */
typedef enum cfg_link_messages {
  CFG_LINK_MESSAGES_MODULE = 0, /* a module_link_t per module and step, on the module's channel */
  CFG_LINK_MESSAGES_NODE = 1,   /* a node_links_t per node and step carrying them all, on the node's channel */
} cfg_link_messages;
#define CFG_LINK_BATCH_MAX 16 /* [net] link_batch's bound */

/* Where the parts of a net run (placement.c): resolved from the node keys
 * of [module], [phylogenetic] and [behavior] sections. */
typedef struct cfg_placement {
  int n_nodes;                              /* 0: not placed, one process runs everything */
  char nodes[CFG_MAX_NODES][CFG_NAME_MAX];  /* in order of first mention */
  int module_node[CFG_MAX_MODULES];         /* node index of each module */
  int phylogenetic_node;                    /* node index of the phylogenetic module */
  int behavior_node[CFG_MAX_BEHAVIORS];     /* node index of each behavior */
  int view_node;                            /* [net] view_node's index: it sends the camera views; -1: none */
} cfg_placement;

/* A net file. */
typedef struct cfg_net {
  char file[512];
  char name[CFG_NAME_MAX];
  uint64_t seed;                   /* ICA, k-means, gaze and movement draws */
  const char *output_text;
  int output;                      /* module index of the network output */
  uint32_t save_every;             /* steps between periodic saves, 0 = only at the end of training and on signals */
  double arena_mb;                 /* most memory the agent may take */
  uint32_t link_timeout_ms;        /* a placed node reports a link or a node silent this long (core_node.h) */
  cfg_link_mode link_mode;         /* [net] link_mode */
  cfg_link_messages link_messages; /* [net] link_messages */
  uint32_t link_batch;             /* [net] link_batch: steps one node_links_t may carry (core_node.h) */
  char view_node[CFG_NAME_MAX];    /* [net] view_node ("": none) */
  idra_agent_desc agent;           /* the agent-wide keys ([net] hebbian) */
  const char *hebbian_from;        /* where the Hebbian source came from: NULL = the file, else a preset's name */
  const char *instincts_text;
  int n_instincts;
  int instincts[CFG_MAX_INSTINCTS]; /* robot instinct indices */
  idra_phylogenetic_params phylogenetic; /* combine */
  int n_modules, n_behaviors, n_layers;
  cfg_module modules[CFG_MAX_MODULES];
  cfg_net_behavior behaviors[CFG_MAX_BEHAVIORS];
  int order[CFG_MAX_MODULES];      /* evaluation order (layer, then forward links) */
  char phylogenetic_node[CFG_NAME_MAX]; /* [phylogenetic] node ("": not placed) */
  cfg_placement placement;
} cfg_net;

/* Everything idra-core was configured with. */
typedef struct cfg_all {
  cfg_robot robot;
  cfg_net net;
  uint64_t hash;                   /* FNV-1a of the effective configuration (after --set), placement keys left out */
  char *canonical;                 /* the effective configuration as text (malloc'ed) */
  ini_doc robot_doc, net_doc;      /* kept for file/line of late diagnostics */
  ini_errors notes;                /* deprecated key names used (printed by --check) */
} cfg_all;

/* Reads robot_path and net_path, applies the n_sets "section.key=value"
 * overrides (a section of the net file, else of the robot file; "kind:name"
 * for named sections, e.g. "module:im1.gate=0.5"), validates and binds.
 * Returns the number of problems (0 = usable); every one is in errs. */
int cfg_load(cfg_all *cfg, const char *robot_path, const char *net_path, const char *const *sets, int n_sets,
             ini_errors *errs);

/* Frees what cfg_load allocated. */
void cfg_free(cfg_all *cfg);

/* One section kind's tables: the key tables whose rows a [kind NAME]
 * section of a robot (robot = 1) or net (0) file reads. */
typedef struct cfg_section_tables {
  const char *kind;
  int robot;
  const key_table *tables[6];
  size_t n;
} cfg_section_tables;

/* Every section kind of robot and net files, with its tables. */
const cfg_section_tables *cfg_sections(size_t *n);

/* Every table once, in reference order (the README's configuration reference). */
const key_table *const *cfg_all_tables(size_t *n);

/* Names for printing. */
const char *cfg_filter_kind_name(int kind);

/* Output length of a filter (values; cartesian_rgb: bytes). */
size_t cfg_filter_len(const cfg_filter *f, const cfg_sensor *s);

/* 1 when row k of t is one a motor preset sets (--check says "preset" for it when the file does not). */
int cfg_key_from_preset(const key_table *t, const key_def *k);

/* The struct a table's rows point into, for section i of its kind, or NULL. */
void *cfg_table_base(cfg_all *cfg, const key_table *t, int i);

#endif

#include "param_keys.h"

#include <string.h>

#include "idra/behavior.h"
#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/ica.h"
#include "idra/im.h"
#include "idra/kmeans.h"
#include "idra/motor.h"
#include "idra/phylogenetic.h"
#include "idra/primitives.h"

/* Smallest positive idra_s in both builds (one Q16.16 LSB): the lower end
 * of the ranges that must stay above zero. */
#define POS (1.0 / 65536.0)
/* Largest magnitude a Q16.16 value holds, rounded down: the upper end of scalar ranges. */
#define SCALAR_MAX 32767.0

/* ---- enum names, {name, value} ---- */

const key_name idra_filter_kind_names[] = {{"logpolar_gray", IDRA_FILTER_LOGPOLAR_GRAY},
                                           {"logpolar_saturation", IDRA_FILTER_LOGPOLAR_SATURATION},
                                           {"logpolar_spectrum", IDRA_FILTER_LOGPOLAR_SPECTRUM},
                                           {"cartesian_rgb", IDRA_FILTER_CARTESIAN_RGB},
                                           {"joint_vector", IDRA_FILTER_JOINT_VECTOR},
                                           {NULL, 0}};
const key_name idra_contrast_names[] = {{"none", IDRA_CONTRAST_NONE}, {"minmax", IDRA_CONTRAST_MINMAX}, {NULL, 0}};
const key_name idra_spectrum_channel_names[] = {
    {"luma", IDRA_SPECTRUM_LUMA}, {"min_rgb", IDRA_SPECTRUM_MIN_RGB}, {NULL, 0}};
const key_name idra_instinct_kind_names[] = {{"saturation_fraction", IDRA_INSTINCT_SATURATION_FRACTION},
                                             {"fraction_above", IDRA_INSTINCT_FRACTION_ABOVE},
                                             {"mean", IDRA_INSTINCT_MEAN},
                                             {NULL, 0}};
const key_name idra_phylo_combine_names[] = {
    {"max", IDRA_PHYLO_MAX}, {"mean", IDRA_PHYLO_MEAN}, {"probsum", IDRA_PHYLO_PROBSUM}, {NULL, 0}};
const key_name idra_ica_method_names[] = {{"symmetric", IDRA_ICA_SYMMETRIC}, {"deflation", IDRA_ICA_DEFLATION}, {NULL, 0}};
const key_name idra_im_norm_names[] = {{"l2", IDRA_IM_NORM_L2}, {"none", IDRA_IM_NORM_NONE}, {NULL, 0}};
const key_name idra_im_full_names[] = {{"join", IDRA_IM_FULL_JOIN}, {"stop", IDRA_IM_FULL_STOP}, {NULL, 0}};
const key_name idra_kmeans_metric_names[] = {{"euclidean", IDRA_KMEANS_EUCLIDEAN}, {"rms", IDRA_KMEANS_RMS}, {NULL, 0}};
const key_name idra_kmeans_activation_names[] = {
    {"gaussian", IDRA_KMEANS_GAUSSIAN}, {"linear", IDRA_KMEANS_LINEAR}, {NULL, 0}};
const key_name idra_signal_source_names[] = {
    {"relevant", IDRA_SIGNAL_RELEVANT}, {"phylogenetic", IDRA_SIGNAL_PHYLOGENETIC}, {NULL, 0}};
const key_name idra_cell_rule_names[] = {{"latest", IDRA_CELL_LATEST}, {"mean", IDRA_CELL_MEAN}, {NULL, 0}};
const key_name idra_explore_rule_names[] = {{"thesis", IDRA_EXPLORE_THESIS},
                                            {"appendix_d", IDRA_EXPLORE_APPENDIX_D},
                                            {"capped", IDRA_EXPLORE_CAPPED},
                                            {"epsilon", IDRA_EXPLORE_EPSILON},
                                            {"counted", IDRA_EXPLORE_COUNTED},
                                            {NULL, 0}};
const key_name idra_unrewarded_rule_names[] = {
    {"schedule", IDRA_UNREWARDED_SCHEDULE}, {"always", IDRA_UNREWARDED_ALWAYS}, {NULL, 0}};
const key_name idra_untried_order_names[] = {{"first", IDRA_UNTRIED_FIRST}, {"random", IDRA_UNTRIED_RANDOM}, {NULL, 0}};
const key_name idra_motor_preset_names[] = {
    {"thesis", IDRA_PRESET_THESIS}, {"faithful", IDRA_PRESET_FAITHFUL}, {"best", IDRA_PRESET_BEST}, {NULL, 0}};
const key_name idra_primitive_shape_names[] = {
    {"gaussian", IDRA_PRIMITIVE_GAUSSIAN}, {"cosine", IDRA_PRIMITIVE_COSINE}, {NULL, 0}};
const key_name param_behavior_kind_names[] = {
    {"gaze", PARAM_BEHAVIOR_GAZE}, {"dynamic", PARAM_BEHAVIOR_DYNAMIC}, {NULL, 0}};

#define BIT(k) (1u << (k))
#define LOGPOLAR_KINDS \
  (BIT(IDRA_FILTER_LOGPOLAR_GRAY) | BIT(IDRA_FILTER_LOGPOLAR_SATURATION) | BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM))

/* ---- [module NAME]: idra_im_params ---- */

/* A nominal 1,024-value input: the defaults do not depend on it but the ICA's sizes do. */
static void im_defaults(void *p) { *(idra_im_params *)p = idra_im_default_params(1024); }

#define IM(f) KEY_FIELD(idra_im_params, f)
static const key_def im_rows[] = {
    {"train_samples", IM(train_samples), KEY_U32, 2, IDRA_ICA_MAX_SAMPLES, NULL, 0, 0, "ica_samples",
     "input vectors collected before the ICA trains", NULL},
    {"ica_max_components", IM(ica.max_components), KEY_U32, 1, IDRA_ICA_MAX_COMPONENTS, NULL, 0, 0, "ica_components",
     "independent components kept at most (fewer when the input has fewer)", NULL},
    {"ica_max_iter", IM(ica.max_iter), KEY_U32, 1, 1e6, NULL, 0, 0, NULL, "FastICA updates at most", NULL},
    {"ica_tol", IM(ica.tol), KEY_FRAC32, 1e-9, 0.5, NULL, 0, 0, NULL,
     "converged when 1 - min|diag(W Wold^T)| is below this", NULL},
    {"ica_eig_threshold", IM(ica.eig_threshold), KEY_FRAC32, 0, 0.5, NULL, 0, 0, NULL,
     "whitening keeps a direction whose eigenvalue exceeds this times the largest", NULL},
    {"ica_method", IM(ica.method), KEY_ENUM, 0, 0, idra_ica_method_names, 0, 0, NULL,
     "decorrelation of the rows of W (Appendix B)", NULL},
    {"normalise", IM(normalise), KEY_ENUM, 0, 0, idra_im_norm_names, 0, 0, NULL,
     "projection normalisation before clustering (thesis: none; l2 makes the thresholds mean \"close\", DESIGN §7)",
     NULL},
    {"kmeans_max_clusters", IM(kmeans.max_clusters), KEY_U32, 1, IDRA_KMEANS_MAX_CLUSTERS, NULL, 0, 0, "max_categories",
     "categories at most (the module's output length)", NULL},
    {"kmeans_threshold", IM(kmeans.threshold), KEY_SCALAR, POS, SCALAR_MAX, NULL, 0, 0, "join_threshold",
     "join radius: a point this close to a category joins it, else founds one", NULL},
    {"kmeans_min_centroid_distance", IM(kmeans.min_centroid_distance), KEY_SCALAR, 0, SCALAR_MAX, NULL, 0, 0,
     "min_centroid_distance", "a new category no closer than this to another; 0 = no check", NULL},
    {"kmeans_max_points", IM(kmeans.max_points), KEY_U32, 0, UINT32_MAX / 2, NULL, 0, 0, "max_points",
     "points a category absorbs before it stops moving; 0 = unlimited", NULL},
    {"kmeans_metric", IM(kmeans.metric), KEY_ENUM, 0, 0, idra_kmeans_metric_names, 0, 0, "metric",
     "distance of the thresholds and activations", NULL},
    {"kmeans_activation", IM(kmeans.activation), KEY_ENUM, 0, 0, idra_kmeans_activation_names, 0, 0, "activation",
     "category activation of a distance (eq. 3.2)", NULL},
    {"kmeans_width", IM(kmeans.width), KEY_SCALAR, POS, SCALAR_MAX, NULL, 0, 0, "width", "activation width", NULL},
    {"creation_gate", IM(creation_gate), KEY_SCALAR, 0, 1, NULL, 0, 0, "gate",
     "categorise only when the relevant signal exceeds this", NULL},
    {"when_full", IM(when_full), KEY_ENUM, 0, 0, idra_im_full_names, 0, 0, NULL,
     "once every category exists: keep joining, or stop categorising (Appendix A.2.1)", NULL},
    {"ontogenetic_learning_rate", IM(ontogenetic.learning_rate), KEY_SCALAR, POS, 1, NULL, 0, 0, "learning_rate",
     "Hebbian rate eta (eq. 3.4)", NULL},
    {"ontogenetic_fix_threshold", IM(ontogenetic.fix_threshold), KEY_SCALAR, POS, 2, NULL, 0, 0, "fix_threshold",
     "a weight reaching this is fixed at 1 (above 1: never)", NULL},
};
const key_table param_im_keys = KEY_TABLE("module", "an Intentional Module's learning (idra_im_params)", im_rows,
                                          idra_im_params, im_defaults, NULL, 0);

/* ---- [filter NAME], log-polar kinds: idra_lpspectrum_params ---- */

static void logpolar_defaults(void *p) { *(idra_lpspectrum_params *)p = idra_lpspectrum_default_params(160, 120); }

#define LP(f) KEY_FIELD(idra_lpspectrum_params, f)
static const key_def logpolar_rows[] = {
    {"rings", LP(geometry.rings), KEY_U16, 1, IDRA_LOGPOLAR_MAX_CELLS, NULL, 0, 0, NULL,
     "log-polar rings (rings x wedges within the library's cell limit)", NULL},
    {"wedges", LP(geometry.wedges), KEY_U16, 1, IDRA_LOGPOLAR_MAX_CELLS, NULL, 0, 0, NULL, "log-polar wedges", NULL},
    {"r_inner", LP(geometry.r_inner), KEY_SCALAR, 0.01, IDRA_IMAGE_MAX_SIDE, NULL, 0, 0, NULL, "innermost ring radius, px",
     NULL},
    {"r_outer", LP(geometry.r_outer), KEY_SCALAR, 0.01, IDRA_IMAGE_MAX_SIDE, NULL, 0, 0, NULL,
     "outermost ring radius, px", "height / 2"},
    {"contrast", LP(geometry.contrast), KEY_ENUM, 0, 0, idra_contrast_names, BIT(IDRA_FILTER_LOGPOLAR_GRAY), 0, NULL,
     "per-frame contrast normalisation of the gray map", NULL},
    {"contrast_floor", LP(geometry.contrast_floor), KEY_SCALAR, POS, 1, NULL, BIT(IDRA_FILTER_LOGPOLAR_GRAY), 0, NULL,
     "minmax: smallest range stretched", NULL},
    {"sigma", LP(sigma), KEY_SCALAR, 1.5, 6, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0, NULL,
     "Gaussian low-pass before sampling, px", NULL},
    {"harmonics", LP(harmonics), KEY_U16, 1, IDRA_SPECTRUM_MAX_HARMONICS, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0,
     NULL, "angular harmonics kept per ring (<= wedges / 2 + 1)", NULL},
    {"gain", LP(gain), KEY_SCALAR, POS, SCALAR_MAX, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0, NULL,
     "spectrum magnitude gain", NULL},
    {"channel", LP(channel), KEY_ENUM, 0, 0, idra_spectrum_channel_names, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0, NULL,
     "image channel: luma, or min_rgb (black and saturated colours alike)", NULL},
    {"skip_low", LP(skip_low), KEY_U16, 0, IDRA_SPECTRUM_MAX_HARMONICS - 2, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0,
     NULL, "harmonics 1..skip_low left out (offset, perspective stretch)", NULL},
    {"recentre", LP(recentre), KEY_SCALAR, 0, IDRA_IMAGE_MAX_SIDE, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0, NULL,
     "centre the map on the ink centroid within this radius, px (0: off; <= r_outer)", NULL},
    {"size_rings", LP(size_rings), KEY_U16, 0, IDRA_LOGPOLAR_MAX_CELLS, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0, NULL,
     "size-normalised output rings cut about the shape's edge (0: off; <= rings)", NULL},
    {"size_inside", LP(size_inside), KEY_U16, 0, IDRA_LOGPOLAR_MAX_CELLS, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0,
     NULL, "ring of the cut the shape's edge lands on (< size_rings)", NULL},
    {"affine_max", LP(affine_max), KEY_SCALAR, 0, 2, NULL, BIT(IDRA_FILTER_LOGPOLAR_SPECTRUM), 0, NULL,
     "sample through the ink's second moments, at most this stretch (0: off; 1..2, needs recentre)", NULL},
};
const key_table param_logpolar_keys =
    KEY_TABLE("filter", "the log-polar map (idra_logpolar_params, idra_lpspectrum_params)", logpolar_rows,
              idra_lpspectrum_params, logpolar_defaults, idra_filter_kind_names, LOGPOLAR_KINDS);

/* ---- [instinct NAME]: idra_instinct_params ---- */

static void instinct_defaults(void *p) { *(idra_instinct_params *)p = idra_instinct_saturation_fraction(); }

#define INS(f) KEY_FIELD(idra_instinct_params, f)
static const key_def instinct_rows[] = {
    {"kind", INS(kind), KEY_ENUM, 0, 0, idra_instinct_kind_names, 0, KEY_REQUIRED, NULL, "what the instinct computes",
     NULL},
    {"threshold", INS(threshold), KEY_SCALAR, -SCALAR_MAX, SCALAR_MAX, NULL, 0, 0, NULL,
     "cell threshold, in the filter's units", NULL},
    {"gain", INS(gain), KEY_SCALAR, 0, SCALAR_MAX, NULL, 0, 0, NULL, "result scale (clipped to [0, 1])", NULL},
};
const key_table param_instinct_keys = KEY_TABLE("instinct", "an instinct of the phylogenetic module (idra_instinct_params)",
                                                instinct_rows, idra_instinct_params, instinct_defaults, NULL, 0);

/* ---- [behavior NAME] of the robot, gaze: idra_gaze_params ---- */

static void gaze_defaults(void *p) { *(idra_gaze_params *)p = idra_gaze_default_params(); }

#define GZ(f) KEY_FIELD(idra_gaze_params, f)
static const key_def gaze_rows[] = {
    {"c1", GZ(c1), KEY_SCALAR, 0, 0.999, NULL, 0, 0, NULL, "walk constant c1 (eq. 5.1)", NULL},
    {"c2", GZ(c2), KEY_SCALAR, 0, 1000, NULL, 0, 0, NULL, "walk constant c2 (eq. 5.1)", NULL},
    {"c3", GZ(c3), KEY_SCALAR, 0, 10, NULL, 0, 0, NULL, "walk constant c3, rad (eq. 5.1)", NULL},
    {"yaw_min", GZ(yaw_min), KEY_SCALAR, -10, 10, NULL, 0, 0, NULL, "clamp box, rad (inside the actuator's limits)", NULL},
    {"yaw_max", GZ(yaw_max), KEY_SCALAR, -10, 10, NULL, 0, 0, NULL, "clamp box, rad", NULL},
    {"pitch_min", GZ(pitch_min), KEY_SCALAR, -10, 10, NULL, 0, 0, NULL, "clamp box, rad", NULL},
    {"pitch_max", GZ(pitch_max), KEY_SCALAR, -10, 10, NULL, 0, 0, NULL, "clamp box, rad", NULL},
};
const key_table param_gaze_keys = KEY_TABLE("behavior", "the gaze walk of a robot behavior (idra_gaze_params)", gaze_rows,
                                            idra_gaze_params, gaze_defaults, param_behavior_kind_names,
                                            BIT(PARAM_BEHAVIOR_GAZE));

/* How a net uses the robot's walk: a net key, so the thesis's net keeps eq. 5.1 on the same robot. */
static const key_def gaze_net_rows[] = {
    {"return_gain", GZ(return_gain), KEY_SCALAR, 0, 100, NULL, 0, 0, NULL,
     "beyond the thesis: while the instinct is silent, a view of lower learned signal l is kept with probability "
     "exp(g (l - l_kept)), else the walk steps from the kept view again (0: eq. 5.1; idra_gaze_step_goal)",
     NULL},
    {"return_after", GZ(return_after), KEY_U32, 0, 1000000, NULL, 0, 0, NULL,
     "steps the instinct stays silent before the walk returns (the instinct has the right of way)", NULL},
};
const key_table param_gaze_net_keys = KEY_TABLE("behavior", "a net's use of a gaze walk (idra_gaze_params)", gaze_net_rows,
                                                idra_gaze_params, gaze_defaults, param_behavior_kind_names,
                                                BIT(PARAM_BEHAVIOR_GAZE));

/* ---- dynamic behaviors: idra_motor_behavior_params ---- */

idra_motor_behavior_params param_motor_behavior_defaults(uint32_t n_actuators) {
  idra_motor_behavior_params b =
      idra_motor_dynamic_params(n_actuators, NULL, NULL, 1, 1, IDRA_BEHAVIOR_DEFAULT_MAX_MOVEMENTS);
  idra_motor_apply_preset(&b, idra_motor_preset_get(IDRA_PRESET_THESIS));
  return b;
}

static void motor_defaults(void *p) { *(idra_motor_behavior_params *)p = param_motor_behavior_defaults(4); }

#define MB(f) KEY_FIELD(idra_motor_behavior_params, f)
static const key_def motor_robot_rows[] = {
    {"duration", MB(duration), KEY_SCALAR, 0.01, 60, NULL, 0, 0, NULL, "movement duration T, s", NULL},
    {"stroke", MB(policy.stroke), KEY_SCALAR, 0, 10, NULL, 0, 0, NULL, "v_max * T: a profile's full swing, rad", NULL},
    {"still_tolerance", MB(still_tolerance), KEY_SCALAR, 0, 1, NULL, 0, 0, NULL,
     "a movement after which no joint moved more than this (rad) is credited reward 0", NULL},
};
const key_table param_motor_robot_keys =
    KEY_TABLE("behavior", "movement execution of a dynamic robot behavior (idra_motor_behavior_params)",
              motor_robot_rows, idra_motor_behavior_params, motor_defaults, param_behavior_kind_names,
              BIT(PARAM_BEHAVIOR_DYNAMIC));

static const key_def motor_net_rows[] = {
    {"n_clusters", MB(n_clusters), KEY_U32, 1, IDRA_BEHAVIOR_MAX_STATES, NULL, 0, 0, "clusters",
     "motor clusters = State-Action table rows", NULL},
    {"reward", MB(reward), KEY_ENUM, 0, 0, idra_signal_source_names, 0, 0, NULL, "signal that scores a movement", NULL},
    {"cell_rule", MB(policy.cell_rule), KEY_ENUM, 0, 0, idra_cell_rule_names, 0, 0, "cells",
     "a cell keeps the latest reward, or the running mean", NULL},
    {"explore", MB(policy.explore), KEY_ENUM, 0, 0, idra_explore_rule_names, 0, 0, NULL, "selection rule (§3.2.2)", NULL},
    {"untried_order", MB(policy.untried_order), KEY_ENUM, 0, 0, idra_untried_order_names, 0, 0, "untried",
     "which untried movement is tried next", NULL},
    {"select_threshold", MB(policy.select_threshold), KEY_SCALAR, 0, 1, NULL, 0, 0, NULL, "exploit a cell above this",
     NULL},
    {"capped_k", MB(policy.capped_k), KEY_U32, 1, IDRA_BEHAVIOR_MAX_MOVEMENTS, NULL, 0, 0, NULL,
     "capped: movements a row explores before exploiting; counted: movements every row tries first", NULL},
    {"capped_threshold", MB(policy.capped_threshold), KEY_SCALAR, 0, 1, NULL, 0, 0, NULL,
     "capped: lowest best cell worth exploiting", NULL},
    {"epsilon", MB(policy.epsilon), KEY_SCALAR, 0, 1, NULL, 0, 0, NULL, "epsilon rule: exploration probability", NULL},
    {"bonus", MB(policy.bonus), KEY_SCALAR, 0, 10, NULL, 0, 0, NULL, "counted: weight c of the count bonus c sqrt(ln N / n)",
     NULL},
    {"growth", MB(policy.growth), KEY_SCALAR, 0, 100, NULL, 0, 0, NULL,
     "counted: a row with no cell above select_threshold tries at most capped_k + growth sqrt(N) movements, N its visits", NULL},
    {"discount", MB(policy.discount), KEY_SCALAR, 0, 0.99, NULL, 0, 0, NULL,
     "share of a cell's target taken from the best cell of the state reached (0: the reward alone)", NULL},
    {"unrewarded", MB(policy.unrewarded), KEY_ENUM, 0, 0, idra_unrewarded_rule_names, 0, 0, NULL,
     "counted: a row whose tried cells are all 0 tries on the growth schedule, or at every visit", NULL},
    {"max_movements", MB(policy.max_movements), KEY_U32, 1, IDRA_BEHAVIOR_MAX_MOVEMENTS, NULL, 0, 0, NULL,
     "table columns kept at most", NULL},
};
const key_table param_motor_net_keys =
    KEY_TABLE("behavior", "the State-Action table of a dynamic behavior (idra_motor_behavior_params; a preset sets them)",
              motor_net_rows, idra_motor_behavior_params, motor_defaults, param_behavior_kind_names,
              BIT(PARAM_BEHAVIOR_DYNAMIC));

/* ---- dynamic behaviors: the primitive bank and motor training (idra_motor_params) ---- */

static void primitives_defaults(void *p) {
  *(idra_primitives_params *)p = idra_primitives_default_params(IDRA_PRIMITIVES_DEFAULT_SAMPLES);
}

#define PR(f) KEY_FIELD(idra_primitives_params, f)
static const key_def primitives_rows[] = {
    {"primitives_count", PR(count), KEY_U32, 1, IDRA_PRIMITIVES_MAX_COUNT, NULL, 0, 0, "primitives",
     "motor primitives P per joint", NULL},
    {"primitives_sigma", PR(sigma), KEY_SCALAR, POS, 100, NULL, 0, 0, "sigma", "primitive width on the 0..100 time axis",
     NULL},
    {"primitives_samples", PR(samples), KEY_U32, 1, IDRA_PRIMITIVES_MAX_SAMPLES, NULL, 0, 0, "samples",
     "profile samples S per movement", NULL},
};
const key_table param_primitives_keys =
    KEY_TABLE("behavior", "the primitive bank of a dynamic robot behavior (idra_primitives_params)", primitives_rows,
              idra_primitives_params, primitives_defaults, param_behavior_kind_names, BIT(PARAM_BEHAVIOR_DYNAMIC));

static void motor_training_defaults(void *p) { *(idra_motor_params *)p = idra_motor_default_params(NULL, 1, 0); }

#define MP(f) KEY_FIELD(idra_motor_params, f)
static const key_def motor_training_rows[] = {
    {"train_samples", MP(train_samples), KEY_U32, 1, IDRA_MOTOR_MAX_TRAIN_SAMPLES, NULL, 0, 0, "motor_samples",
     "network outputs collected for the motor clusters", NULL},
    {"kmeans_max_iter", MP(kmeans_max_iter), KEY_U32, 1, 1e6, NULL, 0, 0, NULL,
     "Lloyd passes of the motor clustering at most", NULL},
};
const key_table param_motor_training_keys =
    KEY_TABLE("behavior", "motor training of a dynamic behavior (idra_motor_params)", motor_training_rows,
              idra_motor_params, motor_training_defaults, param_behavior_kind_names, BIT(PARAM_BEHAVIOR_DYNAMIC));

/* ---- [phylogenetic]: idra_phylogenetic_params ---- */

static void phylogenetic_defaults(void *p) { *(idra_phylogenetic_params *)p = idra_phylogenetic_default_params(); }

static const key_def phylogenetic_rows[] = {
    {"combine", KEY_FIELD(idra_phylogenetic_params, combine), KEY_ENUM, 0, 0, idra_phylo_combine_names, 0, 0, NULL,
     "how the instincts' values combine", NULL},
};
const key_table param_phylogenetic_keys =
    KEY_TABLE("phylogenetic", "the phylogenetic module (idra_phylogenetic_params)", phylogenetic_rows,
              idra_phylogenetic_params, phylogenetic_defaults, NULL, 0);

/* ---- [net]: idra_agent_desc ---- */

static void agent_defaults(void *p) {
  memset(p, 0, sizeof(idra_agent_desc));
  ((idra_agent_desc *)p)->hebbian = IDRA_SIGNAL_RELEVANT;
}

static const key_def agent_rows[] = {
    {"hebbian", KEY_FIELD(idra_agent_desc, hebbian), KEY_ENUM, 0, 0, idra_signal_source_names, 0, 0, NULL,
     "Hebbian learning signal h of every module (eq. 3.4)", "the dynamic behavior's preset, else relevant"},
};
const key_table param_agent_keys =
    KEY_TABLE("net", "the agent (idra_agent_desc)", agent_rows, idra_agent_desc, agent_defaults, NULL, 0);

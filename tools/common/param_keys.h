/* The key tables of the library's parameter structs (keys.h): what the INI
 * files of robots and nets may set in idra_im_params, the log-polar and
 * spectrum filters, instincts, the gaze walk, dynamic behaviors, the
 * primitive bank, motor training, the phylogenetic module and the agent.
 * Host-only keys (names, links, channels) are the daemon's own tables.
 *
 * The enum name lists sit here, beside the tables that use them, as
 * {name, value} pairs: reordering an enum cannot change what a name means.
 * INI names stay out of lib/ (and so out of a board's flash image). */
#ifndef IDRA_TOOLS_PARAM_KEYS_H
#define IDRA_TOOLS_PARAM_KEYS_H

#include "idra/agent.h"
#include "keys.h"

/* Names of the library's enums. */
extern const key_name idra_filter_kind_names[];
extern const key_name idra_contrast_names[];
extern const key_name idra_spectrum_channel_names[];
extern const key_name idra_instinct_kind_names[];
extern const key_name idra_phylo_combine_names[];
extern const key_name idra_ica_method_names[];
extern const key_name idra_im_norm_names[];
extern const key_name idra_im_full_names[];
extern const key_name idra_kmeans_metric_names[];
extern const key_name idra_kmeans_activation_names[];
extern const key_name idra_signal_source_names[];
extern const key_name idra_cell_rule_names[];
extern const key_name idra_explore_rule_names[];
extern const key_name idra_untried_order_names[];
extern const key_name idra_unrewarded_rule_names[];
extern const key_name idra_motor_preset_names[];
extern const key_name idra_primitive_shape_names[];

/* Kinds of robot behaviors (the sections' `kind`), and of sensors. */
typedef enum param_behavior_kind { PARAM_BEHAVIOR_GAZE = 0, PARAM_BEHAVIOR_DYNAMIC = 1 } param_behavior_kind;
extern const key_name param_behavior_kind_names[];

/* [module NAME]: idra_im_params (the ICA, k-means and Hebbian parameters). */
extern const key_table param_im_keys;
/* [filter NAME] of the log-polar kinds: idra_lpspectrum_params (geometry = the log-polar map). */
extern const key_table param_logpolar_keys;
/* [instinct NAME]: idra_instinct_params. */
extern const key_table param_instinct_keys;
/* [behavior NAME] of the robot, gaze: idra_gaze_params. */
extern const key_table param_gaze_keys;
extern const key_table param_gaze_net_keys;
/* [behavior NAME] of the robot, dynamic: idra_motor_behavior_params (movement execution). */
extern const key_table param_motor_robot_keys;
/* [behavior NAME] of the robot, dynamic: idra_primitives_params. */
extern const key_table param_primitives_keys;
/* [behavior NAME] of the net, dynamic: idra_motor_behavior_params (table and policy; the preset's fields). */
extern const key_table param_motor_net_keys;
/* [behavior NAME] of the net, dynamic: idra_motor_params (motor training). */
extern const key_table param_motor_training_keys;
/* [phylogenetic]: idra_phylogenetic_params. */
extern const key_table param_phylogenetic_keys;
/* [net]: idra_agent_desc (the agent-wide Hebbian source). */
extern const key_table param_agent_keys;

/* Defaults of a dynamic behavior before its preset (n actuators, limits +-1). */
idra_motor_behavior_params param_motor_behavior_defaults(uint32_t n_actuators);

#endif

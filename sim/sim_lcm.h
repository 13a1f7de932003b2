/* The LCM face of the simulator: sensor messages filled from the engine,
 * and commands (already checked and decoded by idra_msgs.h) applied to it.
 * Channel names and the protocol are in lcmtypes/README.md. */
#ifndef IDRA_SIM_LCM_H
#define IDRA_SIM_LCM_H

#include <stdint.h>

#include "idra_msgs.h"
#include "sim.h"

/* Sensor messages of one step with the storage they point into. */
typedef struct sim_msgs {
  idra_image_t image;
  idra_joint_state_t joints;
  idra_sim_truth_t truth;
  char *names[SIM_JOINT_COUNT];
  double position[SIM_JOINT_COUNT], velocity[SIM_JOINT_COUNT];
  char board[SIM_SCENE_NAME_MAX];
} sim_msgs;

/* Fills *m for the simulator's current step from a rendered frame (rgb
 * may be NULL: an empty image) and its truth. */
void sim_msgs_fill(sim_msgs *m, const sim *s, const sim_scene *scene, const uint8_t *rgb, const sim_truth *truth,
                   int64_t utime, int64_t session);

/* Starts the movement a command asks for. Returns 0, or -1 if it is refused
 * (unknown or repeated joint names, a head joint with the head fixed,
 * values out of range). */
int sim_apply_motor_command(sim *s, const idra_motor_command_t *cmd);
int sim_apply_joint_command(sim *s, const idra_joint_command_t *cmd);
/* Switches the board (-1 if the name is unknown: nothing changes). */
int sim_apply_scene_command(sim *s, const sim_scene *scene, const idra_scene_command_t *cmd);

#endif

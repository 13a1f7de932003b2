/* Convex contact checks of the ball against the body, through libccd (MPR
 * on support functions): the ball sphere against the torso box and the head
 * sphere of nao_kinematics.h, plus the camera-distance rule. The analytic
 * sim_nao_ball_allowed() answers the same question for toy worlds; a test
 * checks that both agree. The model refuses a step that makes the depth
 * grow, so a pose that starts in contact can still move out of it. */
#ifndef IDRA_SIM_CONTACT_H
#define IDRA_SIM_CONTACT_H

#include <stdbool.h>

/* True if a ball of radius r centred at c (torso frame) touches the torso
 * or the head, or comes closer than SIM_BALL_MIN_CAMERA_DISTANCE to the
 * camera, with the head at (yaw, pitch). */
bool sim_contact_ball(const double c[3], double r, double head_yaw, double head_pitch);

/* How far the ball is inside the forbidden region (m): the largest of its
 * MPR penetration into the torso box or the head sphere and its shortfall
 * from the camera distance; 0 when clear. */
double sim_contact_depth(const double c[3], double r, double head_yaw, double head_pitch);

#endif

/* The ODE model of NAO (DESIGN.md §4): torso fixed to the world, head
 * (HeadYaw, HeadPitch) and right arm (RShoulderPitch, RShoulderRoll,
 * RElbowYaw, RElbowRoll) as hinge chains with the NOTES.md offsets, axes,
 * limits and masses, under gravity. Each hinge is a servo: every step its
 * motor velocity is clamp(ff + kp * (target - angle), +-vmax) with
 * dParamFMax = effort, integrated by dWorldStep (bit-reproducible; see
 * NOTES.md). Limits are kept by clamping the targets (no ODE stops, see
 * model.c). After each step the ball (fixed in the hand) is checked against
 * the body with libccd (contact.h); a step that brings it into contact (or
 * deeper) is undone, and the joints stop and hold there. */
#ifndef IDRA_SIM_MODEL_H
#define IDRA_SIM_MODEL_H

#include <stdbool.h>

#include "nao_kinematics.h"
#include "scene.h"

typedef struct sim_model sim_model;

/* Builds the model in the scene's initial pose (NULL if ODE fails). */
sim_model *sim_model_create(const sim_scene *scene);
void sim_model_destroy(sim_model *model);

/* Measured joint angles (rad) and speeds (rad/s), SIM_JOINT_COUNT each. */
void sim_model_angles(const sim_model *model, double q[SIM_JOINT_COUNT]);
void sim_model_velocities(const sim_model *model, double v[SIM_JOINT_COUNT]);

/* Servo set-point of joint j: target angle (clamped to the limits), feed-
 * forward speed (rad/s) and speed limit (clamped to the joint's vmax). */
void sim_model_set_target(sim_model *model, int j, double target, double ff, double vmax);
double sim_model_target(const sim_model *model, int j);

/* Starts simulating joint j's chain (the head, or the arm). Until its first
 * command a chain stays exactly in the scene's initial pose, held without
 * being integrated. */
void sim_model_wake(sim_model *model, int j);

/* Holds every joint where it is now (targets = angles, no feed-forward). */
void sim_model_hold(sim_model *model);

/* One physics step of dt. Returns false if the ball hit the body: the step
 * was undone and the joints hold. */
bool sim_model_step(sim_model *model);

/* True if every joint is within tol of its target and slower than 10 tol/s. */
bool sim_model_settled(const sim_model *model, double tol);

/* Simulated time since creation (s) and the step length. */
double sim_model_time(const sim_model *model);
double sim_model_dt(const sim_model *model);

/* Ball centre (torso frame, m) at the current angles. */
void sim_model_ball(const sim_model *model, double c[3]);

#endif

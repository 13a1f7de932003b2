/* Experiment-2 toy world (test-only): NAO's right arm carrying a ball in
 * front of a fixed head, seen by CameraTop, rendered without ODE or OSMesa.
 * Geometry of ../shared/DESIGN.md §6 and sim/nao_kinematics:
 *   - the 4 right-arm joints (RShoulderPitch, RShoulderRoll, RElbowYaw,
 *     RElbowRoll) with the NOTES.md offsets and limits; the ball (radius
 *     0.04 m) is centred SIM_BALL_OFFSET_X ahead of the hand frame, as in
 *     the simulator (config/scenes/exp2.ini [ball] offset);
 *   - the head is fixed at yaw 0, pitch 0; a pin-hole CameraTop renders
 *     160 x 120 RGB frames: white background, a flat red ball (only the ball
 *     is drawn: no arm, no shading), one ray per pixel centre;
 *   - a movement (the Motor System's profiles) is executed exactly as
 *     idra/profile.h defines it: per joint idra_profile_integrate over the S
 *     sub-steps, clamped to the joint limits; the sub-steps are walked in
 *     order and the movement stops at the last allowed pose when the next
 *     would put the ball centre closer than 0.15 m to the camera or the ball
 *     inside the head or torso (sim_nao_ball_allowed). That is the
 *     simulator's rule too: sim_model_step undoes the physics step that
 *     would bring the ball into contact and holds, and sim_tick then ends
 *     the movement (mv->profile = false), so no later sub-step runs
 *     (DESIGN.md §6: "a movement stops at contact"). A movement refused at
 *     its first sub-step leaves the arm where it was;
 *   - "visible" = any ball pixel in the frame, "centred" = the projected ball
 *     centre within 40 px of the image centre.
 * The toy world is compiled with one scalar build (it calls libidra). */
#ifndef IDRA_TEST_TOYWORLD_EXP2_H
#define IDRA_TEST_TOYWORLD_EXP2_H

#include <stdbool.h>
#include <stdint.h>

#include "idra/rng.h"
#include "idra/scalar.h"
#include "nao_kinematics.h"

#define TOY2_W 160
#define TOY2_H 120
#define TOY2_BALL_RADIUS 0.04
#define TOY2_CENTRED_PX 40.0
#define TOY2_MAX_SAMPLES 1024

typedef struct toy_arm {
  idra_s q[SIM_ARM_JOINTS];                   /* current arm angles, rad (what the joint sensors read) */
  idra_s lo[SIM_ARM_JOINTS], hi[SIM_ARM_JOINTS]; /* joint limits, rad */
  sim_camera_model cam;
  sim_pose camera;                            /* CameraTop at head yaw 0, pitch 0 */
  double fx, fy;
  uint32_t stops;                             /* movements stopped by the clearance rule */
} toy_arm;

/* Arm at a random allowed pose drawn from rng (uniform within the limits). */
void toy_arm_init(toy_arm *w, idra_rng *rng);

/* Sets the arm to q (must be allowed; returns false and leaves it otherwise). */
bool toy_arm_set(toy_arm *w, const idra_s q[SIM_ARM_JOINTS]);

/* True if the pose q keeps the ball clear of camera, head and torso. */
bool toy_arm_allowed(const toy_arm *w, const double q[SIM_ARM_JOINTS]);

/* Executes one movement: profiles[a * samples + k] for arm joint a, stroke in
 * rad. Returns the sub-steps performed (samples unless stopped). */
uint32_t toy_arm_execute(toy_arm *w, const idra_s *profiles, uint32_t samples, idra_s stroke);

/* Ball centre in the torso frame (m). */
void toy_arm_ball(const toy_arm *w, double c[3]);

/* Renders the frame (TOY2_W x TOY2_H packed RGB); returns the ball pixels. */
uint32_t toy_arm_render(const toy_arm *w, uint8_t *rgb);

/* Projected ball centre within TOY2_CENTRED_PX of the image centre. */
bool toy_arm_centred(const toy_arm *w);

#endif

/* The simulator engine without its LCM front end: the ODE model, the
 * camera, the scene's phase schedule and the execution of commands.
 * main.c wraps it in the lockstep and realtime clocks; tests drive it
 * directly.
 *
 * Movements (DESIGN.md §2 "Motor profiles"): a profile command computes each
 * named joint's trajectory q_1..q_S with idra_profile_integrate() from the
 * core (the selected scalar build) starting at the measured angle, and the
 * servos follow it over the duration T as a piecewise-linear set-point
 * through (0, q_0), (T/S, q_1), ..., (T, q_S) with its slope as feed-forward;
 * then the joints settle (within physics.settle_tol, at most
 * physics.settle_limit s). A target command sets the targets at once with
 * the given speed limits and settles. A contact of the ball with the body
 * ends the movement where it is (sim_truth.contact). */
#ifndef IDRA_SIM_SIM_H
#define IDRA_SIM_SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "nao_kinematics.h"
#include "scene.h"

typedef struct sim sim;

/* Ground truth of the current step (sim_truth_t's fields). */
typedef struct sim_truth {
  int board;              /* board index on the wall, -1 = none */
  int phase;              /* scheduled phase index in force */
  bool gaze_valid;
  double gaze[2];         /* optical axis on the wall, wall coordinates (m) */
  double camera[3];       /* torso frame (m) */
  double hand[3];         /* torso frame (m) */
  double ball[3];         /* ball centre, torso frame (m) */
  bool ball_visible;      /* ball_pixels > 0 */
  int ball_pixels;
  bool ball_in_front;     /* the ball centre projects (in front of the camera) */
  double ball_image[2];   /* projected ball centre (pixels) */
  bool contact;           /* the last movement stopped at a contact */
} sim_truth;

/* Builds the simulator for a loaded scene (which must outlive it). With
 * render false no GL context is made and sim_frame() returns NULL (physics
 * benchmarks). NULL on failure, with a reason in err. */
sim *sim_create(const sim_scene *scene, bool render, char *err, size_t err_size);
void sim_destroy(sim *s);

/* The step whose sensors are current (0 at start). */
long sim_step_index(const sim *s);
/* Advances to the next step and applies the phase schedule. */
void sim_advance(sim *s);
/* Shows board b (-1 none) until the next scheduled phase. */
void sim_set_board(sim *s, int b);
int sim_current_board(const sim *s);

/* Simulated time (s). */
double sim_time(const sim *s);

/* Measured angles and speeds, SIM_JOINT_COUNT each. */
void sim_joints(const sim *s, double q[SIM_JOINT_COUNT], double v[SIM_JOINT_COUNT]);

/* Renders the current state: the RGB8 frame (camera_width x camera_height,
 * rows top-down; owned by the simulator, valid until the next call) and
 * the truth (may be NULL). Returns NULL without a renderer or on failure;
 * truth is filled either way (ball pixels 0 without a renderer). */
const uint8_t *sim_frame(sim *s, sim_truth *truth);

/* Starts a profile movement of n joints (sim_joint indices, distinct):
 * profile[i * samples + k] = a_k of joint i, samples >= 1, duration > 0 s,
 * stroke in rad. Returns 0, or -1 if the command is refused (bad values, a
 * head joint while the scene fixes the head); a refused command changes
 * nothing. */
int sim_begin_profile(sim *s, int n, const int *joints, int samples, const float *profile, double duration,
                      double stroke);

/* Starts a target movement: joint i to target[i] (clamped) at no more than
 * max_speed[i] rad/s (<= 0 or above v_max: v_max). Returns 0 or -1 like
 * sim_begin_profile. */
int sim_begin_targets(sim *s, int n, const int *joints, const double *target, const double *max_speed);

/* True while a movement runs (following or settling). */
bool sim_moving(const sim *s);
/* One physics step (dt) of the current movement, or of holding still. */
void sim_tick(sim *s);
/* Ticks until the current movement has ended (lockstep). */
void sim_finish(sim *s);

/* The trajectory of joint j computed for the last profile movement
 * (idra_profile_integrate's output as radians): *samples values, or NULL if
 * j was not part of it. */
const double *sim_last_trajectory(const sim *s, int j, int *samples);

#endif

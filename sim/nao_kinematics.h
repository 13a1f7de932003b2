/* NAO H25 V5 kinematics for the simulator and the test-only toy worlds:
 * forward kinematics of the head/CameraTop and of the right arm/hand, the
 * pin-hole model of CameraTop, the wall the boards hang on, and the
 * experiment-2 clearance rule for the ball (DESIGN.md §6). Pure C, double
 * precision, libm only: no ODE, GL or LCM.
 *
 * Frames follow the NAO/URDF convention: torso frame x forward, y left, z up,
 * origin at the torso centre; every joint frame is aligned with the torso at
 * angle 0; positive angles turn by the right-hand rule about the joint axis
 * (so HeadPitch > 0 looks down, RShoulderPitch > 0 lowers the arm, and the
 * right arm points straight forward when all its angles are 0). Offsets,
 * axes, limits and speeds are the table of ../shared/NOTES.md. The wrist
 * (RWristYaw) is not modelled: the hand frame is fixed to the forearm.
 *
 * The camera frame has the same axes convention: x along the optical axis,
 * y to the image's left, z to the image's top. Pixel coordinates (u, v) have
 * u to the right and v down, with pixel (i, j) covering [i, i+1) x [j, j+1):
 * its centre is (i + 0.5, j + 0.5) and the image centre is (width/2, height/2). */
#ifndef IDRA_SIM_NAO_KINEMATICS_H
#define IDRA_SIM_NAO_KINEMATICS_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The modelled joints, in the order every joint vector here uses. */
typedef enum sim_joint {
  SIM_HEAD_YAW = 0,
  SIM_HEAD_PITCH,
  SIM_R_SHOULDER_PITCH,
  SIM_R_SHOULDER_ROLL,
  SIM_R_ELBOW_YAW,
  SIM_R_ELBOW_ROLL,
  SIM_JOINT_COUNT
} sim_joint;

/* Right-arm joints start here (q_arm[i] is joint SIM_ARM_FIRST + i). */
#define SIM_ARM_FIRST SIM_R_SHOULDER_PITCH
#define SIM_ARM_JOINTS 4

/* A rigid transform: a point x in the frame is r * x + p in the parent
 * (torso) frame. r is row-major, r[row][col]. */
typedef struct sim_pose {
  double r[3][3]; /* rotation, orthonormal */
  double p[3];    /* origin in the parent frame (m) */
} sim_pose;

/* One joint's fixed data (NOTES.md table). */
typedef struct sim_joint_info {
  const char *name;  /* NAOqi name, e.g. "RShoulderPitch" */
  double origin[3];  /* joint origin in the parent joint's frame (m) */
  int axis;          /* rotation axis in that frame: 0 x, 1 y, 2 z */
  double lo, hi;     /* limits (rad) */
  double vmax;       /* maximum speed (rad/s) */
  double mass;       /* mass of the link this joint moves (kg), see nao_kinematics.c */
} sim_joint_info;

/* CameraTop in the head frame (NOTES.md): position (m) and downward pitch (rad). */
#define SIM_CAMERA_TOP_X 0.05871
#define SIM_CAMERA_TOP_Z 0.06364
#define SIM_CAMERA_TOP_PITCH (1.2 * 3.14159265358979323846 / 180.0)
/* Hand frame origin in the elbow-roll (forearm) frame (m): 0.05595 + 0.05775 forward, 0.01213 down. */
#define SIM_HAND_X (0.05595 + 0.05775)
#define SIM_HAND_Z (-0.01213)
/* CameraTop field of view (rad): 60.9 x 47.6 degrees. */
#define SIM_CAMERA_HFOV (60.9 * 3.14159265358979323846 / 180.0)
#define SIM_CAMERA_VFOV (47.6 * 3.14159265358979323846 / 180.0)

/* Experiment-2 clearance (DESIGN.md §6): the ball centre stays at least this
 * far from the camera (m). */
#define SIM_BALL_MIN_CAMERA_DISTANCE 0.15
/* Collision volumes of the body, torso frame (m): an axis-aligned torso box
 * and a head sphere fixed in the head frame. Rough outer hulls of NAO V5. */
#define SIM_TORSO_BOX_CENTRE_X 0.0
#define SIM_TORSO_BOX_CENTRE_Y 0.0
#define SIM_TORSO_BOX_CENTRE_Z 0.015
#define SIM_TORSO_BOX_HALF_X 0.055
#define SIM_TORSO_BOX_HALF_Y 0.065
#define SIM_TORSO_BOX_HALF_Z 0.100
#define SIM_HEAD_SPHERE_Z 0.058 /* centre above the HeadPitch origin, head frame */
#define SIM_HEAD_SPHERE_RADIUS 0.068

/* Fixed data of joint j, or NULL if j is out of range. */
const sim_joint_info *sim_nao_joint(int j);

/* Index of the joint with this NAOqi name, or -1. */
int sim_nao_joint_from_name(const char *name);

/* Clamps angle q to joint j's limits (j must be valid). */
double sim_nao_clamp(int j, double q);

/* Pose algebra: out = a * b (out may alias neither); x_out = pose * x. */
void sim_pose_identity(sim_pose *pose);
void sim_pose_mul(const sim_pose *a, const sim_pose *b, sim_pose *out);
void sim_pose_apply(const sim_pose *pose, const double x[3], double out[3]);
/* Inverse transform: the point of the parent frame x expressed in pose's frame. */
void sim_pose_apply_inverse(const sim_pose *pose, const double x[3], double out[3]);

/* Head frame (after HeadPitch) in the torso frame. */
void sim_nao_head_pose(double head_yaw, double head_pitch, sim_pose *head);

/* CameraTop frame in the torso frame. */
void sim_nao_camera_pose(double head_yaw, double head_pitch, sim_pose *camera);

/* The right arm's frames in the torso frame, from q_arm = (RShoulderPitch,
 * RShoulderRoll, RElbowYaw, RElbowRoll): frames[0] after RShoulderPitch,
 * [1] after RShoulderRoll (upper arm), [2] after RElbowYaw, [3] after
 * RElbowRoll (forearm), [4] the hand. */
#define SIM_ARM_FRAMES 5
void sim_nao_arm_frames(const double q_arm[SIM_ARM_JOINTS], sim_pose frames[SIM_ARM_FRAMES]);

/* Hand frame origin in the torso frame (m). */
void sim_nao_hand_position(const double q_arm[SIM_ARM_JOINTS], double p[3]);

/* Pin-hole camera. */
typedef struct sim_camera_model {
  int width, height;  /* pixels */
  double hfov, vfov;  /* full fields of view (rad) */
} sim_camera_model;

/* CameraTop at width x height pixels (default 160 x 120, QQVGA). */
sim_camera_model sim_camera_nao(int width, int height);

/* Focal lengths in pixels: fx = (width / 2) / tan(hfov / 2), fy likewise. */
double sim_camera_fx(const sim_camera_model *model);
double sim_camera_fy(const sim_camera_model *model);

/* Projects the torso-frame point p through the camera at pose camera:
 * uv = pixel coordinates (may lie outside the image), *depth = distance along
 * the optical axis (m; may be NULL). Returns false (uv untouched) for points
 * at or behind the camera plane. */
bool sim_camera_project(const sim_camera_model *model, const sim_pose *camera, const double p[3],
                        double uv[2], double *depth);

/* Unit direction, torso frame, of the ray through pixel coordinates (u, v). */
void sim_camera_ray(const sim_camera_model *model, const sim_pose *camera, double u, double v, double dir[3]);

/* True if any part of the sphere (centre c, radius r, torso frame) projects
 * into the image, ignoring occlusion: the geometric "ball visible" of toy
 * worlds (the simulator counts rendered pixels instead). */
bool sim_camera_sees_sphere(const sim_camera_model *model, const sim_pose *camera, const double c[3],
                            double r);

/* The wall is the plane x = distance (torso frame). Wall coordinates
 * (wx, wy): wx to the right as the robot faces the wall (-y), wy up (z);
 * (0, 0) is straight ahead at the torso origin's height. */
void sim_wall_to_torso(double distance, double wx, double wy, double p[3]);

/* Where the ray from origin o along dir meets the wall, in wall coordinates.
 * Returns false if it does not (parallel or pointing away). */
bool sim_wall_hit(double distance, const double o[3], const double dir[3], double wall[2]);

/* The gaze point: the camera's optical axis on the wall. */
bool sim_gaze_on_wall(const sim_pose *camera, double distance, double wall[2]);

/* Experiment-2 clearance: true if a ball of radius r centred at c (torso
 * frame) is at least SIM_BALL_MIN_CAMERA_DISTANCE from the camera and
 * overlaps neither the torso box nor the head sphere at these head angles. */
bool sim_nao_ball_allowed(const double c[3], double r, double head_yaw, double head_pitch);

#ifdef __cplusplus
}
#endif
#endif

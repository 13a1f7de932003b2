/* NAO kinematics (sim/nao_kinematics.h): forward kinematics of the hand and
 * CameraTop against values computed by hand from the NOTES.md offsets, the
 * pin-hole projection, the wall and the ball clearance rule. */
#include <math.h>
#include <string.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "nao_kinematics.h"

#define PI 3.14159265358979323846
#define TOL 1e-12

static void assert_vec(const double got[3], double x, double y, double z, double tol) {
  const double want[3] = {x, y, z};
  for (int i = 0; i < 3; i++)
    if (!(fabs(got[i] - want[i]) <= tol))
      fail_msg("component %d = %.12g, expected %.12g", i, got[i], want[i]);
}

static void test_joint_table(void **state) {
  (void)state;
  assert_int_equal(sim_nao_joint_from_name("RElbowRoll"), SIM_R_ELBOW_ROLL);
  assert_int_equal(sim_nao_joint_from_name("HeadYaw"), SIM_HEAD_YAW);
  assert_int_equal(sim_nao_joint_from_name("LElbowRoll"), -1);
  assert_int_equal(sim_nao_joint_from_name(NULL), -1);
  assert_null(sim_nao_joint(-1));
  assert_null(sim_nao_joint(SIM_JOINT_COUNT));
  const sim_joint_info *j = sim_nao_joint(SIM_HEAD_PITCH);
  assert_true(j->lo == -0.6720 && j->hi == 0.5149 && j->axis == 1);
  assert_true(sim_nao_clamp(SIM_R_ELBOW_ROLL, 0.0) == 0.0349);
  assert_true(sim_nao_clamp(SIM_R_ELBOW_ROLL, 9.0) == 1.5446);
  assert_true(sim_nao_clamp(SIM_R_ELBOW_ROLL, 1.0) == 1.0);
}

/* Hand positions worked out by hand: shoulder (0, -0.098, 0.100), elbow
 * offset (0.105, -0.015, 0), hand offset (0.11370, 0, -0.01213). */
static void test_hand_fk(void **state) {
  (void)state;
  double p[3];
  const double zero[4] = {0, 0, 0, 0};
  sim_nao_hand_position(zero, p);
  assert_vec(p, 0.2187, -0.113, 0.08787, TOL);
  const double down[4] = {PI / 2, 0, 0, 0}; /* arm hanging: offsets turn x -> -z, z -> x */
  sim_nao_hand_position(down, p);
  assert_vec(p, -0.01213, -0.113, 0.1 - 0.105 - 0.1137, TOL);
  const double side[4] = {0, -PI / 2, 0, 0}; /* arm out to the right */
  sim_nao_hand_position(side, p);
  assert_vec(p, -0.015, -0.098 - 0.105 - 0.1137, 0.08787, TOL);
  const double bent[4] = {0, 0, 0, PI / 2}; /* forearm turned to the left */
  sim_nao_hand_position(bent, p);
  assert_vec(p, 0.105, -0.113 + 0.1137, 0.08787, TOL);
  const double up[4] = {0, 0, PI / 2, PI / 2}; /* elbow yaw turns that bend upwards */
  sim_nao_hand_position(up, p);
  assert_vec(p, 0.105, -0.113 + 0.01213, 0.1 + 0.1137, TOL);
  /* Frames chain: the upper arm frame sits at the shoulder whatever the angles. */
  sim_pose f[SIM_ARM_FRAMES];
  const double any[4] = {0.3, -0.4, 1.1, 0.7};
  sim_nao_arm_frames(any, f);
  assert_vec(f[1].p, 0, -0.098, 0.100, TOL);
  double d = 0;
  for (int i = 0; i < 3; i++) d += (f[4].p[i] - f[3].p[i]) * (f[4].p[i] - f[3].p[i]);
  assert_true(fabs(sqrt(d) - sqrt(0.1137 * 0.1137 + 0.01213 * 0.01213)) < TOL);
}

static void test_camera_pose(void **state) {
  (void)state;
  const double t = 1.2 * PI / 180;
  sim_pose cam;
  sim_nao_camera_pose(0, 0, &cam);
  assert_vec(cam.p, 0.05871, 0, 0.1265 + 0.06364, TOL);
  const double axis0[3] = {cam.r[0][0], cam.r[1][0], cam.r[2][0]};
  assert_vec(axis0, cos(t), 0, -sin(t), TOL);
  sim_nao_camera_pose(PI / 2, 0, &cam);
  assert_vec(cam.p, 0, 0.05871, 0.1265 + 0.06364, TOL);
  const double axis1[3] = {cam.r[0][0], cam.r[1][0], cam.r[2][0]};
  assert_vec(axis1, 0, cos(t), -sin(t), TOL);
  const double pitch = 0.5, c = cos(pitch), s = sin(pitch);
  sim_nao_camera_pose(0, pitch, &cam);
  assert_vec(cam.p, 0.05871 * c + 0.06364 * s, 0, -0.05871 * s + 0.06364 * c + 0.1265, TOL);
  const double axis2[3] = {cam.r[0][0], cam.r[1][0], cam.r[2][0]};
  assert_vec(axis2, cos(pitch + t), 0, -sin(pitch + t), TOL);
  /* The image's left (camera y) stays horizontal under pitch. */
  const double left[3] = {cam.r[0][1], cam.r[1][1], cam.r[2][1]};
  assert_vec(left, 0, 1, 0, TOL);
}

static void test_projection(void **state) {
  (void)state;
  sim_camera_model m = sim_camera_nao(160, 120);
  const double fx = 80 / tan(60.9 / 2 * PI / 180), fy = 60 / tan(47.6 / 2 * PI / 180);
  assert_true(fabs(sim_camera_fx(&m) - fx) < 1e-9 && fabs(sim_camera_fy(&m) - fy) < 1e-9);
  sim_pose cam;
  sim_nao_camera_pose(0.3, -0.2, &cam);
  double local[3] = {2.0, 0.1, 0.05}, p[3], uv[2], depth;
  sim_pose_apply(&cam, local, p);
  assert_true(sim_camera_project(&m, &cam, p, uv, &depth));
  assert_true(fabs(uv[0] - (80 - fx * 0.05)) < 1e-9);
  assert_true(fabs(uv[1] - (60 - fy * 0.025)) < 1e-9);
  assert_true(fabs(depth - 2.0) < 1e-12);
  /* The ray through a pixel projects back onto it. */
  double dir[3], q[3], uv2[2];
  sim_camera_ray(&m, &cam, 17.25, 101.5, dir);
  for (int i = 0; i < 3; i++) q[i] = cam.p[i] + 3 * dir[i];
  assert_true(sim_camera_project(&m, &cam, q, uv2, NULL));
  assert_true(fabs(uv2[0] - 17.25) < 1e-9 && fabs(uv2[1] - 101.5) < 1e-9);
  /* Behind the camera: refused, uv untouched. */
  const double back[3] = {-1.0, 0, 0};
  sim_pose_apply(&cam, back, p);
  uv[0] = 7;
  assert_false(sim_camera_project(&m, &cam, p, uv, NULL));
  assert_true(uv[0] == 7);
  /* Corner of the view: the ray through (0, 0) leaves at half the FOV. */
  sim_nao_camera_pose(0, 0, &cam);
  sim_camera_ray(&m, &cam, 0, 0, dir);
  double cl[3];
  const double o[3] = {0, 0, 0};
  sim_pose tmp = cam;
  memcpy(tmp.p, o, sizeof o);
  sim_pose_apply_inverse(&tmp, dir, cl);
  assert_true(fabs(cl[1] / cl[0] - tan(60.9 / 2 * PI / 180)) < 1e-12);
  assert_true(fabs(cl[2] / cl[0] - tan(47.6 / 2 * PI / 180)) < 1e-12);
}

static void test_sphere_visibility(void **state) {
  (void)state;
  sim_camera_model m = sim_camera_nao(160, 120);
  sim_pose cam;
  sim_nao_camera_pose(0, 0, &cam);
  double loc[3] = {1.0, 0, 0}, c[3];
  sim_pose_apply(&cam, loc, c);
  assert_true(sim_camera_sees_sphere(&m, &cam, c, 0.04));
  /* Just outside the left edge: the sphere touches the frustum only if its
   * radius reaches across the side plane. */
  double th = tan(SIM_CAMERA_HFOV / 2), off = 0.05 / cos(SIM_CAMERA_HFOV / 2);
  double out[3] = {1.0, th + off, 0};
  sim_pose_apply(&cam, out, c);
  assert_false(sim_camera_sees_sphere(&m, &cam, c, 0.04));
  assert_true(sim_camera_sees_sphere(&m, &cam, c, 0.06));
  const double behind[3] = {-0.5, 0, 0};
  sim_pose_apply(&cam, behind, c);
  assert_false(sim_camera_sees_sphere(&m, &cam, c, 0.04));
}

static void test_wall_and_gaze(void **state) {
  (void)state;
  double p[3];
  sim_wall_to_torso(1.5, 0.2, 0.3, p);
  assert_vec(p, 1.5, -0.2, 0.3, 0);
  sim_pose cam;
  sim_nao_camera_pose(0, 0, &cam);
  double w[2];
  assert_true(sim_gaze_on_wall(&cam, 1.5, w));
  const double t = 1.2 * PI / 180;
  assert_true(fabs(w[0]) < 1e-12);
  assert_true(fabs(w[1] - (0.19014 - (1.5 - 0.05871) * tan(t))) < 1e-9);
  /* Turning the head left moves the gaze to the robot's left (negative wx). */
  sim_nao_camera_pose(0.4, 0, &cam);
  assert_true(sim_gaze_on_wall(&cam, 1.5, w));
  assert_true(w[0] < -0.5);
  sim_nao_camera_pose(2.0, 0, &cam); /* looking away from the wall */
  assert_false(sim_gaze_on_wall(&cam, 0.01, w));
}

static void test_ball_clearance(void **state) {
  (void)state;
  sim_pose cam;
  sim_nao_camera_pose(0, 0, &cam);
  double c[3] = {cam.p[0] + 0.149, cam.p[1], cam.p[2]};
  assert_false(sim_nao_ball_allowed(c, 0.04, 0, 0));
  c[0] = cam.p[0] + 0.151;
  assert_true(sim_nao_ball_allowed(c, 0.04, 0, 0));
  /* Touching the torso's front face. */
  double t[3] = {0.055 + 0.039, 0, 0};
  assert_false(sim_nao_ball_allowed(t, 0.04, 0, 0));
  t[0] = 0.055 + 0.041;
  assert_true(sim_nao_ball_allowed(t, 0.04, 0, 0));
  /* Behind the head, clear of the camera, inside the head sphere's reach. */
  double h[3] = {-0.1, 0, 0.1265 + 0.058};
  assert_false(sim_nao_ball_allowed(h, 0.04, 0, 0));
  h[0] = -(0.068 + 0.041);
  assert_true(sim_nao_ball_allowed(h, 0.04, 0, 0));
  /* The arm's rest pose (hanging) is allowed. */
  const double down[4] = {1.5, 0, 0, 0.0349};
  double hand[3];
  sim_nao_hand_position(down, hand);
  assert_true(sim_nao_ball_allowed(hand, 0.04, 0, 0));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_joint_table),      cmocka_unit_test(test_hand_fk),
      cmocka_unit_test(test_camera_pose),      cmocka_unit_test(test_projection),
      cmocka_unit_test(test_sphere_visibility), cmocka_unit_test(test_wall_and_gaze),
      cmocka_unit_test(test_ball_clearance),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

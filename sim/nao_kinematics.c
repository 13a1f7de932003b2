#include "nao_kinematics.h"

#include <math.h>
#include <string.h>

/* NOTES.md table. Masses: the link each joint moves; RElbowRoll carries the
 * forearm (0.078) plus wrist and hand (0.185) because the wrist is fixed here. */
static const sim_joint_info joints[SIM_JOINT_COUNT] = {
    [SIM_HEAD_YAW] = {"HeadYaw", {0, 0, 0.1265}, 2, -2.0857, 2.0857, 8.27, 0.078},
    [SIM_HEAD_PITCH] = {"HeadPitch", {0, 0, 0}, 1, -0.6720, 0.5149, 7.19, 0.605},
    [SIM_R_SHOULDER_PITCH] = {"RShoulderPitch", {0, -0.098, 0.100}, 1, -2.0857, 2.0857, 8.27, 0.093},
    [SIM_R_SHOULDER_ROLL] = {"RShoulderRoll", {0, 0, 0}, 2, -1.3265, 0.3142, 7.19, 0.158},
    [SIM_R_ELBOW_YAW] = {"RElbowYaw", {0.105, -0.015, 0}, 0, -2.0857, 2.0857, 8.27, 0.065},
    [SIM_R_ELBOW_ROLL] = {"RElbowRoll", {0, 0, 0}, 2, 0.0349, 1.5446, 7.19, 0.078 + 0.185},
};

const sim_joint_info *sim_nao_joint(int j) { return j >= 0 && j < SIM_JOINT_COUNT ? &joints[j] : NULL; }

int sim_nao_joint_from_name(const char *name) {
  if (!name) return -1;
  for (int j = 0; j < SIM_JOINT_COUNT; j++)
    if (strcmp(name, joints[j].name) == 0) return j;
  return -1;
}

double sim_nao_clamp(int j, double q) {
  const sim_joint_info *ji = &joints[j];
  return q < ji->lo ? ji->lo : q > ji->hi ? ji->hi : q;
}

void sim_pose_identity(sim_pose *pose) {
  memset(pose, 0, sizeof *pose);
  for (int i = 0; i < 3; i++) pose->r[i][i] = 1.0;
}

void sim_pose_mul(const sim_pose *a, const sim_pose *b, sim_pose *out) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) out->r[i][j] = a->r[i][0] * b->r[0][j] + a->r[i][1] * b->r[1][j] + a->r[i][2] * b->r[2][j];
    out->p[i] = a->r[i][0] * b->p[0] + a->r[i][1] * b->p[1] + a->r[i][2] * b->p[2] + a->p[i];
  }
}

void sim_pose_apply(const sim_pose *pose, const double x[3], double out[3]) {
  double y[3];
  for (int i = 0; i < 3; i++) y[i] = pose->r[i][0] * x[0] + pose->r[i][1] * x[1] + pose->r[i][2] * x[2] + pose->p[i];
  memcpy(out, y, sizeof y);
}

void sim_pose_apply_inverse(const sim_pose *pose, const double x[3], double out[3]) {
  double d[3] = {x[0] - pose->p[0], x[1] - pose->p[1], x[2] - pose->p[2]}, y[3];
  for (int i = 0; i < 3; i++) y[i] = pose->r[0][i] * d[0] + pose->r[1][i] * d[1] + pose->r[2][i] * d[2];
  memcpy(out, y, sizeof y);
}

/* Translation by t followed by a rotation of angle q about axis (local frame). */
static void joint_transform(const double t[3], int axis, double q, sim_pose *out) {
  sim_pose_identity(out);
  memcpy(out->p, t, sizeof out->p);
  double c = cos(q), s = sin(q);
  int a = (axis + 1) % 3, b = (axis + 2) % 3;
  out->r[a][a] = c, out->r[a][b] = -s;
  out->r[b][a] = s, out->r[b][b] = c;
}

/* parent * joint(j, q) into out. */
static void chain(const sim_pose *parent, int j, double q, sim_pose *out) {
  sim_pose t;
  joint_transform(joints[j].origin, joints[j].axis, q, &t);
  sim_pose_mul(parent, &t, out);
}

void sim_nao_head_pose(double head_yaw, double head_pitch, sim_pose *head) {
  sim_pose torso, neck;
  sim_pose_identity(&torso);
  chain(&torso, SIM_HEAD_YAW, head_yaw, &neck);
  chain(&neck, SIM_HEAD_PITCH, head_pitch, head);
}

void sim_nao_camera_pose(double head_yaw, double head_pitch, sim_pose *camera) {
  sim_pose head, cam;
  sim_nao_head_pose(head_yaw, head_pitch, &head);
  const double t[3] = {SIM_CAMERA_TOP_X, 0, SIM_CAMERA_TOP_Z};
  joint_transform(t, 1, SIM_CAMERA_TOP_PITCH, &cam);
  sim_pose_mul(&head, &cam, camera);
}

void sim_nao_arm_frames(const double q_arm[SIM_ARM_JOINTS], sim_pose frames[SIM_ARM_FRAMES]) {
  sim_pose torso, hand;
  sim_pose_identity(&torso);
  const sim_pose *parent = &torso;
  for (int i = 0; i < SIM_ARM_JOINTS; i++) {
    chain(parent, SIM_ARM_FIRST + i, q_arm[i], &frames[i]);
    parent = &frames[i];
  }
  const double t[3] = {SIM_HAND_X, 0, SIM_HAND_Z};
  joint_transform(t, 0, 0.0, &hand);
  sim_pose_mul(&frames[3], &hand, &frames[4]);
}

void sim_nao_hand_position(const double q_arm[SIM_ARM_JOINTS], double p[3]) {
  sim_pose frames[SIM_ARM_FRAMES];
  sim_nao_arm_frames(q_arm, frames);
  memcpy(p, frames[4].p, sizeof frames[4].p);
}

sim_camera_model sim_camera_nao(int width, int height) {
  sim_camera_model m = {width, height, SIM_CAMERA_HFOV, SIM_CAMERA_VFOV};
  return m;
}

double sim_camera_fx(const sim_camera_model *model) { return 0.5 * model->width / tan(0.5 * model->hfov); }
double sim_camera_fy(const sim_camera_model *model) { return 0.5 * model->height / tan(0.5 * model->vfov); }

bool sim_camera_project(const sim_camera_model *model, const sim_pose *camera, const double p[3],
                        double uv[2], double *depth) {
  double c[3];
  sim_pose_apply_inverse(camera, p, c);
  if (!(c[0] > 1e-9)) return false;
  uv[0] = 0.5 * model->width - sim_camera_fx(model) * c[1] / c[0];
  uv[1] = 0.5 * model->height - sim_camera_fy(model) * c[2] / c[0];
  if (depth) *depth = c[0];
  return true;
}

void sim_camera_ray(const sim_camera_model *model, const sim_pose *camera, double u, double v, double dir[3]) {
  double c[3] = {1.0, -(u - 0.5 * model->width) / sim_camera_fx(model), -(v - 0.5 * model->height) / sim_camera_fy(model)};
  double n = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  for (int i = 0; i < 3; i++) dir[i] = (camera->r[i][0] * c[0] + camera->r[i][1] * c[1] + camera->r[i][2] * c[2]) / n;
}

bool sim_camera_sees_sphere(const sim_camera_model *model, const sim_pose *camera, const double c[3], double r) {
  double q[3];
  sim_pose_apply_inverse(camera, c, q);
  /* The sphere meets the view frustum iff its centre is within r of each of
   * the four side planes' inner half-spaces and in front of the camera. */
  if (q[0] <= -r) return false;
  double th = tan(0.5 * model->hfov), tv = tan(0.5 * model->vfov);
  /* Side plane normals (pointing inside), unit length. */
  double nh = sqrt(1 + th * th), nv = sqrt(1 + tv * tv);
  double left = (th * q[0] - q[1]) / nh, right = (th * q[0] + q[1]) / nh;
  double top = (tv * q[0] - q[2]) / nv, bottom = (tv * q[0] + q[2]) / nv;
  return left > -r && right > -r && top > -r && bottom > -r && q[0] > 0;
}

void sim_wall_to_torso(double distance, double wx, double wy, double p[3]) {
  p[0] = distance, p[1] = -wx, p[2] = wy;
}

bool sim_wall_hit(double distance, const double o[3], const double dir[3], double wall[2]) {
  if (!(dir[0] > 1e-12)) return false;
  double t = (distance - o[0]) / dir[0];
  if (t < 0) return false;
  wall[0] = -(o[1] + t * dir[1]);
  wall[1] = o[2] + t * dir[2];
  return true;
}

bool sim_gaze_on_wall(const sim_pose *camera, double distance, double wall[2]) {
  const double axis[3] = {camera->r[0][0], camera->r[1][0], camera->r[2][0]};
  return sim_wall_hit(distance, camera->p, axis, wall);
}

bool sim_nao_ball_allowed(const double c[3], double r, double head_yaw, double head_pitch) {
  sim_pose cam, head;
  sim_nao_camera_pose(head_yaw, head_pitch, &cam);
  double d2 = 0;
  for (int i = 0; i < 3; i++) d2 += (c[i] - cam.p[i]) * (c[i] - cam.p[i]);
  if (d2 < SIM_BALL_MIN_CAMERA_DISTANCE * SIM_BALL_MIN_CAMERA_DISTANCE) return false;
  /* Sphere against the torso box: distance from the centre to the box. */
  const double bc[3] = {SIM_TORSO_BOX_CENTRE_X, SIM_TORSO_BOX_CENTRE_Y, SIM_TORSO_BOX_CENTRE_Z};
  const double bh[3] = {SIM_TORSO_BOX_HALF_X, SIM_TORSO_BOX_HALF_Y, SIM_TORSO_BOX_HALF_Z};
  double e2 = 0;
  for (int i = 0; i < 3; i++) {
    double d = fabs(c[i] - bc[i]) - bh[i];
    if (d > 0) e2 += d * d;
  }
  if (e2 < r * r) return false;
  sim_nao_head_pose(head_yaw, head_pitch, &head);
  const double hs[3] = {0, 0, SIM_HEAD_SPHERE_Z};
  double hc[3];
  sim_pose_apply(&head, hs, hc);
  double h2 = 0;
  for (int i = 0; i < 3; i++) h2 += (c[i] - hc[i]) * (c[i] - hc[i]);
  double rr = r + SIM_HEAD_SPHERE_RADIUS;
  return h2 >= rr * rr;
}

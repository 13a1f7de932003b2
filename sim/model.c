#include "model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#include "contact.h"

/* Approximate centres of mass (joint frame at angle 0, m) and box sizes
 * for the inertia of each link. NOTES.md gives masses only; these are
 * rounded from the public NAO URDF where we remembered them, otherwise the
 * link's midpoint. They change how the arm sags under gravity before the
 * servo holds it, not where it settles. */
static const double com[SIM_JOINT_COUNT][3] = {
    [SIM_HEAD_YAW] = {0, 0, -0.0},     [SIM_HEAD_PITCH] = {0, 0, 0.058},
    [SIM_R_SHOULDER_PITCH] = {0, 0, 0}, [SIM_R_SHOULDER_ROLL] = {0.0245, 0.0056, 0.0033},
    [SIM_R_ELBOW_YAW] = {-0.0277, 0, 0}, [SIM_R_ELBOW_ROLL] = {0.0711, 0, -0.001},
};
static const double box[SIM_JOINT_COUNT][3] = {
    [SIM_HEAD_YAW] = {0.04, 0.04, 0.04},     [SIM_HEAD_PITCH] = {0.12, 0.12, 0.12},
    [SIM_R_SHOULDER_PITCH] = {0.04, 0.04, 0.04}, [SIM_R_SHOULDER_ROLL] = {0.09, 0.05, 0.05},
    [SIM_R_ELBOW_YAW] = {0.04, 0.04, 0.04},  [SIM_R_ELBOW_ROLL] = {0.15, 0.05, 0.05},
};
/* Parent link of each joint's link (-1 = the torso, fixed to the world). */
static const int parent[SIM_JOINT_COUNT] = {-1, SIM_HEAD_YAW, -1, SIM_R_SHOULDER_PITCH, SIM_R_SHOULDER_ROLL,
                                            SIM_R_ELBOW_YAW};

typedef struct body_state {
  dReal pos[3], quat[4], lin[3], ang[3];
} body_state;

struct sim_model {
  dWorldID world;
  dBodyID body[SIM_JOINT_COUNT];
  dJointID joint[SIM_JOINT_COUNT];
  double target[SIM_JOINT_COUNT], ff[SIM_JOINT_COUNT], vmax[SIM_JOINT_COUNT];
  double com[SIM_JOINT_COUNT][3]; /* centre of mass in the link frame (m) */
  double dt, kp, effort, time;
  bool ball;
  double ball_radius, ball_offset[3];
  body_state saved[SIM_JOINT_COUNT];
  bool awake[SIM_JOINT_COUNT]; /* the joint's chain has been commanded */
};

static int ode_users;

/* First joint of j's chain (the one hinged on the torso). */
static int chain_root(int j) {
  while (parent[j] >= 0) j = parent[j];
  return j;
}

/* Frame of joint j's link at angles q (torso frame). */
static void link_frame(int j, const double q[SIM_JOINT_COUNT], sim_pose *out) {
  if (j <= SIM_HEAD_PITCH) {
    sim_nao_head_pose(q[SIM_HEAD_YAW], j == SIM_HEAD_PITCH ? q[SIM_HEAD_PITCH] : 0.0, out);
    return;
  }
  sim_pose f[SIM_ARM_FRAMES];
  sim_nao_arm_frames(&q[SIM_ARM_FIRST], f);
  *out = f[j - SIM_ARM_FIRST];
}

/* Places every body at its COM for angles q (joints must already exist). */
static void place_bodies(sim_model *m, const double q[SIM_JOINT_COUNT]) {
  for (int j = 0; j < SIM_JOINT_COUNT; j++) {
    sim_pose f;
    link_frame(j, q, &f);
    double c[3];
    sim_pose_apply(&f, m->com[j], c);
    dMatrix3 r;
    for (int a = 0; a < 3; a++) {
      for (int b = 0; b < 3; b++) r[4 * a + b] = f.r[a][b];
      r[4 * a + 3] = 0;
    }
    dBodySetPosition(m->body[j], c[0], c[1], c[2]);
    dBodySetRotation(m->body[j], r);
    dBodySetLinearVel(m->body[j], 0, 0, 0);
    dBodySetAngularVel(m->body[j], 0, 0, 0);
  }
}

sim_model *sim_model_create(const sim_scene *scene) {
  sim_model *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  if (ode_users++ == 0) dInitODE2(0);
  m->world = dWorldCreate();
  dWorldSetGravity(m->world, 0, 0, -scene->physics.gravity);
  m->dt = scene->physics.dt, m->kp = scene->physics.kp, m->effort = scene->physics.effort;
  m->ball = scene->ball, m->ball_radius = scene->ball_radius;
  memcpy(m->ball_offset, scene->ball_offset, sizeof m->ball_offset);
  const double zero[SIM_JOINT_COUNT] = {0};
  /* Build at angle 0 (every frame aligned with the torso), so each hinge's
   * zero is the URDF zero; then move the bodies to the initial pose. */
  for (int j = 0; j < SIM_JOINT_COUNT; j++) {
    const sim_joint_info *ji = sim_nao_joint(j);
    m->body[j] = dBodyCreate(m->world);
    dMass mass;
    double kg = ji->mass;
    double c[3] = {com[j][0], com[j][1], com[j][2]};
    dMassSetBoxTotal(&mass, kg, box[j][0], box[j][1], box[j][2]);
    if (j == SIM_R_ELBOW_ROLL && scene->ball) {
      /* The ball rides in the hand: add it, then re-centre on the joint COM. */
      dMass bm;
      dMassSetSphereTotal(&bm, scene->ball_mass, scene->ball_radius);
      const double hand[3] = {SIM_HAND_X + scene->ball_offset[0], scene->ball_offset[1], SIM_HAND_Z + scene->ball_offset[2]};
      double cc[3];
      for (int i = 0; i < 3; i++) cc[i] = (kg * c[i] + scene->ball_mass * hand[i]) / (kg + scene->ball_mass);
      dMassTranslate(&bm, hand[0] - cc[0], hand[1] - cc[1], hand[2] - cc[2]);
      dMassTranslate(&mass, c[0] - cc[0], c[1] - cc[1], c[2] - cc[2]);
      dMassAdd(&mass, &bm);
      /* dMassAdd leaves the COM at ~0; pin it exactly for dBodySetMass. */
      mass.c[0] = mass.c[1] = mass.c[2] = 0;
      memcpy(c, cc, sizeof c);
    }
    dBodySetMass(m->body[j], &mass);
    memcpy(m->com[j], c, sizeof c);
    double origin[3] = {0, 0, 0};
    sim_pose f;
    link_frame(j, zero, &f);
    memcpy(origin, f.p, sizeof origin);
    dBodySetPosition(m->body[j], origin[0] + c[0], origin[1] + c[1], origin[2] + c[2]);
    m->joint[j] = dJointCreateHinge(m->world, 0);
    /* (child, parent): matches the URDF axis signs (NOTES.md). */
    dJointAttach(m->joint[j], m->body[j], parent[j] < 0 ? 0 : m->body[parent[j]]);
    dJointSetHingeAnchor(m->joint[j], origin[0], origin[1], origin[2]);
    dJointSetHingeAxis(m->joint[j], ji->axis == 0, ji->axis == 1, ji->axis == 2);
    /* No ODE stops: a hinge resting on its stop jumped by 0.2 rad in one
     * step whenever the motor pushed it off (ODE's stop/motor fudge
     * factor). The limits are kept by clamping every servo target. */
    dJointSetHingeParam(m->joint[j], dParamFMax, m->effort);
  }
  place_bodies(m, scene->initial);
  for (int j = 0; j < SIM_JOINT_COUNT; j++) {
    m->target[j] = sim_nao_clamp(j, scene->initial[j]);
    m->vmax[j] = sim_nao_joint(j)->vmax;
    /* Asleep until commanded: ODE skips disabled bodies, and a chain hinged
     * on the fixed torso is an island of its own, so the head's motion is
     * computed exactly as with the arm awake (the arm only holds its pose
     * in experiment 1, the head in experiment 2). */
    dBodyDisable(m->body[j]);
  }
  return m;
}

void sim_model_destroy(sim_model *m) {
  if (!m) return;
  dWorldDestroy(m->world);
  if (--ode_users == 0) dCloseODE();
  free(m);
}

void sim_model_angles(const sim_model *m, double q[SIM_JOINT_COUNT]) {
  for (int j = 0; j < SIM_JOINT_COUNT; j++) q[j] = dJointGetHingeAngle(m->joint[j]);
}

void sim_model_velocities(const sim_model *m, double v[SIM_JOINT_COUNT]) {
  for (int j = 0; j < SIM_JOINT_COUNT; j++) v[j] = dJointGetHingeAngleRate(m->joint[j]);
}

void sim_model_set_target(sim_model *m, int j, double target, double ff, double vmax) {
  double lim = sim_nao_joint(j)->vmax;
  m->target[j] = sim_nao_clamp(j, target);
  m->ff[j] = ff;
  m->vmax[j] = vmax > 0 && vmax < lim ? vmax : lim;
}

double sim_model_target(const sim_model *m, int j) { return m->target[j]; }

void sim_model_wake(sim_model *m, int j) {
  int root = chain_root(j);
  if (m->awake[root]) return;
  for (int k = 0; k < SIM_JOINT_COUNT; k++)
    if (chain_root(k) == root) {
      m->awake[k] = true;
      dBodyEnable(m->body[k]);
    }
}

void sim_model_hold(sim_model *m) {
  double q[SIM_JOINT_COUNT];
  sim_model_angles(m, q);
  for (int j = 0; j < SIM_JOINT_COUNT; j++) m->target[j] = sim_nao_clamp(j, q[j]), m->ff[j] = 0;
}

static void save_state(sim_model *m) {
  for (int j = 0; j < SIM_JOINT_COUNT; j++) {
    body_state *s = &m->saved[j];
    memcpy(s->pos, dBodyGetPosition(m->body[j]), sizeof s->pos);
    memcpy(s->quat, dBodyGetQuaternion(m->body[j]), sizeof s->quat);
  }
}

static void restore_state(sim_model *m) {
  for (int j = 0; j < SIM_JOINT_COUNT; j++) {
    const body_state *s = &m->saved[j];
    dBodySetPosition(m->body[j], s->pos[0], s->pos[1], s->pos[2]);
    dBodySetQuaternion(m->body[j], s->quat);
    dBodySetLinearVel(m->body[j], 0, 0, 0);
    dBodySetAngularVel(m->body[j], 0, 0, 0);
  }
}

void sim_model_ball(const sim_model *m, double c[3]) {
  double q[SIM_JOINT_COUNT];
  sim_model_angles(m, q);
  sim_nao_hand_point(&q[SIM_ARM_FIRST], m->ball_offset, c);
}

bool sim_model_step(sim_model *m) {
  double q[SIM_JOINT_COUNT];
  sim_model_angles(m, q);
  for (int j = 0; j < SIM_JOINT_COUNT; j++) {
    double v = m->ff[j] + m->kp * (m->target[j] - q[j]);
    v = v > m->vmax[j] ? m->vmax[j] : v < -m->vmax[j] ? -m->vmax[j] : v;
    dJointSetHingeParam(m->joint[j], dParamVel, v);
  }
  double before = 0;
  if (m->ball) {
    double c[3];
    sim_nao_hand_point(&q[SIM_ARM_FIRST], m->ball_offset, c);
    before = sim_contact_depth(c, m->ball_radius, q[SIM_HEAD_YAW], q[SIM_HEAD_PITCH]);
  }
  save_state(m);
  dWorldStep(m->world, m->dt);
  m->time += m->dt;
  if (m->ball) {
    sim_model_angles(m, q);
    double c[3];
    sim_nao_hand_point(&q[SIM_ARM_FIRST], m->ball_offset, c);
    double after = sim_contact_depth(c, m->ball_radius, q[SIM_HEAD_YAW], q[SIM_HEAD_PITCH]);
    if (after > 0 && after >= before) {
      restore_state(m);
      sim_model_hold(m);
      return false;
    }
  }
  return true;
}

bool sim_model_settled(const sim_model *m, double tol) {
  double q[SIM_JOINT_COUNT], v[SIM_JOINT_COUNT];
  sim_model_angles(m, q);
  sim_model_velocities(m, v);
  for (int j = 0; j < SIM_JOINT_COUNT; j++)
    if (fabs(q[j] - m->target[j]) > tol || fabs(v[j]) > 10 * tol) return false;
  return true;
}

double sim_model_time(const sim_model *m) { return m->time; }
double sim_model_dt(const sim_model *m) { return m->dt; }

#include "contact.h"

#include <ccd/ccd.h>
#include <math.h>
#include <string.h>

#include "nao_kinematics.h"

typedef struct sphere_obj {
  double c[3], r;
} sphere_obj;

typedef struct box_obj {
  double c[3], h[3];
} box_obj;

static void sphere_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out) {
  const sphere_obj *s = obj;
  ccd_vec3_t d;
  ccdVec3Copy(&d, dir);
  ccdVec3Normalize(&d);
  ccdVec3Set(out, s->c[0] + s->r * ccdVec3X(&d), s->c[1] + s->r * ccdVec3Y(&d), s->c[2] + s->r * ccdVec3Z(&d));
}

static void sphere_centre(const void *obj, ccd_vec3_t *out) {
  const sphere_obj *s = obj;
  ccdVec3Set(out, s->c[0], s->c[1], s->c[2]);
}

static void box_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out) {
  const box_obj *b = obj;
  ccdVec3Set(out, b->c[0] + ccdSign(ccdVec3X(dir)) * b->h[0], b->c[1] + ccdSign(ccdVec3Y(dir)) * b->h[1],
             b->c[2] + ccdSign(ccdVec3Z(dir)) * b->h[2]);
}

static void box_centre(const void *obj, ccd_vec3_t *out) {
  const box_obj *b = obj;
  ccdVec3Set(out, b->c[0], b->c[1], b->c[2]);
}

/* Penetration depth of two convex objects by GJK + EPA (0 if they do not
 * touch). MPR was tried first: its depth jumps near the box's edges (a
 * 1e-5 m move took it from 0 to 8e-4 m), which made the servo stick. */
static double gjk_depth(const void *a, ccd_support_fn sa, ccd_center_fn ca, const void *b, ccd_support_fn sb,
                        ccd_center_fn cb) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = sa, ccd.support2 = sb, ccd.center1 = ca, ccd.center2 = cb;
  ccd.epa_tolerance = 1e-7;
  ccd.dist_tolerance = 1e-9;
  ccd.max_iterations = 200;
  ccd_real_t depth;
  ccd_vec3_t dir, pos;
  if (ccdGJKPenetration(a, b, &ccd, &depth, &dir, &pos) != 0) return 0.0;
  return depth > 0 ? depth : 1e-12; /* touching counts as contact */
}

double sim_contact_depth(const double c[3], double r, double head_yaw, double head_pitch) {
  sim_pose cam, head;
  sim_nao_camera_pose(head_yaw, head_pitch, &cam);
  double d2 = 0;
  for (int i = 0; i < 3; i++) d2 += (c[i] - cam.p[i]) * (c[i] - cam.p[i]);
  double depth = 0, d = SIM_BALL_MIN_CAMERA_DISTANCE - sqrt(d2);
  if (d > 0) depth = d;
  sphere_obj ball = {{c[0], c[1], c[2]}, r};
  box_obj torso = {{SIM_TORSO_BOX_CENTRE_X, SIM_TORSO_BOX_CENTRE_Y, SIM_TORSO_BOX_CENTRE_Z},
                   {SIM_TORSO_BOX_HALF_X, SIM_TORSO_BOX_HALF_Y, SIM_TORSO_BOX_HALF_Z}};
  d = gjk_depth(&ball, sphere_support, sphere_centre, &torso, box_support, box_centre);
  if (d > depth) depth = d;
  sim_nao_head_pose(head_yaw, head_pitch, &head);
  const double hs[3] = {0, 0, SIM_HEAD_SPHERE_Z};
  sphere_obj hsph = {{0, 0, 0}, SIM_HEAD_SPHERE_RADIUS};
  sim_pose_apply(&head, hs, hsph.c);
  d = gjk_depth(&ball, sphere_support, sphere_centre, &hsph, sphere_support, sphere_centre);
  return d > depth ? d : depth;
}

bool sim_contact_ball(const double c[3], double r, double head_yaw, double head_pitch) {
  return sim_contact_depth(c, r, head_yaw, head_pitch) > 0;
}

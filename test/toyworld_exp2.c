#include "toyworld_exp2.h"

#include <math.h>
#include <string.h>

#include "idra/profile.h"

static const uint8_t BALL_RGB[3] = {220, 30, 30};

static void to_double(const idra_s q[SIM_ARM_JOINTS], double out[SIM_ARM_JOINTS]) {
  for (int j = 0; j < SIM_ARM_JOINTS; j++) out[j] = idra_to_double(q[j]);
}

bool toy_arm_allowed(const toy_arm *w, const double q[SIM_ARM_JOINTS]) {
  (void)w;
  const double local[3] = {SIM_BALL_OFFSET_X, 0, 0};
  double c[3];
  sim_nao_hand_point(q, local, c);
  return sim_nao_ball_allowed(c, TOY2_BALL_RADIUS, 0, 0);
}

static void setup(toy_arm *w) {
  for (int j = 0; j < SIM_ARM_JOINTS; j++) {
    const sim_joint_info *ji = sim_nao_joint(SIM_ARM_FIRST + j);
    w->lo[j] = idra_from_double(ji->lo);
    w->hi[j] = idra_from_double(ji->hi);
  }
  w->cam = sim_camera_nao(TOY2_W, TOY2_H);
  sim_nao_camera_pose(0, 0, &w->camera);
  w->fx = sim_camera_fx(&w->cam);
  w->fy = sim_camera_fy(&w->cam);
  w->stops = 0;
}

void toy_arm_init(toy_arm *w, idra_rng *rng) {
  setup(w);
  for (;;) {
    double qd[SIM_ARM_JOINTS];
    for (int j = 0; j < SIM_ARM_JOINTS; j++) {
      w->q[j] = idra_rng_uniform(rng, w->lo[j], w->hi[j]);
      qd[j] = idra_to_double(w->q[j]);
    }
    if (toy_arm_allowed(w, qd)) return;
  }
}

bool toy_arm_set(toy_arm *w, const idra_s q[SIM_ARM_JOINTS]) {
  if (w->cam.width == 0) setup(w);
  double qd[SIM_ARM_JOINTS];
  to_double(q, qd);
  if (!toy_arm_allowed(w, qd)) return false;
  memcpy(w->q, q, sizeof w->q);
  return true;
}

uint32_t toy_arm_execute(toy_arm *w, const idra_s *profiles, uint32_t samples, idra_s stroke) {
  if (samples == 0 || samples > TOY2_MAX_SAMPLES) return 0;
  idra_s traj[SIM_ARM_JOINTS][TOY2_MAX_SAMPLES];
  for (int j = 0; j < SIM_ARM_JOINTS; j++)
    if (idra_profile_integrate(profiles + (size_t)j * samples, samples, stroke, w->q[j], w->lo[j], w->hi[j],
                               traj[j]) != IDRA_OK)
      return 0;
  for (uint32_t k = 0; k < samples; k++) {
    double qd[SIM_ARM_JOINTS];
    for (int j = 0; j < SIM_ARM_JOINTS; j++) qd[j] = idra_to_double(traj[j][k]);
    if (!toy_arm_allowed(w, qd)) {
      w->stops++;
      return k;
    }
    for (int j = 0; j < SIM_ARM_JOINTS; j++) w->q[j] = traj[j][k];
  }
  return samples;
}

void toy_arm_ball(const toy_arm *w, double c[3]) {
  double qd[SIM_ARM_JOINTS];
  to_double(w->q, qd);
  const double local[3] = {SIM_BALL_OFFSET_X, 0, 0};
  sim_nao_hand_point(qd, local, c);
}

uint32_t toy_arm_render(const toy_arm *w, uint8_t *rgb) {
  memset(rgb, 255, (size_t)TOY2_W * TOY2_H * 3);
  double c[3], cc[3];
  toy_arm_ball(w, c);
  sim_pose_apply_inverse(&w->camera, c, cc); /* x optical axis, y image left, z image up */
  const double r = TOY2_BALL_RADIUS;
  int u0 = 0, u1 = TOY2_W - 1, v0 = 0, v1 = TOY2_H - 1;
  if (cc[0] + r <= 0) return 0; /* wholly behind the camera plane */
  if (cc[0] - r > 1e-6) {
    /* The sphere lies inside its bounding cube, all in front: its image lies
     * inside the box of the cube's projected corners. */
    double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30;
    for (int k = 0; k < 8; k++) {
      double x = cc[0] + ((k & 1) ? r : -r), y = cc[1] + ((k & 2) ? r : -r), z = cc[2] + ((k & 4) ? r : -r);
      double u = TOY2_W / 2.0 - w->fx * y / x, v = TOY2_H / 2.0 - w->fy * z / x;
      umin = fmin(umin, u), umax = fmax(umax, u), vmin = fmin(vmin, v), vmax = fmax(vmax, v);
    }
    u0 = (int)fmax(0, floor(umin)), u1 = (int)fmin(TOY2_W - 1, ceil(umax));
    v0 = (int)fmax(0, floor(vmin)), v1 = (int)fmin(TOY2_H - 1, ceil(vmax));
  }
  const double c2 = cc[0] * cc[0] + cc[1] * cc[1] + cc[2] * cc[2];
  uint32_t count = 0;
  for (int v = v0; v <= v1; v++) {
    for (int u = u0; u <= u1; u++) {
      /* ray d = (1, -(u - W/2)/fx, -(v - H/2)/fy) through the pixel centre */
      double dy = -((u + 0.5) - TOY2_W / 2.0) / w->fx, dz = -((v + 0.5) - TOY2_H / 2.0) / w->fy;
      double d2 = 1 + dy * dy + dz * dz, t = (cc[0] + dy * cc[1] + dz * cc[2]);
      if (t <= 0) continue;
      if (c2 - t * t / d2 > r * r) continue;
      uint8_t *px = rgb + ((size_t)v * TOY2_W + (size_t)u) * 3;
      px[0] = BALL_RGB[0], px[1] = BALL_RGB[1], px[2] = BALL_RGB[2];
      count++;
    }
  }
  return count;
}

bool toy_arm_centred(const toy_arm *w) {
  double c[3], uv[2];
  toy_arm_ball(w, c);
  if (!sim_camera_project(&w->cam, &w->camera, c, uv, NULL)) return false;
  double du = uv[0] - TOY2_W / 2.0, dv = uv[1] - TOY2_H / 2.0;
  return du * du + dv * dv <= TOY2_CENTRED_PX * TOY2_CENTRED_PX;
}

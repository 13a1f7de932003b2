#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra/profile.h"
#include "model.h"
#include "render.h"

#define MAX_SAMPLES 1024

typedef struct movement {
  bool active;
  bool profile;      /* following a trajectory (else settling only) */
  bool contact;      /* stopped at a contact */
  double t, duration, settle_t, settle_limit;
  int samples;
  bool joint[SIM_JOINT_COUNT];
  double q0[SIM_JOINT_COUNT];
} movement;

struct sim {
  const sim_scene *scene;
  sim_model *model;
  sim_renderer *renderer;
  long step;
  int board, phase;
  movement mv;
  bool last_contact;
  double traj[SIM_JOINT_COUNT][MAX_SAMPLES]; /* last profile trajectories */
  int traj_samples;
  bool traj_joint[SIM_JOINT_COUNT];
};

sim *sim_create(const sim_scene *scene, bool render, char *err, size_t err_size) {
  sim *s = calloc(1, sizeof *s);
  if (!s) {
    snprintf(err, err_size, "out of memory");
    return NULL;
  }
  s->scene = scene;
  s->model = sim_model_create(scene);
  if (!s->model) {
    snprintf(err, err_size, "cannot build the ODE model");
    sim_destroy(s);
    return NULL;
  }
  if (render) {
    s->renderer = sim_renderer_create(scene->camera_width, scene->camera_height);
    if (!s->renderer) {
      snprintf(err, err_size, "cannot create an OSMesa context of %dx%d", scene->camera_width, scene->camera_height);
      sim_destroy(s);
      return NULL;
    }
  }
  s->phase = sim_scene_phase_at(scene, 0);
  s->board = scene->phases[s->phase].board;
  return s;
}

void sim_destroy(sim *s) {
  if (!s) return;
  sim_renderer_destroy(s->renderer);
  sim_model_destroy(s->model);
  free(s);
}

long sim_step_index(const sim *s) { return s->step; }

void sim_advance(sim *s) {
  s->step++;
  int ph = sim_scene_phase_at(s->scene, s->step);
  if (ph != s->phase) {
    s->phase = ph;
    s->board = s->scene->phases[ph].board;
  }
}

void sim_set_board(sim *s, int b) { s->board = b >= 0 && b < s->scene->n_boards ? b : -1; }
int sim_current_board(const sim *s) { return s->board; }
double sim_time(const sim *s) { return sim_model_time(s->model); }

void sim_joints(const sim *s, double q[SIM_JOINT_COUNT], double v[SIM_JOINT_COUNT]) {
  if (q) sim_model_angles(s->model, q);
  if (v) sim_model_velocities(s->model, v);
}

const uint8_t *sim_frame(sim *s, sim_truth *truth) {
  double q[SIM_JOINT_COUNT];
  sim_model_angles(s->model, q);
  sim_frame_info info = {0};
  const uint8_t *rgb = s->renderer ? sim_renderer_draw(s->renderer, s->scene, s->board, q, &info) : NULL;
  if (truth) {
    memset(truth, 0, sizeof *truth);
    const sim_scene *sc = s->scene;
    truth->board = s->board, truth->phase = s->phase, truth->contact = s->last_contact;
    sim_pose cam;
    sim_nao_camera_pose(q[SIM_HEAD_YAW], q[SIM_HEAD_PITCH], &cam);
    memcpy(truth->camera, cam.p, sizeof truth->camera);
    truth->gaze_valid = sim_gaze_on_wall(&cam, sc->wall_distance, truth->gaze);
    sim_nao_hand_position(&q[SIM_ARM_FIRST], truth->hand);
    sim_nao_hand_point(&q[SIM_ARM_FIRST], sc->ball_offset, truth->ball);
    if (sc->ball) {
      sim_camera_model cm = sim_camera_nao(sc->camera_width, sc->camera_height);
      truth->ball_in_front = sim_camera_project(&cm, &cam, truth->ball, truth->ball_image, NULL);
      truth->ball_pixels = info.ball_pixels;
      truth->ball_visible = info.ball_pixels > 0;
    }
  }
  return rgb;
}

/* Checks a joint list: valid, distinct indices; the head only if it may move. */
static int check_joints(const sim *s, int n, const int *joints) {
  if (n < 1 || n > SIM_JOINT_COUNT || !joints) return -1;
  unsigned seen = 0;
  for (int i = 0; i < n; i++) {
    int j = joints[i];
    if (j < 0 || j >= SIM_JOINT_COUNT || (seen & (1u << j))) return -1;
    if (s->scene->head_fixed && (j == SIM_HEAD_YAW || j == SIM_HEAD_PITCH)) return -1;
    seen |= 1u << j;
  }
  return 0;
}

int sim_begin_profile(sim *s, int n, const int *joints, int samples, const float *profile, double duration,
                      double stroke) {
  if (check_joints(s, n, joints) || samples < 1 || samples > MAX_SAMPLES || !profile) return -1;
  if (!(duration > 0 && duration <= 60) || !(fabs(stroke) <= 10)) return -1;
  for (long k = 0; k < (long)n * samples; k++)
    if (!isfinite(profile[k]) || fabs(profile[k]) > 1000) return -1;
  double q[SIM_JOINT_COUNT];
  for (int i = 0; i < n; i++) sim_model_wake(s->model, joints[i]);
  sim_model_angles(s->model, q);
  /* The trajectory is the core's (idra/profile.h), in its scalar build. */
  static idra_s a[MAX_SAMPLES], out[MAX_SAMPLES];
  double traj[SIM_JOINT_COUNT][MAX_SAMPLES];
  for (int i = 0; i < n; i++) {
    int j = joints[i];
    const sim_joint_info *ji = sim_nao_joint(j);
    for (int k = 0; k < samples; k++) a[k] = idra_from_double(profile[(size_t)i * samples + k]);
    if (idra_profile_integrate(a, (size_t)samples, idra_from_double(stroke), idra_from_double(q[j]),
                               idra_from_double(ji->lo), idra_from_double(ji->hi), out) != IDRA_OK)
      return -1;
    for (int k = 0; k < samples; k++) traj[j][k] = idra_to_double(out[k]);
  }
  memset(s->traj_joint, 0, sizeof s->traj_joint);
  for (int i = 0; i < n; i++) {
    memcpy(s->traj[joints[i]], traj[joints[i]], sizeof(double) * (size_t)samples);
    s->traj_joint[joints[i]] = true;
  }
  s->traj_samples = samples;
  movement *mv = &s->mv;
  memset(mv, 0, sizeof *mv);
  mv->active = mv->profile = true;
  mv->duration = duration, mv->samples = samples, mv->settle_limit = s->scene->physics.settle_limit;
  for (int i = 0; i < n; i++) mv->joint[joints[i]] = true;
  memcpy(mv->q0, q, sizeof mv->q0);
  sim_model_hold(s->model);
  s->last_contact = false;
  return 0;
}

int sim_begin_targets(sim *s, int n, const int *joints, const double *target, const double *max_speed) {
  if (check_joints(s, n, joints) || !target || !max_speed) return -1;
  for (int i = 0; i < n; i++)
    if (!isfinite(target[i]) || !isfinite(max_speed[i])) return -1;
  for (int i = 0; i < n; i++) sim_model_wake(s->model, joints[i]);
  double q[SIM_JOINT_COUNT];
  sim_model_angles(s->model, q);
  sim_model_hold(s->model);
  double longest = 0;
  for (int i = 0; i < n; i++) {
    int j = joints[i];
    const sim_joint_info *ji = sim_nao_joint(j);
    double v = max_speed[i] > 0 && max_speed[i] < ji->vmax ? max_speed[i] : ji->vmax;
    double goal = sim_nao_clamp(j, target[i]);
    sim_model_set_target(s->model, j, goal, 0.0, v);
    double t = fabs(goal - q[j]) / v;
    if (t > longest) longest = t;
  }
  movement *mv = &s->mv;
  memset(mv, 0, sizeof *mv);
  mv->active = true;
  mv->settle_limit = longest + s->scene->physics.settle_limit;
  s->last_contact = false;
  return 0;
}

bool sim_moving(const sim *s) { return s->mv.active; }

/* Set-points of the profile at time t (end of the coming step). */
static void follow(sim *s, double t) {
  movement *mv = &s->mv;
  double seg = mv->duration / mv->samples;
  double pos = t / seg;
  int k = (int)floor(pos);
  if (k >= mv->samples) k = mv->samples - 1;
  double frac = pos - k;
  if (frac > 1) frac = 1;
  for (int j = 0; j < SIM_JOINT_COUNT; j++) {
    if (!mv->joint[j]) continue;
    double a = k == 0 ? mv->q0[j] : s->traj[j][k - 1], b = s->traj[j][k];
    sim_model_set_target(s->model, j, a + frac * (b - a), (b - a) / seg, 0);
  }
}

void sim_tick(sim *s) {
  movement *mv = &s->mv;
  double dt = sim_model_dt(s->model);
  if (mv->active && mv->profile) {
    if (mv->t + dt < mv->duration + 1e-12) {
      follow(s, mv->t + dt);
    } else {
      for (int j = 0; j < SIM_JOINT_COUNT; j++)
        if (mv->joint[j]) sim_model_set_target(s->model, j, s->traj[j][mv->samples - 1], 0, 0);
      mv->profile = false;
    }
    mv->t += dt;
  }
  if (!sim_model_step(s->model)) {
    s->last_contact = true;
    mv->contact = true;
    mv->profile = false; /* the movement ends here; the model holds */
  }
  if (mv->active && !mv->profile) {
    mv->settle_t += dt;
    if (sim_model_settled(s->model, s->scene->physics.settle_tol) || mv->settle_t >= mv->settle_limit) mv->active = false;
  }
}

void sim_finish(sim *s) {
  while (s->mv.active) sim_tick(s);
}

const double *sim_last_trajectory(const sim *s, int j, int *samples) {
  if (j < 0 || j >= SIM_JOINT_COUNT || !s->traj_joint[j]) return NULL;
  if (samples) *samples = s->traj_samples;
  return s->traj[j];
}

#include "sim_lcm.h"

#include <stdio.h>
#include <string.h>

void sim_msgs_fill(sim_msgs *m, const sim *s, const sim_scene *sc, const uint8_t *rgb, const sim_truth *t,
                   int64_t utime, int64_t session) {
  const int64_t seq = sim_step_index(s);
  memset(m, 0, sizeof *m);
  idra_image_t *im = &m->image;
  im->utime = utime, im->seq = seq, im->session = session;
  im->width = sc->camera_width, im->height = sc->camera_height, im->channels = 3;
  im->pixel_format = IDRA_IMAGE_T_FORMAT_RGB8, im->row_stride = im->width * 3;
  im->size = rgb ? im->row_stride * im->height : 0;
  if (!rgb) im->height = 1, im->row_stride = im->width * 3, im->size = im->row_stride; /* keep it well-formed */
  im->data = (uint8_t *)rgb;
  static uint8_t blank[4096 * 3];
  if (!rgb) im->data = blank;

  sim_joints(s, m->position, m->velocity);
  for (int j = 0; j < SIM_JOINT_COUNT; j++) m->names[j] = (char *)sim_nao_joint(j)->name;
  idra_joint_state_t *js = &m->joints;
  js->utime = utime, js->seq = seq, js->session = session;
  js->num_joints = SIM_JOINT_COUNT, js->name = m->names, js->position = m->position, js->velocity = m->velocity;

  idra_sim_truth_t *tr = &m->truth;
  tr->utime = utime, tr->seq = seq, tr->session = session;
  snprintf(m->board, sizeof m->board, "%s", t->board >= 0 ? sc->boards[t->board].name : "");
  tr->board = m->board;
  tr->phase = t->phase;
  tr->gaze_valid = t->gaze_valid;
  memcpy(tr->gaze, t->gaze, sizeof tr->gaze);
  memcpy(tr->camera, t->camera, sizeof tr->camera);
  memcpy(tr->hand, t->hand, sizeof tr->hand);
  memcpy(tr->ball, t->ball, sizeof tr->ball);
  tr->ball_radius = sc->ball ? sc->ball_radius : 0;
  tr->ball_visible = t->ball_visible;
  tr->ball_pixels = t->ball_pixels;
  tr->ball_in_front = t->ball_in_front;
  memcpy(tr->ball_image, t->ball_image, sizeof tr->ball_image);
  tr->contact = t->contact;
}

/* Joint names to sim_joint indices; -1 on an unknown name or too many. */
static int map_names(int n, char **names, int *joints) {
  if (n < 1 || n > SIM_JOINT_COUNT) return -1;
  for (int i = 0; i < n; i++)
    if ((joints[i] = sim_nao_joint_from_name(names[i])) < 0) return -1;
  return 0;
}

int sim_apply_motor_command(sim *s, const idra_motor_command_t *c) {
  int joints[SIM_JOINT_COUNT];
  if (map_names(c->num_joints, c->name, joints) || c->samples < 1) return -1;
  static float flat[SIM_JOINT_COUNT * 1024];
  if (c->samples > 1024) return -1;
  for (int i = 0; i < c->num_joints; i++) memcpy(flat + (size_t)i * c->samples, c->profile[i], sizeof(float) * (size_t)c->samples);
  return sim_begin_profile(s, c->num_joints, joints, c->samples, flat, c->duration, c->stroke);
}

int sim_apply_joint_command(sim *s, const idra_joint_command_t *c) {
  int joints[SIM_JOINT_COUNT];
  if (map_names(c->num_joints, c->name, joints)) return -1;
  return sim_begin_targets(s, c->num_joints, joints, c->target, c->max_speed);
}

int sim_apply_scene_command(sim *s, const sim_scene *sc, const idra_scene_command_t *c) {
  int b = c->board[0] ? sim_scene_board(sc, c->board) : -1;
  if (c->board[0] && b < 0) return -1;
  sim_set_board(s, b);
  return 0;
}

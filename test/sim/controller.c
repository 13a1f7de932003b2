/* A tiny scripted controller for the end-to-end test: answers every camera
 * frame of idra-sim (lockstep) with a motor command whose profile is a
 * fixed function of the step, sends one malformed buffer and one stale
 * command on the way, and prints a digest of every sensor payload it got.
 * Usage: controller URL STEPS */
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra_msgs.h"

typedef struct state {
  lcm_t *lcm;
  long steps, frames, visible, last_seq, dropped;
  uint64_t digest;
} state;

static void digest_bytes(state *s, const void *data, size_t n) {
  const uint8_t *p = data;
  for (size_t i = 0; i < n; i++) s->digest = (s->digest ^ p[i]) * 1099511628211ull;
}

static void send_command(state *s, int64_t seq) {
  static char *names[4] = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};
  enum { S = 25 };
  static float rows[4][S];
  static float *prof[4] = {rows[0], rows[1], rows[2], rows[3]};
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < S; k++) rows[i][k] = (float)((((seq + 1) * (i + 3) * 7919) % 200) - 100) / 100.0f;
  idra_motor_command_t m = {.seq = seq, .session = 99, .num_joints = 4, .name = names, .samples = S,
                            .profile = prof, .duration = 1.0, .stroke = 1.0};
  idra_motor_command_t_publish(s->lcm, "IDRA_MOTOR_COMMAND", &m);
}

static void on_truth(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  state *s = user;
  idra_sim_truth_t t;
  if (idra_msg_decode_sim_truth(rbuf->data, rbuf->data_size, NULL, &t)) {
    s->dropped++;
    return;
  }
  digest_bytes(s, rbuf->data, rbuf->data_size);
  s->visible += t.ball_visible;
  idra_sim_truth_t_decode_cleanup(&t);
}

static void on_joints(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  state *s = user;
  if (idra_msg_check_joint_state(rbuf->data, rbuf->data_size, NULL)) s->dropped++;
  else digest_bytes(s, rbuf->data, rbuf->data_size);
}

static void on_image(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  state *s = user;
  idra_image_t im;
  if (idra_msg_decode_image(rbuf->data, rbuf->data_size, NULL, &im)) {
    s->dropped++;
    return;
  }
  if (im.seq != s->last_seq) { /* a repeat of the same seq is not answered twice */
    digest_bytes(s, rbuf->data, rbuf->data_size);
    s->frames++;
    s->last_seq = im.seq;
    if (im.seq == 2) {
      uint8_t junk[64];
      memset(junk, 0xff, sizeof junk); /* negative lengths everywhere */
      int64_t fp = idra_msg_fingerprint_motor_command();
      for (int i = 0; i < 8; i++) junk[i] = (uint8_t)(fp >> (56 - 8 * i));
      lcm_publish(s->lcm, "IDRA_MOTOR_COMMAND", junk, sizeof junk);
      send_command(s, im.seq + 5); /* stale: not this step's */
    }
    send_command(s, im.seq);
  }
  idra_image_t_decode_cleanup(&im);
}

int main(int argc, char **argv) {
  if (argc != 3) return fprintf(stderr, "usage: controller URL STEPS\n"), 2;
  state s = {.steps = atol(argv[2]), .last_seq = -1, .digest = 1469598103934665603ull};
  s.lcm = lcm_create(argv[1]);
  if (!s.lcm) return fprintf(stderr, "controller: no LCM\n"), 1;
  lcm_subscribe(s.lcm, "IDRA_CAMERA", on_image, &s);
  lcm_subscribe(s.lcm, "IDRA_JOINT_STATE", on_joints, &s);
  lcm_subscribe(s.lcm, "IDRA_SIM_TRUTH", on_truth, &s);
  int idle = 0;
  while (s.frames < s.steps && idle < 100) idle = lcm_handle_timeout(s.lcm, 100) == 0 ? idle + 1 : 0;
  printf("frames %ld visible %ld dropped %ld digest %016llx\n", s.frames, s.visible, s.dropped, (unsigned long long)s.digest);
  lcm_destroy(s.lcm);
  return s.frames == s.steps && s.dropped == 0 ? 0 : 1;
}

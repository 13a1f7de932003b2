/* The camera frames of a recorded LCM event log, as the inputs of a replay
 * through the library alone (agent_replay ... --frames): every STRIDE-th
 * frame of the first session on CHANNEL, in step order (seq), at most STEPS
 * of them, written one after the other as packed 160 x 120 RGB8 rows
 * (57,600 bytes a frame, no header) to OUT. A repeated step (a seq not above
 * the last one taken) is skipped. Fails unless STEPS frames were written.
 * With --joints JOUT (experiment 2), also each taken step's right-arm joint
 * positions (RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll, the order
 * of nao_sim.ini's [filter arm_joints]) from IDRA_JOINT_STATE's message of
 * the same session and seq, as idra-core pairs them: 4 little-endian int32
 * a step, the idra_s (Q16.16) of idra_from_double(rad) as idra-core converts
 * them; a taken step without its joint state fails.
 * usage: log_frames [--joints JOUT] LOG OUT [STEPS [STRIDE [CHANNEL]]]
 *        (300, 1, IDRA_CAMERA) */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra/scalar.h"
#include "idra_msgs.h"

enum { FRAME_W = 160, FRAME_H = 120, ARM_JOINTS = 4 };

static const char *const arm_names[ARM_JOINTS] = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};

/* The right arm's joints of every step of the first session on
 * IDRA_JOINT_STATE, indexed by seq (have[seq] set where one was found). */
typedef struct arm_log {
  int64_t session, n;
  int32_t (*q)[ARM_JOINTS];
  unsigned char *have;
} arm_log;

static int arm_read(const char *path, arm_log *a) {
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  if (!log) return fprintf(stderr, "log_frames: cannot read %s\n", path), 1;
  idra_msg_limits lim = idra_msg_default_limits();
  int have_session = 0, rc = 0;
  lcm_eventlog_event_t *ev;
  while (rc == 0 && (ev = lcm_eventlog_read_next_event(log))) {
    idra_joint_state_t m;
    if (strcmp(ev->channel, "IDRA_JOINT_STATE") == 0 &&
        idra_msg_decode_joint_state(ev->data, (size_t)ev->datalen, &lim, &m) == IDRA_MSG_OK) {
      if (!have_session) a->session = m.session, have_session = 1;
      if (m.session == a->session && m.seq >= 0 && m.seq < (1 << 24)) {
        if (m.seq >= a->n) {
          int64_t n = a->n ? a->n : 1024;
          while (n <= m.seq) n *= 2;
          void *q = realloc(a->q, (size_t)n * sizeof *a->q), *h = realloc(a->have, (size_t)n);
          if (q) a->q = q;
          if (h) a->have = h;
          if (!q || !h) rc = 1, fprintf(stderr, "log_frames: out of memory\n");
          else memset(a->have + a->n, 0, (size_t)(n - a->n)), a->n = n;
        }
        int found = 0;
        for (int j = 0; rc == 0 && j < ARM_JOINTS; j++)
          for (int k = 0; k < m.num_joints; k++)
            if (strcmp(m.name[k], arm_names[j]) == 0 && m.position[k] > -100 && m.position[k] < 100) {
              a->q[m.seq][j] = (int32_t)idra_from_double(m.position[k]);
              found++;
              break;
            }
        if (rc == 0) a->have[m.seq] = found == ARM_JOINTS;
      }
      idra_joint_state_t_decode_cleanup(&m);
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  return rc;
}

int main(int argc, char **argv) {
  const char *jout = NULL;
  if (argc > 2 && strcmp(argv[1], "--joints") == 0) jout = argv[2], argc -= 2, argv += 2;
  if (argc < 3 || argc > 6)
    return fprintf(stderr, "usage: log_frames [--joints JOUT] LOG OUT [STEPS [STRIDE [CHANNEL]]]\n"), 2;
  const long steps = argc > 3 ? atol(argv[3]) : 300, stride = argc > 4 ? atol(argv[4]) : 1;
  const char *channel = argc > 5 ? argv[5] : "IDRA_CAMERA";
  if (steps < 1 || stride < 1) return fprintf(stderr, "log_frames: STEPS and STRIDE must be positive\n"), 2;
  arm_log arm = {0};
  FILE *jf = NULL;
  if (jout && (arm_read(argv[1], &arm) || !(jf = fopen(jout, "wb"))))
    return fprintf(stderr, "log_frames: no joints for %s\n", jout), 1;
  lcm_eventlog_t *log = lcm_eventlog_create(argv[1], "r");
  if (!log) return fprintf(stderr, "log_frames: cannot read %s\n", argv[1]), 1;
  FILE *out = fopen(argv[2], "wb");
  if (!out) return lcm_eventlog_destroy(log), fprintf(stderr, "log_frames: cannot write %s\n", argv[2]), 1;
  long missing = 0;
  idra_msg_limits lim = idra_msg_default_limits();
  long seen = 0, written = 0, bad = 0;
  int64_t session = 0, last = -1, first = -1;
  int have_session = 0, write_error = 0;
  lcm_eventlog_event_t *ev;
  while (written < steps && (ev = lcm_eventlog_read_next_event(log))) {
    idra_image_t m;
    if (strcmp(ev->channel, channel) == 0) {
      if (idra_msg_decode_image(ev->data, (size_t)ev->datalen, &lim, &m) != IDRA_MSG_OK) {
        bad++;
      } else {
        if (!have_session) session = m.session, have_session = 1;
        if (m.width != FRAME_W || m.height != FRAME_H || m.pixel_format != IDRA_IMAGE_T_FORMAT_RGB8 || m.channels != 3) {
          bad++;
        } else if (m.session == session && m.seq > last) {
          last = m.seq;
          if (seen++ % stride == 0) {
            if (first < 0) first = m.seq;
            if (jf) {
              if (m.session != arm.session || m.seq >= arm.n || !arm.have[m.seq]) {
                missing++;
              } else {
                unsigned char le[4 * ARM_JOINTS];
                for (int j = 0; j < ARM_JOINTS; j++)
                  for (int b = 0; b < 4; b++) le[4 * j + b] = (unsigned char)((uint32_t)arm.q[m.seq][j] >> (8 * b));
                write_error |= fwrite(le, 1, sizeof le, jf) != sizeof le;
              }
            }
            for (int y = 0; y < FRAME_H; y++)
              write_error |= fwrite(m.data + (size_t)y * (size_t)m.row_stride, 1, FRAME_W * 3, out) != FRAME_W * 3;
            written++;
          }
        }
        idra_image_t_decode_cleanup(&m);
      }
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  free(arm.q);
  free(arm.have);
  if (jf && fclose(jf) != 0) write_error = 1;
  if (missing) return fprintf(stderr, "log_frames: %ld taken steps have no right-arm joint state\n", missing), 1;
  if (fclose(out) != 0 || write_error) return fprintf(stderr, "log_frames: cannot write %s\n", argv[2]), 1;
  if (bad) return fprintf(stderr, "log_frames: %ld frames on %s are not %dx%d RGB8 images\n", bad, channel, FRAME_W, FRAME_H), 1;
  if (written < steps)
    return fprintf(stderr, "log_frames: %ld frames of %ld in %s (%ld on %s)\n", written, steps, argv[1], seen, channel), 1;
  printf("log_frames: %ld frames (steps %lld to %lld, every %ld) of session %lld in %s%s%s\n", written,
         (long long)first, (long long)last, stride, (long long)session, argv[2], jf ? ", their joints in " : "",
         jf ? jout : "");
  return 0;
}

/* The camera frames of a recorded LCM event log, as the inputs of a replay
 * through the library alone (agent_replay ... --frames): every STRIDE-th
 * frame of the first session on CHANNEL, in step order (seq), at most STEPS
 * of them, written one after the other as packed 160 x 120 RGB8 rows
 * (57,600 bytes a frame, no header) to OUT. A repeated step (a seq not above
 * the last one taken) is skipped. Fails unless STEPS frames were written.
 * usage: log_frames LOG OUT [STEPS [STRIDE [CHANNEL]]] (300, 1, IDRA_CAMERA) */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra_msgs.h"

enum { FRAME_W = 160, FRAME_H = 120 };

int main(int argc, char **argv) {
  if (argc < 3 || argc > 6) return fprintf(stderr, "usage: log_frames LOG OUT [STEPS [STRIDE [CHANNEL]]]\n"), 2;
  const long steps = argc > 3 ? atol(argv[3]) : 300, stride = argc > 4 ? atol(argv[4]) : 1;
  const char *channel = argc > 5 ? argv[5] : "IDRA_CAMERA";
  if (steps < 1 || stride < 1) return fprintf(stderr, "log_frames: STEPS and STRIDE must be positive\n"), 2;
  lcm_eventlog_t *log = lcm_eventlog_create(argv[1], "r");
  if (!log) return fprintf(stderr, "log_frames: cannot read %s\n", argv[1]), 1;
  FILE *out = fopen(argv[2], "wb");
  if (!out) return lcm_eventlog_destroy(log), fprintf(stderr, "log_frames: cannot write %s\n", argv[2]), 1;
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
  if (fclose(out) != 0 || write_error) return fprintf(stderr, "log_frames: cannot write %s\n", argv[2]), 1;
  if (bad) return fprintf(stderr, "log_frames: %ld frames on %s are not %dx%d RGB8 images\n", bad, channel, FRAME_W, FRAME_H), 1;
  if (written < steps)
    return fprintf(stderr, "log_frames: %ld frames of %ld in %s (%ld on %s)\n", written, steps, argv[1], seen, channel), 1;
  printf("log_frames: %ld frames (steps %lld to %lld, every %ld) of session %lld in %s\n", written, (long long)first,
         (long long)last, stride, (long long)session, argv[2]);
  return 0;
}

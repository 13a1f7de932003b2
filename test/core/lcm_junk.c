/* Hostile LCM traffic for the daemon tests: random bytes, truncated and
 * forged messages (right fingerprint, lying length fields) on the sensor
 * channels, N of each kind. usage: lcm_junk URL PREFIX N SEED */
#include <lcm/lcm.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "be64.h"
#include "idra_msgs.h"

int main(int argc, char **argv) {
  if (argc != 5) return fprintf(stderr, "usage: lcm_junk URL PREFIX N SEED\n"), 2;
  lcm_t *lcm = lcm_create(argv[1]);
  if (!lcm) return 1;
  int n = atoi(argv[3]);
  srand((unsigned)atoi(argv[4]));
  char cam[96], js[96];
  snprintf(cam, sizeof cam, "%sCAMERA", argv[2]);
  snprintf(js, sizeof js, "%sJOINT_STATE", argv[2]);
  uint8_t buf[4096];
  for (int i = 0; i < n; i++) {
    size_t len = (size_t)(rand() % (int)sizeof buf);
    for (size_t k = 0; k < len; k++) buf[k] = (uint8_t)rand();
    lcm_publish(lcm, i % 2 ? cam : js, buf, (unsigned)len); /* random bytes */
    /* forged: the right fingerprint, then seq/session and a huge or negative length */
    memset(buf, 0, 64);
    put_be64(buf, idra_msg_fingerprint_image());
    put_be64(buf + 16, 5), put_be64(buf + 24, 77);
    int32_t w = (i % 3 == 0) ? -5 : (i % 3 == 1) ? 0x7fffffff : 160;
    for (int k = 0; k < 6; k++) {
      int32_t v = k == 5 ? w : 160;
      buf[32 + 4 * k] = (uint8_t)(v >> 24), buf[33 + 4 * k] = (uint8_t)(v >> 16), buf[34 + 4 * k] = (uint8_t)(v >> 8),
                   buf[35 + 4 * k] = (uint8_t)v;
    }
    lcm_publish(lcm, cam, buf, 64);
    put_be64(buf, idra_msg_fingerprint_joint_state());
    buf[32] = 0xff, buf[33] = 0xff, buf[34] = 0xff, buf[35] = 0xfb; /* num_joints = -5 */
    lcm_publish(lcm, js, buf, 40);
  }
  lcm_destroy(lcm);
  return 0;
}

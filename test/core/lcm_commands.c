/* Prints the command messages of an LCM event log, one line per event on a
 * channel ending in COMMAND: the channel, the decoded seq and session, and
 * the payload in hex (so two logs' commands compare byte for byte with
 * diff). A payload that does not decode is an error.
 * usage: lcm_commands LOG */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <string.h>

#include "idra_msgs.h"

int main(int argc, char **argv) {
  if (argc != 2) return fprintf(stderr, "usage: lcm_commands LOG\n"), 2;
  lcm_eventlog_t *log = lcm_eventlog_create(argv[1], "r");
  if (!log) return fprintf(stderr, "lcm_commands: cannot read %s\n", argv[1]), 1;
  idra_msg_limits lim = idra_msg_default_limits();
  int bad = 0;
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(log))) {
    size_t n = strlen(ev->channel);
    if (n >= 7 && !strcmp(ev->channel + n - 7, "COMMAND")) {
      int64_t seq = -1, session = -1;
      int rc = -1;
      if (n >= 13 && !strcmp(ev->channel + n - 13, "MOTOR_COMMAND")) {
        idra_motor_command_t m;
        if ((rc = idra_msg_decode_motor_command(ev->data, (size_t)ev->datalen, &lim, &m)) == IDRA_MSG_OK)
          seq = m.seq, session = m.session, idra_motor_command_t_decode_cleanup(&m);
      } else if (n >= 13 && !strcmp(ev->channel + n - 13, "JOINT_COMMAND")) {
        idra_joint_command_t m;
        if ((rc = idra_msg_decode_joint_command(ev->data, (size_t)ev->datalen, &lim, &m)) == IDRA_MSG_OK)
          seq = m.seq, session = m.session, idra_joint_command_t_decode_cleanup(&m);
      }
      if (rc != IDRA_MSG_OK) {
        fprintf(stderr, "lcm_commands: event %lld on %s does not decode\n", (long long)ev->eventnum, ev->channel);
        bad = 1;
      } else {
        printf("%s %lld %lld ", ev->channel, (long long)seq, (long long)session);
        const unsigned char *d = ev->data;
        for (int32_t i = 0; i < ev->datalen; i++) printf("%02x", d[i]);
        putchar('\n');
      }
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  return bad;
}

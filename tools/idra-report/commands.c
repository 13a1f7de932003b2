#include "commands.h"

#include <lcm/eventlog.h>
#include <stdio.h>
#include <string.h>

#include "idra_msgs.h"

int report_commands(const char *path) {
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  if (!log) return fprintf(stderr, "idra-report commands: cannot read %s\n", path), 1;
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
        fprintf(stderr, "idra-report commands: event %lld on %s does not decode\n", (long long)ev->eventnum, ev->channel);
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

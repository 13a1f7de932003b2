/* Accounts for the learning steps in an LCM event log: idra-core publishes
 * one status per step it learned (a repeated step is answered without one),
 * so every (session, seq) of the status channel must appear once, and
 * within a session the seqs must follow each other.
 * Prints "statuses N distinct D duplicates X gaps G sessions S", then one
 * line "last MODULE CATEGORIES" per module of the last status.
 * usage: lcm_steps LOG [CHANNEL] (default IDRA_STATUS) */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra_msgs.h"

#define MAX_SESSIONS 64

int main(int argc, char **argv) {
  if (argc < 2 || argc > 3) return fprintf(stderr, "usage: lcm_steps LOG [CHANNEL]\n"), 2;
  const char *channel = argc == 3 ? argv[2] : "IDRA_STATUS";
  lcm_eventlog_t *log = lcm_eventlog_create(argv[1], "r");
  if (!log) return fprintf(stderr, "lcm_steps: cannot read %s\n", argv[1]), 1;
  idra_msg_limits lim = idra_msg_default_limits();
  int64_t session[MAX_SESSIONS], last[MAX_SESSIONS];
  int n_sessions = 0;
  long long statuses = 0, duplicates = 0, gaps = 0, bad = 0;
  char last_modules[2048] = "";
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(log))) {
    if (!strcmp(ev->channel, channel)) {
      idra_status_t m;
      if (idra_msg_decode_status(ev->data, (size_t)ev->datalen, &lim, &m) == IDRA_MSG_OK) {
        statuses++;
        int s = 0;
        while (s < n_sessions && session[s] != m.session) s++;
        if (s == n_sessions && n_sessions < MAX_SESSIONS) session[n_sessions] = m.session, last[n_sessions++] = m.seq - 1;
        if (s < n_sessions) {
          if (m.seq <= last[s]) duplicates++; /* the log is in the order the steps were learned */
          else if (m.seq != last[s] + 1) gaps++;
          if (m.seq > last[s]) last[s] = m.seq;
        }
        size_t at = 0;
        for (int k = 0; k < m.num_modules && at < sizeof last_modules; k++)
          at += (size_t)snprintf(last_modules + at, sizeof last_modules - at, "last %s %d\n", m.modules[k].name,
                                 m.modules[k].num_categories);
        idra_status_t_decode_cleanup(&m);
      } else {
        bad++;
      }
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  printf("statuses %lld distinct %lld duplicates %lld gaps %lld sessions %d\n", statuses, statuses - duplicates,
         duplicates, gaps, n_sessions);
  fputs(last_modules, stdout);
  return bad ? fprintf(stderr, "lcm_steps: %lld statuses do not decode\n", bad), 1 : 0;
}

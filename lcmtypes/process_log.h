/* A process's own record of the LCM messages it received and sent, as an
 * LCM event log (readable by lcm-logplayer and idra-report). Written where
 * the message is handled or published, not by a listener on the network, so
 * it holds every message the process used, however loaded the machine is.
 * Each event is flushed as it is written: a killed process's log ends at its
 * last message. idra-report merge joins the logs of several processes. */
#ifndef IDRA_PROCESS_LOG_H
#define IDRA_PROCESS_LOG_H
#include <lcm/lcm.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct process_log process_log;

/* Opens path for writing. channels: a POSIX extended regex that a whole
 * channel name must match to be recorded (NULL: every channel). NULL on
 * failure, with the reason in why. */
process_log *process_log_open(const char *path, const char *channels, char *why, size_t why_size);

/* Records one message (utime: its time stamp, 0 for now). l may be NULL. */
void process_log_put(process_log *l, const char *channel, const void *data, size_t len, int64_t utime);

/* lcm_publish, then records the message (l may be NULL). lcm_publish's result. */
int process_log_publish(lcm_t *lcm, process_log *l, const char *channel, const void *data, size_t len);

/* Closes the log; *events (may be NULL) gets the count recorded. 0, or -1
 * if any write failed. l may be NULL. */
int process_log_close(process_log *l, long long *events);

/* Defines publish_T(lcm, log, channel, msg) for LCM type T: encodes the
 * message, publishes and records it. 0 or -1. */
#define PROCESS_LOG_DEFINE_PUBLISH(T)                                                                  \
  static int publish_##T(lcm_t *lcm, process_log *log, const char *channel, const T *msg) {           \
    int len = T##_encoded_size(msg);                                                                   \
    void *buf = len > 0 ? malloc((size_t)len) : NULL;                                                  \
    int rc = buf && T##_encode(buf, 0, len, msg) == len ? process_log_publish(lcm, log, channel, buf, (size_t)len) : -1; \
    free(buf);                                                                                         \
    return rc;                                                                                         \
  }
#endif

#define _POSIX_C_SOURCE 200809L
#include "process_log.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <regex.h>
#include <stdio.h>
#include <string.h>
#include <sys/time.h>

struct process_log {
  lcm_eventlog_t *log;
  regex_t channels;
  int filtered, failed;
  long long events;
};

process_log *process_log_open(const char *path, const char *channels, char *why, size_t why_size) {
  process_log *l = calloc(1, sizeof *l);
  if (!l) return snprintf(why, why_size, "out of memory"), NULL;
  if (channels) {
    /* whole names, as lcm_subscribe matches them */
    size_t n = strlen(channels) + 5;
    char *anchored = malloc(n);
    if (!anchored) return free(l), snprintf(why, why_size, "out of memory"), NULL;
    snprintf(anchored, n, "^(%s)$", channels);
    int rc = regcomp(&l->channels, anchored, REG_EXTENDED | REG_NOSUB);
    free(anchored);
    if (rc) return free(l), snprintf(why, why_size, "'%s' is not a valid regex", channels), NULL;
    l->filtered = 1;
  }
  l->log = lcm_eventlog_create(path, "w");
  if (!l->log) {
    snprintf(why, why_size, "cannot write %s: %s", path, strerror(errno));
    if (l->filtered) regfree(&l->channels);
    free(l);
    return NULL;
  }
  return l;
}

static int64_t now_utime(void) {
  struct timeval tv;
  gettimeofday(&tv, NULL); /* the clock LCM stamps received messages with */
  return (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
}

void process_log_put(process_log *l, const char *channel, const void *data, size_t len, int64_t utime) {
  if (!l || (l->filtered && regexec(&l->channels, channel, 0, NULL, 0) != 0)) return;
  lcm_eventlog_event_t ev = {0};
  ev.timestamp = utime ? utime : now_utime();
  ev.channellen = (int32_t)strlen(channel);
  ev.channel = (char *)channel;
  ev.datalen = (int32_t)len;
  ev.data = (void *)data;
  if (lcm_eventlog_write_event(l->log, &ev) || fflush(l->log->f)) l->failed = 1;
  else l->events++;
}

int process_log_publish(lcm_t *lcm, process_log *l, const char *channel, const void *data, size_t len) {
  int rc = lcm_publish(lcm, channel, data, (unsigned)len);
  if (rc == 0) process_log_put(l, channel, data, len, 0);
  return rc;
}

int process_log_close(process_log *l, long long *events) {
  if (!l) return 0;
  if (events) *events = l->events;
  int failed = l->failed;
  lcm_eventlog_destroy(l->log);
  if (l->filtered) regfree(&l->channels);
  free(l);
  return failed ? -1 : 0;
}

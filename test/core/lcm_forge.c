/* A forged far-future step for the daemon tests: copies an LCM log and,
 * after the K-th step whose camera frame and joint state have both passed,
 * inserts copies of that pair with seq + DELTA (the running session, so only
 * the seq lies). usage: lcm_forge IN OUT PREFIX K DELTA */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "be64.h"

/* seq is the second int64 of both messages, after the 8-byte fingerprint and utime (big-endian) */
enum { SEQ_AT = 16 };

/* A copy of an event: its data and channel outlive the log's own event. */
typedef struct held {
  lcm_eventlog_event_t ev;
  uint8_t *data;
  char *channel;
  int64_t seq;
} held;

static void hold(held *h, const lcm_eventlog_event_t *ev) {
  free(h->data);
  free(h->channel);
  h->data = malloc((size_t)ev->datalen);
  h->channel = strdup(ev->channel);
  if (!h->data || !h->channel) exit(1);
  memcpy(h->data, ev->data, (size_t)ev->datalen);
  h->ev = *ev;
  h->ev.channel = h->channel;
  h->ev.data = h->data;
  h->seq = get_be64(h->data + SEQ_AT);
}

static int write_forged(lcm_eventlog_t *out, const held *h, int64_t delta) {
  uint8_t *copy = malloc((size_t)h->ev.datalen);
  if (!copy) return -1;
  memcpy(copy, h->data, (size_t)h->ev.datalen);
  put_be64(copy + SEQ_AT, h->seq + delta);
  lcm_eventlog_event_t ev = h->ev;
  ev.data = copy;
  int rc = lcm_eventlog_write_event(out, &ev);
  free(copy);
  return rc;
}

int main(int argc, char **argv) {
  if (argc != 6) return fprintf(stderr, "usage: lcm_forge IN OUT PREFIX K DELTA\n"), 2;
  lcm_eventlog_t *in = lcm_eventlog_create(argv[1], "r"), *out = lcm_eventlog_create(argv[2], "w");
  if (!in || !out) return fprintf(stderr, "lcm_forge: cannot open the logs\n"), 1;
  char cam[96], js[96];
  snprintf(cam, sizeof cam, "%sCAMERA", argv[3]);
  snprintf(js, sizeof js, "%sJOINT_STATE", argv[3]);
  long k = atol(argv[4]), steps = 0;
  int64_t delta = atoll(argv[5]);
  held c = {0}, j = {0};
  int forged = 0;
  for (lcm_eventlog_event_t *ev; (ev = lcm_eventlog_read_next_event(in));) {
    if (lcm_eventlog_write_event(out, ev)) return fprintf(stderr, "lcm_forge: write failed\n"), 1;
    int is_cam = !strcmp(ev->channel, cam), is_js = !strcmp(ev->channel, js);
    if (!forged && (is_cam || is_js) && ev->datalen > SEQ_AT + 8) {
      hold(is_cam ? &c : &j, ev);
      if (c.data && j.data && c.seq == j.seq && ++steps == k) {
        if (write_forged(out, &c, delta) || write_forged(out, &j, delta)) return 1;
        forged = 1;
        printf("forged step %lld as %lld\n", (long long)c.seq, (long long)(c.seq + delta));
      }
    }
    lcm_eventlog_free_event(ev);
  }
  free(c.data), free(j.data), free(c.channel), free(j.channel);
  lcm_eventlog_destroy(in);
  lcm_eventlog_destroy(out);
  return forged ? 0 : 1;
}

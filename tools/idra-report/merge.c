#define _POSIX_C_SOURCE 200809L
#include "merge.h"

#include <lcm/eventlog.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOGS 8

/* One distinct message: its key and how often each log holds it. */
typedef struct copies {
  uint64_t key; /* 0: empty slot */
  uint32_t count[MAX_LOGS];
} copies;

typedef struct table {
  copies *slot;
  size_t cap, used;
} table;

/* FNV-1a over the channel name, a separator and the bytes; never 0. */
static uint64_t message_key(const lcm_eventlog_event_t *ev) {
  uint64_t h = 1469598103934665603ull;
  for (int32_t i = 0; i < ev->channellen; i++) h = (h ^ (uint8_t)ev->channel[i]) * 1099511628211ull;
  h = (h ^ 0xffu) * 1099511628211ull;
  const uint8_t *d = ev->data;
  for (int32_t i = 0; i < ev->datalen; i++) h = (h ^ d[i]) * 1099511628211ull;
  return h ? h : 1;
}

static copies *find(table *t, uint64_t key) {
  size_t i = (size_t)(key % t->cap);
  while (t->slot[i].key && t->slot[i].key != key) i = (i + 1) % t->cap;
  return &t->slot[i];
}

static int grow(table *t) {
  table bigger = {calloc(t->cap * 2, sizeof(copies)), t->cap * 2, t->used};
  if (!bigger.slot) return -1;
  for (size_t i = 0; i < t->cap; i++)
    if (t->slot[i].key) *find(&bigger, t->slot[i].key) = t->slot[i];
  free(t->slot);
  *t = bigger;
  return 0;
}

static copies *count(table *t, uint64_t key) {
  if (2 * (t->used + 1) > t->cap && grow(t)) return NULL;
  copies *c = find(t, key);
  if (!c->key) c->key = key, t->used++;
  return c;
}

/* The log whose copies of c are kept: most copies, the first on a tie. */
static int keeper(const copies *c, int n) {
  int best = 0;
  for (int f = 1; f < n; f++)
    if (c->count[f] > c->count[best]) best = f;
  return best;
}

int report_merge(const char *out, const char *const *in, int n) {
  if (n < 1 || n > MAX_LOGS) return fprintf(stderr, "idra-report merge: 1 to %d input logs\n", MAX_LOGS), 1;
  table t = {calloc(1024, sizeof(copies)), 1024, 0};
  lcm_eventlog_t *log[MAX_LOGS] = {0};
  lcm_eventlog_event_t *ev[MAX_LOGS] = {0};
  lcm_eventlog_t *w = NULL;
  int rc = 1;
  long long written = 0, dropped = 0;
  if (!t.slot) goto done;
  for (int f = 0; f < n; f++) { /* pass 1: how often each log holds each message */
    lcm_eventlog_t *r = lcm_eventlog_create(in[f], "r");
    if (!r) {
      fprintf(stderr, "idra-report merge: cannot read %s\n", in[f]);
      goto done;
    }
    lcm_eventlog_event_t *e;
    while ((e = lcm_eventlog_read_next_event(r))) {
      copies *c = count(&t, message_key(e));
      lcm_eventlog_free_event(e);
      if (!c) {
        lcm_eventlog_destroy(r);
        fprintf(stderr, "idra-report merge: out of memory\n");
        goto done;
      }
      c->count[f]++;
    }
    lcm_eventlog_destroy(r);
  }
  w = lcm_eventlog_create(out, "w");
  if (!w) {
    fprintf(stderr, "idra-report merge: cannot write %s\n", out);
    goto done;
  }
  for (int f = 0; f < n; f++) { /* pass 2: the kept copies, oldest time stamp first */
    log[f] = lcm_eventlog_create(in[f], "r");
    if (!log[f]) {
      fprintf(stderr, "idra-report merge: cannot read %s\n", in[f]);
      goto done;
    }
    ev[f] = lcm_eventlog_read_next_event(log[f]);
  }
  for (;;) {
    int next = -1;
    for (int f = 0; f < n; f++)
      if (ev[f] && (next < 0 || ev[f]->timestamp < ev[next]->timestamp)) next = f;
    if (next < 0) break;
    lcm_eventlog_event_t *e = ev[next];
    if (keeper(find(&t, message_key(e)), n) == next) {
      if (lcm_eventlog_write_event(w, e)) {
        fprintf(stderr, "idra-report merge: writing %s failed\n", out);
        goto done;
      }
      written++;
    } else {
      dropped++;
    }
    lcm_eventlog_free_event(e);
    ev[next] = lcm_eventlog_read_next_event(log[next]);
  }
  printf("%lld events written to %s, %lld copies of the same messages left out\n", written, out, dropped);
  rc = 0;
done:
  for (int f = 0; f < n; f++) {
    if (ev[f]) lcm_eventlog_free_event(ev[f]);
    if (log[f]) lcm_eventlog_destroy(log[f]);
  }
  if (w) lcm_eventlog_destroy(w);
  free(t.slot);
  return rc;
}

#define _POSIX_C_SOURCE 200809L
#include "log_reader.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#define LOG_SYNC 0xEDA1DA01u
#define LOG_HEADER 28u          /* sync, event number, time stamp, channel length, data length */
#define LOG_MAX_CHANNEL 1000u   /* liblcm's bound on a channel name */

struct log_reader {
  const uint8_t *map;
  size_t size, at, skipped;
  const char *skip_why;
  char channel[LOG_MAX_CHANNEL + 1];
};

log_reader *log_reader_open(const char *path, char *why, size_t why_size) {
  int fd = open(path, O_RDONLY);
  if (fd < 0) return snprintf(why, why_size, "cannot read %s: %s", path, strerror(errno)), NULL;
  struct stat st;
  if (fstat(fd, &st)) {
    snprintf(why, why_size, "cannot read %s: %s", path, strerror(errno));
    close(fd);
    return NULL;
  }
  log_reader *r = calloc(1, sizeof *r);
  if (!r) return close(fd), snprintf(why, why_size, "out of memory"), NULL;
  r->size = (size_t)st.st_size, r->skip_why = "";
  if (r->size) {
    void *m = mmap(NULL, r->size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (m == MAP_FAILED) {
      snprintf(why, why_size, "cannot map %s: %s", path, strerror(errno));
      close(fd), free(r);
      return NULL;
    }
    r->map = m;
    posix_madvise(m, r->size, POSIX_MADV_SEQUENTIAL); /* a hint: read ahead, drop what was read */
  }
  close(fd); /* the map keeps the file */
  return r;
}

static uint32_t be32(const uint8_t *p) {
  return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}
static uint64_t be64(const uint8_t *p) { return (uint64_t)be32(p) << 32 | be32(p + 4); }

int log_reader_next(log_reader *r, log_event *ev) {
  while (r->size - r->at >= LOG_HEADER) {
    const uint8_t *h = r->map + r->at;
    if (be32(h) != LOG_SYNC) {
      r->at++, r->skipped++, r->skip_why = "no sync word";
      continue;
    }
    const uint32_t chan_len = be32(h + 20), data_len = be32(h + 24);
    if (chan_len == 0 || chan_len >= LOG_MAX_CHANNEL || data_len > INT32_MAX) {
      r->at++, r->skipped++, r->skip_why = "a bad channel or data length";
      continue;
    }
    if (r->size - r->at - LOG_HEADER < (size_t)chan_len + data_len) break; /* cut short: the end */
    memcpy(r->channel, h + LOG_HEADER, chan_len);
    r->channel[chan_len] = '\0';
    ev->channel = r->channel;
    ev->data = h + LOG_HEADER + chan_len;
    ev->size = data_len;
    ev->eventnum = (int64_t)be64(h + 4);
    ev->utime = (int64_t)be64(h + 12);
    r->at += LOG_HEADER + chan_len + data_len;
    return 1;
  }
  r->at = r->size;
  return 0;
}

size_t log_reader_skipped(const log_reader *r, const char **why) {
  if (why) *why = r->skip_why;
  return r->skipped;
}

void log_reader_close(log_reader *r) {
  if (!r) return;
  if (r->map) munmap((void *)r->map, r->size);
  free(r);
}

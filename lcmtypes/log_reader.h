/* Reading an LCM event log (lcm-logger's format) from a memory map: the
 * events point into the map, nothing is copied or allocated per event.
 * idra-core --replay reads its sensor log this way. liblcm's reader costs a
 * seek and a refilled stdio buffer per event and copies every message
 * twice; the file:// provider adds a thread and a pipe per event. */
#ifndef IDRA_LOG_READER_H
#define IDRA_LOG_READER_H
#include <stddef.h>
#include <stdint.h>

typedef struct log_reader log_reader;

/* One event; valid until the next log_reader_next or log_reader_close. */
typedef struct log_event {
  const char *channel; /* NUL-terminated (a copy: the log's is not) */
  const void *data;
  size_t size;
  int64_t utime, eventnum;
} log_event;

/* Maps path. NULL on failure, with the reason in why. */
log_reader *log_reader_open(const char *path, char *why, size_t why_size);

/* The next event in *ev: 1, or 0 at the end of the log. Bytes that are not
 * an event are skipped up to the next event's sync word, as liblcm's reader
 * does, and counted (log_reader_skipped); an event cut short by the end of
 * the file ends the log (a logger killed mid-write leaves one). */
int log_reader_next(log_reader *r, log_event *ev);

/* Bytes skipped so far, and a reason for the last skip ("" if none). */
size_t log_reader_skipped(const log_reader *r, const char **why);

void log_reader_close(log_reader *r);

#endif

/* idra-report merge: one experiment log from the logs each process wrote of
 * what it received and sent (lcmtypes/process_log.h). */
#ifndef IDRA_REPORT_MERGE_H
#define IDRA_REPORT_MERGE_H

/* Writes out: the events of the n input logs in time-stamp order, each
 * message once. A message that one process sent and another received is in
 * both logs, byte for byte: of the copies of one (channel, bytes) it keeps
 * those of the log holding most of them (its sender's; a message sent k
 * times is there k times), and drops the others. Returns 0, 1 for an
 * unreadable input or a failed write (printed). */
int report_merge(const char *out, const char *const *in, int n);

#endif

/* idra-report commands LOG: the command messages of a log, one line per
 * event on a channel ending in COMMAND: the channel, the decoded seq and
 * session, and the payload in hex, so that two logs' commands compare byte
 * for byte with cmp or diff (a replay against its run, the multicast path
 * against idra-run). */
#ifndef IDRA_REPORT_COMMANDS_H
#define IDRA_REPORT_COMMANDS_H

/* 0, or 1 if the log is unreadable or a command does not decode (printed). */
int report_commands(const char *path);

#endif

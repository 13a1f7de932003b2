/* ARM semihosting (Arm "Semihosting for AArch32 and AArch64", v2): the
 * board's only link to the host. qemu-system-arm serves it with
 * -semihosting-config enable=on,target=native: console output, host files,
 * the command line and the exit status. */
#ifndef IDRA_BOARD_SEMIHOST_H
#define IDRA_BOARD_SEMIHOST_H

#include <stdint.h>

enum {
  SEMIHOST_SYS_OPEN = 0x01,
  SEMIHOST_SYS_CLOSE = 0x02,
  SEMIHOST_SYS_WRITE = 0x05,
  SEMIHOST_SYS_READ = 0x06,
  SEMIHOST_SYS_ISTTY = 0x09,
  SEMIHOST_SYS_SEEK = 0x0a,
  SEMIHOST_SYS_FLEN = 0x0c,
  SEMIHOST_SYS_ERRNO = 0x13,
  SEMIHOST_SYS_GET_CMDLINE = 0x15,
  SEMIHOST_SYS_EXIT_EXTENDED = 0x20,
};

/* One semihosting call: op in r0, the argument block's address in r1. */
intptr_t semihost_call(int op, const void *args);

/* Ends the emulation with this exit status (SYS_EXIT_EXTENDED). */
__attribute__((noreturn)) void semihost_exit(int status);

/* The command line QEMU was given (-semihosting-config arg=...), split at
 * spaces into argv (at most max - 1 words, argv[argc] = NULL). */
int semihost_args(char **argv, int max);

#endif

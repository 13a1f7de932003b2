#include "semihost.h"

intptr_t semihost_call(int op, const void *args) {
  register intptr_t r0 __asm__("r0") = op;
  register const void *r1 __asm__("r1") = args;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void semihost_exit(int status) {
  /* ADP_Stopped_ApplicationExit with a subcode: QEMU exits with it. */
  const uint32_t block[2] = {0x20026u, (uint32_t)status};
  (void)semihost_call(SEMIHOST_SYS_EXIT_EXTENDED, block);
  for (;;) {
  }
}

int semihost_args(char **argv, int max) {
  static char line[512];
  uintptr_t block[2] = {(uintptr_t)line, sizeof line - 1};
  int argc = 0;
  if (semihost_call(SEMIHOST_SYS_GET_CMDLINE, block) == 0) {
    line[block[1] < sizeof line ? block[1] : sizeof line - 1] = '\0';
    for (char *p = line; *p && argc < max - 1;) {
      while (*p == ' ') *p++ = '\0';
      if (!*p) break;
      argv[argc++] = p;
      while (*p && *p != ' ') p++;
    }
  }
  argv[argc] = 0;
  return argc;
}

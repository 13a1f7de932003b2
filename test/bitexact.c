/* Bit-exactness of the fixed-point core: recomputes the checksums of
 * test/checksums.c and compares them with the values pinned below, which were
 * produced on x86-64. The test script also runs this under qemu-user for
 * aarch64, so equal output there proves platform independence.
 *
 * Run with --print to print the current values as a table to paste here
 * (only after a deliberate change of a fixed-point result). */
#include <stdio.h>
#include <string.h>

#include "checksums.h"

static const checksum_entry pinned[] = {
#include "checksums_pinned.inc"
};

int main(int argc, char **argv) {
  checksum_entry now[64];
  int n = compute_checksums(now, 64);
  if (argc > 1 && strcmp(argv[1], "--print") == 0) {
    for (int i = 0; i < n; i++) printf("  {\"%s\", 0x%08xu},\n", now[i].name, (unsigned)now[i].value);
    return 0;
  }
  int n_pinned = (int)(sizeof pinned / sizeof pinned[0]);
  int failed = 0;
  if (n != n_pinned) {
    printf("bitexact: %d checksums computed, %d pinned\n", n, n_pinned);
    failed++;
  }
  for (int i = 0; i < n && i < n_pinned; i++) {
    int ok = strcmp(now[i].name, pinned[i].name) == 0 && now[i].value == pinned[i].value;
    printf("%-10s 0x%08x %s\n", now[i].name, (unsigned)now[i].value, ok ? "ok" : "MISMATCH");
    if (!ok) failed++;
  }
  printf("%d passed, %d failed\n", n - failed, failed);
  return failed ? 1 : 0;
}

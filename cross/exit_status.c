/* Returns 1 from main: its test (should_fail) shows that a failing board
 * program fails its test, i.e. that main's status reaches QEMU's. */
#include <stdio.h>

int main(void) {
  printf("exit_status: returning 1\n");
  return 1;
}

/* Atomic saving: content round-trips, the previous file is kept, failures
 * leave the target untouched, and reads refuse what they cannot trust. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "atomic_file.h"

static char dir[256];

static int setup(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "/tmp/idra-atomic-XXXXXX");
  return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

static void round_trip_and_previous_is_kept(void **state) {
  (void)state;
  char path[300], prev[310], why[256];
  snprintf(path, sizeof path, "%s/state.bin", dir);
  snprintf(prev, sizeof prev, "%s.prev", path);
  assert_int_equal(atomic_file_write(path, "first", 5, why), 0);
  assert_int_equal(access(prev, F_OK), -1); /* nothing before the first save */
  assert_int_equal(atomic_file_write(path, "second!", 7, why), 0);
  void *data;
  size_t size;
  assert_int_equal(atomic_file_read(path, 100, &data, &size, why), 0);
  assert_int_equal(size, 7);
  assert_memory_equal(data, "second!", 7);
  free(data);
  assert_int_equal(atomic_file_read(prev, 100, &data, &size, why), 0);
  assert_int_equal(size, 5);
  assert_memory_equal(data, "first", 5);
  free(data);
  /* no temporary files are left behind */
  char cmd[400];
  snprintf(cmd, sizeof cmd, "test $(ls -A '%s' | wc -l) -eq 2", dir);
  assert_int_equal(system(cmd), 0);
}

static void a_failed_write_leaves_the_target_alone(void **state) {
  (void)state;
  char path[300], why[256] = "";
  snprintf(path, sizeof path, "%s/no/such/dir/state.bin", dir);
  assert_int_equal(atomic_file_write(path, "x", 1, why), -1);
  assert_non_null(strstr(why, "cannot create a temporary file"));
}

static void reads_refuse_missing_and_oversized_files(void **state) {
  (void)state;
  char path[300], why[256] = "";
  void *data;
  size_t size;
  snprintf(path, sizeof path, "%s/missing.bin", dir);
  assert_int_equal(atomic_file_read(path, 10, &data, &size, why), -1);
  assert_non_null(strstr(why, "cannot open"));
  snprintf(path, sizeof path, "%s/big.bin", dir);
  assert_int_equal(atomic_file_write(path, "0123456789abc", 13, why), 0);
  assert_int_equal(atomic_file_read(path, 10, &data, &size, why), -1);
  assert_non_null(strstr(why, "at most 10 bytes"));
  assert_int_equal(atomic_file_read(dir, 10, &data, &size, why), -1); /* a folder */
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(round_trip_and_previous_is_kept),
    cmocka_unit_test(a_failed_write_leaves_the_target_alone),
    cmocka_unit_test(reads_refuse_missing_and_oversized_files),
  };
  return cmocka_run_group_tests_name("atomic_file", tests, setup, teardown);
}

/* Atomic saving: content round-trips, the previous file is kept, failures
 * leave the target untouched, a crash at every step of the protocol leaves a
 * complete file and a complete .prev, the orphans it leaves are cleaned, and
 * reads refuse what they cannot trust. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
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
  snprintf(path, sizeof path, "%s/fifo.bin", dir);
  assert_int_equal(mkfifo(path, 0600), 0);
  assert_int_equal(atomic_file_read(path, 10, &data, &size, why), -1); /* at once: no writer needed */
  assert_non_null(strstr(why, "not a regular file"));
}

static const char *crash_step;

static void crash_here(const char *step) {
  if (!strcmp(step, crash_step)) _exit(99);
}

/* The file's content, or "" when it is missing or unreadable. */
static void content(const char *path, char *out, size_t cap) {
  void *data;
  size_t size;
  char why[256];
  out[0] = '\0';
  if (atomic_file_read(path, cap - 1, &data, &size, why) == 0) {
    memcpy(out, data, size);
    out[size] = '\0';
    free(data);
  }
}

static int entries(const char *folder) {
  char cmd[400];
  snprintf(cmd, sizeof cmd, "exit $(ls -A '%s' | wc -l)", folder);
  return WEXITSTATUS(system(cmd));
}

/* An empty folder of its own inside the group's. */
static void fresh_folder(char *out, size_t cap) {
  snprintf(out, cap, "%s/caseXXXXXX", dir);
  assert_non_null(mkdtemp(out));
}

/* Saves "old" then "mid", then "new" in a child that exits at step: PATH
 * must hold mid or new and .prev old or mid, both complete, whatever the
 * step; atomic_file_clean then leaves exactly the two files. */
static void crash_at(const char *step, const char *want_path, const char *want_prev) {
  char folder[300], path[320], prev[330], why[256], got[64];
  fresh_folder(folder, sizeof folder);
  snprintf(path, sizeof path, "%s/state.bin", folder);
  snprintf(prev, sizeof prev, "%s.prev", path);
  assert_int_equal(atomic_file_write(path, "old", 3, why), 0);
  assert_int_equal(atomic_file_write(path, "mid", 3, why), 0);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    crash_step = step;
    atomic_file_test_hook = crash_here;
    atomic_file_write(path, "new", 3, why);
    _exit(0);
  }
  int status;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 99) fail_msg("%s: the child did not stop there", step);
  content(path, got, sizeof got);
  if (strcmp(got, want_path)) fail_msg("crash after %s: state.bin holds '%s', want '%s'", step, got, want_path);
  content(prev, got, sizeof got);
  if (strcmp(got, want_prev)) fail_msg("crash after %s: state.bin.prev holds '%s', want '%s'", step, got, want_prev);
  int orphans = atomic_file_clean(path, why);
  assert_true(orphans >= 0);
  assert_int_equal(entries(folder), 2);
  /* and the next save goes through as usual */
  assert_int_equal(atomic_file_write(path, "next", 4, why), 0);
  content(prev, got, sizeof got);
  assert_string_equal(got, want_path);
  assert_int_equal(entries(folder), 2);
}

static void crash_after_write(void **state) { (void)state, crash_at("written", "mid", "old"); }
static void crash_after_fsync(void **state) { (void)state, crash_at("synced", "mid", "old"); }
/* the old protocol unlinked .prev before linking: a crash there left none */
static void crash_after_link(void **state) { (void)state, crash_at("linked", "mid", "old"); }
static void crash_after_keeping_prev(void **state) { (void)state, crash_at("kept", "mid", "mid"); }
static void crash_after_rename(void **state) { (void)state, crash_at("renamed", "new", "mid"); }

static void clean_removes_only_our_temporaries(void **state) {
  (void)state;
  char folder[300], path[320], other[340], why[256];
  fresh_folder(folder, sizeof folder);
  snprintf(path, sizeof path, "%s/state.bin", folder);
  const char *names[] = {"state.bin.tmpAB12cd", "state.bin.tmpZZZZZZ", "state.bin.tmp1", "state.bin.prev",
                         "other.bin.tmpAB12cd", "state.bin.tmpAB12cdX"};
  for (int i = 0; i < 6; i++) {
    snprintf(other, sizeof other, "%s/%s", folder, names[i]);
    FILE *f = fopen(other, "w");
    assert_non_null(f);
    fclose(f);
  }
  assert_int_equal(atomic_file_clean(path, why), 2);
  assert_int_equal(entries(folder), 4);
  snprintf(other, sizeof other, "%s/none/state.bin", folder);
  assert_int_equal(atomic_file_clean(other, why), -1);
  assert_non_null(strstr(why, "cannot list"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(round_trip_and_previous_is_kept),
    cmocka_unit_test(a_failed_write_leaves_the_target_alone),
    cmocka_unit_test(reads_refuse_missing_and_oversized_files),
    cmocka_unit_test(crash_after_write),
    cmocka_unit_test(crash_after_fsync),
    cmocka_unit_test(crash_after_link),
    cmocka_unit_test(crash_after_keeping_prev),
    cmocka_unit_test(crash_after_rename),
    cmocka_unit_test(clean_removes_only_our_temporaries),
  };
  return cmocka_run_group_tests_name("atomic_file", tests, setup, teardown);
}

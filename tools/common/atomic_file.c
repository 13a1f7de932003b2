#define _POSIX_C_SOURCE 200809L
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int fail(char *why, const char *what, const char *path) {
  int saved = errno;
  if (why) snprintf(why, 256, "%s %s: %s", what, path, strerror(saved));
  errno = saved;
  return -1;
}

static int write_all(int fd, const void *data, size_t size) {
  const char *p = data;
  while (size) {
    ssize_t n = write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    p += n;
    size -= (size_t)n;
  }
  return 0;
}

static int fsync_dir_of(const char *path) {
  char *copy = strdup(path);
  if (!copy) return -1;
  int fd = open(dirname(copy), O_RDONLY | O_DIRECTORY);
  free(copy);
  if (fd < 0) return -1;
  int rc = fsync(fd);
  close(fd);
  return rc;
}

int atomic_file_write(const char *path, const void *data, size_t size, char *why) {
  size_t n = strlen(path);
  char *tmp = malloc(n + 16), *prev = malloc(n + 8);
  if (!tmp || !prev) {
    free(tmp);
    free(prev);
    errno = ENOMEM;
    return fail(why, "cannot save", path);
  }
  snprintf(tmp, n + 16, "%s.tmpXXXXXX", path);
  snprintf(prev, n + 8, "%s.prev", path);
  int rc = -1;
  int fd = mkstemp(tmp);
  if (fd < 0) {
    fail(why, "cannot create a temporary file beside", path);
    goto out;
  }
  if (write_all(fd, data, size) != 0 || fsync(fd) != 0) {
    fail(why, "cannot write", tmp);
    close(fd);
    unlink(tmp);
    goto out;
  }
  if (close(fd) != 0) {
    fail(why, "cannot close", tmp);
    unlink(tmp);
    goto out;
  }
  /* Keep the previous state: a hard link, so PATH exists throughout. */
  if (access(path, F_OK) == 0) {
    unlink(prev);
    if (link(path, prev) != 0) {
      fail(why, "cannot keep the previous", path);
      unlink(tmp);
      goto out;
    }
  }
  if (rename(tmp, path) != 0) {
    fail(why, "cannot replace", path);
    unlink(tmp);
    goto out;
  }
  if (fsync_dir_of(path) != 0) {
    fail(why, "cannot sync the folder of", path);
    goto out;
  }
  rc = 0;
out:
  free(tmp);
  free(prev);
  return rc;
}

int atomic_file_read(const char *path, size_t max_size, void **data, size_t *size, char *why) {
  *data = NULL;
  *size = 0;
  int fd = open(path, O_RDONLY);
  if (fd < 0) return fail(why, "cannot open", path);
  struct stat st;
  if (fstat(fd, &st) != 0) {
    fail(why, "cannot stat", path);
    close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode) || (size_t)st.st_size > max_size) {
    if (why) snprintf(why, 256, "%s: not a regular file of at most %zu bytes", path, max_size);
    close(fd);
    errno = EFBIG;
    return -1;
  }
  size_t want = (size_t)st.st_size;
  char *buf = malloc(want ? want : 1);
  size_t got = 0;
  while (buf && got < want) {
    ssize_t r = read(fd, buf + got, want - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += (size_t)r;
  }
  close(fd);
  if (!buf || got != want) {
    free(buf);
    if (why) snprintf(why, 256, "%s: short read (%zu of %zu bytes)", path, got, want);
    errno = EIO;
    return -1;
  }
  *data = buf;
  *size = want;
  return 0;
}

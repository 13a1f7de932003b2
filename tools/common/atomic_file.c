#define _POSIX_C_SOURCE 200809L
#include "atomic_file.h"

#include <dirent.h>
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

void (*atomic_file_test_hook)(const char *step) = NULL;

/* A crash point: the tests stop the process here (atomic_file.h). */
static void reached(const char *step) {
  if (atomic_file_test_hook) atomic_file_test_hook(step);
}

/* A fresh name PATH.tmpXXXXXX: created by mkstemp (fd returned), or, with
 * keep_fd 0, reserved and removed again so that link() can take it. */
static int temp_name(const char *path, char *tmp, size_t cap, int keep_fd) {
  snprintf(tmp, cap, "%s.tmpXXXXXX", path);
  int fd = mkstemp(tmp);
  if (fd < 0 || keep_fd) return fd;
  close(fd);
  unlink(tmp);
  return 0;
}

int atomic_file_write(const char *path, const void *data, size_t size, char *why) {
  size_t n = strlen(path);
  char *tmp = malloc(n + 16), *prev = malloc(n + 8), *prev_tmp = malloc(n + 16);
  int rc = -1;
  if (!tmp || !prev || !prev_tmp) {
    errno = ENOMEM;
    fail(why, "cannot save", path);
    goto out;
  }
  snprintf(prev, n + 8, "%s.prev", path);
  int fd = temp_name(path, tmp, n + 16, 1);
  if (fd < 0) {
    fail(why, "cannot create a temporary file beside", path);
    goto out;
  }
  if (write_all(fd, data, size) != 0) {
    fail(why, "cannot write", tmp);
    close(fd);
    unlink(tmp);
    goto out;
  }
  reached("written");
  if (fsync(fd) != 0) {
    fail(why, "cannot write", tmp);
    close(fd);
    unlink(tmp);
    goto out;
  }
  reached("synced");
  if (close(fd) != 0) {
    fail(why, "cannot close", tmp);
    unlink(tmp);
    goto out;
  }
  /* The current file becomes PATH.prev by a hard link under a temporary
   * name renamed over the old .prev: PATH and a complete .prev exist at
   * every instant (unlinking .prev first left none after a crash there). */
  if (access(path, F_OK) == 0) {
    if (temp_name(path, prev_tmp, n + 16, 0) != 0 || link(path, prev_tmp) != 0) {
      fail(why, "cannot keep the previous", path);
      unlink(tmp);
      goto out;
    }
    reached("linked");
    if (rename(prev_tmp, prev) != 0) {
      fail(why, "cannot keep the previous", path);
      unlink(prev_tmp);
      unlink(tmp);
      goto out;
    }
    unlink(prev_tmp); /* rename() leaves both names when they already were one file */
    reached("kept");
  }
  if (rename(tmp, path) != 0) {
    fail(why, "cannot replace", path);
    unlink(tmp);
    goto out;
  }
  reached("renamed");
  if (fsync_dir_of(path) != 0) {
    fail(why, "cannot sync the folder of", path);
    goto out;
  }
  rc = 0;
out:
  free(tmp);
  free(prev);
  free(prev_tmp);
  return rc;
}

int atomic_file_clean(const char *path, char *why) {
  char *copy = strdup(path), *copy2 = strdup(path);
  if (!copy || !copy2) {
    free(copy);
    free(copy2);
    errno = ENOMEM;
    return fail(why, "cannot clean beside", path);
  }
  const char *folder = dirname(copy), *base = basename(copy2);
  size_t base_len = strlen(base);
  int removed = 0;
  DIR *d = opendir(folder);
  if (!d) {
    fail(why, "cannot list the folder of", path);
    removed = -1;
  }
  for (struct dirent *e; d && (e = readdir(d));) {
    /* exactly BASE.tmp + mkstemp's 6 characters: nothing else is ours */
    if (strncmp(e->d_name, base, base_len) || strncmp(e->d_name + base_len, ".tmp", 4) ||
        strlen(e->d_name) != base_len + 10)
      continue;
    char full[4096];
    snprintf(full, sizeof full, "%s/%s", folder, e->d_name);
    if (unlink(full) == 0) removed++;
  }
  if (d) closedir(d);
  free(copy);
  free(copy2);
  return removed;
}

int atomic_file_read(const char *path, size_t max_size, void **data, size_t *size, char *why) {
  *data = NULL;
  *size = 0;
  /* O_NONBLOCK: a FIFO in the file's place must not block the open; it is
   * refused below like anything that is not a regular file */
  int fd = open(path, O_RDONLY | O_NONBLOCK);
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
  int flags = fcntl(fd, F_GETFL);
  if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    fail(why, "cannot read", path);
    close(fd);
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

/* newlib's system calls on semihosting, so that test programs written for a
 * host (stdio, fopen) run unchanged on the board. Test harness only: lib/
 * never calls any of these (scripts/cross-check.sh). */
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "semihost.h"

/* Descriptors 0-2 are the console; others are semihosting handles + 3.
 * Semihosting cannot tell a file position (ftell, SEEK_CUR): it is kept here. */
enum { FD_BASE = 3, FD_MAX = 16 };
static int position[FD_MAX];

static intptr_t console(int fd) {
  static intptr_t handle[3] = {-1, -1, -1};
  if (handle[fd] < 0) {
    /* ":tt" opened for reading is stdin, for writing ("w" = 4) stdout and
     * ("a" = 8) stderr. */
    static const int mode[3] = {0, 4, 8};
    const uintptr_t block[3] = {(uintptr_t)":tt", (uintptr_t)mode[fd], 3};
    handle[fd] = semihost_call(SEMIHOST_SYS_OPEN, block);
  }
  return handle[fd];
}

static intptr_t handle_of(int fd) { return fd < FD_BASE ? console(fd) : fd - FD_BASE; }

int _open(const char *path, int flags, ...);
int _open(const char *path, int flags, ...) {
  /* fopen's O_ flags to the semihosting modes "r", "r+", "w", "w+", "a", "a+" (binary: +1). */
  int acc = flags & 3, mode = 0;
  if (flags & O_APPEND)
    mode = acc == 2 ? 10 : 8;
  else if (flags & O_CREAT)
    mode = acc == 2 ? 6 : 4;
  else
    mode = acc == 2 ? 2 : 0;
  const uintptr_t block[3] = {(uintptr_t)path, (uintptr_t)(mode + 1), strlen(path)};
  intptr_t h = semihost_call(SEMIHOST_SYS_OPEN, block);
  if (h < 0) {
    errno = ENOENT;
    return -1;
  }
  if (h + FD_BASE >= FD_MAX) {
    const uintptr_t cb[1] = {(uintptr_t)h};
    (void)semihost_call(SEMIHOST_SYS_CLOSE, cb);
    errno = EMFILE;
    return -1;
  }
  position[h + FD_BASE] = 0;
  return (int)h + FD_BASE;
}

int _close(int fd);
int _close(int fd) {
  if (fd < FD_BASE) return 0;
  const uintptr_t block[1] = {(uintptr_t)handle_of(fd)};
  return semihost_call(SEMIHOST_SYS_CLOSE, block) == 0 ? 0 : -1;
}

/* SYS_WRITE and SYS_READ return the bytes *not* transferred. */
int _write(int fd, const void *buf, size_t n);
int _write(int fd, const void *buf, size_t n) {
  const uintptr_t block[3] = {(uintptr_t)handle_of(fd), (uintptr_t)buf, n};
  int done = (int)(n - (size_t)semihost_call(SEMIHOST_SYS_WRITE, block));
  position[fd] += done;
  return done;
}

int _read(int fd, void *buf, size_t n);
int _read(int fd, void *buf, size_t n) {
  const uintptr_t block[3] = {(uintptr_t)handle_of(fd), (uintptr_t)buf, n};
  intptr_t left = semihost_call(SEMIHOST_SYS_READ, block);
  if (left < 0) return -1;
  position[fd] += (int)(n - (size_t)left);
  return (int)(n - (size_t)left);
}

int _lseek(int fd, int off, int whence);
int _lseek(int fd, int off, int whence) {
  uintptr_t h = (uintptr_t)handle_of(fd);
  if (fd < FD_BASE) return 0;
  if (whence == SEEK_END) {
    const uintptr_t lb[1] = {h};
    off += (int)semihost_call(SEMIHOST_SYS_FLEN, lb);
  } else if (whence == SEEK_CUR) {
    off += position[fd];
  }
  const uintptr_t block[2] = {h, (uintptr_t)off};
  if (semihost_call(SEMIHOST_SYS_SEEK, block) != 0) return -1;
  position[fd] = off;
  return off;
}

int _isatty(int fd);
int _isatty(int fd) { return fd < FD_BASE; }

int _fstat(int fd, struct stat *st);
int _fstat(int fd, struct stat *st) {
  memset(st, 0, sizeof *st);
  st->st_mode = fd < FD_BASE ? S_IFCHR : S_IFREG;
  return 0;
}

/* The heap: from the end of .bss (and of the stack reserve, when that is in
 * RAM) to the end of RAM (cross/board/sections.ld). */
void *_sbrk(ptrdiff_t incr);
void *_sbrk(ptrdiff_t incr) {
  extern uint8_t __heap_start[], __heap_end[];
  static uint8_t *brk = __heap_start;
  if (incr > __heap_end - brk) {
    errno = ENOMEM;
    return (void *)-1;
  }
  uint8_t *old = brk;
  brk += incr;
  return old;
}

void _exit(int status);
void _exit(int status) { semihost_exit(status); }

int _kill(int pid, int sig);
int _kill(int pid, int sig) {
  (void)pid;
  semihost_exit(128 + sig);
}

int _getpid(void);
int _getpid(void) { return 1; }

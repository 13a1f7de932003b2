#include "lcm_url.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int refuse(char *err, size_t n, const char *fmt, ...) {
  if (err && n) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
  }
  return -1;
}

/* Whole-string decimal integer in [lo, hi]. */
static bool parse_int(const char *s, long long lo, long long hi, long long *out) {
  if (!*s) return false;
  char *end;
  errno = 0;
  long long v = strtoll(s, &end, 10);
  if (errno || *end || v < lo || v > hi) return false;
  *out = v;
  return true;
}

static bool parse_udpm_target(const char *t, char *err, size_t n, int *status) {
  unsigned a[4];
  char rest[32];
  int got = 0, pos = 0;
  *status = 0;
  if (!*t) return true; /* lcm's default group and port */
  got = sscanf(t, "%3u.%3u.%3u.%3u%n", &a[0], &a[1], &a[2], &a[3], &pos);
  if (got != 4 || a[0] > 255 || a[1] > 255 || a[2] > 255 || a[3] > 255) {
    *status = refuse(err, n, "udpm address '%s' is not A.B.C.D", t);
    return false;
  }
  if (a[0] < 224 || a[0] > 239) {
    *status = refuse(err, n, "udpm address '%s' is not a multicast group (224.0.0.0/4)", t);
    return false;
  }
  const char *p = t + pos;
  if (*p == ':') {
    long long port;
    snprintf(rest, sizeof rest, "%s", p + 1);
    if (strlen(p + 1) >= sizeof rest || !parse_int(rest, 1, 65535, &port)) {
      *status = refuse(err, n, "udpm port '%s' is not 1..65535", p + 1);
      return false;
    }
  } else if (*p) {
    *status = refuse(err, n, "udpm address '%s' has trailing characters", t);
    return false;
  }
  return true;
}

int idra_lcm_url_check(const char *url, bool allow_network, char *err, size_t err_size) {
  if (err && err_size) err[0] = 0;
  if (!url || !*url) return refuse(err, err_size, "empty LCM URL");
  char buf[1024];
  if (strlen(url) >= sizeof buf) return refuse(err, err_size, "LCM URL too long");
  strcpy(buf, url);
  char *sep = strstr(buf, "://");
  if (!sep) return refuse(err, err_size, "LCM URL '%s' has no provider:// part", url);
  *sep = 0;
  const char *provider = buf;
  char *target = sep + 3, *query = strchr(target, '?');
  if (query) *query++ = 0;
  enum { UDPM, MEMQ, FILEP } kind;
  if (strcmp(provider, "udpm") == 0) kind = UDPM;
  else if (strcmp(provider, "memq") == 0) kind = MEMQ;
  else if (strcmp(provider, "file") == 0) kind = FILEP;
  else return refuse(err, err_size, "LCM provider '%s' not supported (udpm, memq, file)", provider);

  if (kind == UDPM) {
    int status;
    if (!parse_udpm_target(target, err, err_size, &status)) return status;
  } else if (kind == MEMQ && *target) {
    return refuse(err, err_size, "memq:// takes no address ('%s')", target);
  } else if (kind == FILEP && !*target) {
    return refuse(err, err_size, "file:// needs a path");
  }
  if (query && !*query) return refuse(err, err_size, "empty option list after '?'");
  static const char *const udpm_opts[] = {"ttl", "recv_buf_size", NULL};
  static const char *const file_opts[] = {"mode", "speed", "start_timestamp", NULL};
  const char *const *known = kind == UDPM ? udpm_opts : kind == FILEP ? file_opts : NULL;
  unsigned seen = 0;
  long long ttl = 0;
  for (char *opt = query; opt;) {
    char *next = strchr(opt, '&');
    if (next) *next++ = 0;
    char *eq = strchr(opt, '=');
    if (!eq || eq == opt) return refuse(err, err_size, "LCM URL option '%s' is not name=value", opt);
    *eq = 0;
    const char *name = opt, *value = eq + 1;
    int idx = -1;
    for (int i = 0; known && known[i]; i++)
      if (strcmp(known[i], name) == 0) idx = i;
    if (idx < 0) return refuse(err, err_size, "unknown LCM URL option '%s' for %s://", name, provider);
    if (seen & (1u << idx)) return refuse(err, err_size, "LCM URL option '%s' given twice", name);
    seen |= 1u << idx;
    long long v;
    if (kind == UDPM && idx == 0) {
      if (!parse_int(value, 0, 255, &ttl)) return refuse(err, err_size, "ttl '%s' is not 0..255", value);
    } else if (kind == UDPM && idx == 1) {
      if (!parse_int(value, 1, 1LL << 30, &v)) return refuse(err, err_size, "recv_buf_size '%s' is not a byte count", value);
    } else if (kind == FILEP && idx == 0) {
      if (strcmp(value, "r") && strcmp(value, "w") && strcmp(value, "a"))
        return refuse(err, err_size, "file mode '%s' is not r, w or a", value);
    } else if (kind == FILEP && idx == 1) {
      char *end;
      errno = 0;
      double s = strtod(value, &end);
      if (!*value || *end || errno || !(s >= 0)) return refuse(err, err_size, "speed '%s' is not a number >= 0", value);
    } else if (kind == FILEP && idx == 2) {
      if (!parse_int(value, 0, 1LL << 62, &v)) return refuse(err, err_size, "start_timestamp '%s' is not a time", value);
    }
    opt = next;
  }
  if (ttl > 0 && !allow_network)
    return refuse(err, err_size, "ttl=%lld would let packets leave this host: refused without --allow-network", ttl);
  return 0;
}

#include "ini_values.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* The entry, or NULL (recording "missing" when required). */
static ini_entry *take(ini_section *s, const char *key, ini_presence p, ini_errors *errs) {
  ini_entry *e = ini_section_take(s, key);
  if (!e && p == INI_REQUIRED) ini_errorf(errs, s->file, s->line, s, key, "missing (required)");
  return e;
}

static int parse_real(const char *text, double *v) {
  char *end;
  errno = 0;
  *v = strtod(text, &end);
  return end != text && *end == '\0' && errno == 0 && isfinite(*v) ? 0 : -1;
}

int ini_get_real(ini_section *s, const char *key, ini_presence p, double lo, double hi, double *out, ini_errors *errs) {
  ini_entry *e = take(s, key, p, errs);
  if (!e) return p == INI_REQUIRED ? -1 : 0;
  double v;
  if (parse_real(e->value, &v) != 0) {
    ini_errorf(errs, e->file, e->line, s, key, "'%s' is not a number", e->value);
    return -1;
  }
  if (v < lo || v > hi) {
    ini_errorf(errs, e->file, e->line, s, key, "%g is out of range [%g, %g]", v, lo, hi);
    return -1;
  }
  *out = v;
  return 0;
}

int ini_get_int(ini_section *s, const char *key, ini_presence p, long lo, long hi, long *out, ini_errors *errs) {
  ini_entry *e = take(s, key, p, errs);
  if (!e) return p == INI_REQUIRED ? -1 : 0;
  char *end;
  errno = 0;
  long v = strtol(e->value, &end, 10);
  if (end == e->value || *end != '\0' || errno) {
    ini_errorf(errs, e->file, e->line, s, key, "'%s' is not an integer", e->value);
    return -1;
  }
  if (v < lo || v > hi) {
    ini_errorf(errs, e->file, e->line, s, key, "%ld is out of range [%ld, %ld]", v, lo, hi);
    return -1;
  }
  *out = v;
  return 0;
}

int ini_get_uint32(ini_section *s, const char *key, ini_presence p, uint32_t lo, uint32_t hi, uint32_t *out,
                   ini_errors *errs) {
  long v = (long)*out;
  int rc = ini_get_int(s, key, p, (long)lo, (long)hi, &v, errs);
  if (rc == 0) *out = (uint32_t)v;
  return rc;
}

int ini_get_bool(ini_section *s, const char *key, ini_presence p, int *out, ini_errors *errs) {
  static const char *const yes[] = {"true", "yes", "on", "1", NULL};
  static const char *const no[] = {"false", "no", "off", "0", NULL};
  ini_entry *e = take(s, key, p, errs);
  if (!e) return p == INI_REQUIRED ? -1 : 0;
  for (int i = 0; yes[i]; i++)
    if (!strcasecmp(e->value, yes[i])) return *out = 1, 0;
  for (int i = 0; no[i]; i++)
    if (!strcasecmp(e->value, no[i])) return *out = 0, 0;
  ini_errorf(errs, e->file, e->line, s, key, "'%s' is not a boolean (true/false)", e->value);
  return -1;
}

int ini_get_string(ini_section *s, const char *key, ini_presence p, const char **out, ini_errors *errs) {
  ini_entry *e = take(s, key, p, errs);
  if (!e) return p == INI_REQUIRED ? -1 : 0;
  if (e->value[0] == '\0') {
    ini_errorf(errs, e->file, e->line, s, key, "empty value");
    return -1;
  }
  *out = e->value;
  return 0;
}

int ini_get_enum(ini_section *s, const char *key, ini_presence p, const char *const *choices, int *out,
                 ini_errors *errs) {
  ini_entry *e = take(s, key, p, errs);
  if (!e) return p == INI_REQUIRED ? -1 : 0;
  char list[256] = "";
  for (int i = 0; choices[i]; i++) {
    if (!strcmp(e->value, choices[i])) return *out = i, 0;
    if (strlen(list) + strlen(choices[i]) + 3 < sizeof list) {
      if (i) strcat(list, ", ");
      strcat(list, choices[i]);
    }
  }
  ini_errorf(errs, e->file, e->line, s, key, "'%s' is not one of: %s", e->value, list);
  return -1;
}

int ini_get_real_list(ini_section *s, const char *key, ini_presence p, double *out, int max, int *count,
                      ini_errors *errs) {
  ini_entry *e = take(s, key, p, errs);
  if (!e) return p == INI_REQUIRED ? -1 : 0;
  int n = 0;
  const char *c = e->value;
  while (*c) {
    while (*c == ' ' || *c == '\t' || *c == ',') c++;
    if (!*c) break;
    char item[64];
    size_t len = strcspn(c, " \t,");
    if (len >= sizeof item || n >= max) {
      ini_errorf(errs, e->file, e->line, s, key, n >= max ? "more than %d values" : "value too long", max);
      return -1;
    }
    memcpy(item, c, len);
    item[len] = '\0';
    if (parse_real(item, &out[n]) != 0) {
      ini_errorf(errs, e->file, e->line, s, key, "'%s' is not a number", item);
      return -1;
    }
    n++;
    c += len;
  }
  *count = n;
  return 0;
}

int ini_split_words(const char *text, char *out, size_t cap, int max, const char **bad, size_t *bad_len) {
  int n = 0;
  for (const char *c = text ? text : ""; *c;) {
    while (*c == ' ' || *c == '\t' || *c == ',') c++;
    if (!*c) break;
    size_t len = strcspn(c, " \t,");
    if (n == max) return -1;
    if (len >= cap) {
      if (bad) *bad = c;
      if (bad_len) *bad_len = len;
      return -2;
    }
    memcpy(out + (size_t)n * cap, c, len);
    out[(size_t)n * cap + len] = '\0';
    n++;
    c += len;
  }
  return n;
}

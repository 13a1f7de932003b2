/* Typed values of an INI document: each getter takes the key from its
 * section (so ini_doc_report_unused can flag the rest), converts and
 * range-checks it, and on a bad value records `file:line: [section] key:
 * what is wrong` and leaves *out at its default. A missing key keeps the
 * default unless the getter is asked to require it.
 * Every getter returns 0 when *out holds a valid value, -1 otherwise. */
#ifndef IDRA_TOOLS_INI_VALUES_H
#define IDRA_TOOLS_INI_VALUES_H

#include <stdint.h>

#include "ini_doc.h"

/* Whether a missing key is an error. */
typedef enum ini_presence { INI_OPTIONAL = 0, INI_REQUIRED = 1 } ini_presence;

int ini_get_real(ini_section *s, const char *key, ini_presence p, double lo, double hi, double *out, ini_errors *errs);
int ini_get_int(ini_section *s, const char *key, ini_presence p, long lo, long hi, long *out, ini_errors *errs);
int ini_get_uint32(ini_section *s, const char *key, ini_presence p, uint32_t lo, uint32_t hi, uint32_t *out,
                   ini_errors *errs);
int ini_get_bool(ini_section *s, const char *key, ini_presence p, int *out, ini_errors *errs);
/* *out points into the document (valid until ini_doc_free). */
int ini_get_string(ini_section *s, const char *key, ini_presence p, const char **out, ini_errors *errs);
/* One of choices (NULL-terminated); *out is the index. */
int ini_get_enum(ini_section *s, const char *key, ini_presence p, const char *const *choices, int *out,
                 ini_errors *errs);
/* A comma- or space-separated list of reals, at most max of them; *count gets their number. */
int ini_get_real_list(ini_section *s, const char *key, ini_presence p, double *out, int max, int *count,
                      ini_errors *errs);

/* Splits a list "a b, c" (spaces, tabs, commas) into at most max words of
 * at most cap - 1 characters each, word i at out + i * cap. Returns the
 * count; -1 when there are more than max words, -2 when one is longer
 * (*bad, *bad_len: where and how long; both may be NULL). */
int ini_split_words(const char *text, char *out, size_t cap, int max, const char **bad, size_t *bad_len);

#endif

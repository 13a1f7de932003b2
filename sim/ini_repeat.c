#include "ini_repeat.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The whole file as a NUL-terminated string (malloc'd), or NULL; *too_big
 * when it holds more than INI_MAX_BYTES (a device such as /dev/zero). */
static char *read_all(const char *path, int *too_big) {
  *too_big = 0;
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  size_t n = 0, cap = 4096;
  char *text = malloc(cap);
  while (text) {
    n += fread(text + n, 1, cap - 1 - n, f);
    if (n < cap - 1) break;
    if (n > INI_MAX_BYTES) {
      *too_big = 1;
      free(text);
      text = NULL;
      break;
    }
    char *bigger = realloc(text, cap *= 2);
    if (!bigger) free(text);
    text = bigger;
  }
  if (text && ferror(f)) free(text), text = NULL;
  fclose(f);
  if (text) text[n] = '\0';
  return text;
}

/* ini_doc's word characters (kind and name of a section header). */
static int is_word_char(int c) { return isalnum(c) || c == '_' || c == '-' || c == '.' || c == '/'; }

/* What the physical line at s (line number line) is, read the way ini_doc
 * reads headers: 0 not a section header, 1 a header of another kind, 2 a
 * header of one of kinds. */
static int header_kind(const char *s, int line, const char *const *kinds) {
  if (line == 1 && !strncmp(s, "\xEF\xBB\xBF", 3)) s += 3;
  while (*s != '\n' && isspace((unsigned char)*s)) s++;
  if (*s++ != '[') return 0;
  while (*s != '\n' && isspace((unsigned char)*s)) s++;
  size_t len = 0;
  while (is_word_char((unsigned char)s[len])) len++;
  for (int k = 0; kinds[k]; k++)
    if (strlen(kinds[k]) == len && !strncmp(s, kinds[k], len)) return 2;
  return 1;
}

/* Appends n bytes of s (or n newlines when s is NULL) to buf at *len. */
static void put(char *buf, size_t *len, const char *s, size_t n) {
  if (s) memcpy(buf + *len, s, n);
  else memset(buf + *len, '\n', n);
  *len += n;
}

/* Adds a piece: the text from..end, which starts at line first, padded with
 * first - 1 empty lines so that ini_doc counts the file's line numbers. */
static int load_piece(ini_repeat *r, const char *path, const char *from, const char *end, int first, ini_errors *errs) {
  size_t cap = (size_t)(first - 1) + (size_t)(end - from) + 1, len = 0;
  char *buf = malloc(cap);
  ini_doc *grown = realloc(r->pieces, (r->n_pieces + 1) * sizeof *r->pieces);
  if (!buf || !grown) {
    free(buf);
    if (grown) r->pieces = grown;
    ini_errorf(errs, path, 0, NULL, NULL, "out of memory");
    return -1;
  }
  r->pieces = grown;
  ini_doc *d = &r->pieces[r->n_pieces++];
  memset(d, 0, sizeof *d);
  put(buf, &len, NULL, (size_t)(first - 1));
  put(buf, &len, from, (size_t)(end - from));
  buf[len] = '\0';
  int rc = ini_doc_load_string(d, path, buf, errs);
  free(buf);
  return rc;
}

int ini_repeat_load(ini_repeat *r, const char *path, const char *const *kinds, ini_errors *errs) {
  memset(r, 0, sizeof *r);
  int too_big;
  char *text = read_all(path, &too_big);
  if (!text) {
    if (too_big) ini_errorf(errs, path, 0, NULL, NULL, "more than %d bytes: not a scene file", INI_MAX_BYTES);
    else ini_errorf(errs, path, 0, NULL, NULL, "cannot read the file");
    return -1;
  }
  /* The main text: the file with the lines of repeated sections emptied. */
  size_t size = strlen(text), len = 0;
  char *main_text = malloc(size + 1);
  if (!main_text) {
    free(text);
    ini_errorf(errs, path, 0, NULL, NULL, "out of memory");
    return -1;
  }
  int rc = 0, line = 1, piece_line = 0; /* piece_line: first line of the open piece, 0 = none */
  const char *piece = NULL;
  for (const char *s = text; *s;) {
    const char *nl = strchr(s, '\n');
    const char *next = nl ? nl + 1 : s + strlen(s);
    /* Any header ends the open piece; a repeatable one opens the next. */
    int kind = header_kind(s, line, kinds);
    if (kind && piece) {
      if (load_piece(r, path, piece, s, piece_line, errs)) rc = -1;
      piece = NULL;
    }
    if (kind == 2) piece = s, piece_line = line;
    if (piece) put(main_text, &len, NULL, 1);
    else put(main_text, &len, s, (size_t)(next - s));
    s = next;
    line++;
  }
  if (piece && load_piece(r, path, piece, text + size, piece_line, errs)) rc = -1;
  main_text[len] = '\0';
  if (ini_doc_load_string(&r->main, path, main_text, errs)) rc = -1;
  free(main_text);
  free(text);
  return rc;
}

ini_section *ini_repeat_nth(ini_repeat *r, const char *kind, size_t i) {
  for (size_t p = 0; p < r->n_pieces; p++) {
    ini_section *s = ini_doc_nth(&r->pieces[p], kind, 0);
    if (s && i-- == 0) return s;
  }
  return NULL;
}

void ini_repeat_report_unused(const ini_repeat *r, ini_errors *errs) {
  ini_doc_report_unused(&r->main, errs);
  for (size_t p = 0; p < r->n_pieces; p++) ini_doc_report_unused(&r->pieces[p], errs);
}

void ini_repeat_free(ini_repeat *r) {
  ini_doc_free(&r->main);
  for (size_t p = 0; p < r->n_pieces; p++) ini_doc_free(&r->pieces[p]);
  free(r->pieces);
  memset(r, 0, sizeof *r);
}

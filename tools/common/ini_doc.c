#define _POSIX_C_SOURCE 200809L
#include "ini_doc.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Debian's libinih is built with INI_HANDLER_LINENO=1 (NOTES.md); match its
 * ABI. The line number inih passes is not used: our reader counts. */
#define INI_HANDLER_LINENO 1
#include <ini.h>

static void *xrealloc(void *p, size_t n) {
  void *q = realloc(p, n ? n : 1);
  if (!q) {
    fputs("out of memory\n", stderr);
    exit(70);
  }
  return q;
}

static char *xstrdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = xrealloc(NULL, n);
  memcpy(d, s, n);
  return d;
}

void ini_errorf(ini_errors *errs, const char *file, int line, const ini_section *section, const char *key,
                const char *fmt, ...) {
  char msg[512], where[256] = "", sect[160] = "";
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (line > 0) snprintf(where, sizeof where, "%s:%d:", file ? file : "?", line);
  else snprintf(where, sizeof where, "%s:", file ? file : "?");
  if (section) snprintf(sect, sizeof sect, " [%s%s%s]", section->kind, section->name[0] ? " " : "", section->name);
  size_t n = strlen(where) + strlen(sect) + (key ? strlen(key) + 2 : 0) + strlen(msg) + 4;
  char *out = xrealloc(NULL, n);
  snprintf(out, n, "%s%s %s%s%s", where, sect, key ? key : "", key ? ": " : "", msg);
  if (errs->count == errs->cap) {
    errs->cap = errs->cap ? 2 * errs->cap : 16;
    errs->lines = xrealloc(errs->lines, errs->cap * sizeof *errs->lines);
  }
  errs->lines[errs->count++] = out;
}

/* ---- the counting reader ---- */

typedef struct reader_state {
  FILE *fp;          /* either a file ... */
  const char *text;  /* ... or a string */
  const char *file;  /* name for diagnostics (owned by the document) */
  int line;          /* physical line last handed to inih */
  ini_doc *doc;
  ini_errors *errs;
  ini_section *current; /* the section lines now belong to */
  int skipping;         /* after a refused header: its keys are dropped quietly */
  char *raw;            /* the physical line being read */
  size_t raw_cap;
  size_t bytes;         /* read so far: a file past INI_MAX_BYTES is refused (a device, not a config) */
  int too_big;
} reader_state;

/* Reads one physical line (without its newline); returns its length or -1 at
 * EOF. At most INI_MAX_LINE characters of it are kept (the length says how
 * long it was), and past INI_MAX_BYTES in all it stops as at EOF with
 * too_big set: /dev/zero or /dev/urandom as a file must not run forever. */
static long read_physical(reader_state *st) {
  size_t n = 0, kept = 0;
  int c, any = 0;
  for (;;) {
    if (st->bytes >= INI_MAX_BYTES) {
      st->too_big = 1;
      return -1;
    }
    if (st->fp) {
      c = fgetc(st->fp);
    } else {
      c = *st->text ? (unsigned char)*st->text++ : EOF;
    }
    if (c == EOF) break;
    st->bytes++;
    any = 1;
    if (c == '\n') break;
    n++;
    if (kept >= INI_MAX_LINE) continue;
    if (kept + 2 > st->raw_cap) {
      st->raw_cap = st->raw_cap ? 2 * st->raw_cap : 256;
      st->raw = xrealloc(st->raw, st->raw_cap);
    }
    st->raw[kept++] = (char)c;
  }
  if (!any) return -1;
  if (!st->raw) st->raw = xrealloc(NULL, st->raw_cap = 256);
  if (kept && kept == n && st->raw[kept - 1] == '\r') kept--, n--;
  st->raw[kept] = '\0';
  return (long)n;
}

static int is_word_char(int c) { return isalnum(c) || c == '_' || c == '-' || c == '.' || c == '/'; }

static char *trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

/* Cuts an inline comment: ';' or '#' at the start or after white space. */
static void cut_comment(char *s) {
  for (char *p = s; *p; p++)
    if ((*p == ';' || *p == '#') && (p == s || isspace((unsigned char)p[-1]))) {
      *p = '\0';
      return;
    }
}

static ini_section *add_section(reader_state *st, const char *kind, const char *name) {
  ini_doc *doc = st->doc;
  for (size_t i = 0; i < doc->n_sections; i++) {
    ini_section *s = &doc->sections[i];
    if (!strcmp(s->kind, kind) && !strcmp(s->name, name)) {
      ini_errorf(st->errs, st->file, st->line, s, NULL, "duplicate section (first at %s:%d)", s->file, s->line);
      return NULL;
    }
  }
  if (doc->n_sections == doc->cap_sections) {
    doc->cap_sections = doc->cap_sections ? 2 * doc->cap_sections : 16;
    doc->sections = xrealloc(doc->sections, doc->cap_sections * sizeof *doc->sections);
  }
  ini_section *s = &doc->sections[doc->n_sections++];
  memset(s, 0, sizeof *s);
  s->kind = xstrdup(kind);
  s->name = xstrdup(name);
  s->file = st->file;
  s->line = st->line;
  return s;
}

static ini_entry *find_entry(ini_section *s, const char *key) {
  for (size_t i = 0; i < s->n_entries; i++)
    if (!strcmp(s->entries[i].key, key)) return &s->entries[i];
  return NULL;
}

static void add_entry(ini_section *s, const char *key, const char *value, const char *file, int line) {
  if (s->n_entries == s->cap_entries) {
    s->cap_entries = s->cap_entries ? 2 * s->cap_entries : 8;
    s->entries = xrealloc(s->entries, s->cap_entries * sizeof *s->entries);
  }
  ini_entry *e = &s->entries[s->n_entries++];
  e->key = xstrdup(key);
  e->value = xstrdup(value);
  e->file = file;
  e->line = line;
  e->used = 0;
}

/* Checks a section header's inside: one or two words. */
static int parse_header(char *inside, char **kind, char **name) {
  inside = trim(inside);
  char *p = inside;
  while (is_word_char((unsigned char)*p)) p++;
  if (p == inside) return -1;
  char *kind_end = p;
  while (isspace((unsigned char)*p)) p++;
  char *n = p;
  while (is_word_char((unsigned char)*p)) p++;
  if (*p != '\0') return -1;
  *kind_end = '\0';
  *kind = inside;
  *name = n;
  return 0;
}

/* The ini_reader: hands inih one clean logical line per physical line, so
 * inih's own line count matches ours, and records every syntax error. */
static char *counting_reader(char *str, int num, void *stream) {
  reader_state *st = stream;
  long len = read_physical(st);
  if (len < 0) return NULL;
  st->line++;
  char *s = st->raw;
  if (st->line == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
    s += 3;
  strcpy(str, "\n"); /* what inih sees for anything we consume ourselves */
  if (len >= num - 2) {
    ini_errorf(st->errs, st->file, st->line, NULL, NULL, "line too long (%ld characters, at most %d)", len, num - 3);
    return str;
  }
  char *t = trim(s);
  if (*t == '\0' || *t == ';' || *t == '#') return str;
  if (*t == '[') {
    char *close = strchr(t, ']');
    char *kind, *name;
    if (!close) {
      ini_errorf(st->errs, st->file, st->line, NULL, NULL, "section header without ']'");
    } else {
      *close = '\0';
      char *rest = close + 1;
      cut_comment(rest);
      if (*trim(rest) != '\0' || parse_header(t + 1, &kind, &name) != 0)
        ini_errorf(st->errs, st->file, st->line, NULL, NULL, "bad section header: expected [kind] or [kind name]");
      else if ((st->current = add_section(st, kind, name)) != NULL) {
        st->skipping = 0;
        return str;
      }
    }
    /* A refused header still ends the previous section; its keys were
     * already reported with it. */
    st->current = NULL;
    st->skipping = 1;
    return str;
  }
  char *eq = strchr(t, '=');
  if (!eq) {
    ini_errorf(st->errs, st->file, st->line, NULL, NULL, "expected key = value");
    return str;
  }
  *eq = '\0';
  char *key = trim(t), *value = eq + 1;
  cut_comment(value);
  value = trim(value);
  for (char *k = key; *k; k++)
    if (!is_word_char((unsigned char)*k)) {
      ini_errorf(st->errs, st->file, st->line, st->current, NULL, "bad key name '%s'", key);
      return str;
    }
  if (*key == '\0') {
    ini_errorf(st->errs, st->file, st->line, st->current, NULL, "empty key");
    return str;
  }
  if (!st->current) {
    if (!st->skipping) ini_errorf(st->errs, st->file, st->line, NULL, key, "key before any section");
    return str;
  }
  ini_entry *dup = find_entry(st->current, key);
  if (dup) {
    ini_errorf(st->errs, st->file, st->line, st->current, key, "duplicate key (first at line %d)", dup->line);
    return str;
  }
  add_entry(st->current, key, value, st->file, st->line);
  return str;
}

/* Entries were stored by the reader; inih's callback only confirms them. */
static int handler(void *user, const char *section, const char *name, const char *value, int lineno) {
  (void)user;
  (void)section;
  (void)name;
  (void)value;
  (void)lineno;
  return 1;
}

/* prefix + name, kept for the document's lifetime (diagnostics point at it). */
static const char *keep_name(ini_doc *doc, const char *prefix, const char *name) {
  size_t n = strlen(prefix) + strlen(name) + 1;
  char *owned = xrealloc(NULL, n);
  snprintf(owned, n, "%s%s", prefix, name);
  doc->files = xrealloc(doc->files, (doc->n_files + 1) * sizeof *doc->files);
  doc->files[doc->n_files++] = owned;
  return owned;
}

static int load(ini_doc *doc, const char *name, FILE *fp, const char *text, ini_errors *errs) {
  const char *owned = keep_name(doc, "", name);
  reader_state st = {fp, text, owned, 0, doc, errs, NULL, 0, NULL, 0, 0, 0};
  int rc = ini_parse_stream(counting_reader, &st, handler, NULL);
  free(st.raw);
  if (st.too_big) {
    ini_errorf(errs, owned, st.line + 1, NULL, NULL, "more than %d bytes: not a configuration file", INI_MAX_BYTES);
    return -1;
  }
  if (rc > 0) ini_errorf(errs, owned, rc, NULL, NULL, "syntax error");
  return rc < 0 ? -1 : 0;
}

int ini_doc_load(ini_doc *doc, const char *path, ini_errors *errs) {
  FILE *fp = fopen(path, "r");
  if (!fp) {
    ini_errorf(errs, path, 0, NULL, NULL, "cannot read the file");
    return -1;
  }
  int rc = load(doc, path, fp, NULL, errs);
  fclose(fp);
  return rc;
}

int ini_doc_load_string(ini_doc *doc, const char *name, const char *text, ini_errors *errs) {
  return load(doc, name, NULL, text, errs);
}

ini_section *ini_doc_find(ini_doc *doc, const char *kind, const char *name) {
  for (size_t i = 0; i < doc->n_sections; i++)
    if (!strcmp(doc->sections[i].kind, kind) && !strcmp(doc->sections[i].name, name ? name : ""))
      return &doc->sections[i];
  return NULL;
}

const ini_entry *ini_doc_entry(const ini_doc *doc, const char *kind, const char *name, const char *key) {
  for (size_t i = 0; i < doc->n_sections; i++) {
    const ini_section *s = &doc->sections[i];
    if (strcmp(s->kind, kind) || strcmp(s->name, name ? name : "")) continue;
    for (size_t j = 0; j < s->n_entries; j++)
      if (!strcmp(s->entries[j].key, key)) return &s->entries[j];
  }
  return NULL;
}

ini_section *ini_doc_nth(ini_doc *doc, const char *kind, size_t i) {
  for (size_t j = 0; j < doc->n_sections; j++)
    if (!strcmp(doc->sections[j].kind, kind) && i-- == 0) return &doc->sections[j];
  return NULL;
}

static void remember_key(ini_section *s, const char *key) {
  for (size_t i = 0; i < s->n_asked; i++)
    if (!strcmp(s->asked[i], key)) return;
  if (s->n_asked == s->cap_asked) {
    s->cap_asked = s->cap_asked ? 2 * s->cap_asked : 16;
    s->asked = xrealloc(s->asked, s->cap_asked * sizeof *s->asked);
  }
  s->asked[s->n_asked++] = xstrdup(key);
}

ini_entry *ini_section_take(ini_section *s, const char *key) {
  remember_key(s, key);
  return ini_section_take_old(s, key);
}

ini_entry *ini_section_take_old(ini_section *s, const char *key) {
  s->used = 1;
  ini_entry *e = find_entry(s, key);
  if (e) e->used = 1;
  return e;
}

size_t ini_edit_distance(const char *a, const char *b, size_t limit) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > lb + limit || lb > la + limit) return limit + 1;
  if (lb >= 128) return limit + 1; /* keys are short; longer words are never close */
  size_t row[129];
  for (size_t j = 0; j <= lb; j++) row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0], best = row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t v = diag + (a[i - 1] != b[j - 1]);
      if (up + 1 < v) v = up + 1;
      if (row[j - 1] + 1 < v) v = row[j - 1] + 1;
      row[j] = v, diag = up;
      if (v < best) best = v;
    }
    if (best > limit) return limit + 1;
  }
  return row[lb] > limit ? limit + 1 : row[lb];
}

const char *ini_suggest(const char *word, const char *const *candidates, size_t n) {
  const char *found = NULL;
  for (size_t i = 0; i < n; i++) {
    if (ini_edit_distance(word, candidates[i], 2) > 2) continue;
    if (found && strcmp(found, candidates[i])) return NULL;
    found = candidates[i];
  }
  return found;
}

int ini_doc_override(ini_doc *doc, const char *assignment, ini_errors *errs) {
  return ini_doc_override_as(doc, assignment, assignment, errs);
}

int ini_doc_override_as(ini_doc *doc, const char *assignment, const char *given, ini_errors *errs) {
  char src[300];
  snprintf(src, sizeof src, "--set %s", given);
  const char *eq = strchr(assignment, '=');
  const char *dot = eq ? memchr(assignment, '.', (size_t)(eq - assignment)) : NULL;
  if (!eq || !dot) {
    ini_errorf(errs, src, 0, NULL, NULL, "expected section.key=value");
    return -1;
  }
  /* The key is after the last '.' before '=' (section names may hold dots). */
  const char *last_dot = dot;
  for (const char *p = dot; p < eq; p++)
    if (*p == '.') last_dot = p;
  char sect[256], key[256];
  size_t sl = (size_t)(last_dot - assignment), kl = (size_t)(eq - last_dot - 1);
  if (sl == 0 || kl == 0 || sl >= sizeof sect || kl >= sizeof key) {
    ini_errorf(errs, src, 0, NULL, NULL, "expected section.key=value");
    return -1;
  }
  memcpy(sect, assignment, sl);
  sect[sl] = '\0';
  memcpy(key, last_dot + 1, kl);
  key[kl] = '\0';
  char *colon = strchr(sect, ':');
  const char *name = "";
  if (colon) {
    *colon = '\0';
    name = colon + 1;
  }
  ini_section *s = ini_doc_find(doc, sect, name);
  if (!s) {
    ini_errorf(errs, src, 0, NULL, NULL, "no section [%s%s%s] in the file", sect, *name ? " " : "", name);
    return -1;
  }
  const char *from = keep_name(doc, "--set ", given);
  ini_entry *e = find_entry(s, key);
  if (e) {
    free(e->value);
    e->value = xstrdup(eq + 1);
    e->file = from;
    e->line = 0;
  } else {
    add_entry(s, key, eq + 1, from, 0);
  }
  return 0;
}

void ini_doc_report_unused(const ini_doc *doc, ini_errors *errs) {
  for (size_t i = 0; i < doc->n_sections; i++) {
    const ini_section *s = &doc->sections[i];
    if (!s->used) {
      ini_errorf(errs, s->file, s->line, s, NULL, "unknown section");
      continue;
    }
    for (size_t j = 0; j < s->n_entries; j++) {
      const ini_entry *e = &s->entries[j];
      if (e->used) continue;
      const char *near = ini_suggest(e->key, (const char *const *)s->asked, s->n_asked);
      if (near) ini_errorf(errs, e->file, e->line, s, e->key, "unknown key; did you mean '%s'?", near);
      else ini_errorf(errs, e->file, e->line, s, e->key, "unknown key");
    }
  }
}

void ini_errors_print(const ini_errors *errs, void *stream) {
  for (size_t i = 0; i < errs->count; i++) fprintf((FILE *)stream, "%s\n", errs->lines[i]);
}

void ini_doc_free(ini_doc *doc) {
  for (size_t i = 0; i < doc->n_sections; i++) {
    ini_section *s = &doc->sections[i];
    for (size_t j = 0; j < s->n_entries; j++) {
      free(s->entries[j].key);
      free(s->entries[j].value);
    }
    free(s->entries);
    for (size_t j = 0; j < s->n_asked; j++) free(s->asked[j]);
    free(s->asked);
    free(s->kind);
    free(s->name);
  }
  free(doc->sections);
  for (size_t i = 0; i < doc->n_files; i++) free(doc->files[i]);
  free(doc->files);
  memset(doc, 0, sizeof *doc);
}

void ini_errors_free(ini_errors *errs) {
  for (size_t i = 0; i < errs->count; i++) free(errs->lines[i]);
  free(errs->lines);
  memset(errs, 0, sizeof *errs);
}

/* INI files as documents: every section and key with the file and line it
 * came from, so that every later check can report `file:line: [section]
 * key: what is wrong`, and all of them, not just the first.
 *
 * Parsing goes through inih (Debian r55) with a reader of our own that counts
 * lines itself, refuses over-long lines (inih would silently split them),
 * and checks each line's syntax, because inih only reports its first error
 * and Debian's build options differ from its header (NOTES.md). Inline
 * comments start with " ;" or " #"; multi-line continuations are refused.
 *
 * Section headers are `[kind]` or `[kind name]` (e.g. `[module im1]`).
 * `--set` overrides (ini_doc_override) are applied to the document before
 * validation, so they are checked exactly like the file. */
#ifndef IDRA_TOOLS_INI_DOC_H
#define IDRA_TOOLS_INI_DOC_H

#include <stdarg.h>
#include <stddef.h>

/* A file longer than this is refused ("not a configuration file"): reading
 * stops there, so a device (/dev/zero, /dev/urandom) or an endless pipe ends
 * with file:line instead of running out of memory or forever. The largest
 * shipped file is a few KB. */
#define INI_MAX_BYTES (1 << 20)
/* Characters of one line kept; a longer line is reported too long anyway. */
#define INI_MAX_LINE 4096

/* One key = value line. */
typedef struct ini_entry {
  char *key;
  char *value;
  const char *file; /* file name, or for an override the `--set ARG` it came from (owned by the document) */
  int line;         /* 1-based; 0 for command-line overrides */
  int used;         /* set by ini_doc_take*: unused keys are reported as unknown */
} ini_entry;

/* One [kind name] section. */
typedef struct ini_section {
  char *kind;  /* first word of the header */
  char *name;  /* second word, "" if none */
  const char *file;
  int line;
  int used; /* set when a caller claims the section */
  ini_entry *entries;
  size_t n_entries, cap_entries;
  char **asked; /* every key a caller looked for (present or not): the "did you mean" candidates */
  size_t n_asked, cap_asked;
} ini_section;

/* The diagnostics collected while reading and validating. */
typedef struct ini_errors {
  char **lines;
  size_t count, cap;
} ini_errors;

/* A document: sections in file order, from one or more files. */
typedef struct ini_doc {
  ini_section *sections;
  size_t n_sections, cap_sections;
  char **files; /* names of the files read (owned) */
  size_t n_files;
} ini_doc;

/* Adds one formatted diagnostic "file:line: [section] key: message"; section
 * and key may be NULL. line 0 prints "file: ...". */
void ini_errorf(ini_errors *errs, const char *file, int line, const ini_section *section, const char *key,
                const char *fmt, ...) __attribute__((format(printf, 6, 7)));

/* Reads path into doc (appending); syntax errors go to errs. Returns 0 when
 * the file could be read (even with errors recorded), -1 when it could not. */
int ini_doc_load(ini_doc *doc, const char *path, ini_errors *errs);

/* Parses text as if it were the file `name` (for tests and embedded defaults). */
int ini_doc_load_string(ini_doc *doc, const char *name, const char *text, ini_errors *errs);

/* Applies `section.key=value` (section as "kind" or "kind name" written
 * "kind:name", e.g. "module:im1.gate=0.5"): replaces the key's value or adds
 * it. The entry's file becomes "--set ARG", so a later diagnostic about the
 * value names the argument it came from. Returns 0, or -1 with an error
 * recorded when the text is malformed or the section does not exist. */
int ini_doc_override(ini_doc *doc, const char *assignment, ini_errors *errs);

/* The same, with the diagnostics naming `--set GIVEN` (the argument as the
 * user wrote it, when assignment is a rewritten form of it). */
int ini_doc_override_as(ini_doc *doc, const char *assignment, const char *given, ini_errors *errs);

/* Sections of a kind, in order: iterate with i from 0 while the result is non-NULL. */
ini_section *ini_doc_nth(ini_doc *doc, const char *kind, size_t i);

/* The section [kind name] (name "" for [kind]), or NULL. */
ini_section *ini_doc_find(ini_doc *doc, const char *kind, const char *name);

/* The entry for key in section [kind name] (name "" for none), or NULL;
 * marks nothing: for diagnostics after validation (its file and line). */
const ini_entry *ini_doc_entry(const ini_doc *doc, const char *kind, const char *name, const char *key);

/* The entry for key in a section (marking it used), or NULL. The key is
 * remembered as one the section knows, present or not. */
ini_entry *ini_section_take(ini_section *s, const char *key);

/* The same for a key's deprecated old name: taken, but never suggested. */
ini_entry *ini_section_take_old(ini_section *s, const char *key);

/* Reports every section not marked used and every entry not taken, as
 * "unknown section" / "unknown key"; an unknown key gets "did you mean 'K'?"
 * when exactly one key the section was asked for is within edit distance 2.
 * Call after all takes. */
void ini_doc_report_unused(const ini_doc *doc, ini_errors *errs);

/* Prints every diagnostic, one per line, to the stream (a FILE *). */
void ini_errors_print(const ini_errors *errs, void *stream);

/* Levenshtein distance of a and b, stopping early above limit (returns limit + 1). */
size_t ini_edit_distance(const char *a, const char *b, size_t limit);

/* The one candidate within edit distance 2 of word, or NULL when none or several are. */
const char *ini_suggest(const char *word, const char *const *candidates, size_t n);

void ini_doc_free(ini_doc *doc);
void ini_errors_free(ini_errors *errs);

#endif

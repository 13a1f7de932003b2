/* INI files in which some section kinds repeat under the same header, as
 * scene files do ([shape A] once per shape, [phase] once per phase).
 *
 * ini_doc refuses a second section of the same kind and name, so the file
 * is cut at its section headers: each section of a repeatable kind becomes
 * a document of its own, everything else stays in the main document. Each
 * piece is padded with empty lines so that it keeps the file's line
 * numbers: every diagnostic is still ini_doc's / ini_values'
 * `file:line: [section] key: what is wrong`. (A candidate for ini_doc itself;
 * kept apart so that ini_doc's own files stay untouched.) */
#ifndef IDRA_SIM_INI_REPEAT_H
#define IDRA_SIM_INI_REPEAT_H

#include <stddef.h>

#include "ini_doc.h"

/* A file read as one main document plus one document per repeated section. */
typedef struct ini_repeat {
  ini_doc main;    /* sections of the other kinds, and anything before the first header */
  ini_doc *pieces; /* one per section of a repeatable kind, in file order (owned) */
  size_t n_pieces;
} ini_repeat;

/* Reads path into *r (zeroed first); kinds (NULL-terminated) are the
 * repeatable section kinds. Syntax errors go to errs. Returns 0 when the
 * file could be read (even with errors recorded), -1 when it could not. */
int ini_repeat_load(ini_repeat *r, const char *path, const char *const *kinds, ini_errors *errs);

/* The i-th section of a repeatable kind, in file order, or NULL. */
ini_section *ini_repeat_nth(ini_repeat *r, const char *kind, size_t i);

/* ini_doc_report_unused over the main document and every piece. */
void ini_repeat_report_unused(const ini_repeat *r, ini_errors *errs);

void ini_repeat_free(ini_repeat *r);

#endif

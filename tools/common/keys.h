/* Key tables: one row per INI key, naming the C field it parses into.
 *
 * A table describes one struct (a library *_params struct, or a host struct
 * of the daemon): each row gives the INI name, the field (offsetof and
 * sizeof, KEY_FIELD), its type, its range, the names of an enum's values,
 * the section kinds it applies to, an optional deprecated old name, and a
 * one-line description. The defaults are not in the rows: a table names the
 * function that fills a struct with them (the library's *_default_params()
 * or a preset), and the documentation reads them back from that struct.
 * The loader (keys_apply), `--set` (which edits the document before it),
 * `--check` (keys_print) and the README reference (keys_markdown) all read
 * the same rows, so a key is written once.
 *
 * Naming rule, INI to C: a key is its field's name; a field of an embedded
 * ica / kmeans / ontogenetic struct takes that struct's name as prefix
 * (kmeans_threshold is idra_im_params.kmeans.threshold). */
#ifndef IDRA_TOOLS_KEYS_H
#define IDRA_TOOLS_KEYS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "idra/scalar.h"
#include "ini_doc.h"

/* How a field is stored and written. */
typedef enum key_type {
  KEY_U16,    /* uint16_t, an integer */
  KEY_U32,    /* uint32_t, an integer */
  KEY_U64,    /* uint64_t, an integer (at most 2^53) */
  KEY_INT,    /* int, an integer */
  KEY_REAL,   /* double (host fields) */
  KEY_SCALAR, /* idra_s (Q16.16 or float by build), written as a real */
  KEY_FRAC32, /* uint32_t Q0.32 fraction (IDRA_ICA_FRAC), written as a real in [0, 1) */
  KEY_ENUM,   /* an enum (int-sized), written as one of its names */
  KEY_TEXT,   /* const char *: the value's text, owned by the document (names, lists) */
  KEY_CHARS,  /* char[size]: a copy of the value, 1..size-1 characters */
} key_type;

/* One name of an enum value; lists end with {NULL, 0}. */
typedef struct key_name {
  const char *name;
  int value;
} key_name;

/* Row flags. */
enum {
  KEY_REQUIRED = 1u << 0, /* missing is an error */
  KEY_EARLY = 1u << 1,    /* read by the caller before the defaults (kind, sensor, preset): keys_apply skips it */
};

/* One INI key. */
typedef struct key_def {
  const char *name;        /* INI key */
  size_t offset, size;     /* the field in the table's struct (KEY_FIELD) */
  key_type type;
  double lo, hi;           /* accepted range of numbers, both ends included */
  const key_name *names;   /* KEY_ENUM: the names of the values */
  unsigned kinds;          /* bit k set: applies to sections of kind k (the table's kind_names); 0 = all */
  unsigned flags;          /* KEY_REQUIRED, KEY_EARLY */
  const char *alias;       /* older name still read (reported as deprecated), or NULL */
  const char *doc;         /* what it is, units */
  const char *default_doc; /* the default in words when it depends on other keys, else NULL */
} key_def;

#define KEY_FIELD(T, f) offsetof(T, f), sizeof(((T *)0)->f)

/* The rows of one struct. */
typedef struct key_table {
  const char *section;         /* section kind, e.g. "module" */
  const char *title;           /* what the struct is, for the reference */
  const key_def *keys;
  size_t n_keys;
  size_t struct_size;
  void (*defaults)(void *base); /* fills a struct with the defaults (a nominal context for sizes) */
  const key_name *kind_names;  /* names of the section kinds (e.g. filter kinds), or NULL */
  unsigned kinds;              /* bit k set: the table applies to sections of kind k; 0 = all */
} key_table;

#define KEY_TABLE(sec, title, rows, T, defaults, kind_names, kinds) \
  { (sec), (title), (rows), sizeof(rows) / sizeof(rows)[0], sizeof(T), (defaults), (kind_names), (kinds) }

/* The value named name in names (0 found, -1 not). */
int key_name_value(const key_name *names, const char *name, int *value);
/* The name of value in names, or "?". */
const char *key_value_name(const key_name *names, int value);

/* The entry a row reads in s (its name, else its deprecated alias), or NULL. */
ini_entry *keys_find(const key_def *k, ini_section *s);

/* Reads every row of t that applies to a section of kind `kind` (-1: rows
 * for every kind) and is not KEY_EARLY from s into base, range-checked;
 * each problem is recorded as `file:line: [section] key: what is wrong`
 * (a row for other kinds given here: "only for ..."), use of an alias is
 * recorded in notes (may be NULL). Returns the number of problems. */
int keys_apply(const key_table *t, ini_section *s, void *base, int kind, ini_errors *errs, ini_errors *notes);

/* The row called name (not its alias), or NULL. */
const key_def *keys_row(const key_table *t, const char *name);

/* Reads the one row `name` of t from s into base (for KEY_EARLY rows):
 * 1 given and valid, 0 absent (an error if required), -1 invalid. */
int keys_read(const key_table *t, const char *name, ini_section *s, void *base, ini_errors *errs);

/* Parses one value for row k into base. 0, or -1 with the error recorded
 * against entry e of section s. */
int keys_parse(const key_def *k, const ini_entry *e, ini_section *s, void *base, ini_errors *errs);

/* Formats row k's value in base ("%g" for reals, the enum's name). */
void keys_format(const key_def *k, const void *base, char *buf, size_t n);

/* An idra_s as the shortest decimal that parses back to it. */
void keys_format_scalar(idra_s v, char *buf, size_t n);
/* A Q0.32 fraction (KEY_FRAC32) the same way. */
void keys_format_frac32(uint32_t v, char *buf, size_t n);

/* 1 when row k of t applies to sections of this kind (-1: any). */
int keys_applies(const key_table *t, const key_def *k, int kind);

/* Writes the reference of the tables as Markdown (one table per key_table:
 * key, values, default, meaning), the README's configuration reference. */
void keys_markdown(FILE *out, const key_table *const *tables, size_t n);

#endif

#include "keys.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "idra/ica.h"
#include "idra/scalar.h"

int key_name_value(const key_name *names, const char *name, int *value) {
  for (const key_name *n = names; n && n->name; n++)
    if (!strcmp(n->name, name)) return *value = n->value, 0;
  return -1;
}

const char *key_value_name(const key_name *names, int value) {
  for (const key_name *n = names; n && n->name; n++)
    if (n->value == value) return n->name;
  return "?";
}

int keys_applies(const key_table *t, const key_def *k, int kind) {
  unsigned m = k->kinds ? k->kinds : t->kinds;
  return kind < 0 || !m || (m >> kind & 1u);
}

ini_entry *keys_find(const key_def *k, ini_section *s) {
  ini_entry *e = ini_section_take(s, k->name);
  if (!e && k->alias) e = ini_section_take_old(s, k->alias);
  return e;
}

const key_def *keys_row(const key_table *t, const char *name) {
  for (size_t i = 0; i < t->n_keys; i++)
    if (!strcmp(t->keys[i].name, name)) return &t->keys[i];
  return NULL;
}


static void *field(void *base, const key_def *k) { return (char *)base + k->offset; }
static const void *cfield(const void *base, const key_def *k) { return (const char *)base + k->offset; }

static void names_list(const key_name *names, char *buf, size_t n, const char *sep) {
  buf[0] = '\0';
  for (const key_name *x = names; x && x->name; x++) {
    if (strlen(buf) + strlen(x->name) + strlen(sep) + 1 >= n) break;
    if (x != names) strcat(buf, sep);
    strcat(buf, x->name);
  }
}

int keys_parse(const key_def *k, const ini_entry *e, ini_section *s, void *base, ini_errors *errs) {
  const char *v = e->value;
  void *f = field(base, k);
  if (k->type == KEY_ENUM) {
    int x;
    if (key_name_value(k->names, v, &x) == 0) return memcpy(f, &x, sizeof x), 0;
    char list[256];
    names_list(k->names, list, sizeof list, ", ");
    ini_errorf(errs, e->file, e->line, s, e->key, "'%s' is not one of: %s", v, list);
    return -1;
  }
  if (k->type == KEY_TEXT || k->type == KEY_CHARS) {
    if (!*v) return ini_errorf(errs, e->file, e->line, s, e->key, "empty value"), -1;
    if (k->type == KEY_TEXT) return *(const char **)f = v, 0;
    if (strlen(v) >= k->size)
      return ini_errorf(errs, e->file, e->line, s, e->key, "longer than %zu characters", k->size - 1), -1;
    strcpy((char *)f, v);
    return 0;
  }
  char *end;
  errno = 0;
  double d = strtod(v, &end);
  int integral = k->type == KEY_U16 || k->type == KEY_U32 || k->type == KEY_U64 || k->type == KEY_INT;
  if (end == v || *end != '\0' || errno || !isfinite(d) || (integral && d != floor(d)))
    return ini_errorf(errs, e->file, e->line, s, e->key, "'%s' is not %s", v, integral ? "an integer" : "a number"), -1;
  if (d < k->lo || d > k->hi)
    return ini_errorf(errs, e->file, e->line, s, e->key, "%s is out of range [%g, %g]", v, k->lo, k->hi), -1;
  switch (k->type) {
  case KEY_U16: *(uint16_t *)f = (uint16_t)d; break;
  case KEY_U32: *(uint32_t *)f = (uint32_t)d; break;
  case KEY_U64: *(uint64_t *)f = (uint64_t)d; break;
  case KEY_INT: *(int *)f = (int)d; break;
  case KEY_REAL: *(double *)f = d; break;
  case KEY_SCALAR: *(idra_s *)f = idra_from_double(d); break;
  case KEY_FRAC32: *(uint32_t *)f = IDRA_ICA_FRAC(d); break;
  default: break;
  }
  return 0;
}

static const char *kinds_text(const key_table *t, unsigned kinds, char *buf, size_t n) {
  buf[0] = '\0';
  for (const key_name *x = t->kind_names; x && x->name; x++)
    if (kinds >> x->value & 1u) {
      if (strlen(buf) + strlen(x->name) + 3 >= n) break;
      if (buf[0]) strcat(buf, ", ");
      strcat(buf, x->name);
    }
  return buf;
}

/* Reads row k of t from s into base: its name, else its deprecated alias
 * (noted), refused for another kind or when both are given. 1 given and
 * valid, 0 absent (an error if required), -1 refused. */
static int read_row(const key_table *t, const key_def *k, ini_section *s, void *base, int kind, ini_errors *errs,
                    ini_errors *notes) {
  ini_entry *e = ini_section_take(s, k->name);
  ini_entry *old = k->alias ? ini_section_take_old(s, k->alias) : NULL;
  if (e && old) {
    ini_errorf(errs, old->file, old->line, s, k->alias, "given with its new name %s (line %d): keep one", k->name, e->line);
    return -1;
  }
  if (!e && old) {
    e = old;
    if (notes) ini_errorf(notes, old->file, old->line, s, k->alias, "deprecated name: use %s", k->name);
  }
  if (!keys_applies(t, k, kind)) {
    char kinds[128];
    if (!e) return 0;
    ini_errorf(errs, e->file, e->line, s, e->key, "only for %s %s sections",
               kinds_text(t, k->kinds ? k->kinds : t->kinds, kinds, sizeof kinds), t->section);
    return -1;
  }
  if (!e) {
    if (!(k->flags & KEY_REQUIRED)) return 0;
    ini_errorf(errs, s->file, s->line, s, k->name, "missing (required)");
    return -1;
  }
  return keys_parse(k, e, s, base, errs) == 0 ? 1 : -1;
}

int keys_read(const key_table *t, const char *name, ini_section *s, void *base, ini_errors *errs) {
  const key_def *k = keys_row(t, name);
  return k ? read_row(t, k, s, base, -1, errs, NULL) : -1;
}

int keys_apply(const key_table *t, ini_section *s, void *base, int kind, ini_errors *errs, ini_errors *notes) {
  size_t before = errs->count;
  for (size_t i = 0; i < t->n_keys; i++)
    if (!(t->keys[i].flags & KEY_EARLY)) read_row(t, &t->keys[i], s, base, kind, errs, notes);
  return (int)(errs->count - before);
}

/* The shortest decimal (up to 9 digits) that parses back to the same stored
 * value: what was written, not its binary rounding. */
static void shortest(char *buf, size_t n, double v, int (*same)(double, const void *), const void *stored) {
  int digits = fabs(v) >= 1 ? (int)floor(log10(fabs(v))) + 1 : 1; /* no exponent for whole numbers */
  for (int p = digits < 9 ? digits : 9; p <= 9; p++) {
    snprintf(buf, n, "%.*g", p, v);
    if (same(strtod(buf, NULL), stored)) return;
  }
}
static int same_scalar(double d, const void *f) { return idra_from_double(d) == *(const idra_s *)f; }
static int same_frac(double d, const void *f) { return IDRA_ICA_FRAC(d) == *(const uint32_t *)f; }

void keys_format_scalar(idra_s v, char *buf, size_t n) { shortest(buf, n, idra_to_double(v), same_scalar, &v); }
void keys_format_frac32(uint32_t v, char *buf, size_t n) { shortest(buf, n, (double)v / 4294967296.0, same_frac, &v); }

void keys_format(const key_def *k, const void *base, char *buf, size_t n) {
  const void *f = cfield(base, k);
  switch (k->type) {
  case KEY_U16: snprintf(buf, n, "%u", (unsigned)*(const uint16_t *)f); break;
  case KEY_U32: snprintf(buf, n, "%lu", (unsigned long)*(const uint32_t *)f); break;
  case KEY_U64: snprintf(buf, n, "%llu", (unsigned long long)*(const uint64_t *)f); break;
  case KEY_INT: snprintf(buf, n, "%d", *(const int *)f); break;
  case KEY_REAL: snprintf(buf, n, "%g", *(const double *)f); break;
  case KEY_SCALAR: keys_format_scalar(*(const idra_s *)f, buf, n); break;
  case KEY_FRAC32: keys_format_frac32(*(const uint32_t *)f, buf, n); break;
  case KEY_ENUM: {
    int x;
    memcpy(&x, f, sizeof x);
    snprintf(buf, n, "%s", key_value_name(k->names, x));
    break;
  }
  case KEY_TEXT: snprintf(buf, n, "%s", *(const char *const *)f ? *(const char *const *)f : ""); break;
  case KEY_CHARS: snprintf(buf, n, "%s", (const char *)f); break;
  }
}

/* The accepted values of a row, in words. */
static void values_text(const key_def *k, char *buf, size_t n) {
  switch (k->type) {
  case KEY_ENUM: {
    char list[256];
    names_list(k->names, list, sizeof list, "\\|");
    snprintf(buf, n, "`%s`", list);
    break;
  }
  case KEY_TEXT:
  case KEY_CHARS: snprintf(buf, n, "text"); break;
  case KEY_U16:
  case KEY_U32:
  case KEY_U64:
  case KEY_INT: snprintf(buf, n, "%.0f..%.0f", k->lo, k->hi); break;
  default: snprintf(buf, n, "%g..%g", k->lo, k->hi); break;
  }
}

void keys_markdown(FILE *out, const key_table *const *tables, size_t n) {
  for (size_t i = 0; i < n; i++) {
    const key_table *t = tables[i];
    void *d = calloc(1, t->struct_size);
    if (!d) return;
    if (t->defaults) t->defaults(d);
    char tk[128] = "";
    if (t->kinds) kinds_text(t, t->kinds, tk, sizeof tk);
    fprintf(out, "\n`[%s]`%s%s%s — %s\n\n| key | values | default | meaning |\n|---|---|---|---|\n", t->section,
            tk[0] ? " (" : "", tk, tk[0] ? ")" : "", t->title);
    for (size_t j = 0; j < t->n_keys; j++) {
      const key_def *k = &t->keys[j];
      char vals[300], def[160], kinds[128];
      values_text(k, vals, sizeof vals);
      if (k->flags & KEY_REQUIRED) snprintf(def, sizeof def, "*required*");
      else if (k->default_doc) snprintf(def, sizeof def, "%s", k->default_doc);
      else {
        char v[128];
        keys_format(k, d, v, sizeof v);
        snprintf(def, sizeof def, "%s", v[0] ? v : "—");
      }
      fprintf(out, "| `%s` | %s | %s | %s%s%s%s%s%s%s |\n", k->name, vals, def, k->kinds ? "(" : "",
              k->kinds ? kinds_text(t, k->kinds, kinds, sizeof kinds) : "", k->kinds ? ") " : "", k->doc,
              k->alias ? "; old name `" : "", k->alias ? k->alias : "", k->alias ? "`" : "");
    }
    free(d);
  }
}

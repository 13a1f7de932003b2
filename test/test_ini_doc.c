/* INI documents: every kind of bad line is reported with its file and line,
 * all of them; typed getters name file:line:[section] key; --set overrides
 * are validated like the file. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "ini_doc.h"
#include "ini_values.h"

/* True when some diagnostic contains all of the given fragments. */
static int has_error(const ini_errors *e, const char *a, const char *b) {
  for (size_t i = 0; i < e->count; i++)
    if (strstr(e->lines[i], a) && (!b || strstr(e->lines[i], b))) return 1;
  return 0;
}

static void dump(const ini_errors *e) {
  for (size_t i = 0; i < e->count; i++) print_message("  %s\n", e->lines[i]);
}

static void a_good_file_reads_back_with_lines(void **state) {
  (void)state;
  ini_doc d = {0};
  ini_errors e = {0};
  const char *text = "; comment\n[robot]\nname = nao ; inline\n\n[module im1]\nlayer=1\ngate = 0.6 # why\n";
  assert_int_equal(ini_doc_load_string(&d, "net.ini", text, &e), 0);
  dump(&e);
  assert_int_equal(e.count, 0);
  ini_section *r = ini_doc_find(&d, "robot", "");
  ini_section *m = ini_doc_find(&d, "module", "im1");
  assert_non_null(r);
  assert_non_null(m);
  assert_int_equal(m->line, 5);
  ini_entry *g = ini_section_take(m, "gate");
  assert_string_equal(g->value, "0.6");
  assert_int_equal(g->line, 7);
  assert_string_equal(ini_section_take(r, "name")->value, "nao");
  assert_ptr_equal(ini_doc_nth(&d, "module", 0), m);
  assert_null(ini_doc_nth(&d, "module", 1));
  ini_doc_free(&d);
  ini_errors_free(&e);
}

static void every_bad_line_is_reported_with_its_line(void **state) {
  (void)state;
  char long_line[400];
  memset(long_line, 'x', sizeof long_line);
  memcpy(long_line, "k = ", 4);
  long_line[sizeof long_line - 1] = '\0';
  char text[2048];
  snprintf(text, sizeof text,
           "orphan = 1\n"           /* 1: before any section */
           "[robot\n"               /* 2: no ] */
           "[a b c]\n"              /* 3: three words */
           "[robot]\n"              /* 4 */
           "just words\n"           /* 5: no = */
           "na me = 2\n"            /* 6: bad key */
           "name = 1\n"             /* 7 */
           "name = 2\n"             /* 8: duplicate key */
           "  indented = 3\n"       /* 9: fine (no continuation lines) */
           "%s\n"                   /* 10: too long */
           "[robot]\n"              /* 11: duplicate section */
           "x = 1\n"                /* 12: dropped with it, not reported again */
           "= 5\n",                 /* 13: empty key */
           long_line);
  ini_doc d = {0};
  ini_errors e = {0};
  assert_int_equal(ini_doc_load_string(&d, "r.ini", text, &e), 0);
  dump(&e);
  assert_true(has_error(&e, "r.ini:1:", "before any section"));
  assert_true(has_error(&e, "r.ini:2:", "without ']'"));
  assert_true(has_error(&e, "r.ini:3:", "bad section header"));
  assert_true(has_error(&e, "r.ini:5:", "expected key = value"));
  assert_true(has_error(&e, "r.ini:6:", "bad key name"));
  assert_true(has_error(&e, "r.ini:8: [robot] name:", "duplicate key (first at line 7)"));
  assert_true(has_error(&e, "r.ini:10:", "line too long"));
  assert_true(has_error(&e, "r.ini:11: [robot]", "duplicate section (first at r.ini:4)"));
  assert_true(has_error(&e, "r.ini:13:", "empty key") || has_error(&e, "r.ini:13:", "bad key"));
  assert_int_equal(e.count, 9);
  ini_section *r = ini_doc_find(&d, "robot", "");
  assert_string_equal(ini_section_take(r, "indented")->value, "3");
  ini_doc_free(&d);
  ini_errors_free(&e);
}

static void typed_getters_check_types_ranges_and_presence(void **state) {
  (void)state;
  ini_doc d = {0};
  ini_errors e = {0};
  const char *text = "[m x]\nr = 0.5\nbig = 7\nword = abc\nb = yes\nbad_b = maybe\nk = thesis\nbad_k = other\n"
                     "n = 12\nneg = -3\nlist = 1, 2.5 3\nbad_list = 1, two\n";
  assert_int_equal(ini_doc_load_string(&d, "m.ini", text, &e), 0);
  ini_section *s = ini_doc_find(&d, "m", "x");
  double r = -1, big = -1;
  assert_int_equal(ini_get_real(s, "r", INI_REQUIRED, 0, 1, &r, &e), 0);
  assert_true(r == 0.5);
  assert_int_equal(ini_get_real(s, "big", INI_OPTIONAL, 0, 1, &big, &e), -1);
  assert_true(big == -1); /* default kept */
  assert_int_equal(ini_get_real(s, "word", INI_OPTIONAL, 0, 1, &big, &e), -1);
  double missing = 9;
  assert_int_equal(ini_get_real(s, "absent", INI_OPTIONAL, 0, 1, &missing, &e), 0);
  assert_true(missing == 9);
  assert_int_equal(ini_get_real(s, "absent2", INI_REQUIRED, 0, 1, &missing, &e), -1);
  int b = 0, k = -1;
  assert_int_equal(ini_get_bool(s, "b", INI_OPTIONAL, &b, &e), 0);
  assert_int_equal(b, 1);
  assert_int_equal(ini_get_bool(s, "bad_b", INI_OPTIONAL, &b, &e), -1);
  static const char *const kinds[] = {"best", "thesis", NULL};
  assert_int_equal(ini_get_enum(s, "k", INI_OPTIONAL, kinds, &k, &e), 0);
  assert_int_equal(k, 1);
  assert_int_equal(ini_get_enum(s, "bad_k", INI_OPTIONAL, kinds, &k, &e), -1);
  uint32_t n = 0;
  assert_int_equal(ini_get_uint32(s, "n", INI_OPTIONAL, 1, 100, &n, &e), 0);
  assert_int_equal(n, 12);
  assert_int_equal(ini_get_uint32(s, "neg", INI_OPTIONAL, 0, 100, &n, &e), -1);
  double list[4];
  int count = 0;
  assert_int_equal(ini_get_real_list(s, "list", INI_OPTIONAL, list, 4, &count, &e), 0);
  assert_int_equal(count, 3);
  assert_true(list[1] == 2.5 && list[2] == 3);
  assert_int_equal(ini_get_real_list(s, "bad_list", INI_OPTIONAL, list, 4, &count, &e), -1);
  const char *w = NULL;
  assert_int_equal(ini_get_string(s, "word", INI_OPTIONAL, &w, &e), 0);
  assert_string_equal(w, "abc");
  dump(&e);
  assert_true(has_error(&e, "m.ini:3: [m x] big:", "out of range"));
  assert_true(has_error(&e, "m.ini:4: [m x] word:", "not a number"));
  assert_true(has_error(&e, "m.ini:1: [m x] absent2:", "missing"));
  assert_true(has_error(&e, "m.ini:6: [m x] bad_b:", "not a boolean"));
  assert_true(has_error(&e, "m.ini:8: [m x] bad_k:", "not one of: best, thesis"));
  assert_true(has_error(&e, "m.ini:10: [m x] neg:", "out of range"));
  assert_true(has_error(&e, "m.ini:12: [m x] bad_list:", "'two' is not a number"));
  assert_int_equal(e.count, 7);
  ini_doc_free(&d);
  ini_errors_free(&e);
}

static void unknown_sections_and_keys_are_reported(void **state) {
  (void)state;
  ini_doc d = {0};
  ini_errors e = {0};
  assert_int_equal(ini_doc_load_string(&d, "u.ini", "[known]\na = 1\ntypo = 2\n[other]\nb = 3\n", &e), 0);
  ini_section *s = ini_doc_find(&d, "known", "");
  double a = 0;
  assert_int_equal(ini_get_real(s, "a", INI_OPTIONAL, 0, 9, &a, &e), 0);
  ini_doc_report_unused(&d, &e);
  dump(&e);
  assert_true(has_error(&e, "u.ini:3: [known] typo:", "unknown key"));
  assert_true(has_error(&e, "u.ini:4: [other]", "unknown section"));
  assert_int_equal(e.count, 2);
  ini_doc_free(&d);
  ini_errors_free(&e);
}

static void overrides_replace_or_add_and_are_checked_like_the_file(void **state) {
  (void)state;
  ini_doc d = {0};
  ini_errors e = {0};
  assert_int_equal(ini_doc_load_string(&d, "o.ini", "[module im1]\ngate = 0.6\n[robot]\nname = nao\n", &e), 0);
  assert_int_equal(ini_doc_override(&d, "module:im1.gate=0.5", &e), 0);
  assert_int_equal(ini_doc_override(&d, "module:im1.threshold=2", &e), 0);
  assert_int_equal(ini_doc_override(&d, "robot.name=sim", &e), 0);
  assert_int_equal(ini_doc_override(&d, "nosuch.key=1", &e), -1);
  assert_int_equal(ini_doc_override(&d, "garbage", &e), -1);
  assert_int_equal(ini_doc_override(&d, ".x=1", &e), -1);
  ini_section *m = ini_doc_find(&d, "module", "im1");
  double gate = 0, thr = 0;
  assert_int_equal(ini_get_real(m, "gate", INI_REQUIRED, 0, 1, &gate, &e), 0);
  assert_true(gate == 0.5);
  assert_int_equal(ini_get_real(m, "threshold", INI_REQUIRED, 0, 1, &thr, &e), -1);
  dump(&e);
  assert_true(has_error(&e, "--set module:im1.threshold=2: [module im1] threshold:", "out of range"));
  assert_true(has_error(&e, "nosuch.key=1", "no section"));
  assert_true(has_error(&e, "garbage", "expected section.key=value"));
  assert_int_equal(e.count, 4);
  /* an unknown key: "did you mean" when exactly one asked-for key is within edit distance 2 */
  ini_errors u = {0};
  assert_int_equal(ini_doc_override(&d, "module:im1.thresold=1", &u), 0);
  assert_int_equal(ini_doc_override(&d, "module:im1.zzzzzz=1", &u), 0);
  ini_doc_report_unused(&d, &u);
  dump(&u);
  assert_true(has_error(&u, "--set module:im1.thresold=1: [module im1] thresold:", "unknown key; did you mean 'threshold'?"));
  assert_true(has_error(&u, "--set module:im1.zzzzzz=1: [module im1] zzzzzz:", "unknown key"));
  assert_false(has_error(&u, "zzzzzz", "did you mean"));
  ini_errors_free(&u);
  assert_int_equal(ini_edit_distance("gate", "gaet", 2), 2);
  assert_int_equal(ini_edit_distance("gate", "gate", 2), 0);
  assert_int_equal(ini_edit_distance("gate", "creation_gate", 2), 3);
  const char *two[] = {"width", "widths"};
  assert_null(ini_suggest("widt", two, 2)); /* two candidates: no suggestion */
  assert_string_equal(ini_suggest("widht", two, 1), "width");
  ini_doc_free(&d);
  ini_errors_free(&e);
}

static void a_missing_file_is_an_error(void **state) {
  (void)state;
  ini_doc d = {0};
  ini_errors e = {0};
  assert_int_equal(ini_doc_load(&d, "/nonexistent/x.ini", &e), -1);
  assert_true(has_error(&e, "/nonexistent/x.ini:", "cannot read"));
  ini_doc_free(&d);
  ini_errors_free(&e);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(a_good_file_reads_back_with_lines),
    cmocka_unit_test(every_bad_line_is_reported_with_its_line),
    cmocka_unit_test(typed_getters_check_types_ranges_and_presence),
    cmocka_unit_test(unknown_sections_and_keys_are_reported),
    cmocka_unit_test(overrides_replace_or_add_and_are_checked_like_the_file),
    cmocka_unit_test(a_missing_file_is_an_error),
  };
  return cmocka_run_group_tests_name("ini_doc", tests, NULL, NULL);
}

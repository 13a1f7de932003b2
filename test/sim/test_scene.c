/* The scene library alone (sim/scene.h through scene_dep: no ODE, OSMesa or
 * OpenCV): scene files read through tools/common's INI front end, with
 * `file:line: [section] key: what is wrong` diagnostics. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "scene.h"

#ifndef SCENE_DIR
#error "SCENE_DIR must name config/scenes"
#endif

static char path[64];   /* the temporary scene file of the last load_text */
static char *diag;      /* its diagnostics (malloc'd) */

/* Loads text as a scene file; returns the error count, diagnostics in diag. */
static int load_text(const char *text, sim_scene *sc) {
  snprintf(path, sizeof path, "/tmp/idra_scene_XXXXXX.ini");
  int fd = mkstemps(path, 4);
  assert_true(fd >= 0);
  assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
  close(fd);
  free(diag);
  size_t size;
  FILE *err = open_memstream(&diag, &size);
  int n = sim_scene_load(path, sc, err);
  fclose(err);
  remove(path);
  return n;
}

/* Whether diag has a line starting "PATH:rest". */
static bool said(const char *rest) {
  char want[256];
  snprintf(want, sizeof want, "%s:%s", path, rest);
  return strstr(diag, want) != NULL;
}

/* Fails unless diag has every one of the n lines of want. */
static void said_all(const char *const *want, size_t n) {
  for (size_t i = 0; i < n; i++)
    if (!said(want[i])) fail_msg("missing '%s' in:\n%s", want[i], diag);
}

static int lines(const char *s) {
  int n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

static void test_shipped_scenes_load_silently(void **state) {
  (void)state;
  const char *names[] = {"exp1.ini", "exp2.ini"};
  for (size_t i = 0; i < 2; i++) {
    char file[512], *text;
    size_t size;
    snprintf(file, sizeof file, "%s/%s", SCENE_DIR, names[i]);
    FILE *err = open_memstream(&text, &size);
    static sim_scene sc;
    int n = sim_scene_load(file, &sc, err);
    fclose(err);
    if (n || size) fail_msg("%s: %d errors:\n%s", names[i], n, text);
    free(text);
    sim_scene_free(&sc);
  }
}

static void test_bad_value_names_file_line_section_key(void **state) {
  (void)state;
  static sim_scene sc;
  assert_int_equal(load_text("[scene]\nwall_distance = 1.5\n[board A]\nsize = 1 1\ncolour = 300 0 0\n", &sc), 1);
  const char *want[] = {"5: [board A] colour: '300 0 0' is not R G B in 0..255"};
  said_all(want, 1);
}

static void test_unknown_sections_and_keys(void **state) {
  (void)state;
  static sim_scene sc;
  const char *text = "[scene]\nwall_distance = 1.5\nwal_distance = 2\n"
                     "[board A]\nsize = 1 1\n"
                     "[shape A]\nkind = star\ncentre = 0 0\nsize = 0.1\n"
                     "[shape A]\nkind = circle\ncentre = 0.2 0\nsize = 0.1\nrotaton = 5\n"
                     "[phase]\nfrom_step = 0\nboard = A\nbord = B\n"
                     "[boards B]\nsize = 1 1\n";
  assert_int_equal(load_text(text, &sc), 4);
  const char *want[] = {"3: [scene] wal_distance: unknown key", "14: [shape A] rotaton: unknown key",
                        "18: [phase] bord: unknown key", "19: [boards B] unknown section"};
  said_all(want, sizeof want / sizeof *want);
}

static void test_every_error_is_reported(void **state) {
  (void)state;
  static sim_scene sc;
  const char *text = "[scene]\nwall_distance = -1\nbackground = x\ncamera_width = 4\nhead = 0 1.0\n"
                     "[physics]\ndt = 0\n"
                     "[board A]\nsize = 1 1\n"
                     "[shape A]\nkind = pentagon\ncentre = 0.45 0\nsize = 0.2\n"
                     "[shape Z]\nkind = star\ncentre = 0 0\nsize = 0.1\n"
                     "[phase]\nfrom_step = 5\nboard = Q\n"
                     "[phase]\nfrom_step = 5\nboard = none\n";
  int n = load_text(text, &sc);
  assert_int_equal(n, lines(diag));
  const char *want[] = {"2: [scene] wall_distance: '-1' is not a distance in (0.3, 100] m",
                        "3: [scene] background: 'x' is not a number",
                        "4: [scene] camera_width: 4 is out of range [8, 1024]",
                        "5: [scene] head: HeadPitch 1 is outside [-0.672, 0.5149]",
                        "7: [physics] dt: '0' is not a step in (1e-05, 0.05] s",
                        "11: [shape A] kind: 'pentagon' is not a shape (star, triangle, square, circle, cross, hexagon)",
                        "12: [shape A] centre: shape 1 of board 'A' reaches beyond the board",
                        "14: [shape Z] board 'Z' is not defined above",
                        "19: [phase] from_step: the first phase must start at step 0",
                        "20: [phase] board: board 'Q' is not defined",
                        "22: [phase] from_step: phases must start at increasing steps"};
  said_all(want, sizeof want / sizeof *want);
  assert_int_equal(n, (int)(sizeof want / sizeof *want));
}

static void test_missing_and_duplicate(void **state) {
  (void)state;
  static sim_scene sc;
  const char *text = "[scene]\ncamera_width = 160\ncamera_width = 80\n"
                     "[board A]\ncentre = 0 0\n"
                     "[board A]\nsize = 1 1\n"
                     "[shape A]\nkind = star\n"
                     "[phase]\n";
  load_text(text, &sc);
  const char *want[] = {"1: [scene] wall_distance: missing (required)",
                        "3: [scene] camera_width: duplicate key (first at line 2)",
                        "4: [board A] size: missing (required)",
                        "6: [board A] duplicate section (first at ",
                        "8: [shape A] centre: missing (required)",
                        "8: [shape A] size: missing (required)",
                        "10: [phase] from_step: missing (required)",
                        "10: [phase] board: missing (required)"};
  said_all(want, sizeof want / sizeof *want);
  assert_int_equal(load_text("[board A]\nsize = 1 1\n", &sc), 1);
  if (!strstr(diag, ": no [scene] section (required)\n")) fail_msg("%s", diag);
  assert_int_not_equal(sim_scene_load("/nonexistent/scene.ini", &sc, NULL), 0);
}

/* Repeated sections keep their order; values, defaults and the phase schedule. */
static void test_values(void **state) {
  (void)state;
  static sim_scene sc;
  const char *text = "[scene]\nwall_distance = 2\nhead_fixed = true\n"
                     "[board A]\nsize = 2, 1\ncentre = 0.5 0.1\nimage = pics/a.png\n"
                     "[shape A]\nkind = star\ncentre = 0.1 0\nsize = 0.2\n"
                     "[board B]\nsize = 1 1\n"
                     "[shape B]\nkind = cross\ncentre = 0 0\nsize = 0.2\nrotation = 15\ncolour = 1 2 3\n"
                     "[shape A]\nkind = circle\ncentre = -0.5 0\nsize = 0.2\n"
                     "[ball]\n"
                     "[phase]\nfrom_step = 0\nboard = B\n[phase]\nfrom_step = 10\nboard = none\n";
  assert_int_equal(load_text(text, &sc), 0);
  assert_true(sc.head_fixed && sc.ball);
  assert_int_equal(sc.camera_width, 160);
  assert_true(sc.ball_radius == 0.04 && sc.physics.dt == 0.005);
  assert_int_equal(sc.n_boards, 2);
  assert_int_equal(sc.boards[0].n_shapes, 2);
  assert_int_equal(sc.boards[0].shapes[0].kind, SIM_SHAPE_STAR);
  assert_int_equal(sc.boards[0].shapes[1].kind, SIM_SHAPE_CIRCLE);
  assert_true(sc.boards[0].width == 2 && sc.boards[0].cx == 0.5);
  assert_true(sc.boards[1].shapes[0].rotation == 15 && sc.boards[1].shapes[0].rgb[2] == 3);
  /* The image is recorded (relative to the scene's folder), not decoded. */
  assert_string_equal(sc.boards[0].image_path, "/tmp/pics/a.png");
  assert_int_equal(sc.boards[0].image_line, 7);
  assert_null(sc.boards[0].image);
  assert_int_equal(sc.n_phases, 2);
  assert_int_equal(sc.phases[0].board, 1);
  assert_int_equal(sc.phases[1].board, -1);
  assert_int_equal(sim_scene_phase_at(&sc, 9), 0);
  assert_int_equal(sim_scene_phase_at(&sc, 10), 1);
  sim_scene_free(&sc);
  /* No [phase]: one phase showing the first board. */
  assert_int_equal(load_text("[scene]\nwall_distance = 1\n[board X]\nsize = 1 1\n", &sc), 0);
  assert_int_equal(sc.n_phases, 1);
  assert_int_equal(sc.phases[0].board, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shipped_scenes_load_silently),
      cmocka_unit_test(test_bad_value_names_file_line_section_key),
      cmocka_unit_test(test_unknown_sections_and_keys),
      cmocka_unit_test(test_every_error_is_reported),
      cmocka_unit_test(test_missing_and_duplicate),
      cmocka_unit_test(test_values),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  free(diag);
  return rc;
}

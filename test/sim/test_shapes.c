/* Board shapes (sim/shapes.h): names, polygon outlines against closed-form
 * areas, the point test, and the rasteriser (coverage, blending, clipping,
 * pixels outside the shape untouched). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "shapes.h"

#define PI 3.14159265358979323846

static double polygon_area(const double *xy, size_t n) {
  double a = 0;
  for (size_t i = 0, j = n - 1; i < n; j = i++) a += xy[2 * j] * xy[2 * i + 1] - xy[2 * i] * xy[2 * j + 1];
  return a / 2;
}

/* Closed-form area of each kind at size s (shapes.h size convention). */
static double expected_area(sim_shape_kind k, double s) {
  double r = s / 2;
  switch (k) {
  case SIM_SHAPE_CIRCLE: return PI * r * r;
  case SIM_SHAPE_SQUARE: return s * s;
  case SIM_SHAPE_CROSS: return 5 * (s / 3) * (s / 3);
  case SIM_SHAPE_TRIANGLE: return 3 * sqrt(3) / 4 * r * r;
  case SIM_SHAPE_HEXAGON: return 3 * sqrt(3) / 2 * r * r;
  case SIM_SHAPE_STAR: return 5 * r * r * SIM_STAR_INNER_RATIO * sin(PI / 5); /* 10 triangles */
  default: return 0;
  }
}

static void test_names(void **state) {
  (void)state;
  for (int k = 0; k < SIM_SHAPE_KIND_COUNT; k++) {
    sim_shape_kind got;
    assert_true(sim_shape_kind_from_name(sim_shape_kind_name((sim_shape_kind)k), &got));
    assert_int_equal(got, k);
  }
  assert_false(sim_shape_kind_from_name("Star", NULL));
  assert_false(sim_shape_kind_from_name("pentagon", NULL));
  assert_false(sim_shape_kind_from_name(NULL, NULL));
  assert_null(sim_shape_kind_name(SIM_SHAPE_KIND_COUNT));
}

static void test_polygons(void **state) {
  (void)state;
  double xy[2 * SIM_SHAPE_MAX_VERTICES];
  for (int k = 0; k < SIM_SHAPE_KIND_COUNT; k++) {
    sim_shape s = {(sim_shape_kind)k, 3.0, -2.0, 2.0, 17.0, {0, 0, 0}};
    size_t n = sim_shape_polygon(&s, xy, SIM_SHAPE_MAX_VERTICES);
    assert_true(n >= 3);
    double area = polygon_area(xy, n), want = expected_area(s.kind, s.size);
    if (s.kind == SIM_SHAPE_CIRCLE) want *= SIM_SHAPE_CIRCLE_VERTICES / (2 * PI) * sin(2 * PI / SIM_SHAPE_CIRCLE_VERTICES);
    if (fabs(area - want) > 1e-9) fail_msg("%s: area %.12g, expected %.12g", sim_shape_kind_name(s.kind), area, want);
    /* Every vertex lies within the stated radius, some on it. */
    double rmax = 0;
    for (size_t i = 0; i < n; i++) rmax = fmax(rmax, hypot(xy[2 * i] - 3.0, xy[2 * i + 1] + 2.0));
    assert_true(fabs(rmax - sim_shape_radius(&s)) < 1e-9);
    assert_true(sim_shape_contains(&s, 3.0, -2.0));
    assert_false(sim_shape_contains(&s, 3.0 + sim_shape_radius(&s) * 1.01, -2.0));
    /* Too little room, or a bad shape: 0 vertices. */
    assert_int_equal(sim_shape_polygon(&s, xy, n - 1), 0);
    s.size = -1;
    assert_int_equal(sim_shape_polygon(&s, xy, SIM_SHAPE_MAX_VERTICES), 0);
    assert_false(sim_shape_contains(&s, 3.0, -2.0));
  }
}

static void test_star_tip_up(void **state) {
  (void)state;
  sim_shape s = {SIM_SHAPE_STAR, 0, 0, 2.0, 0, {0, 0, 0}};
  assert_true(sim_shape_contains(&s, 0, 0.95));   /* top tip */
  assert_false(sim_shape_contains(&s, 0, -0.95)); /* between the two lower tips */
  s.rotation = 180;
  assert_true(sim_shape_contains(&s, 0, -0.95));
  sim_shape c = {SIM_SHAPE_CROSS, 0, 0, 3.0, 0, {0, 0, 0}};
  assert_true(sim_shape_contains(&c, 1.4, 0));
  assert_false(sim_shape_contains(&c, 1.0, 1.0)); /* the cross's corner notch */
  c.rotation = 45;
  assert_true(sim_shape_contains(&c, 1.0, 1.0));
}

static void test_raster_area(void **state) {
  (void)state;
  enum { W = 200, H = 160 };
  static uint8_t buf[W * H * 3 + 16];
  sim_image img = {buf, W, H};
  const uint8_t white[3] = {255, 255, 255};
  for (int k = 0; k < SIM_SHAPE_KIND_COUNT; k++) {
    memset(buf + W * H * 3, 0xA5, 16);
    sim_image_fill(&img, white);
    /* Board in "pixels": the view's top-left at (0, H), one unit per pixel. */
    sim_raster_view view = {0, H, 1.0, 1};
    sim_shape s = {(sim_shape_kind)k, 100, 80, 120, 10, {0, 0, 200}};
    sim_raster_shape(&img, &view, &s);
    size_t filled = 0, other = 0;
    for (size_t i = 0; i < (size_t)W * H; i++) {
      if (buf[3 * i] == 0 && buf[3 * i + 2] == 200) filled++;
      else if (buf[3 * i] != 255) other++;
    }
    double want = expected_area(s.kind, s.size);
    if (fabs(filled - want) > 0.03 * want) fail_msg("%s: %zu pixels, area %.1f", sim_shape_kind_name(s.kind), filled, want);
    assert_int_equal(other, 0); /* supersample 1: all or nothing */
    /* The pixel at the centre is painted, the corners are not. */
    assert_int_equal(buf[3 * (80 * W + 100) + 2], 200);
    assert_int_equal(buf[0], 255);
    for (int i = 0; i < 16; i++) assert_int_equal(buf[W * H * 3 + i], 0xA5);
  }
}

static void test_raster_blend_and_clip(void **state) {
  (void)state;
  enum { W = 8, H = 4 };
  uint8_t buf[W * H * 3];
  sim_image img = {buf, W, H};
  const uint8_t black[3] = {0, 0, 0}, white[3] = {255, 255, 255};
  sim_image_fill(&img, black);
  /* A rectangle covering the left half of pixel column 2, 4x4 supersampling:
   * that column gets half the colour, column 1 all of it. */
  sim_raster_view view = {0, 4, 1.0, 4};
  sim_raster_rect(&img, &view, -5, -5, 2.5, 10, white);
  assert_int_equal(buf[3 * 1], 255);
  assert_int_equal(buf[3 * 2], 128);
  assert_int_equal(buf[3 * 3], 0);
  /* Far outside the image: nothing happens, nothing crashes. */
  sim_shape s = {SIM_SHAPE_CIRCLE, -100, -100, 3, 0, {9, 9, 9}};
  sim_raster_shape(&img, &view, &s);
  s.cx = 1e300;
  sim_raster_shape(&img, &view, &s);
  view.supersample = 0;
  sim_raster_rect(&img, &view, 0, 0, 8, 4, white); /* invalid view: ignored */
  assert_int_equal(buf[3 * 3], 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_names),       cmocka_unit_test(test_polygons),
      cmocka_unit_test(test_star_tip_up), cmocka_unit_test(test_raster_area),
      cmocka_unit_test(test_raster_blend_and_clip),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

/* Filters: log-polar gray and saturation against OpenCV (warpPolar with
 * WARP_POLAR_LOG, cvtColor to GRAY and HSV) on the same frames, the angular
 * spectrum (blur against GaussianBlur + warpPolar, DFT against a double DFT,
 * rotation invariance, harmonic signatures of shapes), cartesian_rgb,
 * joint_vector, and every error path.
 *
 * Mapping to OpenCV (see idra/filters.h): cell (ring i, wedge j) is
 * warpPolar(src, Size(2, wedges), c, (r_i + 1)^2, INTER_LINEAR | WARP_POLAR_LOG)
 * at (row j, column 1), with r_i = r_in (r_out / r_in)^(i / (R - 1)) and
 * c = ((W - 1) / 2, (H - 1) / 2); cv_ref.cpp computes it on a float copy of
 * the frame padded by edge replication. The measured errors are printed. */
#include "test_util.h"

#include <stdlib.h>

#include "cv_ref.h"
#include "idra/filters.h"
#include "idra/rng.h"
#include "shapes.h"

enum { W = 160, H = 120 };

static _Alignas(16) uint8_t arena_buf[1 << 20];
static uint8_t frame[W * H * 3];
static const uint8_t WHITE[3] = {255, 255, 255}, BLACK[3] = {0, 0, 0};

static void fill(uint8_t *rgb, int w, int h, const uint8_t colour[3]) {
  sim_image img = {rgb, w, h};
  sim_image_fill(&img, colour);
}

/* Paints a sim/shapes outline centred on image point (cx, cy) (pixel centres
 * at integers, y down): size px as sim_shape defines it, rotation in degrees,
 * ss x ss supersamples per pixel. Board point (x, -y) is image point (x, y). */
static void draw(uint8_t *rgb, int w, int h, sim_shape_kind kind, double cx, double cy, double size, double rot_deg,
                 const uint8_t colour[3], int ss) {
  sim_image img = {rgb, w, h};
  sim_raster_view view = {-0.5, 0.5, 1.0, ss};
  sim_shape shape = {kind, cx, -cy, size, rot_deg, {colour[0], colour[1], colour[2]}};
  sim_raster_shape(&img, &view, &shape);
}

static void arena_fresh(idra_arena *a) { assert_int_equal(idra_arena_init(a, arena_buf, sizeof arena_buf), IDRA_OK); }

/* The default 32 x 32 map of a 160 x 120 frame in a fresh arena. */
static void default_map(idra_arena *a, idra_logpolar *lp) {
  arena_fresh(a);
  idra_logpolar_params p = idra_logpolar_default_params(W, H);
  assert_int_equal(idra_logpolar_init(lp, &p, a), IDRA_OK);
}

/* Smooth colour field: per channel three plane waves of 20..60 px wavelength. */
static void smooth_frame(uint8_t *rgb, int w, int h, uint64_t seed) {
  idra_rng r;
  idra_rng_seed(&r, seed, 1);
  double k[3][3][2], ph[3][3];
  for (int c = 0; c < 3; c++)
    for (int m = 0; m < 3; m++) {
      double lambda = 20 + 40 * D(idra_rng_uniform01(&r)), dir = 2 * M_PI * D(idra_rng_uniform01(&r));
      k[c][m][0] = 2 * M_PI / lambda * cos(dir);
      k[c][m][1] = 2 * M_PI / lambda * sin(dir);
      ph[c][m] = 2 * M_PI * D(idra_rng_uniform01(&r));
    }
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      for (int c = 0; c < 3; c++) {
        double v = 0;
        for (int m = 0; m < 3; m++) v += sin(k[c][m][0] * x + k[c][m][1] * y + ph[c][m]);
        rgb[3 * (y * w + x) + c] = (uint8_t)lround(127.5 + 40 * v);
      }
}

/* Hard-edged scene: white, with black and saturated stars, squares, discs. */
static void shapes_frame(uint8_t *rgb, int w, int h, uint64_t seed) {
  static const uint8_t colours[5][3] = {{0, 0, 0}, {230, 20, 20}, {20, 200, 40}, {30, 40, 220}, {240, 200, 0}};
  idra_rng r;
  idra_rng_seed(&r, seed, 2);
  static const sim_shape_kind kinds[3] = {SIM_SHAPE_STAR, SIM_SHAPE_SQUARE, SIM_SHAPE_CIRCLE};
  fill(rgb, w, h, WHITE);
  for (int s = 0; s < 7; s++) {
    double cx = w * D(idra_rng_uniform01(&r)), cy = h * D(idra_rng_uniform01(&r));
    double size = 16 + 50 * D(idra_rng_uniform01(&r)), rot = 360 * D(idra_rng_uniform01(&r));
    sim_shape_kind kind = kinds[idra_rng_below(&r, 3)];
    draw(rgb, w, h, kind, cx, cy, size, rot, colours[idra_rng_below(&r, 5)], 4);
  }
}

static void to_gray(const uint8_t *rgb, uint8_t *gray, int n) {
  for (int i = 0; i < n; i++) gray[i] = (uint8_t)((rgb[3 * i] * 77 + rgb[3 * i + 1] * 150 + rgb[3 * i + 2] * 29 + 128) >> 8);
}

static void exact_radii(const idra_logpolar_params *p, double *radii) {
  for (int i = 0; i < p->rings; i++)
    radii[i] = p->rings == 1 ? D(p->r_inner)
                             : D(p->r_inner) * pow(D(p->r_outer) / D(p->r_inner), (double)i / (p->rings - 1));
}

typedef struct err_stats {
  double max, mean;
} err_stats;

static err_stats compare(const idra_s *got, const double *want, size_t n) {
  err_stats e = {0, 0};
  for (size_t i = 0; i < n; i++) {
    double d = fabs(D(got[i]) - want[i]);
    e.max = fmax(e.max, d);
    e.mean += d / (double)n;
  }
  return e;
}

/* Runs gray or saturation on a frame and compares with OpenCV. */
static err_stats against_opencv(idra_logpolar *lp, const uint8_t *pixels, int channels, cvref_kind kind) {
  const idra_logpolar_params *p = &lp->params;
  size_t n = idra_logpolar_len(lp);
  idra_s *got = malloc((n + 1) * sizeof *got);
  double *want = malloc(n * sizeof *want), radii[256];
  exact_radii(p, radii);
  idra_image img = idra_image_packed(pixels, p->width, p->height, channels == 3 ? IDRA_PIXEL_RGB8 : IDRA_PIXEL_GRAY8);
  got[n] = S(-7);
  int rc = kind == CVREF_GRAY ? idra_logpolar_gray(lp, &img, got) : idra_logpolar_saturation(lp, &img, got);
  assert_int_equal(rc, IDRA_OK);
  assert_true(got[n] == S(-7)); /* tail untouched */
  assert_int_equal(cvref_logpolar(pixels, p->width, p->height, channels, kind, 0, (p->width - 1) / 2.0,
                                  (p->height - 1) / 2.0, radii, p->rings, p->wedges, want),
                   0);
  for (size_t i = 0; i < n; i++) {
    assert_true(got[i] >= 0 && got[i] <= IDRA_ONE);
  }
  err_stats e = compare(got, want, n);
  free(got);
  free(want);
  return e;
}

static void default_geometry(void **state) {
  (void)state;
  idra_logpolar_params p = idra_logpolar_default_params(W, H);
  assert_int_equal(p.rings, 32);
  assert_int_equal(p.wedges, 32);
  assert_close(D(p.r_inner), 1.0, 0);
  assert_close(D(p.r_outer), 60.0, 0);
  double radii[32];
  exact_radii(&p, radii);
  for (uint16_t i = 0; i < 32; i++)
    assert_close(D(idra_logpolar_ring_radius(&p, i)), radii[i], PER_BUILD(2e-4 * radii[i], 1e-5 * radii[i]));
  idra_arena a;
  arena_fresh(&a);
  idra_logpolar lp;
  assert_int_equal(idra_logpolar_init(&lp, &p, &a), IDRA_OK);
  assert_int_equal(idra_logpolar_len(&lp), 1024);
  assert_true(a.used <= idra_logpolar_bytes(&p));
  for (size_t c = 0; c < 1024; c++) {
    const idra_logpolar_tap *t = &lp.taps[c];
    assert_int_equal(t->w[0] + t->w[1] + t->w[2] + t->w[3], 4096);
    assert_true(t->x0 + 1 < W && t->y0 + 1 < H);
  }
}

static void uniform_frames_are_exact(void **state) {
  (void)state;
  idra_arena a;
  idra_logpolar lp;
  default_map(&a, &lp);
  static idra_s out[1024];
  const uint8_t colours[4][3] = {{255, 255, 255}, {0, 0, 0}, {128, 128, 128}, {255, 0, 0}};
  const double gray[4] = {1, 0, 128 / 255.0, 0.299}, sat[4] = {0, 0, 0, 1};
  for (int k = 0; k < 4; k++) {
    fill(frame, W, H, colours[k]);
    idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
    assert_int_equal(idra_logpolar_gray(&lp, &img, out), IDRA_OK);
    for (int c = 0; c < 1024; c++) assert_close(D(out[c]), gray[k], FIXED_LSB);
    assert_int_equal(idra_logpolar_saturation(&lp, &img, out), IDRA_OK);
    for (int c = 0; c < 1024; c++) assert_close(D(out[c]), sat[k], FIXED_LSB);
  }
  /* White and black are exact, not merely close. */
  fill(frame, W, H, WHITE);
  idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  assert_int_equal(idra_logpolar_gray(&lp, &img, out), IDRA_OK);
  for (int c = 0; c < 1024; c++) assert_true(out[c] == IDRA_ONE);
}

static void gray_and_saturation_match_opencv(void **state) {
  (void)state;
  idra_arena a;
  idra_logpolar lp;
  default_map(&a, &lp);
  static uint8_t gray[W * H];
  err_stats worst[2][3] = {{{0, 0}}};
  for (uint64_t seed = 0; seed < 4; seed++) {
    for (int scene = 0; scene < 2; scene++) {
      if (scene == 0)
        smooth_frame(frame, W, H, seed);
      else
        shapes_frame(frame, W, H, seed);
      to_gray(frame, gray, W * H);
      err_stats e[3] = {against_opencv(&lp, frame, 3, CVREF_GRAY), against_opencv(&lp, frame, 3, CVREF_SATURATION),
                        against_opencv(&lp, gray, 1, CVREF_GRAY)};
      for (int k = 0; k < 3; k++) {
        worst[scene][k].max = fmax(worst[scene][k].max, e[k].max);
        worst[scene][k].mean = fmax(worst[scene][k].mean, e[k].mean);
      }
    }
  }
  const char *names[3] = {"gray(rgb)", "saturation", "gray(gray8)"};
  for (int scene = 0; scene < 2; scene++)
    for (int k = 0; k < 3; k++)
      print_message("  vs OpenCV, %s frames, %-11s: max |err| %.5f, mean |err| %.6f\n", scene ? "shapes" : "smooth",
                    names[k], worst[scene][k].max, worst[scene][k].mean);
  /* Smooth frames: OpenCV rounds sample coordinates to 1/32 px; the luma
   * gradient stays below ~0.04 per px (saturation, a ratio, is steeper where
   * the colour is dark), hence 2e-3 and 5e-3. Hard edges (a full 0..1 step
   * within 1 px) can differ by up to ~1/32 per cell. */
  for (int k = 0; k < 3; k++) {
    assert_true(worst[0][k].max < (k == 1 ? 5e-3 : 2e-3));
    assert_true(worst[1][k].max < 0.04);
    assert_true(worst[1][k].mean < 2e-3);
  }
}

static void other_sizes_match_opencv(void **state) {
  (void)state;
  const struct {
    uint16_t w, h, rings, wedges;
    double r_in, r_out;
  } cases[] = {{64, 48, 16, 24, 1.0, 24.0}, {33, 77, 7, 5, 2.5, 16.0}, {40, 40, 1, 8, 10.0, 10.0},
               {50, 30, 12, 12, 0.5, 40.0} /* past the frame: edge replicated */};
  static uint8_t pixels[160 * 160 * 3];
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    idra_arena a;
    arena_fresh(&a);
    idra_logpolar_params p = idra_logpolar_default_params(cases[k].w, cases[k].h);
    p.rings = cases[k].rings;
    p.wedges = cases[k].wedges;
    p.r_inner = S(cases[k].r_in);
    p.r_outer = S(cases[k].r_out);
    idra_logpolar lp;
    assert_int_equal(idra_logpolar_init(&lp, &p, &a), IDRA_OK);
    smooth_frame(pixels, cases[k].w, cases[k].h, 10 + k);
    err_stats g = against_opencv(&lp, pixels, 3, CVREF_GRAY), s = against_opencv(&lp, pixels, 3, CVREF_SATURATION);
    assert_true(g.max < 2e-3);
    assert_true(s.max < 5e-3);
  }
}

static void stride_and_repeated_calls(void **state) {
  (void)state;
  idra_arena a;
  idra_logpolar lp;
  default_map(&a, &lp);
  shapes_frame(frame, W, H, 3);
  /* The same frame inside rows of 500 bytes. */
  static uint8_t wide[500 * H];
  memset(wide, 0xAB, sizeof wide);
  for (int y = 0; y < H; y++) memcpy(wide + 500 * y, frame + 3 * W * y, 3 * W);
  idra_image packed = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  idra_image strided = {wide, W, H, 500, IDRA_PIXEL_RGB8};
  static idra_s a1[1024], a2[1024], b1[1024];
  assert_int_equal(idra_logpolar_gray(&lp, &packed, a1), IDRA_OK);
  assert_int_equal(idra_logpolar_gray(&lp, &strided, a2), IDRA_OK);
  assert_memory_equal(a1, a2, sizeof a1);
  assert_int_equal(idra_logpolar_saturation(&lp, &packed, a1), IDRA_OK);
  assert_int_equal(idra_logpolar_saturation(&lp, &strided, a2), IDRA_OK);
  assert_memory_equal(a1, a2, sizeof a1);
  /* No state between calls: the second call on the same frame repeats the first. */
  assert_int_equal(idra_logpolar_saturation(&lp, &packed, b1), IDRA_OK);
  assert_memory_equal(a1, b1, sizeof a1);
}

/* The inner rings read through the pixel box: the same values as reading
 * every cell's own taps (the map with box_cells = 0), for gray, saturation
 * and both, on maps of several shapes, random and shape frames. */
static void box_cells_equal_their_own_taps(void **state) {
  (void)state;
  static const uint16_t shapes[][4] = {{W, H, 32, 32}, {64, 48, 32, 32}, {400, 300, 64, 128}, {W, H, 16, 64}, {9, 7, 3, 16}};
  static uint8_t big[400 * 300 * 3];
  static idra_s g1[8192], s1[8192], g2[8192], s2[8192], g3[8192], s3[8192];
  for (size_t k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
    idra_logpolar_params p = idra_logpolar_default_params(shapes[k][0], shapes[k][1]);
    p.rings = shapes[k][2];
    p.wedges = shapes[k][3];
    if (k == 3) p.r_outer = S(80); /* beyond the frame: clamped taps */
    idra_arena a;
    arena_fresh(&a);
    idra_logpolar lp;
    assert_int_equal(idra_logpolar_init(&lp, &p, &a), IDRA_OK);
    assert_true(a.used <= idra_logpolar_bytes(&p));
    const size_t n = idra_logpolar_len(&lp);
    assert_true(lp.box_cells > 0 && lp.box_cells <= n && lp.box_cells % p.wedges == 0);
    for (size_t c = 0; c < lp.box_cells; c++) {
      const idra_logpolar_tap *t = &lp.taps[c];
      assert_true(t->x0 >= lp.box_x && t->x0 + 1 < lp.box_x + lp.box_w);
      assert_true(t->y0 >= lp.box_y && t->y0 + 1 < lp.box_y + lp.box_h);
    }
    idra_logpolar direct = lp;
    direct.box_cells = 0;
    for (int f = 0; f < 4; f++) {
      if (f < 2) {
        idra_rng r;
        idra_rng_seed(&r, 40 + (uint64_t)f, k);
        for (size_t i = 0; i < (size_t)p.width * p.height * 3; i++) big[i] = (uint8_t)idra_rng_below(&r, 256);
      } else {
        shapes_frame(big, p.width, p.height, 9 + (uint64_t)f);
      }
      idra_image img = idra_image_packed(big, p.width, p.height, IDRA_PIXEL_RGB8);
      assert_int_equal(idra_logpolar_gray_saturation(&lp, &img, g1, s1), IDRA_OK);
      assert_int_equal(idra_logpolar_gray(&lp, &img, g2), IDRA_OK);
      assert_int_equal(idra_logpolar_saturation(&lp, &img, s2), IDRA_OK);
      assert_int_equal(idra_logpolar_gray_saturation(&direct, &img, g3, s3), IDRA_OK);
      assert_memory_equal(g1, g3, n * sizeof *g1);
      assert_memory_equal(s1, s3, n * sizeof *s1);
      assert_memory_equal(g2, g3, n * sizeof *g2);
      assert_memory_equal(s2, s3, n * sizeof *s2);
    }
  }
}

static void contrast_normalisation_removes_colour(void **state) {
  (void)state;
  idra_arena a;
  arena_fresh(&a);
  idra_logpolar_params p = idra_logpolar_default_params(W, H);
  p.contrast = IDRA_CONTRAST_MINMAX;
  idra_logpolar lp;
  assert_int_equal(idra_logpolar_init(&lp, &p, &a), IDRA_OK);
  /* The same star in black, red, green and blue on white: one vector. */
  const uint8_t colours[4][3] = {{0, 0, 0}, {255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  static idra_s out[4][1024];
  for (int k = 0; k < 4; k++) {
    fill(frame, W, H, WHITE);
    draw(frame, W, H, SIM_SHAPE_STAR, 83.3, 57.1, 70, 17, colours[k], 4);
    idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
    assert_int_equal(idra_logpolar_gray(&lp, &img, out[k]), IDRA_OK);
    idra_s mn = IDRA_ONE, mx = 0;
    for (int c = 0; c < 1024; c++) mn = idra_min(mn, out[k][c]), mx = idra_max(mx, out[k][c]);
    assert_true(mn == 0);
    assert_true(mx == IDRA_ONE);
  }
  double worst = 0;
  for (int k = 1; k < 4; k++)
    for (int c = 0; c < 1024; c++) worst = fmax(worst, fabs(D(out[k][c]) - D(out[0][c])));
  /* Only the 8-bit rounding of the anti-aliased edge pixels differs. */
  print_message("  contrast-normalised colour stars vs the black star: max |diff| %.5f\n", worst);
  assert_true(worst < 0.03);
  /* Without normalisation they differ by the colour's luma. */
  idra_logpolar plain;
  p.contrast = IDRA_CONTRAST_NONE;
  assert_int_equal(idra_logpolar_init(&plain, &p, &a), IDRA_OK);
  idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  assert_int_equal(idra_logpolar_gray(&plain, &img, out[1]), IDRA_OK);
  assert_close(D(out[1][0]), 0.114, 2e-3); /* blue star at the fovea */
  /* A blank view gives zeros, not amplified noise. */
  fill(frame, W, H, WHITE);
  frame[3 * (60 * W + 80)] = 250; /* one slightly different pixel at the centre */
  assert_int_equal(idra_logpolar_gray(&lp, &img, out[0]), IDRA_OK);
  for (int c = 0; c < 1024; c++) assert_true(D(out[0][c]) <= 5 / 255.0 / 0.1 + 1e-3);
  fill(frame, W, H, WHITE);
  assert_int_equal(idra_logpolar_gray(&lp, &img, out[0]), IDRA_OK);
  for (int c = 0; c < 1024; c++) assert_true(out[0][c] == 0);
}

/* ---- spectrum ---- */

static void spectrum_of(idra_lpspectrum *sp, const uint8_t *rgb, idra_s *out) {
  idra_image img = idra_image_packed(rgb, sp->params.geometry.width, sp->params.geometry.height, IDRA_PIXEL_RGB8);
  assert_int_equal(idra_logpolar_spectrum(sp, &img, out), IDRA_OK);
}

static void spectrum_setup(idra_lpspectrum *sp, idra_arena *a) {
  arena_fresh(a);
  idra_lpspectrum_params p = idra_lpspectrum_default_params(W, H);
  size_t need = idra_lpspectrum_bytes(&p);
  assert_true(need > 0);
  assert_int_equal(idra_lpspectrum_init(sp, &p, a), IDRA_OK);
  assert_true(a->used <= need);
  assert_int_equal(sp->taps, 9);
  assert_int_equal(idra_lpspectrum_len(sp), 32 * 9);
}

/* A second spectrum filter with params p, in its own arena (beside spectrum_setup's). */
static void spectrum_setup_with(idra_lpspectrum *sp, const idra_lpspectrum_params *p) {
  static _Alignas(16) uint8_t buf[1 << 18];
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, buf, sizeof buf), IDRA_OK);
  assert_int_equal(idra_lpspectrum_init(sp, p, &a), IDRA_OK);
}

static void blur_matches_opencv_gaussian(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum sp;
  spectrum_setup(&sp, &a);
  const idra_logpolar_params *g = &sp.params.geometry;
  double radii[32];
  exact_radii(g, radii);
  static idra_s got[1025];
  static double want[1024];
  err_stats worst[2] = {{0, 0}, {0, 0}};
  for (uint64_t seed = 0; seed < 4; seed++)
    for (int scene = 0; scene < 2; scene++) {
      if (scene == 0)
        smooth_frame(frame, W, H, seed);
      else
        shapes_frame(frame, W, H, seed);
      idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
      got[1024] = S(-3);
      assert_int_equal(idra_logpolar_blurred(&sp, &img, got), IDRA_OK);
      assert_true(got[1024] == S(-3));
      assert_int_equal(cvref_logpolar(frame, W, H, 3, CVREF_BLURRED, 3.0, (W - 1) / 2.0, (H - 1) / 2.0, radii, 32, 32,
                                      want),
                       0);
      err_stats e = compare(got, want, 1024);
      worst[scene].max = fmax(worst[scene].max, e.max);
      worst[scene].mean = fmax(worst[scene].mean, e.mean);
    }
  print_message("  blurred log-polar vs GaussianBlur(3)+warpPolar: smooth max %.5f mean %.6f; shapes max %.5f mean %.6f\n",
                worst[0].max, worst[0].mean, worst[1].max, worst[1].mean);
  assert_true(worst[0].max < 5e-3);
  assert_true(worst[1].max < 0.03);
  assert_true(worst[1].mean < 5e-3);
}

static void spectrum_is_the_dft_of_the_blurred_rings(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum sp;
  spectrum_setup(&sp, &a);
  static idra_s blurred[1024], spec[32 * 9 + 1];
  double worst = 0;
  for (uint64_t seed = 0; seed < 3; seed++) {
    shapes_frame(frame, W, H, seed + 20);
    idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
    assert_int_equal(idra_logpolar_blurred(&sp, &img, blurred), IDRA_OK);
    spec[32 * 9] = S(-5);
    assert_int_equal(idra_logpolar_spectrum(&sp, &img, spec), IDRA_OK);
    assert_true(spec[32 * 9] == S(-5));
    for (int i = 0; i < 32; i++)
      for (int k = 0; k < 9; k++) {
        double re = 0, im = 0;
        for (int j = 0; j < 32; j++) {
          re += D(blurred[i * 32 + j]) * cos(2 * M_PI * k * j / 32);
          im -= D(blurred[i * 32 + j]) * sin(2 * M_PI * k * j / 32);
        }
        double want = log(1 + 10 * sqrt(re * re + im * im));
        worst = fmax(worst, fabs(D(spec[i * 9 + k]) - want));
      }
  }
  print_message("  spectrum vs double DFT of the blurred rings: max |err| %.5f\n", worst);
  assert_true(worst < PER_BUILD(0.01, 0.01));
}

static void draw_centred(sim_shape_kind kind, double size, double rot_deg) {
  fill(frame, W, H, WHITE);
  draw(frame, W, H, kind, (W - 1) / 2.0, (H - 1) / 2.0, size, rot_deg, BLACK, 8);
}

static double spec_dist(const idra_s *a, const idra_s *b, size_t n) {
  double m = 0;
  for (size_t i = 0; i < n; i++) m = fmax(m, fabs(D(a[i]) - D(b[i])));
  return m;
}

static void spectrum_is_rotation_invariant(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum sp;
  spectrum_setup(&sp, &a);
  static idra_s base[288], rot[288], square[288];
  draw_centred(SIM_SHAPE_STAR, 76, 6);
  spectrum_of(&sp, frame, base);
  double worst = 0;
  for (int k = 1; k <= 8; k++) {
    draw_centred(SIM_SHAPE_STAR, 76, 6 + k * 360.0 / 32);
    spectrum_of(&sp, frame, rot);
    worst = fmax(worst, spec_dist(base, rot, 288));
  }
  /* A rotation that is not a multiple of the wedge: still close. */
  draw_centred(SIM_SHAPE_STAR, 76, 6 + 21.2);
  spectrum_of(&sp, frame, rot);
  double off_grid = spec_dist(base, rot, 288);
  draw_centred(SIM_SHAPE_SQUARE, 54, 6);
  spectrum_of(&sp, frame, square);
  double other_shape = spec_dist(base, square, 288);
  print_message("  star rotated by k*360/32 deg: max |diff| %.4f; by 21.2 deg: %.4f; star vs square: %.4f\n", worst,
                off_grid, other_shape);
  /* Rasterising a rotated star is not an exact rotation; what is left
   * (0.05 measured) is small against the distance to another shape (4.3). */
  assert_true(worst < 0.1);
  assert_true(off_grid < 0.1);
  assert_true(other_shape > 2.0);
}

/* Sum over the rings that cross the outline of the spectrum at harmonic k. */
static void harmonic_energy(const idra_s *spec, const idra_lpspectrum_params *p, double r_lo, double r_hi, double *e) {
  for (int k = 0; k < 9; k++) e[k] = 0;
  for (uint16_t i = 0; i < p->geometry.rings; i++) {
    double r = D(idra_logpolar_ring_radius(&p->geometry, i));
    if (r < r_lo || r > r_hi) continue;
    for (int k = 0; k < 9; k++) e[k] += D(spec[i * 9 + k]);
  }
}

static void spectrum_signatures_of_shapes(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum sp;
  spectrum_setup(&sp, &a);
  static idra_s spec[288];
  /* Outlines of about 40 px radius; the rings between the inscribed and the
   * circumscribed radius cross the outline. */
  const struct {
    sim_shape_kind kind;
    double size, r_lo, r_hi;
    int want;
    const char *name;
  } shapes[] = {{SIM_SHAPE_STAR, 80, 17, 38, 5, "star"},
                {SIM_SHAPE_SQUARE, 56, 28, 38, 4, "square"},
                {SIM_SHAPE_TRIANGLE, 80, 20, 38, 3, "triangle"}};
  for (size_t s = 0; s < 3; s++) {
    draw_centred(shapes[s].kind, shapes[s].size, 11);
    spectrum_of(&sp, frame, spec);
    double e[9];
    harmonic_energy(spec, &sp.params, shapes[s].r_lo, shapes[s].r_hi, e);
    int best = 1;
    for (int k = 2; k < 9; k++)
      if (e[k] > e[best]) best = k;
    print_message("  %-8s harmonic energy 1..8:", shapes[s].name);
    for (int k = 1; k < 9; k++) print_message(" %.2f", e[k]);
    print_message("  -> peak %d\n", best);
    assert_int_equal(best, shapes[s].want);
  }
  /* A circle: nothing but harmonic 0 anywhere, up to the pixel grid: an
   * exact double-precision Gaussian at the exact points gives 0.09 on the
   * same rasterised circle (harmonics 4 and 8 of the square grid, at the rim
   * rings), this filter 0.12, against a star's harmonic 5 of 4 per ring. */
  draw_centred(SIM_SHAPE_CIRCLE, 60, 0);
  spectrum_of(&sp, frame, spec);
  double worst = 0;
  for (int i = 0; i < 32; i++)
    for (int k = 1; k < 9; k++) worst = fmax(worst, D(spec[i * 9 + k]));
  print_message("  circle: largest harmonic 1..8 value %.4f (harmonic 0 at the rim ring %.2f)\n", worst, D(spec[26 * 9]));
  assert_true(worst < 0.2);
}

/* channel = min_rgb: a shape in any fully saturated colour has the spectrum
 * of the same shape in black (every one of its pixels has min(R, G, B) = 0),
 * where luma tells them apart; a gray frame reads the same in both channels. */
static void spectrum_min_rgb_sees_colour_as_black(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum luma, minrgb;
  spectrum_setup(&luma, &a);
  idra_lpspectrum_params p = idra_lpspectrum_default_params(W, H);
  p.channel = IDRA_SPECTRUM_MIN_RGB;
  spectrum_setup_with(&minrgb, &p);
  static const uint8_t colours[4][3] = {{255, 0, 0}, {0, 200, 0}, {20, 0, 255}, {255, 255, 0}};
  static uint8_t black[W * H * 3], colour[W * H * 3];
  static idra_s s_black[32 * 9], s_colour[32 * 9], l_black[32 * 9], l_colour[32 * 9];
  fill(black, W, H, WHITE);
  draw(black, W, H, SIM_SHAPE_STAR, W / 2.0 + 3, H / 2.0 - 2, 40, 17, BLACK, 4);
  spectrum_of(&minrgb, black, s_black);
  spectrum_of(&luma, black, l_black);
  for (int c = 0; c < 4; c++) {
    fill(colour, W, H, WHITE);
    draw(colour, W, H, SIM_SHAPE_STAR, W / 2.0 + 3, H / 2.0 - 2, 40, 17, colours[c], 4);
    spectrum_of(&minrgb, colour, s_colour);
    spectrum_of(&luma, colour, l_colour);
    double d_min = 0, d_luma = 0;
    for (int i = 0; i < 32 * 9; i++) {
      d_min = fmax(d_min, fabs(D(s_colour[i]) - D(s_black[i])));
      d_luma = fmax(d_luma, fabs(D(l_colour[i]) - D(l_black[i])));
    }
    print_message("  colour %d: largest spectrum change from black: min_rgb %.4f, luma %.4f\n", c, d_min, d_luma);
    assert_true(d_min < 1e-3); /* the antialiased edge blends with white: min(R, G, B) agrees there too */
    assert_true(d_luma > 0.5);
  }
  /* A gray frame: both channels give the luma (equal fields). */
  smooth_frame(colour, W, H, 5);
  for (int i = 0; i < W * H; i++) colour[3 * i + 1] = colour[3 * i + 2] = colour[3 * i];
  spectrum_of(&minrgb, colour, s_colour);
  spectrum_of(&luma, colour, l_colour);
  for (int i = 0; i < 32 * 9; i++) assert_true(fabs(D(s_colour[i]) - D(l_colour[i])) < 2e-4);
  /* An unknown channel is refused. */
  p.channel = (idra_spectrum_channel)2;
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
}

/* skip_low = 2: each ring keeps harmonics 0 and 3..8 of the full spectrum,
 * in order, and the output is that much shorter. */
static void spectrum_skip_low_drops_harmonics(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum full, part;
  spectrum_setup(&full, &a);
  idra_lpspectrum_params p = idra_lpspectrum_default_params(W, H);
  p.skip_low = 2;
  assert_int_equal(idra_lpspectrum_params_len(&p), 32 * 7);
  spectrum_setup_with(&part, &p);
  assert_int_equal(idra_lpspectrum_len(&part), 32 * 7);
  static idra_s s_full[32 * 9], s_part[32 * 7 + 1];
  shapes_frame(frame, W, H, 4);
  spectrum_of(&full, frame, s_full);
  s_part[32 * 7] = S(-5);
  spectrum_of(&part, frame, s_part);
  assert_true(s_part[32 * 7] == S(-5)); /* nothing written past the shorter output */
  for (int i = 0; i < 32; i++) {
    assert_true(s_part[i * 7] == s_full[i * 9]);
    for (int k = 3; k < 9; k++) assert_true(s_part[i * 7 + (k - 2)] == s_full[i * 9 + k]);
  }
  /* At least one harmonic above 0 stays. */
  p.skip_low = 8;
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
  assert_int_equal(idra_lpspectrum_params_len(&p), 0);
  p.skip_low = 7;
  assert_int_equal(idra_lpspectrum_params_len(&p), 32 * 2);
}

/* recentre = 30: a star drawn 8 px right and 6 px up of the frame centre
 * is sampled about its own centre (the shift is 4, -3 half-res px), so its
 * spectrum is that of the centred star; without recentring it is not. A
 * uniform frame keeps the centre. */
static void spectrum_recentres_on_the_ink(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum plain, moved;
  spectrum_setup(&plain, &a);
  idra_lpspectrum_params p = idra_lpspectrum_default_params(W, H);
  p.recentre = S(30);
  spectrum_setup_with(&moved, &p);
  assert_int_equal(moved.reach, 15);
  static uint8_t centred[W * H * 3], off[W * H * 3];
  static idra_s s_c[32 * 9], s_off[32 * 9], p_c[32 * 9], p_off[32 * 9];
  /* Centre at pixel (79.5, 59.5) is between half-res pixels; draw both stars on half-res pixel centres. */
  fill(centred, W, H, WHITE);
  draw(centred, W, H, SIM_SHAPE_STAR, 80.5, 60.5, 40, 10, BLACK, 4);
  fill(off, W, H, WHITE);
  draw(off, W, H, SIM_SHAPE_STAR, 88.5, 54.5, 40, 10, BLACK, 4);
  spectrum_of(&moved, centred, s_c);
  assert_int_equal(moved.shift_u, 0);
  assert_int_equal(moved.shift_v, 0);
  spectrum_of(&moved, off, s_off);
  assert_int_equal(moved.shift_u, 4);
  assert_int_equal(moved.shift_v, -3);
  spectrum_of(&plain, centred, p_c);
  spectrum_of(&plain, off, p_off);
  double d_moved = 0, d_plain = 0;
  for (int i = 0; i < 32 * 9; i++) {
    d_moved += fabs(D(s_off[i]) - D(s_c[i]));
    d_plain += fabs(D(p_off[i]) - D(p_c[i]));
  }
  print_message("  star 8 px right, 6 px up: mean spectrum change %.4f recentred, %.4f not\n", d_moved / 288, d_plain / 288);
  assert_true(d_moved / 288 < 0.01);
  assert_true(d_plain / 288 > 0.1);
  fill(off, W, H, WHITE);
  spectrum_of(&moved, off, s_off);
  assert_int_equal(moved.shift_u, 0);
  assert_int_equal(moved.shift_v, 0);
  /* recentre beyond r_outer is refused. */
  p.recentre = idra_add(p.geometry.r_outer, S(1));
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
}

/* A frame as seen on a wall turned about the vertical: the star drawn
 * 1 / squash times as wide, then averaged back column by column (each output
 * column the box of source columns it covers), so its width is squash times
 * its height. */
static void draw_squashed(uint8_t *rgb, sim_shape_kind kind, double size, double rot_deg, double squash) {
  enum { WIDE = 4 * W };
  static uint8_t wide[WIDE * H * 3];
  int ww = (int)ceil(W / squash);
  assert_true(ww <= WIDE);
  fill(wide, ww, H, WHITE);
  draw(wide, ww, H, kind, (79.5 + 0.5) / squash - 0.5, 59.5, size, rot_deg, BLACK, 4);
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++)
      for (int c = 0; c < 3; c++) {
        double a = x / squash, b = (x + 1) / squash, acc = 0;
        for (int u = (int)floor(a); u < (int)ceil(b) && u < ww; u++)
          acc += (fmin(b, u + 1) - fmax(a, u)) * wide[((size_t)y * ww + u) * 3 + c];
        rgb[((size_t)y * W + x) * 3 + c] = (uint8_t)lround(acc * squash);
      }
}

/* Relative L2 distance of two spectra, |a - b| / |b|. */
static double rel_l2(const idra_s *x, const idra_s *y, size_t n) {
  double d = 0, m = 0;
  for (size_t i = 0; i < n; i++) d += pow(D(x[i]) - D(y[i]), 2), m += pow(D(y[i]), 2);
  return sqrt(d / m);
}

/* affine_max (with recentre 30 and the shipped size cut): the map is
 * sampled about the ink's centroid to the sub-pixel, through its second
 * moments. A square-on star, square and circle have round moments (warp
 * within 0.03 of the identity). A star turned 9 or 27 degrees (not a
 * multiple of the 11.25-degree wedge) keeps its spectrum within 0.05
 * (relative L2) with affine_max = 1 (no stretch: the sub-pixel centre
 * alone), where the whole-pixel recentring moves it by more than 0.3 (its
 * half-res pixel rounds the other way). A star squashed to 0.64 of its width
 * (a wall about 50 degrees to the side) is sampled through its moments
 * (stretch (1 / 0.64)^(1/2) = 1.25 across, 0.8 along) and comes nearer the
 * square-on star than without them. affine_max without recentre, or outside
 * 1..2, is refused. */
static void spectrum_unsquashes_by_moments(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum plain, centred, warped;
  idra_lpspectrum_params p = idra_lpspectrum_default_params(W, H);
  p.recentre = S(30);
  p.size_rings = 24;
  p.size_inside = 18;
  arena_fresh(&a);
  assert_int_equal(idra_lpspectrum_init(&plain, &p, &a), IDRA_OK);
  p.affine_max = IDRA_ONE;
  assert_int_equal(idra_lpspectrum_init(&centred, &p, &a), IDRA_OK);
  p.affine_max = S(1.5);
  assert_int_equal(idra_lpspectrum_init(&warped, &p, &a), IDRA_OK);
  enum { N = 24 * 9 };
  static uint8_t square_on[W * H * 3], other[W * H * 3];
  static idra_s w_on[N], w_x[N], p_on[N], p_x[N], c_on[N], c_x[N];
  sim_shape_kind round_kinds[3] = {SIM_SHAPE_STAR, SIM_SHAPE_SQUARE, SIM_SHAPE_CIRCLE};
  for (int k = 0; k < 3; k++) {
    fill(square_on, W, H, WHITE);
    draw(square_on, W, H, round_kinds[k], 79.5, 59.5, 40, 10, BLACK, 4);
    spectrum_of(&warped, square_on, w_on);
    assert_true(fabs(D(warped.warp[0]) - 1) < 0.03 && fabs(D(warped.warp[3]) - 1) < 0.03 &&
                fabs(D(warped.warp[1])) < 0.03);
  }
  fill(square_on, W, H, WHITE);
  draw(square_on, W, H, SIM_SHAPE_STAR, 79.5, 59.5, 40, 10, BLACK, 4);
  spectrum_of(&plain, square_on, p_on);
  spectrum_of(&centred, square_on, c_on);
  spectrum_of(&warped, square_on, w_on);
  const double turns[2] = {9, 27};
  for (int t = 0; t < 2; t++) {
    fill(other, W, H, WHITE);
    draw(other, W, H, SIM_SHAPE_STAR, 79.5, 59.5, 40, 10 + turns[t], BLACK, 4);
    spectrum_of(&plain, other, p_x);
    spectrum_of(&centred, other, c_x);
    double dp = rel_l2(p_x, p_on, N), dc = rel_l2(c_x, c_on, N);
    print_message("  star turned %.0f degrees: spectrum moved %.3f about the sub-pixel centroid, %.3f whole-pixel\n",
                  turns[t], dc, dp);
    assert_true(dc < 0.05 && dp > 0.3);
  }
  draw_squashed(other, SIM_SHAPE_STAR, 40, 10, 0.64);
  spectrum_of(&warped, other, w_x);
  double wx = D(warped.warp[0]), wy = D(warped.warp[3]), wxy = D(warped.warp[1]);
  spectrum_of(&centred, other, c_x);
  double dw = rel_l2(w_x, w_on, N), dc = rel_l2(c_x, c_on, N);
  print_message("  star squashed to 0.64: warp %.3f %.3f / %.3f; spectrum moved %.3f through the moments, %.3f "
                "without\n", wx, wy, wxy, dw, dc);
  assert_true(fabs(wx - 0.8) < 0.06 && fabs(wy - 1.25) < 0.08 && fabs(wxy) < 0.03);
  assert_true(dw < 0.75 * dc);
  p.recentre = 0;
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
  p.recentre = S(30);
  p.affine_max = S(0.9);
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
  p.affine_max = S(2.5);
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
}

/* size_rings = 20, size_inside = 14: the edges of a star of 28 px and one
 * of 40 px (seen from 1.4 times as far) are found 2.6 rings apart, and each
 * output ring m is the spectrum of the map interpolated at edge - 14 + m
 * (checked against a double-precision DFT of sp->map); an empty frame cuts
 * from ring 0. */
static void spectrum_size_normalises(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum plain, sized;
  spectrum_setup(&plain, &a);
  idra_lpspectrum_params p = idra_lpspectrum_default_params(W, H);
  p.size_rings = 20;
  p.size_inside = 14;
  assert_int_equal(idra_lpspectrum_params_len(&p), 20 * 9);
  spectrum_setup_with(&sized, &p);
  assert_int_equal(idra_lpspectrum_len(&sized), 20 * 9);
  static uint8_t big[W * H * 3], small[W * H * 3];
  static idra_s s_big[20 * 9 + 1], s_small[20 * 9];
  fill(big, W, H, WHITE);
  draw(big, W, H, SIM_SHAPE_STAR, 79.5, 59.5, 40, 10, BLACK, 4);
  fill(small, W, H, WHITE);
  draw(small, W, H, SIM_SHAPE_STAR, 79.5, 59.5, 28, 10, BLACK, 4);
  s_big[20 * 9] = S(-7);
  spectrum_of(&sized, big, s_big);
  assert_true(s_big[20 * 9] == S(-7));
  double e_big = D(sized.edge);
  spectrum_of(&sized, small, s_small);
  double e_small = D(sized.edge);
  /* ring ratio (60/1)^(1/31): a 40/28 size ratio is 2.6 rings */
  double rings_apart = log(40.0 / 28.0) / (log(60.0) / 31);
  print_message("  star edges at rings %.2f and %.2f (%.2f apart, expected %.2f)\n", e_big, e_small, e_big - e_small,
                rings_apart);
  assert_true(fabs((e_big - e_small) - rings_apart) < 0.5);
  /* The small star's cut, recomputed from its map (sp->map holds the last frame's rings). */
  double worst = 0;
  for (int m = 0; m < 20; m++) {
    double q = fmin(fmax(e_small - 14 + m, 0), 31);
    int r0 = (int)floor(q), r1 = r0 < 31 ? r0 + 1 : r0;
    double t = q - r0, ring[32];
    for (int j = 0; j < 32; j++) ring[j] = ((1 - t) * sized.map[r0 * 32 + j] + t * sized.map[r1 * 32 + j]) / 65536.0;
    for (int k = 0; k < 9; k++) {
      double re = 0, im = 0;
      for (int j = 0; j < 32; j++) re += ring[j] * cos(2 * M_PI * k * j / 32), im -= ring[j] * sin(2 * M_PI * k * j / 32);
      worst = fmax(worst, fabs(D(s_small[m * 9 + k]) - log(1 + 10 * hypot(re, im))));
    }
  }
  print_message("  size-normalised cut against the interpolated map: largest difference %.4f\n", worst);
  assert_true(worst < 0.02);
  fill(big, W, H, WHITE);
  spectrum_of(&sized, big, s_big);
  assert_true(sized.edge == S(14));
  /* Bad combinations are refused. */
  p.size_inside = 20;
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
  p.size_rings = 33, p.size_inside = 0;
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
  p.size_rings = 0, p.size_inside = 1;
  assert_int_equal(idra_lpspectrum_bytes(&p), 0);
}

static void spectrum_state_across_calls(void **state) {
  (void)state;
  idra_arena a;
  idra_lpspectrum sp;
  spectrum_setup(&sp, &a);
  static idra_s first[288], other[288], again[288];
  shapes_frame(frame, W, H, 7);
  static uint8_t frame2[W * H * 3];
  shapes_frame(frame2, W, H, 8);
  spectrum_of(&sp, frame, first);
  spectrum_of(&sp, frame2, other);
  spectrum_of(&sp, frame, again);
  assert_memory_equal(first, again, sizeof first);
  assert_true(spec_dist(first, other, 288) > 0.1);
  /* A gray frame equals its RGB expansion of the same luma. */
  static uint8_t gray[W * H], rgb[W * H * 3];
  for (int i = 0; i < W * H; i++) gray[i] = rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = frame[3 * i + 1];
  idra_image gi = idra_image_packed(gray, W, H, IDRA_PIXEL_GRAY8);
  assert_int_equal(idra_logpolar_spectrum(&sp, &gi, first), IDRA_OK);
  spectrum_of(&sp, rgb, again);
  assert_true(spec_dist(first, again, 288) <= PER_BUILD(4 * FIXED_LSB, 1e-4));
}

/* ---- cartesian_rgb, joint_vector, errors ---- */

static void cartesian_and_joints(void **state) {
  (void)state;
  shapes_frame(frame, W, H, 1);
  static uint8_t out[W * H * 3 + 1];
  out[W * H * 3] = 0x5A;
  idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  assert_int_equal(idra_cartesian_rgb(&img, out, W * H * 3), IDRA_OK);
  assert_memory_equal(out, frame, W * H * 3);
  assert_int_equal(out[W * H * 3], 0x5A);
  assert_int_equal(idra_cartesian_rgb(&img, out, W * H * 3 - 1), IDRA_ENOMEM);
  uint8_t g[6] = {0, 10, 20, 30, 40, 50};
  idra_image gi = idra_image_packed(g, 3, 2, IDRA_PIXEL_GRAY8);
  assert_int_equal(idra_cartesian_rgb(&gi, out, 18), IDRA_OK);
  for (int i = 0; i < 6; i++) assert_true(out[3 * i] == g[i] && out[3 * i + 1] == g[i] && out[3 * i + 2] == g[i]);
  assert_int_equal(idra_cartesian_rgb(NULL, out, 18), IDRA_EINVAL);

  /* The four right-arm joints of NAO (NOTES.md limits). */
  const idra_s lo[4] = {S(-2.0857), S(-1.3265), S(-2.0857), S(0.0349)};
  const idra_s hi[4] = {S(2.0857), S(0.3142), S(2.0857), S(1.5446)};
  idra_jointvec jv;
  assert_int_equal(idra_jointvec_init(&jv, 4, lo, hi), IDRA_OK);
  const idra_s q[4] = {S(0), S(-1.3265), S(3.0), S(1.0)};
  idra_s v[5];
  v[4] = S(9);
  assert_int_equal(idra_joint_vector(&jv, q, v), IDRA_OK);
  assert_close(D(v[0]), 0.5, PER_BUILD(4 * FIXED_LSB, 1e-6));
  assert_close(D(v[1]), 0.0, PER_BUILD(4 * FIXED_LSB, 1e-6));
  assert_close(D(v[2]), 1.0, 0); /* past the limit: clamped */
  assert_close(D(v[3]), (1.0 - 0.0349) / (1.5446 - 0.0349), PER_BUILD(4 * FIXED_LSB, 1e-6));
  assert_true(v[4] == S(9));
  const idra_s bad_hi[4] = {S(2.0857), S(-1.3265), S(2.0857), S(1.5446)};
  assert_int_equal(idra_jointvec_init(&jv, 4, lo, bad_hi), IDRA_EINVAL);
  assert_int_equal(idra_jointvec_init(&jv, 0, lo, hi), IDRA_EINVAL);
  assert_int_equal(idra_jointvec_init(&jv, IDRA_JOINTS_MAX + 1, lo, hi), IDRA_EINVAL);
  assert_int_equal(idra_joint_vector(&jv, NULL, v), IDRA_EINVAL);
}

/* An RGB565 frame (little-endian words), read in place, gives exactly what
 * its RGB8 widening gives, in every filter: log-polar gray, saturation and
 * both at once (also with a row stride past the pixels), the spectrum (luma
 * and min(R, G, B) with recentring), cartesian_rgb. */
static void rgb565_frames_give_their_rgb8_widening(void **state) {
  (void)state;
  enum { PAD = 6, ST565 = W * 2 + PAD };
  static uint8_t f565[ST565 * H], wide[W * H * 3], cart[W * H * 3];
  static const uint16_t white = 0xFFFF;
  for (int seed = 0; seed < 4; seed++) {
    if (seed & 1)
      smooth_frame(frame, W, H, 90 + (uint64_t)seed);
    else
      shapes_frame(frame, W, H, 90 + (uint64_t)seed);
    for (int i = 0; i < W * H; i++) {
      const uint8_t *c = frame + 3 * i;
      uint16_t v = (uint16_t)((c[0] >> 3) << 11 | (c[1] >> 2) << 5 | c[2] >> 3);
      if (seed == 0 && i == 0) v = white;
      uint8_t *o = f565 + (i / W) * ST565 + 2 * (i % W);
      o[0] = (uint8_t)(v & 0xFF), o[1] = (uint8_t)(v >> 8);
    }
    /* the reference: each channel's top bits repeated, within 1 of v * 255 / max */
    for (int i = 0; i < W * H; i++) {
      const uint8_t *o = f565 + (i / W) * ST565 + 2 * (i % W);
      uint32_t v = (uint32_t)o[0] | (uint32_t)o[1] << 8, r = v >> 11, g = (v >> 5) & 63, b = v & 31;
      uint8_t *c = wide + 3 * i;
      c[0] = (uint8_t)(r << 3 | r >> 2), c[1] = (uint8_t)(g << 2 | g >> 4), c[2] = (uint8_t)(b << 3 | b >> 2);
      assert_true(abs((int)c[0] - (int)((r * 255 + 15) / 31)) <= 1 && abs((int)c[1] - (int)((g * 255 + 31) / 63)) <= 1 &&
                  abs((int)c[2] - (int)((b * 255 + 15) / 31)) <= 1);
    }
    idra_image img565 = {f565, W, H, ST565, IDRA_PIXEL_RGB565};
    idra_image img8 = idra_image_packed(wide, W, H, IDRA_PIXEL_RGB8);
    idra_arena a;
    idra_logpolar lp;
    default_map(&a, &lp);
    static idra_s g8[1024], s8[1024], g565[1024], s565[1024];
    assert_int_equal(idra_logpolar_gray_saturation(&lp, &img8, g8, s8), IDRA_OK);
    assert_int_equal(idra_logpolar_gray_saturation(&lp, &img565, g565, s565), IDRA_OK);
    assert_memory_equal(g8, g565, sizeof g8);
    assert_memory_equal(s8, s565, sizeof s8);
    memset(g565, 0, sizeof g565);
    memset(s565, 0, sizeof s565);
    assert_int_equal(idra_logpolar_gray(&lp, &img565, g565), IDRA_OK);
    assert_int_equal(idra_logpolar_saturation(&lp, &img565, s565), IDRA_OK);
    assert_memory_equal(g8, g565, sizeof g8);
    assert_memory_equal(s8, s565, sizeof s8);
    for (int ch = 0; ch < 2; ch++) {
      idra_lpspectrum_params p = idra_lpspectrum_default_params(W, H);
      if (ch) p.channel = IDRA_SPECTRUM_MIN_RGB, p.recentre = IDRA_C(30);
      idra_lpspectrum sp;
      spectrum_setup_with(&sp, &p);
      static idra_s sp8[32 * 9], sp565[32 * 9];
      assert_int_equal(idra_logpolar_spectrum(&sp, &img8, sp8), IDRA_OK);
      assert_int_equal(idra_logpolar_spectrum(&sp, &img565, sp565), IDRA_OK);
      assert_memory_equal(sp8, sp565, sizeof sp8);
    }
    assert_int_equal(idra_cartesian_rgb(&img565, cart, sizeof cart), IDRA_OK);
    assert_memory_equal(cart, wide, sizeof wide);
  }
  /* a short stride is refused as for the other formats */
  idra_arena a;
  idra_logpolar lp;
  default_map(&a, &lp);
  static idra_s out[1024];
  idra_image bad = {f565, W, H, 2 * W - 1, IDRA_PIXEL_RGB565};
  assert_int_equal(idra_logpolar_gray(&lp, &bad, out), IDRA_EINVAL);
  idra_image packed = idra_image_packed(f565, W, H, IDRA_PIXEL_RGB565);
  assert_int_equal(packed.stride, 2 * W);
}

static void errors_are_reported(void **state) {
  (void)state;
  idra_arena a;
  arena_fresh(&a);
  idra_logpolar lp;
  idra_logpolar_params good = idra_logpolar_default_params(W, H);
  idra_logpolar_params bad[9];
  for (int i = 0; i < 9; i++) bad[i] = good;
  bad[0].width = 1;
  bad[1].rings = 0;
  bad[2].wedges = 0;
  bad[3].r_inner = 0;
  bad[4].r_outer = S(0.5); /* below r_inner */
  bad[5].contrast = (idra_contrast)5;
  bad[6].contrast = IDRA_CONTRAST_MINMAX, bad[6].contrast_floor = 0;
  bad[7].rings = 200, bad[7].wedges = 200; /* too many cells */
  bad[8].rings = 1;                        /* one ring needs r_inner == r_outer */
  for (int i = 0; i < 9; i++) {
    assert_int_equal(idra_logpolar_bytes(&bad[i]), 0);
    assert_int_equal(idra_logpolar_init(&lp, &bad[i], &a), IDRA_EINVAL);
  }
  assert_int_equal(idra_logpolar_init(NULL, &good, &a), IDRA_EINVAL);
  assert_int_equal(idra_logpolar_init(&lp, &good, NULL), IDRA_EINVAL);
  /* Too small an arena: refused and the arena left as it was. */
  assert_int_equal(idra_arena_init(&a, arena_buf, idra_logpolar_bytes(&good) - 200), IDRA_OK);
  assert_int_equal(idra_logpolar_init(&lp, &good, &a), IDRA_ENOMEM);
  assert_int_equal(a.used, 0);
  /* The advertised size is enough whatever the buffer alignment. */
  assert_int_equal(idra_arena_init(&a, arena_buf + 3, idra_logpolar_bytes(&good)), IDRA_OK);
  assert_int_equal(idra_logpolar_init(&lp, &good, &a), IDRA_OK);

  static idra_s out[1024];
  fill(frame, W, H, WHITE);
  idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  idra_image small = idra_image_packed(frame, 80, 60, IDRA_PIXEL_RGB8);
  idra_image short_stride = img, bad_format = img, no_data = img;
  short_stride.stride = W * 3 - 1;
  bad_format.format = (idra_pixel_format)9;
  no_data.data = NULL;
  assert_int_equal(idra_logpolar_gray(&lp, &small, out), IDRA_EMISMATCH);
  assert_int_equal(idra_logpolar_saturation(&lp, &small, out), IDRA_EMISMATCH);
  assert_int_equal(idra_logpolar_gray(&lp, &short_stride, out), IDRA_EINVAL);
  assert_int_equal(idra_logpolar_gray(&lp, &bad_format, out), IDRA_EINVAL);
  assert_int_equal(idra_logpolar_saturation(&lp, &no_data, out), IDRA_EINVAL);
  assert_int_equal(idra_logpolar_gray(&lp, &img, NULL), IDRA_EINVAL);
  assert_int_equal(idra_logpolar_gray(&lp, NULL, out), IDRA_EINVAL);
  assert_int_equal(idra_cartesian_rgb(&short_stride, (uint8_t *)out, sizeof out), IDRA_EINVAL);

  /* Spectrum parameters and calls. */
  arena_fresh(&a);
  idra_lpspectrum sp;
  idra_lpspectrum_params sgood = idra_lpspectrum_default_params(W, H), sbad[6];
  for (int i = 0; i < 6; i++) sbad[i] = sgood;
  sbad[0].sigma = S(1.0);
  sbad[1].sigma = S(7.0);
  sbad[2].harmonics = 0;
  sbad[3].harmonics = 18; /* > wedges / 2 + 1 */
  sbad[4].gain = 0;
  sbad[5].geometry.rings = 0;
  for (int i = 0; i < 6; i++) {
    assert_int_equal(idra_lpspectrum_bytes(&sbad[i]), 0);
    assert_int_equal(idra_lpspectrum_init(&sp, &sbad[i], &a), IDRA_EINVAL);
  }
  assert_int_equal(idra_lpspectrum_init(NULL, &sgood, &a), IDRA_EINVAL);
  size_t need = idra_lpspectrum_bytes(&sgood);
  assert_int_equal(idra_arena_init(&a, arena_buf, need - 64), IDRA_OK);
  assert_int_equal(idra_lpspectrum_init(&sp, &sgood, &a), IDRA_ENOMEM);
  assert_int_equal(a.used, 0);
  assert_int_equal(idra_arena_init(&a, arena_buf + 1, need), IDRA_OK);
  assert_int_equal(idra_lpspectrum_init(&sp, &sgood, &a), IDRA_OK);
  assert_int_equal(idra_logpolar_spectrum(&sp, &small, out), IDRA_EMISMATCH);
  assert_int_equal(idra_logpolar_blurred(&sp, &small, out), IDRA_EMISMATCH);
  assert_int_equal(idra_logpolar_spectrum(&sp, &bad_format, out), IDRA_EINVAL);
  assert_int_equal(idra_logpolar_spectrum(&sp, &img, NULL), IDRA_EINVAL);
  assert_int_equal(idra_logpolar_blurred(NULL, &img, out), IDRA_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(default_geometry),
    cmocka_unit_test(uniform_frames_are_exact),
    cmocka_unit_test(gray_and_saturation_match_opencv),
    cmocka_unit_test(other_sizes_match_opencv),
    cmocka_unit_test(stride_and_repeated_calls),
    cmocka_unit_test(box_cells_equal_their_own_taps),
    cmocka_unit_test(contrast_normalisation_removes_colour),
    cmocka_unit_test(blur_matches_opencv_gaussian),
    cmocka_unit_test(spectrum_is_the_dft_of_the_blurred_rings),
    cmocka_unit_test(spectrum_is_rotation_invariant),
    cmocka_unit_test(spectrum_signatures_of_shapes),
    cmocka_unit_test(spectrum_state_across_calls),
    cmocka_unit_test(spectrum_min_rgb_sees_colour_as_black),
    cmocka_unit_test(spectrum_skip_low_drops_harmonics),
    cmocka_unit_test(spectrum_recentres_on_the_ink),
    cmocka_unit_test(spectrum_unsquashes_by_moments),
    cmocka_unit_test(spectrum_size_normalises),
    cmocka_unit_test(cartesian_and_joints),
    cmocka_unit_test(rgb565_frames_give_their_rgb8_widening),
    cmocka_unit_test(errors_are_reported),
  };
  return cmocka_run_group_tests_name("filters_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}

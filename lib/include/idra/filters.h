/* Filters (thesis §4.1 "Sensor data -> Filter data", §5.1.3, §5.2.3): pure
 * functions from one step's sensor data to the vectors instincts and
 * Intentional Modules read.
 *
 *   logpolar_gray        camera frame -> log-polar luma, rings x wedges, [0, 1]
 *   logpolar_saturation  camera frame -> log-polar HSV saturation, [0, 1]
 *   logpolar_spectrum    camera frame -> per-ring angular spectrum (beyond the
 *                        thesis: rotation invariant), rings x harmonics
 *   cartesian_rgb        camera frame -> packed RGB bytes (for viewers)
 *   joint_vector         joint angles -> angles scaled from their limits to [0, 1]
 *
 * Log-polar geometry (one convention for every log-polar filter):
 *   - pixel (x, y) has its centre at integer coordinates, x to the right, y
 *     down; the map is centred on the image centre c = ((W-1)/2, (H-1)/2);
 *   - ring i (0 = innermost) has radius r_i = r_in (r_out / r_in)^(i / (R-1))
 *     (default r_in = 1 px, r_out = H/2, so the disk stays in the frame);
 *   - wedge j has angle theta_j = 2 pi j / N, measured from +x towards +y
 *     (clockwise on screen, the convention of OpenCV's warpPolar);
 *   - output cell (i, j) is out[i * N + j]: rows are rings, columns wedges;
 *   - the sample point is c + r_i (cos theta_j, sin theta_j); pixels outside
 *     the frame replicate the nearest edge pixel.
 * Cell (i, j) equals OpenCV's
 *     cv::warpPolar(src, dst, Size(2, N), c, (r_i + 1)^2, INTER_LINEAR | WARP_POLAR_LOG)
 * at dst(row j, column 1) (warpPolar's column rho has radius
 * maxRadius^(rho / width) - 1), up to OpenCV's 1/32 px coordinate rounding;
 * test/test_filters.c checks that on the same frames.
 *
 * Cost: the sampling map is a table built once at init in arena storage; a
 * step is one pass over it (4 bilinear taps per cell for gray/saturation,
 * the inner rings' pixels converted once each: see idra_logpolar).
 * Arithmetic is integer-only in both scalar builds: 8-bit pixels, per-pixel
 * values in Q16 (1.0 = 65536), table weights in Q12, 32- and 64-bit sums;
 * only the final value is converted to idra_s. The tables themselves are
 * computed with the idra_s helpers, so the fixed build is bit-identical on
 * every platform and the float build differs from it only where a table
 * entry rounds differently (both stay within the OpenCV tolerances of the
 * tests). Per-call times: bench/bench_filters.c. */
#ifndef IDRA_FILTERS_H
#define IDRA_FILTERS_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_LOGPOLAR_MAX_CELLS
#define IDRA_LOGPOLAR_MAX_CELLS 16384 /* rings * wedges per map */
#endif
#ifndef IDRA_IMAGE_MAX_SIDE
#define IDRA_IMAGE_MAX_SIDE 4096 /* frame width and height, px */
#endif
#ifndef IDRA_SPECTRUM_MAX_HARMONICS
#define IDRA_SPECTRUM_MAX_HARMONICS 64
#endif
#ifndef IDRA_SPECTRUM_MAX_TAPS
#define IDRA_SPECTRUM_MAX_TAPS 17 /* window side of the blur, half-resolution px (17: sigma 6) */
#endif
#ifndef IDRA_JOINTS_MAX
#define IDRA_JOINTS_MAX 32 /* joints in one joint_vector filter */
#endif

/* Defaults of the thesis experiments (§5.1.3) and of ../shared/DESIGN.md §7. */
#define IDRA_LOGPOLAR_DEFAULT_RINGS 32
#define IDRA_LOGPOLAR_DEFAULT_WEDGES 32
#define IDRA_SPECTRUM_DEFAULT_SIGMA IDRA_C(3.0)
#define IDRA_SPECTRUM_DEFAULT_HARMONICS 9
#define IDRA_SPECTRUM_DEFAULT_GAIN IDRA_C(10.0)

/* The filters a robot can provide; instincts and module inputs name them. */
typedef enum idra_filter_kind {
  IDRA_FILTER_LOGPOLAR_GRAY = 0,
  IDRA_FILTER_LOGPOLAR_SATURATION = 1,
  IDRA_FILTER_LOGPOLAR_SPECTRUM = 2,
  IDRA_FILTER_CARTESIAN_RGB = 3, /* bytes for viewers, not an idra_s vector */
  IDRA_FILTER_JOINT_VECTOR = 4,
  IDRA_FILTER_KIND_COUNT
} idra_filter_kind;

/* One filter's output of the current step as readers see it: data == NULL
 * (len 0) means "not computed this step". Not owned. */
typedef struct idra_filter_view {
  const idra_s *data; /* len values */
  size_t len;
} idra_filter_view;

typedef enum idra_pixel_format {
  IDRA_PIXEL_RGB8 = 0,  /* 3 bytes per pixel, R G B */
  IDRA_PIXEL_GRAY8 = 1, /* 1 byte per pixel */
  /* 2 bytes per pixel, a little-endian 16-bit word: R bits 15-11, G 10-5,
   * B 4-0 (a camera's DMA buffer, read in place). Every filter widens each
   * pixel to 8-bit channels (r << 3 | r >> 2, g << 2 | g >> 4, b as r) and
   * gives exactly what it gives on the RGB8 frame so widened. */
  IDRA_PIXEL_RGB565 = 2,
} idra_pixel_format;

/* A camera frame owned by the caller. */
typedef struct idra_image {
  const uint8_t *data;      /* row-major pixels, row y starts at data + y * stride */
  uint16_t width, height;   /* px */
  size_t stride;            /* bytes between rows, >= width * channels */
  idra_pixel_format format; /* RGB8, GRAY8 or RGB565 */
} idra_image;

/* A packed frame: stride = width * channels. */
idra_image idra_image_packed(const uint8_t *data, uint16_t width, uint16_t height, idra_pixel_format format);

/* Optional per-frame contrast normalisation of the gray output. */
typedef enum idra_contrast {
  IDRA_CONTRAST_NONE = 0,
  /* v' = clamp((v - min) / max(max - min, floor), 0, 1) over the frame's
   * cells: the darkest cell maps to 0 and the brightest to 1, so a red, a
   * blue and a black star on white give the same vector (what learning a
   * shape independently of its colour needs, DESIGN.md §7). The floor keeps
   * a nearly uniform view from being amplified into noise: a blank view
   * gives all zeros. */
  IDRA_CONTRAST_MINMAX = 1,
} idra_contrast;

/* Geometry and options of a log-polar map. */
typedef struct idra_logpolar_params {
  uint16_t width, height;  /* frame size the map is built for, 2..IDRA_IMAGE_MAX_SIDE px */
  uint16_t rings, wedges;  /* >= 1 each, rings * wedges <= IDRA_LOGPOLAR_MAX_CELLS */
  idra_s r_inner, r_outer; /* ring radii, px, 0 < r_inner <= r_outer <= IDRA_IMAGE_MAX_SIDE */
  idra_contrast contrast;  /* gray output only */
  idra_s contrast_floor;   /* MINMAX: smallest range stretched, (0, 1] (default 0.1) */
} idra_logpolar_params;

/* One table cell: the top-left tap and the four bilinear weights (Q12, sum 2^12). */
typedef struct idra_logpolar_tap {
  uint16_t x0, y0;  /* taps at (x0, y0), (x0+1, y0), (x0, y0+1), (x0+1, y0+1) */
  uint16_t w[4];    /* weights of those taps, in that order */
} idra_logpolar_tap;

/* A built map: the struct points into the arena given to init. The inner
 * rings sample overlapping pixels (a ring of radius r < wedges / 2 pi has
 * its taps less than a pixel apart, and neighbouring rings share pixels),
 * so an RGB pass first converts the pixel box around them once (luma and
 * saturation per pixel) and interpolates their cells from it; the other
 * cells read their 4 pixels directly. A ring joins the box while that adds
 * no more pixels to it than the ring has taps. */
typedef struct idra_logpolar {
  idra_logpolar_params params;
  idra_logpolar_tap *taps; /* rings * wedges cells, row-major (ring, wedge) */
  uint32_t *sat_recip;     /* 256 entries: round(2^24 / v), the HSV saturation divisor */
  uint32_t box_cells;      /* cells (whole inner rings, first in taps) interpolated from the box; may be 0 */
  uint16_t box_x, box_y;   /* top-left pixel of the box */
  uint16_t box_w, box_h;   /* box size, px (0 x 0 when there is no box) */
  uint32_t *box;           /* scratch of the RGB passes: box_w * box_h pixels, row-major, 2 values each */
} idra_logpolar;

/* 32 x 32 map of a width x height frame: r_in 1 px, r_out height / 2, no
 * contrast normalisation (floor 0.1 if it is switched on). */
idra_logpolar_params idra_logpolar_default_params(uint16_t width, uint16_t height);

/* Arena bytes idra_logpolar_init needs (0 for invalid params). */
size_t idra_logpolar_bytes(const idra_logpolar_params *params);

/* Checks params and builds the table. On failure the arena is left as it was. */
int idra_logpolar_init(idra_logpolar *lp, const idra_logpolar_params *params, idra_arena *arena) IDRA_MUST_CHECK;

/* Output length: rings * wedges. */
size_t idra_logpolar_len(const idra_logpolar *lp);

/* Radius of ring i (px) as the map uses it (for tests and viewers). */
idra_s idra_logpolar_ring_radius(const idra_logpolar_params *params, uint16_t ring);

/* Log-polar luma (BT.601: 0.299 R + 0.587 G + 0.114 B, / 255; a gray frame
 * is used as is) into out[0 .. rings*wedges), in [0, 1], then the contrast
 * normalisation of params. Overwrites the map's box scratch (one call at a
 * time per map). IDRA_EMISMATCH if the frame size differs from the map's,
 * IDRA_EINVAL for a NULL pointer, unknown format or short stride. */
int idra_logpolar_gray(idra_logpolar *lp, const idra_image *img, idra_s *out) IDRA_MUST_CHECK;

/* Log-polar HSV saturation S = (max - min) / max of each pixel (0 where
 * max = 0; a gray frame gives 0), interpolated like the gray map, in [0, 1].
 * Scratch and errors as idra_logpolar_gray. */
int idra_logpolar_saturation(idra_logpolar *lp, const idra_image *img, idra_s *out) IDRA_MUST_CHECK;

/* Both of the above from one pass over the table (what experiment 1 needs
 * each step; cheaper than two calls). gray and sat must not overlap. */
int idra_logpolar_gray_saturation(idra_logpolar *lp, const idra_image *img, idra_s *gray,
                                  idra_s *sat) IDRA_MUST_CHECK;

/* The angular spectrum filter (beyond the thesis, DESIGN.md §7):
 *   1. luma (or min(R, G, B), see channel) low-passed by a Gaussian of sigma px, folded into the sampling
 *      (no full-frame blur): the luma of the disk's bounding box is first
 *      decimated 2x by the separable binomial [1 5 10 10 5 1] / 32
 *      (variance 5/4 px^2 per axis), then each log-polar cell is a separable
 *      K x K Gaussian window on that half-resolution image centred on the
 *      nearest half-res pixel, with sigma_h = sqrt(sigma^2 - 5/4) / 2
 *      half-res px so that both stages together have variance sigma^2,
 *      K = 2 ceil(2.3 sigma_h + 1/2) + 1 (9 for sigma 3), weights Q12 from
 *      a table of 256 sub-pixel phases. Checked against
 *      GaussianBlur(sigma) + warpPolar in test/test_filters.c;
 *   2. per ring, the DFT over the N wedges, F_k = sum_j v_j e^(-2 pi i k j / N)
 *      (unnormalised, numpy's convention), for k = 0 .. harmonics-1;
 *   3. out[i * kept + m] = log(1 + gain |F_k|), k running over the kept
 *      harmonics 0, skip_low + 1, .., harmonics - 1 (m counts them).
 * A rotation of the frame about its centre by a multiple of 360/N degrees
 * shifts every ring cyclically and leaves |F_k| unchanged: the output is
 * rotation invariant (and nearly so for other angles). A 5-point star has
 * energy at k = 5, a square at 4 (and 8), a triangle at 3 (and 6), a circle
 * only at 0. Range [0, log(1 + gain N)] (5.77 for the defaults). */
/* The image channel the spectrum is taken of (step 1). */
typedef enum idra_spectrum_channel {
  IDRA_SPECTRUM_LUMA = 0,    /* BT.601 luma (default): a saturated colour on white has anything from strong
                              * (blue) to almost no (yellow) contrast, so a colour star and a black star differ */
  IDRA_SPECTRUM_MIN_RGB = 1, /* min(R, G, B) of each pixel: 0 for black and for every fully saturated colour
                              * alike, unchanged for white and grays, so a shape's outline looks the same
                              * whatever its colour; taken per pixel before the (linear) decimation */
} idra_spectrum_channel;

typedef struct idra_lpspectrum_params {
  idra_logpolar_params geometry; /* size, rings, wedges, radii (contrast ignored) */
  idra_s sigma;                  /* Gaussian low-pass, px, 1.5 .. 6 (default 3) */
  uint16_t harmonics;            /* 1 .. min(wedges/2 + 1, IDRA_SPECTRUM_MAX_HARMONICS) (default 9) */
  idra_s gain;                   /* > 0 (default 10) */
  idra_spectrum_channel channel; /* luma (default) or min_rgb */
  uint16_t skip_low;             /* harmonics 1 .. skip_low are left out, 0 .. harmonics - 2 (default 0): k = 1
                                  * grows with the shape's offset from the view centre and k = 2 with its
                                  * perspective stretch on an oblique wall, neither says which shape it is */
  idra_s recentre;               /* px, 0 .. r_outer (default 0 = off): the map is centred on the centroid of
                                  * the ink (the disk's brightest value minus each value) within this radius
                                  * of the frame centre, in whole half-res pixels (2 px; to the sub-pixel
                                  * with affine_max), so a shape near the fovea is sampled about its own
                                  * centre wherever the walk left it */
  uint16_t size_rings;           /* 0 (default): the output has the map's rings. 1 .. rings: size-normalised
                                  * output of this many rings, cut from the map so that the shape's edge
                                  * (the first ring whose ink falls below half the centre ring's) lands on
                                  * ring size_inside, by linear interpolation between rings: a shape seen
                                  * nearer or farther (a board off to the side is farther) keeps its
                                  * spectrum. With nothing at the centre the cut starts at ring 0 */
  uint16_t size_inside;          /* 0 .. size_rings - 1 (default 0) */
  idra_s affine_max;             /* 0 (default: off), or 1 .. 2: with recentre on, the map is sampled through
                                  * the ink's second moments, A = S^(1/2) / det(S)^(1/4) about the centroid
                                  * to the sub-pixel (area kept, at most this stretch along an axis), so a
                                  * shape squashed by an oblique view (a wall 50 degrees to the side: 0.64)
                                  * is sampled as if seen square on; regular shapes have round moments and
                                  * keep their map */
} idra_lpspectrum_params;

/* A built spectrum filter: the struct points into the arena given to init. */
typedef struct idra_lpspectrum {
  idra_lpspectrum_params params;
  uint16_t taps;         /* K, window side in half-res px (odd) */
  int32_t u_min, v_min;  /* half-res coordinates of scratch[0] */
  uint16_t su, sv;       /* scratch size (half-res px) */
  uint32_t *origin;      /* per cell: window origin index in scratch (row-major) */
  uint8_t *phase;        /* per cell: x phase, y phase (2 bytes) */
  uint16_t *weights;     /* 256 phases x K, Q12, each row sums to 4096 */
  int16_t *dft;          /* harmonics x wedges cos then harmonics x wedges sin, Q14 */
  int32_t *scratch;      /* su x sv half-res luma (Q16) */
  int32_t reach;         /* recentre radius in half-res px (0 = off) */
  int32_t cu, cv;        /* scratch coordinates of the half-res pixel nearest the frame centre */
  int32_t shift_u, shift_v; /* the last frame's recentring shift, half-res px (telemetry, tests) */
  int32_t *ring;         /* wedges blurred samples of one ring (Q16) */
  int32_t *map;          /* rings x wedges blurred samples (size_rings > 0 only, else NULL) */
  idra_s edge;           /* the last frame's shape edge, fractional ring (size_rings > 0; telemetry, tests) */
  idra_s *base;          /* per cell: sample offset from the frame centre, x then y, px (affine_max > 0) */
  uint32_t *w_origin;    /* per cell: this frame's window origin through the moments (affine_max > 0) */
  uint8_t *w_phase;      /* per cell: its phases (affine_max > 0) */
  idra_s warp[4];        /* the last frame's sampling matrix a11 a12 a21 a22 (identity when off; telemetry, tests) */
  idra_s at[2];          /* the last frame's sampling centre through the moments, px (affine_max > 0) */
  uint64_t *luma_row;    /* 2 su + 4 packed RGB pixels of one full-res row */
  uint64_t *binom_rows;  /* 8 x su horizontally decimated rows, packed RGB */
} idra_lpspectrum;

/* Defaults: the 32 x 32 map of idra_logpolar_default_params, sigma 3, 9 harmonics, gain 10. */
idra_lpspectrum_params idra_lpspectrum_default_params(uint16_t width, uint16_t height);

/* Arena bytes idra_lpspectrum_init needs (0 for invalid params). */
size_t idra_lpspectrum_bytes(const idra_lpspectrum_params *params);

/* Checks params and builds the tables. On failure the arena is left as it was. */
int idra_lpspectrum_init(idra_lpspectrum *sp, const idra_lpspectrum_params *params, idra_arena *arena) IDRA_MUST_CHECK;

/* Output length: (size_rings, or rings) * (harmonics - skip_low). */
size_t idra_lpspectrum_len(const idra_lpspectrum *sp);

/* The same from the parameters alone (0 if they are invalid). */
size_t idra_lpspectrum_params_len(const idra_lpspectrum_params *params);

/* The spectrum of a frame into out[0 .. rings*harmonics). The filter keeps
 * per-step scratch in its arena storage, so it is not const: one call at a
 * time per filter. Errors as idra_logpolar_gray. */
int idra_logpolar_spectrum(idra_lpspectrum *sp, const idra_image *img, idra_s *out) IDRA_MUST_CHECK;

/* Step 1 alone: the low-passed log-polar luma, out[0 .. rings*wedges) in
 * [0, 1], laid out like idra_logpolar_gray (for tests and viewers). */
int idra_logpolar_blurred(idra_lpspectrum *sp, const idra_image *img, idra_s *out) IDRA_MUST_CHECK;

/* cartesian_rgb: the frame as packed RGB bytes (width * height * 3; a gray
 * frame is expanded to R = G = B) into out, for viewers (§5.1.3: not used by
 * the architecture). IDRA_ENOMEM if out_size is too small, IDRA_EINVAL for
 * NULL pointers, an unknown format or a short stride. */
int idra_cartesian_rgb(const idra_image *img, uint8_t *out, size_t out_size) IDRA_MUST_CHECK;

/* joint_vector (§5.2.3 rightArmPosition): per joint, the angle scaled from
 * its limits to [0, 1], (q - lo) / (hi - lo), clamped (a reading slightly
 * past a limit gives 0 or 1). The thesis passed radians; scaling makes the
 * vector commensurable with the [0, 1] image filters. */
typedef struct idra_jointvec {
  uint32_t count;                /* joints, 1..IDRA_JOINTS_MAX */
  idra_s lo[IDRA_JOINTS_MAX];    /* lower limits, rad */
  idra_s scale[IDRA_JOINTS_MAX]; /* 1 / (hi - lo), 1/rad */
} idra_jointvec;

/* Stores the limits of count joints: lo[i] < hi[i] (radians). */
int idra_jointvec_init(idra_jointvec *jv, uint32_t count, const idra_s *lo, const idra_s *hi) IDRA_MUST_CHECK;

/* out[i] = clamp((angles[i] - lo[i]) / (hi[i] - lo[i]), 0, 1), i < count. */
int idra_joint_vector(const idra_jointvec *jv, const idra_s *angles, idra_s *out) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif

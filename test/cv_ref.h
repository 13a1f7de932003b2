/* OpenCV references for the filter tests (test-only). OpenCV 4 has no C API,
 * so cv_ref.cpp wraps the calls behind this C interface. */
#ifndef IDRA_TEST_CV_REF_H
#define IDRA_TEST_CV_REF_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum cvref_kind {
  CVREF_GRAY = 0,       /* cvtColor(COLOR_RGB2GRAY) on the float frame */
  CVREF_SATURATION = 1, /* cvtColor(COLOR_RGB2HSV) on the float frame, channel S */
  CVREF_BLURRED = 2,    /* the gray frame through GaussianBlur(sigma) */
} cvref_kind;

/* Samples a packed 8-bit frame (channels 3 = RGB or 1 = gray, values / 255)
 * at log-polar cells around centre (cx, cy): for each ring radius r_i,
 *   cv::warpPolar(src, dst, Size(2, wedges), centre, (r_i + 1)^2, INTER_LINEAR | WARP_POLAR_LOG)
 * and out[i * wedges + j] = dst(j, 1), the point c + r_i (cos 2 pi j / wedges,
 * sin 2 pi j / wedges). The frame is first padded by replicating its edge
 * (copyMakeBorder BORDER_REPLICATE), so points near or past the border read
 * the replicated edge, as the library does. sigma is used by CVREF_BLURRED
 * only (BORDER_REPLICATE, kernel size chosen by OpenCV). Returns 0 on success. */
int cvref_logpolar(const uint8_t *pixels, int width, int height, int channels, cvref_kind kind, double sigma,
                   double cx, double cy, const double *radii, int rings, int wedges, double *out);

#ifdef __cplusplus
}
#endif
#endif

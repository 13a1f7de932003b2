// OpenCV references behind the C interface of cv_ref.h (test-only).
#include "cv_ref.h"

#include <cmath>
#include <exception>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

extern "C" int cvref_logpolar(const uint8_t *pixels, int width, int height, int channels, cvref_kind kind,
                              double sigma, double cx, double cy, const double *radii, int rings, int wedges,
                              double *out) {
  if (!pixels || !radii || !out || width < 1 || height < 1 || rings < 1 || wedges < 1 ||
      (channels != 1 && channels != 3))
    return -1;
  try {
    cv::setNumThreads(0);  // no worker threads in a unit test
    double r_max = 0;
    for (int i = 0; i < rings; i++) r_max = std::max(r_max, radii[i]);
    // Enough margin for the outermost point, its bilinear taps and a 4-sigma blur.
    const int margin = (int)std::ceil(r_max + 4 * sigma) + 4;
    cv::Mat frame(height, width, channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<uint8_t *>(pixels));
    cv::Mat padded, unit, plane;
    cv::copyMakeBorder(frame, padded, margin, margin, margin, margin, cv::BORDER_REPLICATE);
    padded.convertTo(unit, channels == 3 ? CV_32FC3 : CV_32FC1, 1.0 / 255.0);
    if (kind == CVREF_SATURATION) {
      if (channels == 1) {
        plane = cv::Mat::zeros(unit.size(), CV_32FC1);
      } else {
        cv::Mat hsv;
        cv::cvtColor(unit, hsv, cv::COLOR_RGB2HSV);
        cv::extractChannel(hsv, plane, 1);
      }
    } else {
      if (channels == 3)
        cv::cvtColor(unit, plane, cv::COLOR_RGB2GRAY);
      else
        plane = unit;
      if (kind == CVREF_BLURRED) {
        cv::Mat blurred;
        cv::GaussianBlur(plane, blurred, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
        plane = blurred;
      }
    }
    const cv::Point2f centre((float)(cx + margin), (float)(cy + margin));
    for (int i = 0; i < rings; i++) {
      cv::Mat dst;
      cv::warpPolar(plane, dst, cv::Size(2, wedges), centre, (radii[i] + 1) * (radii[i] + 1),
                    cv::INTER_LINEAR | cv::WARP_POLAR_LOG);
      for (int j = 0; j < wedges; j++) out[i * wedges + j] = dst.at<float>(j, 1);
    }
  } catch (const std::exception &) {
    return -2;
  }
  return 0;
}

#include "image_io.h"

#include <cstdlib>
#include <cstring>
#include <exception>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

extern "C" int sim_image_read(const char *path, uint8_t **rgb, int *width, int *height) {
  try {
    cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty() || bgr.cols > 8192 || bgr.rows > 8192) return -1;
    cv::Mat out;
    cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
    size_t n = (size_t)out.cols * (size_t)out.rows * 3;
    uint8_t *buf = static_cast<uint8_t *>(std::malloc(n));
    if (!buf) return -1;
    for (int r = 0; r < out.rows; r++) std::memcpy(buf + (size_t)r * out.cols * 3, out.ptr(r), (size_t)out.cols * 3);
    *rgb = buf, *width = out.cols, *height = out.rows;
    return 0;
  } catch (const std::exception &) {
    return -1;
  }
}

extern "C" int sim_image_write(const char *path, const uint8_t *rgb, int width, int height) {
  try {
    cv::Mat in(height, width, CV_8UC3, const_cast<uint8_t *>(rgb)), bgr;
    cv::cvtColor(in, bgr, cv::COLOR_RGB2BGR);
    return cv::imwrite(path, bgr) ? 0 : -1;
  } catch (const std::exception &) {
    return -1;
  }
}

// One picture of a view_model: the window and --headless draw the same
// pixels (the screenshot test compares them). Layout constants are here so
// that tests can find a panel's pixels from the logged data.
#ifndef IDRA_VIEW_COMPOSE_HPP
#define IDRA_VIEW_COMPOSE_HPP
#include <opencv2/core.hpp>
#include <string>

#include "view_model.h"

namespace view {

constexpr int kWidth = 1280, kHeight = 720;
// The wall panel: gaze points on the wall (m), x right in [-kWallX, kWallX],
// y up in [kWallYMin, kWallYMax], drawn into kWallRect.
const cv::Rect kWallRect(840, 40, 430, 330);
constexpr double kWallX = 3.0, kWallYMin = -1.8, kWallYMax = 2.5;
// The pixel of a wall point (for the panel and its test).
cv::Point wall_pixel(double x, double y);
const cv::Scalar kGazeColour(40, 40, 230); // BGR: the current gaze marker

// What the footer says beside the model: replay speed, paused, frames the
// viewer dropped (filled by the caller).
struct Footer {
  std::string source;
  double speed = 1;
  bool paused = false;
};

// Draws m into canvas (resized to kWidth x kHeight, BGR).
void compose(const view_model &m, const Footer &f, cv::Mat &canvas);

} // namespace view
#endif

#include "view_compose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace view {
namespace {

const cv::Scalar kBackground(30, 30, 30), kPanel(45, 45, 45), kText(220, 220, 220), kDim(140, 140, 140);
const cv::Scalar kPhylo(60, 60, 230), kOnto(230, 140, 40), kRelevant(80, 200, 80); // BGR: red, blue, green
const cv::Scalar kPickColour[VIEW_PICK_KINDS] = {{80, 200, 80}, {40, 200, 230}, {230, 140, 40}, {150, 150, 150}};
const char *const kPickName[VIEW_PICK_KINDS] = {"best", "untried", "new", "random"};

void text(cv::Mat &c, const std::string &s, cv::Point at, double scale = 0.45, const cv::Scalar &colour = kText) {
  cv::putText(c, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string fmt(const char *f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char *f, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, f);
  vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

void panel(cv::Mat &c, const cv::Rect &r, const std::string &title) {
  cv::rectangle(c, r, kPanel, cv::FILLED);
  text(c, title, {r.x, r.y - 6}, 0.45, kDim);
}

// The ring buffer's i-th oldest entry.
int history_at(const view_model &m, int i) {
  return (m.history_head - m.history_n + i + VIEW_HISTORY) % VIEW_HISTORY;
}

void camera(cv::Mat &c, const view_model &m) {
  const cv::Rect r(10, 40, 480, 360);
  panel(c, r, m.have_frame ? fmt("camera, seq %lld", (long long)m.frame_seq) : "camera (no frame yet)");
  if (!m.have_frame) return;
  cv::Mat rgb(m.height, m.width, CV_8UC3, m.rgb), bgr, big;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  double s = std::min((double)r.width / m.width, (double)r.height / m.height);
  cv::resize(bgr, big, cv::Size((int)(m.width * s), (int)(m.height * s)), 0, 0, cv::INTER_NEAREST);
  big.copyTo(c(cv::Rect(r.x, r.y, big.cols, big.rows)));
  cv::Point centre(r.x + big.cols / 2, r.y + big.rows / 2);
  float radius = m.filter.ready ? m.filter.r_outer : (float)m.height / 2; // the fovea: the log-polar map's reach
  cv::circle(c, centre, (int)(radius * s), kGazeColour, 1, cv::LINE_AA);
  cv::drawMarker(c, centre, kGazeColour, cv::MARKER_CROSS, 10, 1);
  if (m.ball_in_front)
    cv::circle(c, {r.x + (int)(m.ball_image[0] * s), r.y + (int)(m.ball_image[1] * s)}, 6, {0, 220, 255}, 2);
}

void filter(cv::Mat &c, const view_model &m) {
  const cv::Rect r(510, 40, 310, 310);
  const view_filter &f = m.filter;
  panel(c, r, f.ready ? "filter: " + std::string(f.name) : "filter (none)");
  if (!f.ready) return;
  cv::Mat v(f.rows, f.cols, CV_32F, f.values), u8, big, colour;
  double lo, hi;
  cv::minMaxLoc(v, &lo, &hi);
  // stretched to the map's range; a flat map is shown as its value (the maps are in [0, 1])
  bool flat = hi - lo < 1e-6;
  v.convertTo(u8, CV_8U, flat ? 255.0 : 255.0 / (hi - lo), flat ? 0.0 : -lo * 255.0 / (hi - lo));
  cv::resize(u8, big, r.size(), 0, 0, cv::INTER_NEAREST);
  cv::cvtColor(big, colour, cv::COLOR_GRAY2BGR);
  colour.copyTo(c(r));
  text(c, fmt("rows: rings, columns: %s; %.3g..%.3g", f.spec.kind == IDRA_FILTER_LOGPOLAR_SPECTRUM ? "harmonics" : "wedges",
              lo, hi), {r.x, r.y + r.height + 16}, 0.4, kDim);
}

void wall(cv::Mat &c, const view_model &m) {
  panel(c, kWallRect, m.have_truth ? fmt("gaze on the wall: board %s, phase %d", m.board[0] ? m.board : "none", m.phase + 1)
                                   : "gaze on the wall (no ground truth)");
  cv::line(c, wall_pixel(-kWallX, 0), wall_pixel(kWallX, 0), kDim, 1);
  cv::line(c, wall_pixel(0, kWallYMin), wall_pixel(0, kWallYMax), kDim, 1);
  const view_trail &t = m.gaze_trail;
  for (int i = 1; i < t.n; i++) { // oldest first, fading in
    const float *a = t.p[(t.head - t.n + i - 1 + VIEW_TRAIL) % VIEW_TRAIL], *b = t.p[(t.head - t.n + i + VIEW_TRAIL) % VIEW_TRAIL];
    double k = 0.25 + 0.75 * i / t.n;
    cv::line(c, wall_pixel(a[0], a[1]), wall_pixel(b[0], b[1]), cv::Scalar(200 * k, 200 * k, 200 * k), 1, cv::LINE_AA);
  }
  if (m.have_truth && m.gaze_valid) { // drawn last: above the trail
    cv::circle(c, wall_pixel(m.gaze[0], m.gaze[1]), 7, kGazeColour, cv::FILLED, cv::LINE_AA);
  }
  text(c, "trail: the last 200 gazes", {kWallRect.x + 6, kWallRect.y + kWallRect.height - 8}, 0.4, kDim);
}

void modules(cv::Mat &c, const view_model &m) {
  const cv::Rect r(10, 440, 480, 270);
  panel(c, r, "modules: categories, largest activations, winner's Hebbian weight");
  int y = r.y + 18;
  for (int i = 0; i < m.n_modules && y < r.y + r.height - 10; i++) {
    const view_module &v = m.modules[i];
    std::string w = v.winner >= 0 ? fmt("winner %d: w %.2f%s", v.winner, v.winner_weight, v.winner_fixed ? " fixed" : "") : "no category";
    text(c, fmt("%s  %d cat.  %s", v.name, v.categories, w.c_str()), {r.x + 6, y});
    y += 6;
    for (int k = 0; k < v.n_top; k++) {
      int len = (int)std::lround(std::clamp(v.top_value[k], 0.0f, 1.0f) * 300);
      cv::rectangle(c, cv::Rect(r.x + 60, y + 2, std::max(1, len), 9), k == 0 ? kRelevant : kDim, cv::FILLED);
      text(c, fmt("%d", v.top_index[k]), {r.x + 10, y + 11}, 0.38, kDim);
      text(c, fmt("%.2f", v.top_value[k]), {r.x + 66 + len, y + 11}, 0.38, kDim);
      y += 12;
    }
    y += 14;
  }
}

void charts(cv::Mat &c, const view_model &m) {
  const cv::Rect r(510, 440, 400, 270);
  const char *name = m.n_modules ? m.modules[m.n_modules - 1].name : "-";
  panel(c, r, fmt("signals of %s, last %d steps", name, VIEW_HISTORY));
  const cv::Scalar colours[3] = {kPhylo, kOnto, kRelevant};
  const char *labels[3] = {"phylogenetic", "ontogenetic", "relevant"};
  int h = (r.height - 20) / 3;
  for (int s = 0; s < 3; s++) {
    cv::Rect band(r.x + 4, r.y + 6 + s * (h + 4), r.width - 8, h - 4);
    cv::rectangle(c, band, kBackground, cv::FILLED);
    for (int i = 1; i < m.history_n; i++) {
      auto px = [&](int k) {
        float v = std::clamp(m.history[s][history_at(m, k)], 0.0f, 1.0f);
        return cv::Point(band.x + k * band.width / VIEW_HISTORY, band.y + band.height - 1 - (int)(v * (band.height - 1)));
      };
      cv::line(c, px(i - 1), px(i), colours[s], 1, cv::LINE_AA);
    }
    text(c, labels[s], {band.x + 4, band.y + 14}, 0.4, colours[s]); // above the data
  }
}

void behavior(cv::Mat &c, const view_model &m) {
  const cv::Rect r(930, 440, 340, 270);
  panel(c, r, "dynamic behavior");
  int counts[VIEW_PICK_KINDS] = {0}, n = 0;
  for (int i = 0; i < m.history_n; i++) {
    int k = m.picks[history_at(m, i)];
    if (k >= 0) counts[k]++, n++;
  }
  if (!n) {
    text(c, "none in this net", {r.x + 6, r.y + 20}, 0.45, kDim);
    return;
  }
  text(c, fmt("table: %d states x %d movements", m.states, m.movements), {r.x + 6, r.y + 18});
  for (int k = 0, x = r.x + 6; k < VIEW_PICK_KINDS; k++) { // the pick mix of the last steps, one bar
    int w = (r.width - 12) * counts[k] / n;
    cv::rectangle(c, cv::Rect(x, r.y + 28, std::max(0, w), 14), kPickColour[k], cv::FILLED);
    text(c, fmt("%s %d%%", kPickName[k], 100 * counts[k] / n), {r.x + 6 + k * 82, r.y + 58}, 0.38, kPickColour[k]);
    x += w;
  }
  // the hand, seen from the front (y right to left as the robot's right arm, z up), high-instinct steps red
  const cv::Rect v(r.x + 6, r.y + 70, r.width - 12, r.height - 90);
  cv::rectangle(c, v, kBackground, cv::FILLED);
  auto px = [&](const float *p) {
    return cv::Point(v.x + (int)((0.05 - p[1]) / 0.45 * v.width), v.y + v.height - (int)((p[2] + 0.15) / 0.45 * v.height));
  };
  const view_trail &t = m.hand_trail;
  for (int i = 0; i < t.n; i++) {
    const float *p = t.p[(t.head - t.n + i + VIEW_TRAIL) % VIEW_TRAIL];
    cv::circle(c, px(p), 2, p[3] > 0 ? kPhylo : kDim, cv::FILLED);
  }
  text(c, fmt("hand %.2f %.2f %.2f m (torso); red: instinct > 0.8", m.hand[0], m.hand[1], m.hand[2]),
       {v.x + 4, v.y + v.height + 14}, 0.38, kDim);
}

const char *mode_name(int mode) {
  return mode == 1 ? "train-net" : mode == 2 ? "train-motor" : mode == 3 ? "run" : "-";
}

// A node of a placed net: whom it waits for and when it last heard the others.
void node_line(cv::Mat &c, const view_model &m) {
  std::string line = fmt("node %s  |  %s  |", m.node, m.waiting_for[0] ? fmt("waiting for %s", m.waiting_for).c_str() : "not waiting");
  for (int k = 0; k < m.n_peers; k++)
    line += m.peer_heard_s[k] < 0 ? fmt("  %s never heard", m.peer_name[k])
            : m.peer_ended[k]     ? fmt("  %s ended", m.peer_name[k])
                                  : fmt("  %s heard %.1f s ago", m.peer_name[k], m.peer_heard_s[k]);
  line += fmt("  |  %lld link timeouts", m.link_timeouts);
  text(c, line, {10, 416}, 0.42, m.waiting_for[0] ? kRelevant : kDim);
}

} // namespace

cv::Point wall_pixel(double x, double y) {
  x = std::clamp(x, -kWallX, kWallX), y = std::clamp(y, kWallYMin, kWallYMax);
  return {kWallRect.x + (int)std::lround((x + kWallX) / (2 * kWallX) * (kWallRect.width - 1)),
          kWallRect.y + (int)std::lround((kWallYMax - y) / (kWallYMax - kWallYMin) * (kWallRect.height - 1))};
}

void compose(const view_model &m, const Footer &f, cv::Mat &canvas) {
  canvas.create(kHeight, kWidth, CV_8UC3);
  canvas.setTo(kBackground);
  text(canvas,
       fmt("%s  mode %s %3.0f%%  seq %lld  session %lld  |  %lld events, %lld undecodable, %lld frames dropped by the viewer  "
           "|  core: %lld malformed, %lld stale  |  %s%gx",
           f.source.c_str(), mode_name(m.mode), 100.0 * m.progress, (long long)m.seq, (long long)m.session, m.events,
           m.undecodable, m.dropped_frames, m.dropped_messages, m.stale_messages, f.paused ? "paused " : "", f.speed),
       {10, 18}, 0.42);
  if (m.node[0]) node_line(canvas, m);
  camera(canvas, m);
  filter(canvas, m);
  wall(canvas, m);
  modules(canvas, m);
  charts(canvas, m);
  behavior(canvas, m);
}

} // namespace view

#include "acslam/sim/visualize.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace acslam {
namespace sim {

cv::Mat renderTopView(const World& world, const std::vector<std::vector<TrajectoryPoint>>& trajectories,
                      const std::vector<std::string>& names, int max_side) {
  const WorldGeometry& g = *world.geometry;
  // drawn at an integer scale of at least 3 pixels per cell, then resized to max_side
  const int scale = std::max(3, (max_side + std::max(g.width(), g.height()) - 1) / std::max(g.width(), g.height()));
  cv::Mat img(g.height() * scale, g.width() * scale, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - g.originX()) / g.resolution() * scale),
                     static_cast<int>((g.height() - (y - g.originY()) / g.resolution()) * scale));
  };
  // unreachable floor light gray, solids by height
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      cv::Scalar c(255, 255, 255);
      const int8_t gt = world.ground_truth.at(x, y);
      if (gt < 0) c = cv::Scalar(225, 225, 225);
      if (g.wallCell(x, y)) c = cv::Scalar(40, 40, 40);
      if (c != cv::Scalar(255, 255, 255)) {
        const cv::Point p0(x * scale, (g.height() - 1 - y) * scale);
        cv::rectangle(img, p0, p0 + cv::Point(scale - 1, scale - 1), c, cv::FILLED);
      }
    }
  std::vector<std::size_t> order(g.boxes().size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return g.boxes()[a].zmax() < g.boxes()[b].zmax(); });
  for (std::size_t i : order) {
    const Box& b = g.boxes()[i];
    const double c = std::cos(b.yaw), s = std::sin(b.yaw), hx = 0.5 * b.size[0], hy = 0.5 * b.size[1];
    std::vector<cv::Point> pts;
    for (const auto& k : {std::make_pair(-1, -1), std::make_pair(1, -1), std::make_pair(1, 1), std::make_pair(-1, 1)})
      pts.push_back(px(b.center[0] + c * k.first * hx - s * k.second * hy, b.center[1] + s * k.first * hx + c * k.second * hy));
    // darker = taller; texture 0 (plain) surfaces in blue-gray
    const int shade = static_cast<int>(200 - std::min(1.0, b.zmax() / std::max(0.1, g.maxHeight())) * 160);
    const cv::Scalar col = b.texture <= 0.0 ? cv::Scalar(200, 140, 110) : cv::Scalar(shade, shade, shade);
    if (b.zmin() > kGroundRobotHeight) {
      // passable (a table top): outline only, ground robots drive under it
      cv::polylines(img, pts, true, col, 2, cv::LINE_AA);
    } else {
      cv::fillConvexPoly(img, pts, col, cv::LINE_AA);
    }
  }
  static const cv::Scalar colors[] = {{0, 0, 220}, {220, 90, 0}, {0, 160, 0}, {200, 0, 200}, {0, 170, 220}, {120, 60, 0}};
  for (std::size_t r = 0; r < trajectories.size(); ++r) {
    const cv::Scalar col = colors[r % 6];
    const auto& t = trajectories[r];
    for (std::size_t k = 1; k < t.size(); ++k) cv::line(img, px(t[k - 1].x, t[k - 1].y), px(t[k].x, t[k].y), col, 2, cv::LINE_AA);
    if (!t.empty()) {
      cv::circle(img, px(t.front().x, t.front().y), 6, col, 2, cv::LINE_AA);
      const auto& e = t.back();
      cv::arrowedLine(img, px(e.x, e.y), px(e.x + 0.5 * std::cos(e.yaw), e.y + 0.5 * std::sin(e.yaw)), col, 2, cv::LINE_AA, 0, 0.4);
      if (r < names.size())
        cv::putText(img, names[r], px(e.x, e.y) + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, col, 1, cv::LINE_AA);
    }
  }
  const double f = static_cast<double>(max_side) / std::max(img.cols, img.rows);
  if (f < 1.0) cv::resize(img, img, cv::Size(), f, f, cv::INTER_AREA);
  return img;
}

cv::Mat colorizeDepth(const cv::Mat& depth, double max_range) {
  cv::Mat d8;
  depth.convertTo(d8, CV_8U, 255.0 / max_range);
  cv::Mat color;
  cv::applyColorMap(d8, color, cv::COLORMAP_TURBO);
  color.setTo(cv::Scalar(0, 0, 0), depth == 0);
  return color;
}

cv::Ptr<cv::ORB> makeOrb(int features) { return cv::ORB::create(features, 1.2f, 4, 15, 0, 2, cv::ORB::HARRIS_SCORE, 15, 12); }

std::vector<cv::KeyPoint> detectOrb(const cv::Mat& intensity, int features) {
  std::vector<cv::KeyPoint> kp;
  makeOrb(features)->detect(intensity, kp);
  return kp;
}

}  // namespace sim
}  // namespace acslam

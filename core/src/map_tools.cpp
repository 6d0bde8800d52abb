#include "acslam/map_tools.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace acslam {

GridMap revealFrom(const GridMap& truth, const Point2D& start, double radius, int occupied_from) {
  GridMap out(truth.width(), truth.height(), truth.resolution(), truth.origin(), GridMap::kUnknown);
  const double res = truth.resolution();
  // Enough rays that neighbouring rays are less than half a cell apart at the full radius.
  const int rays = std::max(360, static_cast<int>(std::ceil(2.0 * M_PI * radius / (0.5 * res))));
  const double step = 0.5 * res;
  for (int i = 0; i < rays; ++i) {
    const double a = 2.0 * M_PI * i / rays;
    const double ca = std::cos(a), sa = std::sin(a);
    for (double r = 0.0; r <= radius; r += step) {
      Cell c;
      if (!truth.worldToCell({start.x + r * ca, start.y + r * sa}, &c)) break;
      const int8_t v = truth.at(c);
      if (v < 0) break;
      out.set(c, v);
      if (v >= occupied_from) break;
    }
  }
  return out;
}

cv::Mat renderMap(const GridMap& map, int scale) {
  cv::Mat img(map.height(), map.width(), CV_8UC3);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const int8_t v = map.at(x, y);
      unsigned char g = v < 0 ? 160 : static_cast<unsigned char>(255 - v * 255 / 100);
      img.at<cv::Vec3b>(map.height() - 1 - y, x) = cv::Vec3b(g, g, g);
    }
  }
  if (scale > 1) cv::resize(img, img, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return img;
}

namespace {
cv::Point toPixel(const GridMap& map, const Cell& c, int scale) {
  return {c.x * scale + scale / 2, (map.height() - 1 - c.y) * scale + scale / 2};
}
}  // namespace

void drawFrontiers(cv::Mat& image, const GridMap& map, const Frontiers& frontiers, const cv::Scalar& cell_color,
                   const cv::Scalar& point_color, int scale) {
  for (const Frontier& f : frontiers) {
    for (const Cell& c : f.cells) {
      const cv::Point p = toPixel(map, c, scale);
      cv::rectangle(image, {p.x - scale / 2, p.y - scale / 2}, {p.x + (scale - 1) / 2, p.y + (scale - 1) / 2},
                    cell_color, cv::FILLED);
    }
  }
  for (const Frontier& f : frontiers) {
    const cv::Point p = toPixel(map, map.worldToCellUnchecked(f.point), scale);
    cv::circle(image, p, std::max(3, 2 * scale), point_color, 2, cv::LINE_AA);
  }
}

void drawMarker(cv::Mat& image, const GridMap& map, const Point2D& pt, const cv::Scalar& color, int scale) {
  const cv::Point p = toPixel(map, map.worldToCellUnchecked(pt), scale);
  cv::drawMarker(image, p, color, cv::MARKER_TILTED_CROSS, std::max(9, 4 * scale), 2, cv::LINE_AA);
}

}  // namespace acslam

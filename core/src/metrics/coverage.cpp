#include "acslam/metrics/coverage.h"

#include <algorithm>
#include <cmath>

namespace acslam {

CoverageMeter::CoverageMeter(const GridMap& truth, const Pose2D& truth_in_map, double free_area)
    : cell_area_(truth.cellArea()), free_area_(free_area) {
  const double c = std::cos(truth_in_map.yaw), s = std::sin(truth_in_map.yaw);
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x) {
      if (truth.at(x, y) != 0) continue;
      const Point2D p = truth.cellCenter(x, y);
      centres_.push_back({truth_in_map.x + c * p.x - s * p.y, truth_in_map.y + s * p.x + c * p.y});
    }
}

double CoverageMeter::operator()(const GridMap& map, bool free_only) {
  if (map.empty() || free_area_ <= 0) return 0.0;
  const Pose2D& o = map.origin();
  if (map.width() != width_ || map.height() != height_ || map.resolution() != resolution_ || o.x != origin_.x ||
      o.y != origin_.y || o.yaw != origin_.yaw) {
    width_ = map.width();
    height_ = map.height();
    resolution_ = map.resolution();
    origin_ = o;
    indices_.clear();
    for (const Point2D& p : centres_) {
      Cell c;
      if (map.worldToCell(p, &c)) indices_.push_back(map.index(c.x, c.y));
    }
  }
  const std::vector<int8_t>& d = map.data();
  long seen = 0;
  for (std::size_t i : indices_) seen += d[i] >= 0 && (!free_only || d[i] < 25);
  return std::min(100.0, 100.0 * seen * cell_area_ / free_area_);
}

}  // namespace acslam

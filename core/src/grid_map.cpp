#include "acslam/grid_map.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "acslam/errors.h"

namespace acslam {

GridMap::GridMap(int width, int height, double resolution, Pose2D origin, int8_t fill)
    : width_(width), height_(height), resolution_(resolution), origin_(origin), cos_(std::cos(origin.yaw)), sin_(std::sin(origin.yaw)) {
  if (width < 0 || height < 0) {
    std::ostringstream os;
    os << "grid size " << width << " x " << height << " is negative";
    throw MapError(os.str());
  }
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    std::ostringstream os;
    os << "grid resolution " << resolution << " must be > 0";
    throw MapError(os.str());
  }
  data_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

Point2D GridMap::cellCenter(int x, int y) const {
  const double lx = (x + 0.5) * resolution_;
  const double ly = (y + 0.5) * resolution_;
  return {origin_.x + cos_ * lx - sin_ * ly, origin_.y + sin_ * lx + cos_ * ly};
}

Cell GridMap::worldToCellUnchecked(const Point2D& p) const {
  const double dx = p.x - origin_.x, dy = p.y - origin_.y;
  const double lx = cos_ * dx + sin_ * dy;
  const double ly = -sin_ * dx + cos_ * dy;
  return {static_cast<int>(std::floor(lx / resolution_)), static_cast<int>(std::floor(ly / resolution_))};
}

bool GridMap::worldToCell(const Point2D& p, Cell* out) const {
  const Cell c = worldToCellUnchecked(p);
  if (!inBounds(c)) return false;
  if (out) *out = c;
  return true;
}

std::size_t GridMap::countFree(int free_below) const {
  return static_cast<std::size_t>(
      std::count_if(data_.begin(), data_.end(), [&](int8_t v) { return v >= 0 && v < free_below; }));
}

std::size_t GridMap::countOccupied(int occupied_from) const {
  return static_cast<std::size_t>(
      std::count_if(data_.begin(), data_.end(), [&](int8_t v) { return v >= occupied_from; }));
}

std::size_t GridMap::countUnknown() const {
  return static_cast<std::size_t>(std::count_if(data_.begin(), data_.end(), [](int8_t v) { return v < 0; }));
}

}  // namespace acslam

#include "acslam/frontier_utils.h"

#include <limits>

#include "acslam/errors.h"
#include "acslam/parameters.h"

namespace acslam {

bool isFrontierCell(const GridMap& map, int x, int y, const OccupancyThresholds& thr) {
  if (!thr.isFree(map.at(x, y))) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (!dx && !dy) continue;
      const int nx = x + dx, ny = y + dy;
      if (map.inBounds(nx, ny) && OccupancyThresholds::isUnknown(map.at(nx, ny))) return true;
    }
  }
  return false;
}

Frontier makeFrontier(const GridMap& map, std::vector<Cell> cells, const std::string& source) {
  Frontier f;
  f.source = source;
  f.size = static_cast<int>(cells.size());
  double sx = 0, sy = 0;
  for (const Cell& c : cells) {
    const Point2D p = map.cellCenter(c);
    sx += p.x;
    sy += p.y;
  }
  const double n = static_cast<double>(cells.size());
  f.centroid = {sx / n, sy / n};
  double best = std::numeric_limits<double>::infinity();
  for (const Cell& c : cells) {
    const Point2D p = map.cellCenter(c);
    const double d = distance(p, f.centroid);
    if (d < best) {
      best = d;
      f.point = p;
    }
  }
  f.cells = std::move(cells);
  return f;
}

OccupancyThresholds thresholdsFrom(const ParamSet& params, const std::string& id) {
  OccupancyThresholds t;
  t.free_below = static_cast<int>(params.getInt("free_threshold"));
  t.occupied_from = static_cast<int>(params.getInt("occupied_threshold"));
  if (t.free_below > t.occupied_from)
    throw PluginError(id + ": free_threshold " + std::to_string(t.free_below) + " > occupied_threshold " +
                      std::to_string(t.occupied_from));
  return t;
}

}  // namespace acslam

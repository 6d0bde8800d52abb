#include "acslam/plugins/wavefront_frontier_detector.h"

#include <cmath>
#include <deque>
#include <limits>

#include "acslam/errors.h"
#include "acslam/frontier_utils.h"

namespace acslam {

void WavefrontFrontierDetector::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  thr_ = thresholdsFrom(p, id());
  connectivity_ = static_cast<int>(p.getInt("connectivity"));
  if (connectivity_ != 4 && connectivity_ != 8)
    throw PluginError(id() + ": connectivity " + std::to_string(connectivity_) + " must be 4 or 8");
  start_search_radius_ = p.getDouble("start_search_radius");
}

Frontiers WavefrontFrontierDetector::detect(const ExplorationContext& context) {
  requireInitialized("WavefrontFrontierDetector::detect");
  const GridMap* m = context.map(map_);
  if (!m || m->empty()) return {};
  return detectOnMap(*m, context.self().pose.position());
}

Frontiers WavefrontFrontierDetector::detectOnMap(const GridMap& map, const Point2D& robot) const {
  const int w = map.width(), h = map.height();
  if (w == 0 || h == 0) return {};
  // Start cell: the robot's cell, or the nearest free cell within start_search_radius
  // (the robot may sit on a cell its own map marks unknown or inflated).
  Cell start = map.worldToCellUnchecked(robot);
  const auto freeAt = [&](int x, int y) { return map.inBounds(x, y) && thr_.isFree(map.at(x, y)); };
  if (!freeAt(start.x, start.y)) {
    const int r = static_cast<int>(std::ceil(start_search_radius_ / map.resolution()));
    double best = std::numeric_limits<double>::infinity();
    Cell found{-1, -1};
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const double d = dx * dx + dy * dy;
        if (d <= r * r && d < best && freeAt(start.x + dx, start.y + dy)) {
          best = d;
          found = {start.x + dx, start.y + dy};
        }
      }
    if (found.x < 0) return {};  // no known free space near the robot: nothing reachable
    start = found;
  }

  static const int kDx8[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDy8[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int nb = connectivity_;
  std::vector<uint8_t> map_closed(map.size(), 0), frontier_closed(map.size(), 0);
  std::deque<Cell> queue{start};
  map_closed[map.index(start.x, start.y)] = 1;
  Frontiers out;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    if (!frontier_closed[map.index(c.x, c.y)] && isFrontierCell(map, c.x, c.y, thr_)) {
      // Extract the connected frontier containing c.
      std::vector<Cell> cells;
      std::deque<Cell> fq{c};
      frontier_closed[map.index(c.x, c.y)] = 1;
      while (!fq.empty()) {
        const Cell f = fq.front();
        fq.pop_front();
        cells.push_back(f);
        for (int k = 0; k < 8; ++k) {  // frontiers are grouped 8-connected
          const int nx = f.x + kDx8[k], ny = f.y + kDy8[k];
          if (!map.inBounds(nx, ny) || frontier_closed[map.index(nx, ny)]) continue;
          if (!isFrontierCell(map, nx, ny, thr_)) continue;
          frontier_closed[map.index(nx, ny)] = 1;
          fq.push_back({nx, ny});
        }
      }
      out.push_back(makeFrontier(map, std::move(cells), id()));
    }
    for (int k = 0; k < nb; ++k) {
      const int nx = c.x + kDx8[k], ny = c.y + kDy8[k];
      if (!freeAt(nx, ny) || map_closed[map.index(nx, ny)]) continue;
      map_closed[map.index(nx, ny)] = 1;
      queue.push_back({nx, ny});
    }
  }
  return out;
}

}  // namespace acslam

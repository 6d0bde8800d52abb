#include "acslam/frontier_utils.h"

#include <limits>
#include <map>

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

std::vector<std::vector<Cell>> splitFrontierCells(const std::vector<Cell>& cells, int max_steps) {
  if (max_steps <= 0 || cells.empty()) return {cells};
  std::map<std::pair<int, int>, std::size_t> index;
  for (std::size_t i = 0; i < cells.size(); ++i) index[{cells[i].x, cells[i].y}] = i;
  std::vector<int> depth(cells.size(), -1);
  std::vector<bool> taken(cells.size(), false);
  std::vector<std::vector<Cell>> pieces;
  for (std::size_t seed = 0; seed < cells.size(); ++seed) {
    if (taken[seed]) continue;
    std::vector<Cell> piece;
    std::vector<std::size_t> queue = {seed}, visited = {seed};
    depth[seed] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t c = queue[q];
      taken[c] = true;
      piece.push_back(cells[c]);
      if (depth[c] >= max_steps) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = index.find({cells[c].x + dx, cells[c].y + dy});
          if (it == index.end() || taken[it->second] || depth[it->second] >= 0) continue;
          depth[it->second] = depth[c] + 1;
          queue.push_back(it->second);
          visited.push_back(it->second);
        }
    }
    for (std::size_t v : visited) depth[v] = -1;
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

}  // namespace acslam

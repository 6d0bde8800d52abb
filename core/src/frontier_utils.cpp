#include "acslam/frontier_utils.h"

#include <algorithm>
#include <cstdint>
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
  // cell -> its index (the last one for a repeated cell), dense over the cells' bounding box with
  // a border of one, so that every neighbour lookup is one load (a std::map was 2 % of a run)
  int x0 = cells[0].x, x1 = x0, y0 = cells[0].y, y1 = y0;
  for (const Cell& c : cells) {
    x0 = std::min(x0, c.x), x1 = std::max(x1, c.x);
    y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
  }
  const std::int64_t w = static_cast<std::int64_t>(x1) - x0 + 3, h = static_cast<std::int64_t>(y1) - y0 + 3;
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> dense;
  std::map<std::pair<int, int>, std::size_t> sparse;  // a box too large for the dense table
  const bool use_dense = w * h <= std::max<std::int64_t>(1 << 18, 64 * static_cast<std::int64_t>(cells.size()));
  if (use_dense) dense.assign(static_cast<std::size_t>(w * h), kNone);
  auto slot = [&](int x, int y) { return static_cast<std::size_t>((static_cast<std::int64_t>(y) - y0 + 1) * w + (x - x0 + 1)); };
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (use_dense) dense[slot(cells[i].x, cells[i].y)] = i;
    else sparse[{cells[i].x, cells[i].y}] = i;
  }
  auto find = [&](int x, int y) -> std::size_t {
    if (use_dense) return dense[slot(x, y)];  // a neighbour is within the border
    const auto it = sparse.find({x, y});
    return it == sparse.end() ? kNone : it->second;
  };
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
          const std::size_t n = find(cells[c].x + dx, cells[c].y + dy);
          if (n == kNone || taken[n] || depth[n] >= 0) continue;
          depth[n] = depth[c] + 1;
          queue.push_back(n);
          visited.push_back(n);
        }
    }
    for (std::size_t v : visited) depth[v] = -1;
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

}  // namespace acslam

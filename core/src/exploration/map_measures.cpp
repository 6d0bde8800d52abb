#include "acslam/exploration/map_measures.h"

#include <cmath>
#include <cstdlib>

namespace acslam {

double binaryEntropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -p * std::log2(p) - (1.0 - p) * std::log2(1.0 - p);
}

std::vector<Cell> walkCells(const Cell& a, const Cell& b) {
  const int dx = std::abs(b.x - a.x), dy = std::abs(b.y - a.y);
  const int sx = b.x >= a.x ? 1 : -1, sy = b.y >= a.y ? 1 : -1;
  std::vector<Cell> cells;
  cells.reserve(static_cast<std::size_t>(1 + dx + dy));
  Cell c = a;
  cells.push_back(c);
  int ix = 0, iy = 0;
  while (ix < dx || iy < dy) {
    // step along the axis whose next crossing is nearer (ties: x first)
    if ((0.5 + ix) * dy <= (0.5 + iy) * dx) {
      c.x += sx;
      ++ix;
    } else {
      c.y += sy;
      ++iy;
    }
    cells.push_back(c);
  }
  return cells;
}

namespace {

double cellEntropy(const GridMap& map, const Cell& c) {
  const bool known = map.inBounds(c) && !OccupancyThresholds::isUnknown(map.at(c));
  return binaryEntropy(known ? kEntropyPKnown : kEntropyPUnknown);
}

void accumulate(const GridMap& map, const Point2D& a, const Point2D& b, bool skip_first, double* sum, int* n) {
  const auto cells = walkCells(map.worldToCellUnchecked(a), map.worldToCellUnchecked(b));
  for (std::size_t i = skip_first ? 1 : 0; i < cells.size(); ++i) {
    *sum += cellEntropy(map, cells[i]);
    ++*n;
  }
}

}  // namespace

PathEntropy rayEntropy(const GridMap& map, const Point2D& from, const Point2D& to) {
  PathEntropy r;
  double sum = 0;
  accumulate(map, from, to, false, &sum, &r.cells);
  r.mean_entropy = r.cells ? sum / r.cells : 0.0;
  r.length = distance(from, to);
  return r;
}

PathEntropy pathEntropy(const GridMap& map, const Path& path) {
  PathEntropy r;
  if (path.empty()) return r;
  if (path.size() == 1) return rayEntropy(map, path[0].position(), path[0].position());
  double sum = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    accumulate(map, path[i - 1].position(), path[i].position(), i > 1, &sum, &r.cells);
    r.length += distance(path[i - 1].position(), path[i].position());
  }
  r.mean_entropy = r.cells ? sum / r.cells : 0.0;
  return r;
}

double unknownPercentSquare(const GridMap& map, const Point2D& p, double radius) {
  const Cell c = map.worldToCellUnchecked(p);
  const int half = static_cast<int>(std::floor(radius / map.resolution() + 1e-9));
  int in = 0, unknown = 0;
  for (int y = c.y - half; y <= c.y + half; ++y)
    for (int x = c.x - half; x <= c.x + half; ++x) {
      if (!map.inBounds(x, y)) continue;
      ++in;
      unknown += OccupancyThresholds::isUnknown(map.at(x, y));
    }
  return in ? 100.0 * unknown / in : 100.0;
}

namespace {
template <class F>
void forDisc(const GridMap& map, const Point2D& p, double radius, F&& f) {
  const Cell c = map.worldToCellUnchecked(p);
  const int r = static_cast<int>(std::ceil(radius / map.resolution())) + 1;
  for (int y = c.y - r; y <= c.y + r; ++y)
    for (int x = c.x - r; x <= c.x + r; ++x) {
      const Point2D q = map.cellCenter(x, y);
      if (distanceExceeds(p, q, radius + 1e-9)) continue;
      f(map.inBounds(x, y) ? map.at(x, y) : GridMap::kUnknown);
    }
}
}  // namespace

double unknownFractionDisc(const GridMap& map, const Point2D& p, double radius) {
  int n = 0, unknown = 0;
  forDisc(map, p, radius, [&](int8_t v) {
    ++n;
    unknown += OccupancyThresholds::isUnknown(v);
  });
  return n ? static_cast<double>(unknown) / n : 1.0;
}

double unknownAreaDisc(const GridMap& map, const Point2D& p, double radius) {
  int unknown = 0;
  forDisc(map, p, radius, [&](int8_t v) { unknown += OccupancyThresholds::isUnknown(v); });
  return unknown * map.cellArea();
}

}  // namespace acslam

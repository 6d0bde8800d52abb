#include "acslam/plugins/rrt_frontier_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "acslam/errors.h"
#include "acslam/frontier_utils.h"

namespace acslam {

void RrtFrontierDetector::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  thr_ = thresholdsFrom(p, id());
  global_eta_ = p.getDouble("global_eta");
  local_eta_ = p.getDouble("local_eta");
  iterations_ = static_cast<int>(p.getInt("iterations"));
  max_points_ = static_cast<int>(p.getInt("max_points"));
  const std::string trees = p.getString("trees");
  use_global_ = trees != "local";
  use_local_ = trees != "global";
  seed_ = static_cast<unsigned>(p.getInt("seed"));
}

Point2D RrtFrontierDetector::steer(const Point2D& from, const Point2D& to, double eta) {
  const double d = distance(from, to);
  if (d <= eta) return to;
  // (rrt_exploration's vertical special case always steps +eta in y; the general formula is used)
  return {from.x + (to.x - from.x) * eta / d, from.y + (to.y - from.y) * eta / d};
}

RrtFrontierDetector::March RrtFrontierDetector::march(const GridMap& map, const Point2D& a, const Point2D& b,
                                                      Point2D* reached) const {
  const double step = 0.2 * map.resolution();
  const double len = distance(a, b);
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  // a frontier needs known free space behind it: a tree rooted in unknown space (nothing
  // mapped yet) detects nothing
  Cell start;
  bool behind_free = map.worldToCell(a, &start) && thr_.isFree(map.at(start));
  for (int i = 1; i <= n; ++i) {
    const Point2D p{a.x + (b.x - a.x) * i / n, a.y + (b.y - a.y) * i / n};
    Cell c;
    if (!map.worldToCell(p, &c)) {
      *reached = p;
      return March::Obstacle;  // outside the map: rejected, as the multi-robot version does
    }
    const int8_t v = map.at(c);
    if (thr_.isOccupied(v)) {
      *reached = p;
      return March::Obstacle;
    }
    if (OccupancyThresholds::isUnknown(v)) {
      *reached = p;
      return behind_free ? March::Frontier : March::Obstacle;
    }
    behind_free = thr_.isFree(v);
  }
  *reached = b;
  return March::Free;
}

std::size_t RrtFrontierDetector::nearestVertex(const std::vector<Point2D>& tree, const Point2D& p) {
  // The vertex of least distance(), the last one on ties. std::hypot is slow (a third of a
  // MEXP run went into it), so squared distances pick the few vertices within rounding of the
  // least one and only those are compared by distance(): the same vertex as comparing all.
  double least = std::numeric_limits<double>::infinity();
  for (const Point2D& v : tree) {
    const double dx = v.x - p.x, dy = v.y - p.y;
    least = std::min(least, dx * dx + dy * dy);
  }
  // hypot is within an ulp of the true distance, the squares within a few ulps of the true
  // squares: a vertex whose distance() can tie the least lies within 1e-12 relative of it
  // (the absolute slack covers squares that underflow into subnormals)
  const double bound = least * (1.0 + 1e-12) + std::numeric_limits<double>::min();
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  bool any = false;
  // an infinite or NaN least (overflow, non-finite coordinates): squares cannot rank, compare all
  for (std::size_t i = 0; i < tree.size() && least < std::numeric_limits<double>::infinity(); ++i) {
    const double dx = tree[i].x - p.x, dy = tree[i].y - p.y;
    if (!(dx * dx + dy * dy <= bound)) continue;
    any = true;
    const double d = distance(tree[i], p);
    if (d <= best) {
      best = d;
      nearest = i;
    }
  }
  if (any) return nearest;
  for (std::size_t i = 0; i < tree.size(); ++i) {
    const double d = distance(tree[i], p);
    if (d <= best) {
      best = d;
      nearest = i;
    }
  }
  return nearest;
}

void RrtVertexIndex::clear() {
  buckets_.clear();
  points_.clear();
  w_ = h_ = 0;
  plain_ = false;
}

namespace {
constexpr std::size_t kMinIndexed = 64;  // smaller trees (the local one, mostly) are scanned
constexpr long long kMaxBuckets = 1ll << 20;

// p's bucket, false if p is not finite or too far out for int bucket coordinates
bool bucketOf(const Point2D& p, double cell, int* bx, int* by) {
  const double fx = std::floor(p.x / cell), fy = std::floor(p.y / cell);
  if (!(std::fabs(fx) < 1e8 && std::fabs(fy) < 1e8)) return false;
  *bx = static_cast<int>(fx);
  *by = static_cast<int>(fy);
  return true;
}
}  // namespace

void RrtVertexIndex::add(const Point2D& p, std::size_t index) {
  points_.push_back(p);
  if (plain_ || points_.size() < kMinIndexed) return;
  int ix = 0, iy = 0;
  if (!bucketOf(p, cell_, &ix, &iy) || index > 0xffffffffu || index + 1 != points_.size()) {
    plain_ = true;
    buckets_.clear();
    return;
  }
  if (w_ == 0 || ix < x0_ || iy < y0_ || ix >= x0_ + w_ || iy >= y0_ + h_) {
    rebuild();  // buckets every point, this one too
    return;
  }
  buckets_[static_cast<std::size_t>(iy - y0_) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(ix - x0_)].push_back(
      static_cast<uint32_t>(index));
}

void RrtVertexIndex::rebuild() {
  int xa = 0, xb = 0, ya = 0, yb = 0;
  std::vector<std::pair<int, int>> at(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!bucketOf(points_[i], cell_, &at[i].first, &at[i].second)) {
      plain_ = true;
      buckets_.clear();
      return;
    }
    if (i == 0) xa = xb = at[i].first, ya = yb = at[i].second;
    xa = std::min(xa, at[i].first), xb = std::max(xb, at[i].first);
    ya = std::min(ya, at[i].second), yb = std::max(yb, at[i].second);
  }
  // a margin of half the span each way: a tree exploring outward rebuilds a few times only
  const int mx = std::max(8, (xb - xa + 1) / 2), my = std::max(8, (yb - ya + 1) / 2);
  const long long w = static_cast<long long>(xb - xa + 1) + 2 * mx, h = static_cast<long long>(yb - ya + 1) + 2 * my;
  if (w * h > kMaxBuckets) {  // the vertices spread too far for a grid: scan them all
    plain_ = true;
    buckets_.clear();
    return;
  }
  x0_ = xa - mx, y0_ = ya - my, w_ = static_cast<int>(w), h_ = static_cast<int>(h);
  buckets_.assign(static_cast<std::size_t>(w * h), {});
  for (std::size_t i = 0; i < points_.size(); ++i)
    buckets_[static_cast<std::size_t>(at[i].second - y0_) * static_cast<std::size_t>(w_) +
             static_cast<std::size_t>(at[i].first - x0_)]
        .push_back(static_cast<uint32_t>(i));
}

std::size_t RrtVertexIndex::nearest(const std::vector<Point2D>& tree, const Point2D& p) const {
  int qx = 0, qy = 0;
  if (plain_ || w_ == 0 || points_.size() != tree.size() || !bucketOf(p, cell_, &qx, &qy))
    return RrtFrontierDetector::nearestVertex(tree, p);
  // Rings of buckets around p's bucket, nearest first. A vertex in ring r (r >= 1) is at least
  // (r - 1) cells from p in x or y (less a margin for the rounding of floor(x / cell)), so the
  // search stops when that bound exceeds the least squared distance found: every vertex whose
  // squared distance is within the scan's tie bound has been seen.
  const int px = qx, py = qy;
  const int r_max = std::max({px - x0_, x0_ + w_ - 1 - px, py - y0_, y0_ + h_ - 1 - py, 0});
  // rings before r0 lie wholly outside the grid (p's bucket outside it)
  const int r0 = std::max({0, x0_ - px, px - (x0_ + w_ - 1), y0_ - py, py - (y0_ + h_ - 1)});
  double least = std::numeric_limits<double>::infinity();
  auto at = [&](int bx, int by) -> const std::vector<uint32_t>& {
    return buckets_[static_cast<std::size_t>(by - y0_) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(bx - x0_)];
  };
  auto ring = [&](int r, auto&& f) {  // the ring's buckets inside the grid
    const int xa = std::max(px - r, x0_), xb = std::min(px + r, x0_ + w_ - 1);
    for (int by : {py - r, py + r}) {
      if (by >= y0_ && by < y0_ + h_)
        for (int bx = xa; bx <= xb; ++bx) f(at(bx, by));
      if (r == 0) return;
    }
    const int ya = std::max(py - r + 1, y0_), yb = std::min(py + r - 1, y0_ + h_ - 1);
    for (int bx : {px - r, px + r})
      if (bx >= x0_ && bx < x0_ + w_)
        for (int by = ya; by <= yb; ++by) f(at(bx, by));
  };
  auto lowerBound = [&](int r) {  // of the distance to any vertex in ring r
    const double d = (r - 1) * cell_;
    return r <= 1 ? 0.0 : d * (1.0 - 1e-9) - 1e-9 * (std::fabs(p.x) + std::fabs(p.y) + 1.0);
  };
  auto bound = [&] { return least * (1.0 + 1e-12) + std::numeric_limits<double>::min(); };
  int r = r0;
  for (; r <= r_max; ++r) {
    if (least < std::numeric_limits<double>::infinity()) {
      const double lb = lowerBound(r);
      if (lb > 0.0 && lb * lb > bound() * (1.0 + 1e-9)) break;
    }
    ring(r, [&](const std::vector<uint32_t>& b) {
      for (uint32_t i : b) {
        const double dx = tree[i].x - p.x, dy = tree[i].y - p.y;
        least = std::min(least, dx * dx + dy * dy);
      }
    });
  }
  if (!(least < std::numeric_limits<double>::infinity())) return RrtFrontierDetector::nearestVertex(tree, p);
  // the candidates within the tie bound, compared by distance() in index order, the last wins
  const double bd = bound();
  std::vector<uint32_t> candidates;
  for (int k = r0; k < r; ++k)
    ring(k, [&](const std::vector<uint32_t>& b) {
      for (uint32_t i : b) {
        const double dx = tree[i].x - p.x, dy = tree[i].y - p.y;
        if (dx * dx + dy * dy <= bd) candidates.push_back(i);
      }
    });
  std::sort(candidates.begin(), candidates.end());
  std::size_t nearest = candidates.front();
  double best = std::numeric_limits<double>::infinity();
  for (uint32_t i : candidates) {
    const double d = distance(tree[i], p);
    if (d <= best) {
      best = d;
      nearest = i;
    }
  }
  return nearest;
}

bool RrtFrontierDetector::grow(const GridMap& map, std::vector<Point2D>& tree, RrtVertexIndex& index, double eta,
                               std::mt19937& rng, Point2D* detected) const {
  const double x0 = map.origin().x, y0 = map.origin().y;
  const double w = map.width() * map.resolution(), h = map.height() * map.resolution();
  // uniform in [0, 1) from the raw generator (std::uniform_real_distribution is not
  // specified bit for bit across standard libraries)
  const double ux = static_cast<double>(rng()) / 4294967296.0, uy = static_cast<double>(rng()) / 4294967296.0;
  const Point2D sample{x0 + ux * w, y0 + uy * h};
  const std::size_t nearest = index.nearest(tree, sample);
  const Point2D target = steer(tree[nearest], sample, eta);
  Point2D reached;
  switch (march(map, tree[nearest], target, &reached)) {
    case March::Frontier:
      *detected = reached;
      return true;
    case March::Free:
      tree.push_back(target);
      index.add(target, tree.size() - 1);
      return false;
    case March::Obstacle:
      return false;
  }
  return false;
}

std::size_t RrtFrontierDetector::globalTreeSize(const std::string& robot) const {
  const auto it = trees_.find(robot);
  return it == trees_.end() ? 0 : it->second.global.size();
}

std::size_t RrtFrontierDetector::localTreeSize(const std::string& robot) const {
  const auto it = trees_.find(robot);
  return it == trees_.end() ? 0 : it->second.local.size();
}

Frontiers RrtFrontierDetector::detect(const ExplorationContext& context) {
  requireInitialized("RrtFrontierDetector::detect");
  const GridMap* map = context.map(map_);
  if (!map || map->empty()) return {};
  const RobotState& self = context.self();
  auto it = trees_.find(self.name);
  if (it == trees_.end()) {
    Trees t;
    t.rng.seed(seed_ * 1000003u + static_cast<unsigned>(context.robot));
    t.global.push_back(self.pose.position());
    t.local.push_back(self.pose.position());
    t.global_index.add(t.global.back(), 0);
    t.local_index.add(t.local.back(), 0);
    it = trees_.emplace(self.name, std::move(t)).first;
  }
  Trees& t = it->second;
  auto remember = [&](const Point2D& p) {
    t.detected.push_back(p);
    if (static_cast<int>(t.detected.size()) > max_points_) t.detected.erase(t.detected.begin());
  };
  for (int i = 0; i < iterations_; ++i) {
    Point2D p;
    if (use_global_ && grow(*map, t.global, t.global_index, global_eta_, t.rng, &p)) remember(p);
    if (use_local_ && grow(*map, t.local, t.local_index, local_eta_, t.rng, &p)) {
      remember(p);
      t.local.assign(1, self.pose.position());
      t.local_index.clear();
      t.local_index.add(t.local.back(), 0);
    }
  }
  // keep the points whose cell is still unknown
  std::vector<Point2D> kept;
  Frontiers out;
  for (const Point2D& p : t.detected) {
    Cell c;
    if (!map->worldToCell(p, &c) || !OccupancyThresholds::isUnknown(map->at(c))) continue;
    kept.push_back(p);
    Frontier f;
    f.point = f.centroid = p;
    f.size = 1;
    f.source = id();
    out.push_back(f);
  }
  t.detected = std::move(kept);
  return out;
}

}  // namespace acslam

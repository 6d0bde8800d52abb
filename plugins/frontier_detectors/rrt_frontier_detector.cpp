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

bool RrtFrontierDetector::grow(const GridMap& map, std::vector<Point2D>& tree, double eta, std::mt19937& rng,
                               Point2D* detected) const {
  const double x0 = map.origin().x, y0 = map.origin().y;
  const double w = map.width() * map.resolution(), h = map.height() * map.resolution();
  // uniform in [0, 1) from the raw generator (std::uniform_real_distribution is not
  // specified bit for bit across standard libraries)
  const double ux = static_cast<double>(rng()) / 4294967296.0, uy = static_cast<double>(rng()) / 4294967296.0;
  const Point2D sample{x0 + ux * w, y0 + uy * h};
  const std::size_t nearest = nearestVertex(tree, sample);
  const Point2D target = steer(tree[nearest], sample, eta);
  Point2D reached;
  switch (march(map, tree[nearest], target, &reached)) {
    case March::Frontier:
      *detected = reached;
      return true;
    case March::Free:
      tree.push_back(target);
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
    it = trees_.emplace(self.name, std::move(t)).first;
  }
  Trees& t = it->second;
  auto remember = [&](const Point2D& p) {
    t.detected.push_back(p);
    if (static_cast<int>(t.detected.size()) > max_points_) t.detected.erase(t.detected.begin());
  };
  for (int i = 0; i < iterations_; ++i) {
    Point2D p;
    if (use_global_ && grow(*map, t.global, global_eta_, t.rng, &p)) remember(p);
    if (use_local_ && grow(*map, t.local, local_eta_, t.rng, &p)) {
      remember(p);
      t.local.assign(1, self.pose.position());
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

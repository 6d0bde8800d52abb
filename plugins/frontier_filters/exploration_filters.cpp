#include "acslam/plugins/exploration_filters.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "acslam/errors.h"
#include "acslam/exploration/map_measures.h"

namespace acslam {

// --- IouFrontierFilter ---------------------------------------------------------------------

void IouFrontierFilter::onInitialize() {
  const ParamSet& p = parameters();
  dist_thresh_ = p.getDouble("dist_thresh");
  truncate_ = p.getBool("truncate_to_metres");
  ParamSet d;
  d.set("map", std::string("iou"));
  d.set("free_threshold", p.getInt("free_threshold"));
  d.set("occupied_threshold", p.getInt("occupied_threshold"));
  d.set("canny_low", p.getDouble("canny_low"));
  d.set("canny_high", p.getDouble("canny_high"));
  d.set("obstacle_margin", p.getInt("obstacle_margin"));
  d.set("min_radius", 0.0);
  d.set("split_length", 0.0);
  iou_detector_.initialize(id() + "/iou_detector", d);
}

Frontiers IouFrontierFilter::frontFil(const Frontiers& own, const Frontiers& iou, double dist_thresh) {
  Frontiers all = own;
  all.insert(all.end(), iou.begin(), iou.end());
  Frontiers kept;
  for (const Frontier& p : all) {
    bool too_close = false;
    for (const Frontier& fp : kept)
      if (distance(p.point, fp.point) < dist_thresh) {
        too_close = true;
        break;
      }
    if (!too_close) kept.push_back(p);
  }
  return kept;
}

Frontiers IouFrontierFilter::filter(const ExplorationContext& context, Frontiers frontiers) {
  requireInitialized("IouFrontierFilter::filter");
  Frontiers iou;
  if (context.iou_map) {
    iou = iou_detector_.detectOnMap(*context.iou_map);
    for (auto& f : iou) f.source = id();
  }
  if (truncate_) {  // the authors' code casts both lists to int (whole metres)
    for (auto* list : {&frontiers, &iou})
      for (auto& f : *list) f.point = {std::trunc(f.point.x), std::trunc(f.point.y)};
  }
  return frontFil(frontiers, iou, dist_thresh_);
}

// --- MergePointsFilter ---------------------------------------------------------------------

void MergePointsFilter::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  max_pts_ = static_cast<int>(p.getInt("max_pts"));
  min_pts_ = static_cast<int>(p.getInt("min_pts"));
  rad_ = p.getDouble("rad");
  per_unk_ = p.getDouble("per_unk");
  rad_step_ = p.getDouble("rad_step");
  max_steps_ = static_cast<int>(p.getInt("max_steps"));
  never_empty_ = p.getBool("never_empty");
  if (min_pts_ > max_pts_)
    throw PluginError(id() + ": min_pts " + std::to_string(min_pts_) + " exceeds max_pts " + std::to_string(max_pts_));
}

Frontiers MergePointsFilter::select(const GridMap& map, const Frontiers& input, double* final_radius) const {
  // unique: one point per grid cell, first occurrence wins
  Frontiers unique;
  std::vector<Cell> seen;
  for (const Frontier& f : input) {
    const Cell c = map.worldToCellUnchecked(f.point);
    if (std::find(seen.begin(), seen.end(), c) != seen.end()) continue;
    seen.push_back(c);
    unique.push_back(f);
  }
  std::vector<double> u0(unique.size());
  for (std::size_t i = 0; i < unique.size(); ++i) u0[i] = unknownPercentSquare(map, unique[i].point, rad_);
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < unique.size(); ++i)
    if (u0[i] >= per_unk_ && u0[i] > 0.0) kept.push_back(i);
  double R = rad_;
  std::vector<double> u = u0;
  for (int step = 0; static_cast<int>(kept.size()) > max_pts_ && step < max_steps_; ++step) {
    R += rad_step_;
    std::vector<std::size_t> next;
    for (std::size_t i : kept) {
      u[i] = unknownPercentSquare(map, unique[i].point, R);
      if (u[i] >= per_unk_ && u[i] > 0.0) next.push_back(i);
    }
    kept = std::move(next);
  }
  if (static_cast<int>(kept.size()) > max_pts_) {
    std::stable_sort(kept.begin(), kept.end(), [&](std::size_t a, std::size_t b) { return u[a] > u[b]; });
    kept.resize(static_cast<std::size_t>(max_pts_));
    std::sort(kept.begin(), kept.end());
  }
  const int want = std::max(min_pts_, (never_empty_ && kept.empty() && !unique.empty()) ? 1 : 0);
  if (static_cast<int>(kept.size()) < want) {
    std::vector<std::size_t> rest;
    for (std::size_t i = 0; i < unique.size(); ++i)
      if (std::find(kept.begin(), kept.end(), i) == kept.end() && u0[i] > 0.0) rest.push_back(i);
    std::stable_sort(rest.begin(), rest.end(), [&](std::size_t a, std::size_t b) { return u0[a] > u0[b]; });
    for (std::size_t k = 0; k < rest.size() && static_cast<int>(kept.size()) < want; ++k) kept.push_back(rest[k]);
    std::sort(kept.begin(), kept.end());
  }
  if (final_radius) *final_radius = R;
  Frontiers out;
  for (std::size_t i : kept) out.push_back(unique[i]);
  return out;
}

Frontiers MergePointsFilter::filter(const ExplorationContext& context, Frontiers frontiers) {
  requireInitialized("MergePointsFilter::filter");
  const GridMap* map = context.map(map_);
  if (!map || map->empty()) return frontiers;
  return select(*map, frontiers);
}

// --- BlacklistFilter -----------------------------------------------------------------------

void BlacklistFilter::onInitialize() { radius_ = parameters().getDouble("radius"); }

Frontiers BlacklistFilter::filter(const ExplorationContext& context, Frontiers frontiers) {
  requireInitialized("BlacklistFilter::filter");
  frontiers.erase(std::remove_if(frontiers.begin(), frontiers.end(),
                                 [&](const Frontier& f) {
                                   for (const Point2D& b : context.blacklist)
                                     if (distance(b, f.point) < radius_) return true;
                                   return false;
                                 }),
                  frontiers.end());
  return frontiers;
}

void MeanShiftFilter::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  bandwidth_ = p.getDouble("bandwidth");
  clearance_ = p.getDouble("clearance");
  gain_radius_ = p.getDouble("gain_radius");
  min_gain_ = p.getDouble("min_gain");
  thr_.occupied_from = static_cast<int>(p.getInt("occupied_threshold"));
  repair_ = p.getString("blocked") == "repair";
}

Frontiers MeanShiftFilter::meanShift(const Frontiers& points, double bandwidth) {
  struct Centre {
    Point2D p;
    int members = 0;
  };
  const double bw2 = bandwidth * bandwidth;
  std::vector<Centre> centres;
  for (const Frontier& seed : points) {
    Point2D m = seed.point;
    int members = 0;
    for (int it = 0; it < 300; ++it) {
      double sx = 0, sy = 0;
      int n = 0;
      for (const Frontier& q : points) {
        const double dx = q.point.x - m.x, dy = q.point.y - m.y;
        if (dx * dx + dy * dy <= bw2) {
          sx += q.point.x;
          sy += q.point.y;
          ++n;
        }
      }
      if (n == 0) break;
      const Point2D next{sx / n, sy / n};
      members = n;
      const bool done = distance(next, m) < 1e-3 * bandwidth;
      m = next;
      if (done) break;
    }
    centres.push_back({m, members});
  }
  // most populated first (stable: input order on ties), near-duplicates removed
  std::stable_sort(centres.begin(), centres.end(), [](const Centre& a, const Centre& b) { return a.members > b.members; });
  Frontiers out;
  for (const Centre& c : centres) {
    bool near = false;
    for (const Frontier& k : out) near = near || distance(k.point, c.p) < bandwidth;
    if (near) continue;
    Frontier f;
    f.point = f.centroid = c.p;
    f.size = c.members;
    out.push_back(f);
  }
  return out;
}

bool MeanShiftFilter::passes(const GridMap& map, const Point2D& p) const {
  const int r = static_cast<int>(std::ceil(clearance_ / map.resolution()));
  const Cell cc = map.worldToCellUnchecked(p);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      if (!map.inBounds(cc.x + dx, cc.y + dy)) continue;
      if (distanceExceeds(map.cellCenter(cc.x + dx, cc.y + dy), p, clearance_)) continue;
      if (thr_.isOccupied(map.at(cc.x + dx, cc.y + dy))) return false;
    }
  return unknownAreaDisc(map, p, gain_radius_) >= min_gain_;
}

Frontiers MeanShiftFilter::filter(const ExplorationContext& context, Frontiers frontiers) {
  requireInitialized("MeanShiftFilter::filter");
  if (frontiers.empty()) return frontiers;
  Frontiers centres = meanShift(frontiers, bandwidth_);
  for (Frontier& c : centres) c.source = id();
  const GridMap* map = context.map(map_);
  if (!map || map->empty()) return centres;
  Frontiers out;
  for (const Frontier& c : centres) {
    if (passes(*map, c.point)) {
      out.push_back(c);
      continue;
    }
    if (!repair_) continue;
    // the cluster's members (the flat kernel's support around the centre), nearest first
    const Frontier* best = nullptr;
    double best_d = 0;
    for (const Frontier& q : frontiers) {
      if (distanceExceeds(q.point, c.point, bandwidth_)) continue;
      const double d = distance(q.point, c.point);
      if ((best && d >= best_d) || !passes(*map, q.point)) continue;
      best = &q;
      best_d = d;
    }
    if (!best) continue;
    Frontier f = c;
    f.point = best->point;
    out.push_back(f);
  }
  return out;
}

}  // namespace acslam

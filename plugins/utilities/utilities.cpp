#include "acslam/plugins/utilities.h"

#include <cmath>
#include <limits>

#include "acslam/exploration/map_measures.h"

namespace acslam {
namespace {
// Length of the candidate's planned path, or of the straight line when it has none.
double travelLength(const GoalCandidate& c, const Point2D& robot) {
  if (c.path.size() < 2) return distance(robot, c.frontier.point);
  double length = 0.0;
  for (std::size_t i = 1; i < c.path.size(); ++i) length += distance(c.path[i - 1].position(), c.path[i].position());
  return length;
}
}  // namespace

void PathEntropyUtility::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  along_path_ = p.getString("along") == "path";
  eta_auto_ = p.getString("eta_mode") == "auto";
  eta_ = p.getDouble("eta");
  decay_ = p.getDouble("decay");
}

double PathEntropyUtility::etaFor(double prior) {
  if (!std::isfinite(prior) || prior < 1.0) return 10.0;
  const int k = static_cast<int>(std::floor(std::log10(prior))) + 1;
  return std::pow(10.0, k);
}

void PathEntropyUtility::score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) {
  requireInitialized("PathEntropyUtility::score");
  const GridMap* map = context.map(map_);
  const Point2D robot = context.self().pose.position();
  for (GoalCandidate& c : candidates) {
    if (!map || map->empty()) {
      c.utility = 0.0;
      continue;
    }
    const PathEntropy e = along_path_ && c.path.size() >= 2 ? pathEntropy(*map, c.path)
                                                            : rayEntropy(*map, robot, c.frontier.point);
    const double eta = eta_auto_ ? etaFor(c.prior_utility) : eta_;
    c.utility = eta * e.term() + std::exp(-decay_ * e.length);
  }
}

void InformationGainUtility::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  rad_ = p.getDouble("rad");
  per_unk_ = p.getDouble("per_unk");
  gain_ = p.getDouble("gain");
  distance_cost_ = p.getDouble("distance_cost");
}

void InformationGainUtility::score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) {
  requireInitialized("InformationGainUtility::score");
  const GridMap* map = context.map(map_);
  const Point2D robot = context.self().pose.position();
  for (GoalCandidate& c : candidates) {
    if (!map || map->empty()) {
      c.utility = 0.0;
      continue;
    }
    if (per_unk_ > 0.0 && unknownPercentSquare(*map, c.frontier.point, rad_) < per_unk_) {
      c.utility = -std::numeric_limits<double>::infinity();
      continue;
    }
    const double length = travelLength(c, robot);
    c.utility = gain_ * unknownAreaDisc(*map, c.frontier.point, rad_) - distance_cost_ * length;
  }
}

void DcmUtility::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  lambda_c_ = p.getDouble("lambda_c");
  lambda_u_ = p.getDouble("lambda_u");
  lambda_f_ = p.getDouble("lambda_f");
  r_f_ = p.getDouble("r_f");
  info_radius_ = p.getDouble("info_radius");
  others_ = p.getString("goal_term") == "others";
}

double DcmUtility::goalProximity(const Point2D& f, const Point2D& g, double lambda_f, double r_f) {
  const double d = distance(f, g);
  return d <= r_f ? lambda_f * std::exp(-d * d / (2.0 * r_f * r_f)) : 0.0;
}

void DcmUtility::score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) {
  requireInitialized("DcmUtility::score");
  const GridMap* map = context.map(map_);
  const Point2D robot = context.self().pose.position();
  for (GoalCandidate& c : candidates) {
    const Point2D f = c.frontier.point;
    const double length = travelLength(c, robot);
    double F = 0.0;
    for (std::size_t k = 0; k < context.robots.size(); ++k) {
      const RobotState& r = context.robots[k];
      const bool self = static_cast<int>(k) == context.robot;
      if (r.is_uav || !r.has_goal || self == others_) continue;
      F += goalProximity(f, r.goal, lambda_f_, r_f_);
    }
    const double ig = map && !map->empty() ? unknownAreaDisc(*map, f, info_radius_) : 0.0;
    c.utility = -std::max(0.0, lambda_c_ * length + F - lambda_u_ * ig);
  }
}

}  // namespace acslam

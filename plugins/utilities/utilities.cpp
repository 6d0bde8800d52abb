#include "acslam/plugins/utilities.h"

#include <cmath>
#include <limits>

#include "acslam/exploration/map_measures.h"

namespace acslam {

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
    double length = 0.0;
    if (c.path.size() >= 2)
      for (std::size_t i = 1; i < c.path.size(); ++i) length += distance(c.path[i - 1].position(), c.path[i].position());
    else
      length = distance(robot, c.frontier.point);
    c.utility = gain_ * unknownAreaDisc(*map, c.frontier.point, rad_) - distance_cost_ * length;
  }
}

}  // namespace acslam

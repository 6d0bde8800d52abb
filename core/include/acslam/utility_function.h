// UtilityFunction: scores goal candidates for one robot. Receives the context and the
// candidates (frontier, and the path the PathPlanner found to it); writes `utility` of each
// candidate (higher is better; -infinity = never choose). Several utilities may be listed;
// the executor sums them weighted by each id's `weight`. Not thread-safe per instance.
#pragma once

#include <limits>
#include <vector>

#include "acslam/exploration_context.h"
#include "acslam/frontier.h"
#include "acslam/plugin.h"

namespace acslam {

struct GoalCandidate {
  Frontier frontier;
  Path path;              // planned path from the robot to frontier.point (empty if none)
  bool reachable = false; // the planner found a path
  double utility = -std::numeric_limits<double>::infinity();
  // Set by the executor before each utility runs: the weighted sum of the utilities listed
  // before it (0 for the first), for terms scaled to the others (the paper's eta = 10^k).
  double prior_utility = 0.0;
};

class UtilityFunction : public Plugin {
 public:
  virtual void score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) = 0;
};

}  // namespace acslam

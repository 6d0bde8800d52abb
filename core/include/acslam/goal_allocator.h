// GoalAllocator: chooses goals for robots that request one. Receives the team context
// (context.robot = the requesting robot; for a decentralized allocator every robot solves the
// whole problem and keeps its own row) and, per robot of the team, its scored candidates
// (empty for robots not requesting); returns, per robot, the chosen goal or none. A central
// allocator (the paper's choose-goals server) may keep state across calls, e.g. every goal it
// issued. Not thread-safe per instance.
#pragma once

#include <optional>
#include <vector>

#include "acslam/exploration_context.h"
#include "acslam/plugin.h"
#include "acslam/utility_function.h"

namespace acslam {

struct GoalAssignment {
  std::optional<Point2D> goal;   // none: this robot gets no new goal this cycle
  double utility = 0.0;          // utility of the chosen candidate after the allocator's update
};

class GoalAllocator : public Plugin {
 public:
  // candidates.size() == context.robots.size(); the result has the same size.
  virtual std::vector<GoalAssignment> allocate(
      const ExplorationContext& context,
      const std::vector<std::vector<GoalCandidate>>& candidates) = 0;
};

}  // namespace acslam

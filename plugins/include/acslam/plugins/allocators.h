// Goal allocators:
// - RewardMatrixAllocator, the paper's choose-goals server: it remembers every goal it issued
//   (all robots, never cleared). For a request, with C the issued goals and K = max U / |C|:
//   a candidate within dist_thresh of an issued goal gets U = -infinity, every other one
//   U -= K / d^2 for each issued goal at distance d; the argmax is issued. Requests of one cycle
//   are served in robot order, each seeing the goals issued before it.
// - GreedyAllocator (MEXP): each robot takes its own best candidate, no coordination.
#pragma once

#include "acslam/goal_allocator.h"

namespace acslam {

class RewardMatrixAllocator : public GoalAllocator {
 public:
  std::vector<GoalAssignment> allocate(const ExplorationContext& context,
                                       const std::vector<std::vector<GoalCandidate>>& candidates) override;
  // The reward update of one request against the issued goals; returns the updated utilities.
  std::vector<double> updatedUtilities(const std::vector<GoalCandidate>& candidates) const;
  const std::vector<Point2D>& issued() const { return chosen_; }

 protected:
  void onInitialize() override;

 private:
  double dist_thresh_ = 1.0;
  bool squared_ = false;
  std::vector<Point2D> chosen_;
};

class GreedyAllocator : public GoalAllocator {
 public:
  std::vector<GoalAssignment> allocate(const ExplorationContext& context,
                                       const std::vector<std::vector<GoalCandidate>>& candidates) override;
};

}  // namespace acslam

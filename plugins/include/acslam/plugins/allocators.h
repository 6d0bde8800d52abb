// Goal allocators:
// - RewardMatrixAllocator, the paper's choose-goals server: it remembers every goal it issued
//   (all robots, never cleared). For a request, with C the issued goals and K = max U / |C|:
//   a candidate within dist_thresh of an issued goal gets U = -infinity, every other one
//   U -= K / d^2 for each issued goal at distance d; the argmax is issued. Requests of one cycle
//   are served in robot order, each seeing the goals issued before it.
// - GreedyAllocator (MEXP): each robot takes its own best candidate, no coordination.
// - DecentralizedAllocator (DCM): no central server and no memory. Each robot that needs a
//   goal solves the team's assignment itself from what every robot shares (frontiers, poses,
//   current goals): candidates within exclusion_radius of another robot's current goal are
//   dropped; the cost matrix has one row per robot asking this cycle and one column per
//   distinct candidate point, cost = -utility (the utilities of that robot; -infinity or a
//   point it has no path to is forbidden); the Hungarian method minimises the total cost
//   (zero-padded when not square), and the robot keeps its own row's column.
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

class DecentralizedAllocator : public GoalAllocator {
 public:
  std::vector<GoalAssignment> allocate(const ExplorationContext& context,
                                       const std::vector<std::vector<GoalCandidate>>& candidates) override;
  // What robot `robot` decides on its own from the shared candidates (its row of the joint
  // assignment); none when it asks for nothing or every candidate is forbidden.
  GoalAssignment decideFor(std::size_t robot, const ExplorationContext& context,
                           const std::vector<std::vector<GoalCandidate>>& candidates) const;

 protected:
  void onInitialize() override;

 private:
  double exclusion_radius_ = 0.5;
};

}  // namespace acslam

// PathPlanner: plans a collision-free path on an occupancy grid (OMPL-style typed result).
// Receives the grid to plan on (the executor passes the robot's local or the merged map),
// start and goal in the map frame; returns a status and, when solved, a path whose first pose
// is the start and whose last is the goal. Must be safe to call repeatedly; not thread-safe.
#pragma once

#include "acslam/grid_map.h"
#include "acslam/plugin.h"
#include "acslam/types.h"

namespace acslam {

enum class PlanStatus { Solved, ApproximateSolution, InvalidStart, InvalidGoal, Timeout, Failed };
const char* toString(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::Failed;
  Path path;
  double length = 0.0;  // m
  bool ok() const { return status == PlanStatus::Solved; }
};

class PathPlanner : public Plugin {
 public:
  virtual PlanResult plan(const GridMap& map, const Pose2D& start, const Pose2D& goal) = 0;
};

}  // namespace acslam

// OmplPlanner: OMPL geometric planning in the plane over an occupancy grid. The state space is
// R^2 over the grid's extent; a state is valid when its cell is free (or unknown, with
// allow_unknown) and farther than inflation_radius from every occupied cell (the validity
// check is done at cell resolution, on a mask rebuilt only when the grid changes); motions are
// checked every half cell. Planner by name (rrtconnect, rrt, rrtstar, prmstar, lazyprmstar,
// bitstar), stopped after max_iterations termination checks or time_limit s, whichever comes
// first (iterations keep runs deterministic); the path is simplified (vertex reduction and
// shortcutting). A start or goal in an invalid cell is moved to the nearest valid cell within
// start_search_radius / goal_search_radius (the start is kept as the path's first pose).
// OMPL's random generator is seeded once per process with `seed`.
#pragma once

#include <memory>

#include "acslam/path_planner.h"

namespace acslam {

class OmplPlanner : public PathPlanner {
 public:
  OmplPlanner();
  ~OmplPlanner() override;
  PlanResult plan(const GridMap& map, const Pose2D& start, const Pose2D& goal) override;
  // The validity mask of the last planned map (1 = valid), for tests and pictures.
  bool valid(const GridMap& map, const Point2D& p);

 protected:
  void onInitialize() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace acslam

// Oracle bound on exploration time: how fast a team of ground robots that knew the map could
// see all of its free floor. Plain C++, no ROS; deterministic (no randomness); not thread-safe
// per call but reentrant (no shared state).
//
// Steps, all on the ground-truth grid (free < thresholds.free_below, obstacle >=
// thresholds.occupied_from, the rest unknown):
//  1. Clearance: a cell is drivable when it is free and no non-free cell (obstacle, unknown, or
//     outside the map) comes within robot_radius of its centre. The reachable cells are those an
//     8-connected walk over drivable cells (no corner cutting) reaches from a start. A start in a
//     cell without clearance is moved to the nearest drivable cell within two cells, else it is
//     an OracleError.
//  2. Candidate viewpoints: the map is cut into square blocks of `spacing`; each block with a
//     reachable cell gives the one nearest its centre; the starts' cells come first. Every position
//     is paired with `headings` camera directions 2*pi*k/headings (world frame).
//  3. Visibility (the model): the camera sits at the centre of the viewpoint's cell and casts 2D
//     rays across the horizontal FOV, half a cell apart at max_range. A ray stops at the first
//     obstacle cell or at max_range (Euclidean); every free cell it enters on the way is seen. A
//     ray that hits an obstacle nearer than min_range sees nothing (the depth image drops such
//     pixels, so the ray that would have cleared those cells is not inserted). Unknown cells are
//     transparent and are never targets.
//     How this relates to the runs' coverage metric: the metric counts true free cells that the
//     robots' 2D maps know (free or occupied). Those maps are the octomap projected to a height
//     band (0.05..0.5 m): a cell becomes known when a camera ray through the band clears or hits
//     it. A level camera 0.3 m above the floor clears the band along every ray to a wall and,
//     through rays to the floor, out to about 4 m even with no wall in range; so the 2D ray
//     model is close to what dense depth clears, slightly optimistic where no surface lies within
//     max_range, and optimistic for sparse ORB points (fewer rays). Obstacles are opaque at any
//     height, so the camera does not see over low furniture (pessimistic). Cells are seen only
//     at viewpoints, not while driving (pessimistic). The UAV is not part of the team here.
//  4. Greedy set cover (lazy evaluation, ties to the lower candidate index: starts first) of the
//     coverable free cells not already seen from the start poses; then viewpoints whose every
//     cell another chosen view (or a start view) also sees are dropped, smallest gain first.
//     Free cells no candidate sees are reported as never coverable.
//  5. Min-max tours: travel time between two views = shortest 8-connected path on the
//     drivable cells / max_linear_speed + |heading change| / max_angular_speed (turn in place;
//     turns along the path are not charged). Cheapest insertion by resulting makespan builds the
//     tours; 2-opt and or-opt within a tour, and moves, swaps and tail exchanges (2-opt*) between
//     two robots improve them while (makespan, total time) decreases. Tours are open (no return).
//
// What the numbers are: t_oracle_s is the makespan of an achievable plan in this model (greedy
// set cover and a heuristic tour): an upper bound on the optimal oracle time, not a proof of a
// lower bound. t_lower_bound_s is a true lower bound in the same model (up to the grid's
// discretization): a cell c can only be seen from within max_range of it along a line of sight,
// so no robot sees it before it has driven d(c)/1.0824 - max_range - 2 cells, where d(c) is the
// 8-connected distance from the nearest start through non-obstacle cells (an over-estimate of the
// Euclidean geodesic by at most 1/cos(22.5 deg) = 1.0824); cells seen from the start poses are at
// 0. t_lower_bound_s is the largest such time over the coverable cells, t_lower_bound90_s the time
// by which `coverage_fraction` of them could at best be seen. Both ignore turning.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "acslam/errors.h"
#include "acslam/grid_map.h"
#include "acslam/types.h"

namespace acslam {

// Invalid input (parameters, empty map, a start outside the map or without clearance).
class OracleError : public Error {
 public:
  explicit OracleError(const std::string& what) : Error(what) {}
};

struct OracleCamera {
  double hfov_deg = 60.0;  // (0, 360]
  double min_range = 0.3;  // m, >= 0
  double max_range = 5.0;  // m, > min_range
};

struct OracleParams {
  double spacing = 0.5;               // m, side of the blocks giving one candidate position each
  int headings = 8;                   // camera directions per candidate position, >= 1
  double max_linear_speed = 0.5;      // m/s
  double max_angular_speed = 1.5;     // rad/s
  double robot_radius = 0.1414;       // m, >= 0 (a 0.2 x 0.2 m footprint turning in place)
  double coverage_fraction = 0.9;     // for t_oracle90_s and t_lower_bound90_s, (0, 1]
  bool improve_tours = true;          // false: the insertion tours as built (for comparison)
  OccupancyThresholds thresholds;     // what is free and what is an obstacle in the map
};

struct OracleViewpoint {
  Pose2D pose;            // world frame; yaw = camera direction
  Cell cell;
  std::size_t cells = 0;  // free cells it sees
  std::size_t gain = 0;   // of them, not yet seen when the set cover picked it
};

struct OracleTour {
  Pose2D start;                    // the start pose (moved to the drivable cell used)
  std::vector<std::size_t> stops;  // indices into OracleResult::viewpoints, visiting order
  std::vector<double> arrival_s;   // per stop: when the robot is there, turned to its heading
  std::vector<Point2D> path;       // driven polyline (cell centres), the start first
  double length_m = 0.0;
  double turn_rad = 0.0;
  double time_s = 0.0;  // arrival at the last stop; 0 without stops
};

struct OracleCoveragePoint {
  double t_s = 0.0;
  double seen_m2 = 0.0;  // coverable area seen by then (start views at t = 0)
};

struct OracleResult {
  std::size_t free_cells = 0, reachable_cells = 0, coverable_cells = 0, seen_at_start_cells = 0;
  std::size_t candidates = 0;  // positions x headings
  double free_area_m2 = 0.0, reachable_m2 = 0.0, coverable_m2 = 0.0, uncoverable_m2 = 0.0, seen_at_start_m2 = 0.0;
  std::vector<Cell> uncoverable;  // free cells no candidate viewpoint sees
  std::vector<OracleViewpoint> viewpoints;
  std::vector<OracleTour> tours;  // one per start, same order
  std::vector<OracleCoveragePoint> coverage;  // one point per stop, in time order
  double t_oracle_s = 0.0;         // makespan: every coverable cell seen
  double t_oracle90_s = 0.0;       // coverage_fraction of the coverable area seen
  double t_lower_bound_s = 0.0;    // no plan sees every coverable cell sooner
  double t_lower_bound90_s = 0.0;  // no plan sees coverage_fraction of them sooner
};

// starts: the ground robots' start poses (world frame). Throws OracleError on bad input.
OracleResult computeOracle(const GridMap& truth, const std::vector<Pose2D>& starts, const OracleCamera& camera,
                           const OracleParams& params = {});

// The visibility model of step 3 for one camera pose (world frame): the free cells it sees.
std::vector<Cell> visibleFreeCells(const GridMap& truth, const Pose2D& camera_pose, const OracleCamera& camera,
                                   const OccupancyThresholds& thresholds = {});

}  // namespace acslam

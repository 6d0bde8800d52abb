// A frontier: a connected group of grid cells on the border between known free space and
// unknown space. `point` is the frontier cell nearest the centroid (on the frontier, so it is
// reachable through known free space); `centroid` is the mean of the cells' centres.
#pragma once

#include <string>
#include <vector>

#include "acslam/types.h"

namespace acslam {

struct Frontier {
  Point2D point;
  Point2D centroid;
  std::vector<Cell> cells;   // may be empty for point-only frontiers (RRT, merged points)
  int size = 0;              // number of frontier cells (1 for a point-only frontier)
  std::string source;        // id of the detector that produced it
};

using Frontiers = std::vector<Frontier>;

}  // namespace acslam

// Explored share of the reachable floor: the percentage of the ground truth's free cells whose
// cell in a map (in the map's own frame, placed by a known pose) is known, as the experiments
// report coverage. A meter is asked many times (every decision cycle) about maps that grow
// rarely: the map cell of each true free cell is kept until the map's geometry changes.
#pragma once

#include <cstddef>
#include <vector>

#include "acslam/grid_map.h"

namespace acslam {

class CoverageMeter {
 public:
  // truth: 0 = free; truth_in_map: the pose of the truth's frame in the map's frame; free_area:
  // the reachable free area (m2) the percentage refers to.
  CoverageMeter(const GridMap& truth, const Pose2D& truth_in_map, double free_area);
  // % (at most 100) of the true free cells known (>= 0) in map, or with free_only known free
  // (0..24); 0 for an empty map.
  double operator()(const GridMap& map, bool free_only = false);

 private:
  std::vector<Point2D> centres_;  // the true free cells' centres in the map frame
  double cell_area_ = 0, free_area_ = 0;
  // the geometry the indices below are for
  int width_ = -1, height_ = -1;
  double resolution_ = 0;
  Pose2D origin_;
  std::vector<std::size_t> indices_;  // map cell (row-major) of each centre inside the map
};

}  // namespace acslam

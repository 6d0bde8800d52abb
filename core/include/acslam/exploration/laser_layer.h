// The executor's laser layer: a scan rasterised into a grid of cells, free where a beam passed
// and hit where it ended (the planning map's overlay against ORB speckle and unseen obstacles).
#pragma once

#include <cstdint>
#include <vector>

#include "acslam/exploration/path_follower.h"
#include "acslam/grid_map.h"

namespace acslam {

// For each beam k of `scan` (angle pose.yaw + angle_min + k angle_increment), in order: the
// cells of the points at distances d = 0, step, 2 step, ... (d accumulated as d += step) below
// clear_to become free_value, then, for a return (finite, <= range_max and <= range), the cell
// of the return becomes hit_value. clear_to is the return's distance minus one cell
// (resolution) or, without a return, min(range, range_max). Points outside the grid are
// skipped; later beams overwrite earlier ones (last observation wins). `samples` is scratch.
// Nothing is written for step <= 0 or an infinite min(range, range_max) (the executor's range
// is a validated 0 - 100 m).
// Where the CPU has AVX2 the points of a beam are located four at a time, with the same
// arithmetic (no fused multiply-add) and the scalar path for points near a cell border.
void rasterizeScan(GridMap* layer, const Pose2D& pose, const RangeScan& scan, double range, double step,
                   int8_t free_value, int8_t hit_value, std::vector<double>* samples);

}  // namespace acslam

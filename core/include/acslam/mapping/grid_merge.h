// Merging occupancy grids of several agents, and the paper's IoU map (algorithm 1).
#pragma once

#include <vector>

#include "acslam/grid_map.h"

namespace acslam {

// A grid and the pose of its frame in the target frame (for merging into robot_0's frame from
// the known initial relative poses).
struct GridInFrame {
  const GridMap* map = nullptr;
  Pose2D pose;  // target <- grid frame
};

// The agent's grid re-expressed in the common frame: same cells, origin composed with `start`
// (common <- the agent's SLAM frame). The Executor, the map merger and the IoU mapper use it.
GridMap inCommonFrame(const GridMap& grid, const Pose2D& start);

// Merges grids into one grid in the target frame, covering the union of their extents, at
// `resolution` (0 = the finest input resolution). Each output cell samples every input at the
// cell centre (nearest cell). Rule for conflicting cells: occupied (>= occupied_from) from any
// agent wins (a ground robot sees low obstacles a UAV's height band omits; a UAV sees walls a
// ground robot has not reached), else free if any agent knows the cell free, else unknown.
// Values are written as 0 / 100 / -1.
GridMap mergeGrids(const std::vector<GridInFrame>& grids, double resolution = 0.0, int occupied_from = 65);

struct IouMap {
  GridMap map;                 // 0 / 100 / -1 over the overlap region
  double intersection_m2 = 0;  // cells occupied in every map that knows them (at least two)
  double union_m2 = 0;         // cells occupied in some map, over cells known to at least two maps
  double score = 0;            // intersection / union (0 when the union is empty)
  double overlap_m2 = 0;       // known (0 or 100) cells of the IoU map
};

// The paper's algorithm 1 for two grids in the same frame: over the overlap rectangle of the
// two extents, at the coarser resolution, each cell samples both maps at its centre; if both
// are known: both free -> 0, both occupied ->
// 100 (counted in the intersection and the union), one occupied -> 100 (the union); else -1.
IouMap computeIou(const GridMap& a, const GridMap& b, int occupied_from = 65);

// Generalisation to N grids: the region where at least `min_known` of them overlap; a cell
// known to at least `min_known` maps is 100 if any of those says occupied (in the intersection
// if all of them do), 0 if all say free; else -1. For N = 2, min_known = 2 this is algorithm 1.
IouMap computeIou(const std::vector<const GridMap*>& maps, int min_known = 2, int occupied_from = 65);

}  // namespace acslam

// Map measures the exploration stages share: the binary entropy of cells along a ray or a
// path (the paper's path entropy, from the authors' aslam_rosbot code), the fraction of
// unknown cells around a point (the merge server's near_border) and the unknown area in a disc
// (information gain). Plain functions over a GridMap; no state.
#pragma once

#include <vector>

#include "acslam/grid_map.h"
#include "acslam/types.h"

namespace acslam {

// Occupancy probability the path entropy assigns to a cell: 0.10 for an unknown cell, 0.45 for
// a known one (free or occupied), as the authors' code does.
constexpr double kEntropyPUnknown = 0.10;
constexpr double kEntropyPKnown = 0.45;
// h(p) = -p log2 p - (1-p) log2 (1-p).
double binaryEntropy(double p);

// The cells of the 4-connected walk from cell a to cell b (1 + |dx| + |dy| cells, both ends
// included), the authors' Bresenham variant.
std::vector<Cell> walkCells(const Cell& a, const Cell& b);

struct PathEntropy {
  double mean_entropy = 0.0;  // H-bar: mean h(p) over the cells walked (cells outside the map count as unknown)
  int cells = 0;              // cells walked
  double length = 0.0;        // m, along the walk's polyline (straight ray: Euclidean length)
  double term() const { return 1.0 - mean_entropy; }  // the utility term 1 - H-bar
};

// Along the straight ray from `from` to `to`.
PathEntropy rayEntropy(const GridMap& map, const Point2D& from, const Point2D& to);
// Along a planned path (poly-line through its poses), each cell counted once per segment walk.
PathEntropy pathEntropy(const GridMap& map, const Path& path);

// Percentage (0-100) of unknown cells among the in-bounds cells of the square window of side
// 2*floor(radius/res)+1 cells centred on p's cell (the merge server's near_border). A point
// outside the map gives 100.
double unknownPercentSquare(const GridMap& map, const Point2D& p, double radius);
// Fraction (0-1) of unknown cells among the in-bounds cells whose centre is within `radius` of
// p (the sigma of the utility; cells outside the map count as unknown).
double unknownFractionDisc(const GridMap& map, const Point2D& p, double radius);
// Unknown area (m2) within `radius` of p: the information gain of rrt_exploration and DCM.
double unknownAreaDisc(const GridMap& map, const Point2D& p, double radius);

}  // namespace acslam

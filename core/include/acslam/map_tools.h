// Map utilities for demos and tests: a partially explored map seen from one point, and
// rendering a grid with frontiers to an image.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "acslam/frontier.h"
#include "acslam/grid_map.h"

namespace acslam {

// What a 360-degree range sensor at `start` with range `radius` would have seen of `truth`:
// cells within the radius and in line of sight keep their value; rays stop at the first
// occupied (value >= occupied_from) or unknown cell, which is revealed (occupied) or not
// (unknown); all other cells become unknown.
GridMap revealFrom(const GridMap& truth, const Point2D& start, double radius, int occupied_from = 65);

// Gray image of the grid, flipped so that +y is up (free white, occupied black, unknown gray).
cv::Mat renderMap(const GridMap& map, int scale = 1);
// Draws frontier cells and points on an image made by renderMap with the same scale.
void drawFrontiers(cv::Mat& image, const GridMap& map, const Frontiers& frontiers, const cv::Scalar& cell_color,
                   const cv::Scalar& point_color, int scale = 1);
void drawMarker(cv::Mat& image, const GridMap& map, const Point2D& p, const cv::Scalar& color, int scale = 1);

}  // namespace acslam

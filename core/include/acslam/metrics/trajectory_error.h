// Absolute trajectory error (ATE) of an estimated trajectory against the true one, at
// corresponding stamps, in the plane (the ground robots drive on it, the UAV holds its
// altitude; SLAM's z is not compared).
//
// Two forms. In the start frame (`rmse2D`): the estimate is compared as it is; every agent
// starts at its known pose, and the maps are merged through those poses, so an error of heading
// made early (which no loop closure can observe) counts at every later position. Aligned
// (`alignedAte2D`): the ATE of the TUM RGB-D benchmark (Sturm et al., IROS 2012): first the
// rigid motion that maps the estimated positions onto the true ones with the least squared
// distance (Horn's closed form; the benchmark's in 3D, here in the plane: a rotation about the
// vertical and a translation), then the RMSE of what remains. It measures the
// trajectory's shape, not where the whole of it was placed.
#pragma once

#include <cstddef>
#include <vector>

#include "acslam/types.h"

namespace acslam {

// RMSE of the distances between est[i] and truth[i]; 0 for empty input. Throws
// std::invalid_argument if the sizes differ.
double rmse2D(const std::vector<Point2D>& est, const std::vector<Point2D>& truth);

struct AlignedAte {
  double rmse = 0.0;       // m, after the alignment
  double yaw = 0.0;        // rad: the alignment's rotation (est rotated by it, then moved by translation)
  Point2D translation;     // m
  std::size_t n = 0;
};

// The least-squares rigid alignment of est onto truth and the RMSE after it. Throws
// std::invalid_argument if the sizes differ; fewer than two positions give the identity.
AlignedAte alignedAte2D(const std::vector<Point2D>& est, const std::vector<Point2D>& truth);

}  // namespace acslam

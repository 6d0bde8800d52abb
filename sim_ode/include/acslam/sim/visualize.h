// Pictures of a simulation: a top view with solids, robots and trajectories; a false-colour
// depth image; ORB keypoints on an intensity image.
#pragma once

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "acslam/sim/simulator.h"

namespace acslam {
namespace sim {

cv::Mat renderTopView(const World& world, const std::vector<std::vector<TrajectoryPoint>>& trajectories,
                      const std::vector<std::string>& names, int max_side = 900);
cv::Mat colorizeDepth(const cv::Mat& depth, double max_range);
// The ORB configuration used by the demo and the sensor tests (small images: 15 px patches).
cv::Ptr<cv::ORB> makeOrb(int features = 500);
std::vector<cv::KeyPoint> detectOrb(const cv::Mat& intensity, int features = 500);

}  // namespace sim
}  // namespace acslam

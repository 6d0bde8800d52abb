// Depth-only frame-to-frame alignment (point-to-plane ICP with projective association, as
// KinectFusion's tracking), fused with the odometry's increment as a prior, for the frames the
// ORB tracking cannot use. In front of a bare wall ORB finds no corners, but the depth image
// still holds the wall's plane: its normal in the camera fixes the camera's turn about the
// vertical (yaw) and its distance the motion along the normal; what the geometry leaves free
// (sliding along the wall) comes from the odometry, through the prior's information. On bench
// slam's tour, the ground robots' re-anchor edges (keyframes after five LOST seconds, placed by
// the odometry alone before) carried yaw errors up to 2 deg from turns in front of walls.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "acslam/slam/uncertainty.h"

namespace acslam {

struct PinholeCamera;

// A depth image subsampled on a grid of `step` pixels: points in the camera frame and their
// surface normals (Sobel differences of the 3 x 3 grid neighbourhood, pointing at the camera).
// An invalid point (depth outside [min_depth, max_depth], or no normal: a neighbour missing,
// across a depth discontinuity, or off the plane through the centre, as on a crease where a wall
// meets the floor) has z = 0.
struct DepthCloud {
  int cols = 0, rows = 0, step = 0;
  std::vector<Eigen::Vector3f> points, normals;
  bool empty() const { return points.empty(); }
  bool valid(std::size_t i) const { return points[i].z() > 0.0f; }
  int validCount() const;
};

// depth: CV_32FC1 metres (0 or NaN invalid). step >= 1. depth_noise: the camera's (sigma =
// depth_noise z^2), which widens the crease test.
DepthCloud buildDepthCloud(const cv::Mat& depth, const PinholeCamera& camera, int step, double depth_noise = 0.0);
// Every factor-th point of c in each direction (a cloud of step c.step * factor; the normals
// stay those of c's finer grid). factor >= 1.
DepthCloud subsampleCloud(const DepthCloud& c, int factor);

struct DepthIcpParams {
  int cloud_step = 4;  // px between the cloud's points (AgentSlam builds each frame's cloud)
  int iterations = 10;
  // correspondences farther apart than this (m, point to point) are dropped
  double max_distance = 0.05;
  // ... and so are those whose normals differ by more than acos(min_normal_cos) (25 deg)
  double min_normal_cos = 0.9;
  // fewer correspondences: no result
  int min_correspondences = 100;
  // per point sigma^2 = sigma0^2 + (depth_noise z_src^2)^2 + (depth_noise z_dst^2)^2 (m)
  double sigma0 = 0.003;
  double depth_noise = 0.0012;
  // Huber threshold in sigmas
  double huber = 2.0;
  // The geometry's information (sum of J^T J / sigma^2 over the correspondences) times this:
  // neighbouring depth pixels of one surface do not err independently.
  double information_scale = 0.05;
};

struct DepthIcpResult {
  bool ok = false;
  Eigen::Isometry3d dst_T_src = Eigen::Isometry3d::Identity();  // the fused estimate
  int correspondences = 0;
  double rms = 0.0;                        // point-to-plane residual over the correspondences, m
  Matrix6d information = Matrix6d::Zero();  // the geometry's (scaled), without the prior
};

// Aligns src (the current frame) to dst (the previous frame) starting from `prior` (dst_T_src
// from the odometry) and minimising the point-to-plane residuals plus the prior's term
// d^T prior_information d (d: the right perturbation of dst_T_src away from `prior`).
DepthIcpResult alignDepthIcp(const DepthCloud& src, const DepthCloud& dst, const PinholeCamera& camera,
                             const Eigen::Isometry3d& prior, const Matrix6d& prior_information,
                             const DepthIcpParams& params = {});

}  // namespace acslam

// RGB-D pose estimation from 3D-3D correspondences: Kabsch (least-squares rigid transform),
// RANSAC over minimal 3-point samples, then refinement on all inliers, and the information
// matrix of the estimate.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "acslam/slam/uncertainty.h"

namespace acslam {

// T minimising sum |T * src_i - dst_i|^2 (rotation + translation, no scale).
// Needs at least 3 non-collinear points; returns false otherwise.
bool kabsch(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, Eigen::Isometry3d* T);

struct RansacParams {
  int iterations = 200;
  double inlier_threshold = 0.04;  // m, residual |T src - dst|
  int min_inliers = 15;
  uint64_t seed = 1;
  // Depth-scaled thresholds (the tracker's; off when depth_noise = 0): a correspondence of
  // points at depths z1 and z2 is an inlier within max(inlier_threshold, sigma_multiple *
  // sqrt(s2(z1) + s2(z2))), s2(z) = (depth_noise z^2)^2 + 2 (pixel_sigma z)^2: the depth noise
  // of an RGB-D camera (sigma = k z^2) and a keypoint's lateral error (pixel_sigma = its sigma in
  // px / fx, per metre of depth).
  double depth_noise = 0.0, pixel_sigma = 0.0, sigma_multiple = 3.0;
  // Minimal-sample hypotheses fitted together (1 - 4; their SVDs share one four-lane call, see
  // acslam/slam/svd3.h). The result is the same for every value: each hypothesis is judged in
  // order as if alone (1 is the one-at-a-time reference of the tests).
  int hypothesis_batch = 4;
  // Level motion (4 degrees of freedom instead of 6): T's rotation is a turn about dst's z axis
  // after level_R_src, T = [Rz(yaw) level_R_src, t], where level_R_src takes src's axes into a
  // frame whose z axis is dst's (a camera's rotation on a level base when dst is a z-up world:
  // a ground robot on a flat floor, a UAV whose attitude the flight controller levels). Minimal
  // samples of 2 points, each fitted in closed form (yaw of the horizontal cross-covariance,
  // translation of the means); the refinement is the same closed form on all inliers. Roll and
  // pitch noise of the depth no longer tilts the estimate, and with it the lateral translation
  // a tilt couples to at depth z (z times the tilt).
  bool level = false;
  Eigen::Matrix3d level_R_src = Eigen::Matrix3d::Identity();
  // With level: T's translation has this z (a ground robot's camera at its fixed height above
  // the floor): 3 degrees of freedom (x, y, yaw); NaN: z is fitted too (a UAV's altitude).
  double level_z = std::numeric_limits<double>::quiet_NaN();
};

struct RigidEstimate {
  bool ok = false;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // dst <- src
  std::vector<int> inliers;                             // indices into the correspondences
  double rmse = 0.0;                                    // over the inliers, m
  // Information of T in the tangent space [translation (m), rotation (rad)] of a right
  // perturbation T * Exp(d) (the pose graph's convention): sum over inliers of J^T J / sigma^2,
  // J = [I, -[src]x] (the rotation R of d(T Exp(d) src)/dd = R [I, -[src]x] cancels in J^T J),
  // sigma^2 = the inliers' mean squared residual per axis (at least (0.005 m)^2).
  Matrix6d information = Matrix6d::Zero();
};

RigidEstimate estimateRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                  const RansacParams& params = {});
// T = [Rz(yaw) level_R_src, t] minimising sum |T * src_i - dst_i|^2 (the level fit of
// RansacParams::level, closed form), with t.z = level_z unless that is NaN (the fit's yaw and
// t.x, t.y do not depend on z); false when the points' horizontal spread is degenerate.
bool kabschLevel(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                 const Eigen::Matrix3d& level_R_src, Eigen::Isometry3d* T,
                 double level_z = std::numeric_limits<double>::quiet_NaN());
// The same with a squared threshold per correspondence (thr2[i] for pair i; params'
// inlier_threshold is then unused).
RigidEstimate estimateRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                  const RansacParams& params, const std::vector<double>& thr2);

}  // namespace acslam

// Pose graph over keyframes in SE(3), optimised with Levenberg-Marquardt on a sparse system of
// 6x6 blocks (BlockCholesky). The error of an edge (i -> j, measurement Z, information Omega) is
//   e = [t(E); log(R(E))],  E = Z^-1 * T_i^-1 * T_j,
// the increment of a node is a right perturbation T <- T * Exp([dt; dtheta]), and the
// Jacobians are analytic (edgeJacobians; they were central differences before, 24 evaluations
// of the error per edge and linearisation, most of a loop closure's time). Node 0 is held fixed.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "acslam/slam/uncertainty.h"

namespace acslam {

class PoseGraph {
 public:
  struct Edge {
    int from = 0, to = 0;
    Eigen::Isometry3d measurement = Eigen::Isometry3d::Identity();  // from <- to
    Matrix6d information = Matrix6d::Identity();
    bool loop_closure = false;
  };

  int addNode(const Eigen::Isometry3d& pose);
  void addEdge(const Edge& e);
  std::size_t nodeCount() const { return nodes_.size(); }
  const std::vector<Eigen::Isometry3d>& nodes() const { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  void setNode(int i, const Eigen::Isometry3d& pose) { nodes_.at(static_cast<std::size_t>(i)) = pose; }
  // Level poses (4 degrees of freedom, the tracker's level_motion): every node's rotation may
  // turn only about `up`, the world's vertical axis in the node's own frame (the same for every
  // node: the camera's mounting on a level base). The optimisation then moves a node by a
  // translation and a turn about that axis (the tilt coordinates of its increment are held at
  // zero), so level nodes stay level; their marginal covariance has no tilt. fixed_height: the
  // translation along `up` is held too (a ground robot's camera at its height above the floor:
  // x, y, yaw). Call before optimising; a zero vector turns it off.
  void setLevelAxis(const Eigen::Vector3d& up, bool fixed_height = false);

  // Sum over edges of e^T Omega e.
  double chi2() const;
  // Runs up to `iterations` LM steps, stopping when a step lowers chi2 by less than 1e-6 of
  // it (Ceres's default function tolerance); returns the final chi2.
  double optimize(int iterations = 20);
  // Marginal covariance of node i (6x6, [t, theta]) from the last linearisation around the
  // current estimate (the inverse of the Hessian restricted to node i). Node 0 has zero.
  Matrix6d marginalCovariance(int i) const;

  static Eigen::Matrix<double, 6, 1> edgeError(const Eigen::Isometry3d& Ti, const Eigen::Isometry3d& Tj,
                                               const Eigen::Isometry3d& Z);
  // d edgeError / d(increment of Ti) and of Tj at zero, 6x6 each (rows [t; log R], columns
  // [dt; dtheta] of the right perturbation retract() applies).
  static void edgeJacobians(const Eigen::Isometry3d& Ti, const Eigen::Isometry3d& Tj, const Eigen::Isometry3d& Z,
                            Matrix6d* Ji, Matrix6d* Jj);
  static Eigen::Isometry3d retract(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& d);

 private:
  std::vector<Eigen::Isometry3d> nodes_;
  std::vector<Edge> edges_;
  // level: increment coordinates [dt; a, b, c] -> [dt; Q (a, b, c)], Q's third column the up
  // axis, a and b (the tilt) held at zero; with fixed_height [Q (u, v, w); ...] and w (the
  // height) held too
  bool level_ = false;
  bool fixed_height_ = false;
  Matrix6d level_basis_ = Matrix6d::Identity();
};

}  // namespace acslam

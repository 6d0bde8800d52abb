// Pose-graph optimisation on hand-made graphs: exact measurements from a perturbed start, a
// drifting loop closed by one edge, and marginal covariances of chains.
#include <cmath>

#include "acslam/slam/pose_graph.h"
#include "test_helpers.h"

using namespace acslam;

namespace {

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace

TEST(PoseGraph, ExactMeasurementsFromAPerturbedStart) {
  std::vector<Eigen::Isometry3d> truth = {pose(0, 0, 0), pose(1, 0, M_PI / 2), pose(1, 1, M_PI), pose(0, 1, -M_PI / 2)};
  PoseGraph g;
  for (std::size_t i = 0; i < truth.size(); ++i) g.addNode(i == 0 ? truth[i] : truth[i] * pose(0.1, -0.05, 0.08));
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::size_t j = (i + 1) % truth.size();
    g.addEdge({static_cast<int>(i), static_cast<int>(j), truth[i].inverse() * truth[j], Matrix6d::Identity(), j == 0});
  }
  EXPECT_GT(g.chi2(), 1e-3);
  EXPECT_LT(g.optimize(), 1e-10);
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_LT((g.nodes()[i].matrix() - truth[i].matrix()).norm(), 1e-5) << i;
}

TEST(PoseGraph, LoopClosureRemovesAccumulatedDrift) {
  // 12 nodes on a circle of radius 2; odometry turns 2 deg too much per step
  const int n = 12;
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    truth.push_back(pose(2 * std::sin(a), 2 - 2 * std::cos(a), a));
  }
  PoseGraph g;
  g.addNode(truth[0]);
  Eigen::Isometry3d cur = truth[0];
  Matrix6d odom_info = Matrix6d::Identity() * 100;
  for (int i = 1; i < n; ++i) {
    const Eigen::Isometry3d z = truth[static_cast<std::size_t>(i - 1)].inverse() * truth[static_cast<std::size_t>(i)] * pose(0, 0, 2.0 * M_PI / 180);
    cur = cur * z;
    g.addNode(cur);
    g.addEdge({i - 1, i, z, odom_info, false});
  }
  const double before = (g.nodes().back().translation() - truth.back().translation()).norm();
  // the last node sees the first: an exact loop-closure edge with high information
  g.addEdge({n - 1, 0, truth.back().inverse() * truth[0], Matrix6d::Identity() * 1e4, true});
  g.optimize(50);
  const double after = (g.nodes().back().translation() - truth.back().translation()).norm();
  EXPECT_GT(before, 0.5);
  EXPECT_LT(after, 0.3 * before);
  RecordProperty("before_mm", static_cast<int>(1000 * before));
  RecordProperty("after_mm", static_cast<int>(1000 * after));
}

TEST(PoseGraph, MarginalCovarianceOfAChain) {
  PoseGraph g;
  for (int i = 0; i < 3; ++i) g.addNode(Eigen::Isometry3d::Identity());
  g.addEdge({0, 1, Eigen::Isometry3d::Identity(), Matrix6d::Identity(), false});
  g.addEdge({1, 2, Eigen::Isometry3d::Identity(), Matrix6d::Identity(), false});
  EXPECT_TRUE(g.marginalCovariance(1).isApprox(Matrix6d::Identity(), 1e-6));
  EXPECT_TRUE(g.marginalCovariance(2).isApprox(2 * Matrix6d::Identity(), 1e-6));
  EXPECT_TRUE(g.marginalCovariance(0).isZero());
  // the D-optimality of that covariance grows along the chain
  EXPECT_LT(dOptimality(g.marginalCovariance(1)), dOptimality(g.marginalCovariance(2)));
}

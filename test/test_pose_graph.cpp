// Pose-graph optimisation on hand-made graphs: exact measurements from a perturbed start, a
// drifting loop closed by one edge, and marginal covariances of chains.
#include <algorithm>
#include <cmath>
#include <random>

#include "acslam/slam/block_cholesky.h"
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

namespace {

Eigen::Isometry3d randomPose(std::mt19937& rng, double t_scale, double max_angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  axis.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(max_angle * std::fabs(u(rng)), axis).toRotationMatrix();
  T.translation() = t_scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return T;
}

// central differences of edgeError over retract() of either pose, the plain way
void numericJacobians(const Eigen::Isometry3d& Ti, const Eigen::Isometry3d& Tj, const Eigen::Isometry3d& Z, Matrix6d* Ji,
                      Matrix6d* Jj) {
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    d(k) = h;
    Ji->col(k) = (PoseGraph::edgeError(PoseGraph::retract(Ti, d), Tj, Z) - PoseGraph::edgeError(PoseGraph::retract(Ti, -d), Tj, Z)) / (2 * h);
    Jj->col(k) = (PoseGraph::edgeError(Ti, PoseGraph::retract(Tj, d), Z) - PoseGraph::edgeError(Ti, PoseGraph::retract(Tj, -d), Z)) / (2 * h);
  }
}

}  // namespace

TEST(PoseGraph, AnalyticJacobiansMatchCentralDifferences) {
  std::mt19937 rng(7);
  int checked = 0;
  // residual rotations from tiny (the series branch) to 3 rad (near the log's singularity at pi)
  for (const double residual_angle : {1e-9, 1e-5, 0.01, 0.3, 1.5, 2.5, 3.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Isometry3d Ti = randomPose(rng, 5.0, M_PI), Tj = randomPose(rng, 5.0, M_PI);
      // Z such that the residual E = Z^-1 Ti^-1 Tj has the wanted angle
      const Eigen::Isometry3d E = randomPose(rng, 0.5, 0.0) * Eigen::Isometry3d(Eigen::AngleAxisd(
                                                                 residual_angle, randomPose(rng, 0, 1).linear().col(0)));
      const Eigen::Isometry3d Z = Ti.inverse() * Tj * E.inverse();
      Matrix6d Ai, Aj, Ni, Nj;
      PoseGraph::edgeJacobians(Ti, Tj, Z, &Ai, &Aj);
      numericJacobians(Ti, Tj, Z, &Ni, &Nj);
      EXPECT_LT((Ai - Ni).cwiseAbs().maxCoeff(), 1e-5) << "angle " << residual_angle << "\n" << Ai << "\n\n" << Ni;
      EXPECT_LT((Aj - Nj).cwiseAbs().maxCoeff(), 1e-5) << "angle " << residual_angle << "\n" << Aj << "\n\n" << Nj;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 140);
}

TEST(PoseGraph, OptimumOfANoisy3DGraphIsStationary) {
  // 30 nodes on a 3D random walk with noisy odometry and a few noisy loop closures: after the
  // optimisation the gradient of chi2 (by central differences over every node's increment)
  // vanishes, which it would not if the linearisation were wrong
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.02);
  auto noisy = [&](const Eigen::Isometry3d& T) {
    Eigen::Matrix<double, 6, 1> d;
    for (int k = 0; k < 6; ++k) d(k) = noise(rng);
    return PoseGraph::retract(T, d);
  };
  std::vector<Eigen::Isometry3d> truth = {Eigen::Isometry3d::Identity()};
  for (int i = 1; i < 30; ++i) truth.push_back(truth.back() * randomPose(rng, 0.5, 0.4));
  PoseGraph g;
  Eigen::Isometry3d cur = truth[0];
  g.addNode(cur);
  Matrix6d info = Matrix6d::Identity() * 2500;
  for (int i = 1; i < 30; ++i) {
    const Eigen::Isometry3d z = noisy(truth[static_cast<std::size_t>(i - 1)].inverse() * truth[static_cast<std::size_t>(i)]);
    cur = cur * z;
    g.addNode(cur);
    g.addEdge({i - 1, i, z, info, false});
  }
  for (const auto& [a, b] : {std::make_pair(0, 29), std::make_pair(5, 20), std::make_pair(10, 27)})
    g.addEdge({a, b, noisy(truth[static_cast<std::size_t>(a)].inverse() * truth[static_cast<std::size_t>(b)]), info * 4, true});
  const double before = g.chi2();
  const double after = g.optimize(50);
  EXPECT_LT(after, 0.5 * before);
  double max_grad = 0;
  const double h = 1e-6;
  for (int i = 1; i < 30; ++i)
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
      d(k) = h;
      PoseGraph p = g, m = g;
      p.setNode(i, PoseGraph::retract(g.nodes()[static_cast<std::size_t>(i)], d));
      m.setNode(i, PoseGraph::retract(g.nodes()[static_cast<std::size_t>(i)], -d));
      max_grad = std::max(max_grad, std::fabs(p.chi2() - m.chi2()) / (2 * h));
    }
  // the gradient at the start is of the order of chi2 / 0.02 (thousands); at the optimum it is
  // limited by the convergence test
  EXPECT_LT(max_grad, 1e-2) << "chi2 " << before << " -> " << after;
  RecordProperty("max_gradient_x1e6", static_cast<int>(1e6 * max_grad));
}

TEST(PoseGraph, EdgeFromANodeToItselfKeepsItsCrossTerms) {
  // a self-edge's Hessian block is (Ji + Jj)^T Omega (Ji + Jj): the same linear system a pair of
  // nodes gets when they are merged. Its covariance must match that of the full form, computed
  // here by hand from the Jacobians.
  PoseGraph g;
  g.addNode(Eigen::Isometry3d::Identity());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1.0, 0.2, 0.0);
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  g.addNode(T);
  const Matrix6d info = Matrix6d::Identity() * 4;
  g.addEdge({0, 1, T, info, false});
  Eigen::Isometry3d Z = Eigen::Isometry3d::Identity();
  Z.translation() = Eigen::Vector3d(0.0, 0.1, 0.0);
  Z.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  g.addEdge({1, 1, Z, info, false});
  Matrix6d A0, B0, Ai, Aj;
  PoseGraph::edgeJacobians(g.nodes()[0], T, T, &A0, &B0);
  PoseGraph::edgeJacobians(T, T, Z, &Ai, &Aj);
  const Matrix6d H = B0.transpose() * info * B0 + (Ai + Aj).transpose() * info * (Ai + Aj);
  EXPECT_TRUE(g.marginalCovariance(1).isApprox(H.inverse(), 1e-9)) << g.marginalCovariance(1) << "\n\n" << H.inverse();
}

namespace {

// a camera's rotation on a level base: optical axis forward along the base's x, tilted down
Eigen::Matrix3d mounting() {
  Eigen::Matrix3d forward;  // base <- optical (z forward, x right, y down)
  forward << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return forward * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

Eigen::Isometry3d levelPose(const Eigen::Matrix3d& M, double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * M;
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// how far T's rotation is from a turn about the world's z after M (0 for a level pose)
double tiltOf(const Eigen::Isometry3d& T, const Eigen::Matrix3d& M) {
  const Eigen::Matrix3d A = T.linear() * M.transpose();
  return std::sqrt(A(0, 2) * A(0, 2) + A(1, 2) * A(1, 2) + A(2, 0) * A(2, 0) + A(2, 1) * A(2, 1));
}

// the information of a RANSAC estimate over points in front of the camera (J^T J with the
// translation-rotation coupling the tracker's edges have)
Matrix6d pointInformation(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6d H = Matrix6d::Zero();
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d p(u(rng), 0.5 * u(rng), 2.5 + 1.5 * u(rng));
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = Eigen::Matrix3d::Identity();
    J.rightCols<3>() << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;
    H += J.transpose() * J;
  }
  return H / (0.01 * 0.01);
}

}  // namespace

// Level poses (setLevelAxis): a loop of level camera poses with level but drifting measurements
// and informations that couple translation and rotation. Optimised with the level axis, every
// node stays level and the result is the optimum among level graphs (the gradient of chi2 along
// the four level directions of every node vanishes); without it the same graph tilts. The
// marginal covariance has no tilt.
TEST(PoseGraph, LevelAxisKeepsLevelPosesLevelAtTheLevelOptimum) {
  const Eigen::Matrix3d M = mounting();
  const Eigen::Vector3d up = M.row(2).transpose();  // the world's z in the camera frame
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = 16;
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    truth.push_back(levelPose(M, 3 * std::sin(a), 3 - 3 * std::cos(a), 0.1 * std::sin(2 * a), a));
  }
  // a level measurement: the true relative pose moved by a level error
  auto measured = [&](int a, int b) {
    const Eigen::Isometry3d e = levelPose(Eigen::Matrix3d::Identity(), 0.03 * noise(rng), 0.03 * noise(rng),
                                          0.01 * noise(rng), 0.02 + 0.01 * noise(rng));
    const Eigen::Isometry3d Ta = truth[static_cast<std::size_t>(a)], Tb = truth[static_cast<std::size_t>(b)];
    // the error applied in the world at b, then expressed from a: level poses stay level
    Eigen::Isometry3d Tb_err = Tb;
    Tb_err.linear() = e.linear() * Tb.linear();
    Tb_err.translation() = Tb.translation() + e.translation();
    return Eigen::Isometry3d(Ta.inverse() * Tb_err);
  };
  PoseGraph level, free;
  Eigen::Isometry3d cur = truth[0];
  level.addNode(cur);
  for (int i = 1; i < n; ++i) {
    const Eigen::Isometry3d z = measured(i - 1, i);
    cur = cur * z;
    level.addNode(cur);
    level.addEdge({i - 1, i, z, pointInformation(rng), false});
  }
  level.addEdge({n - 1, 0, measured(n - 1, 0), 4 * pointInformation(rng), true});
  level.addEdge({n / 2, 1, measured(n / 2, 1), 4 * pointInformation(rng), true});
  for (const auto& T : level.nodes()) ASSERT_LT(tiltOf(T, M), 1e-9) << "the start is level";
  free = level;
  const PoseGraph start = level;
  level.setLevelAxis(up);
  const double before = level.chi2();
  const double after = level.optimize(50);
  EXPECT_LT(after, 0.2 * before);
  double max_tilt = 0, free_tilt = 0;
  free.optimize(50);
  for (int i = 0; i < n; ++i) {
    max_tilt = std::max(max_tilt, tiltOf(level.nodes()[static_cast<std::size_t>(i)], M));
    free_tilt = std::max(free_tilt, tiltOf(free.nodes()[static_cast<std::size_t>(i)], M));
  }
  EXPECT_LT(max_tilt, 1e-9);
  EXPECT_GT(free_tilt, 1e-4) << "the 6-dof optimum tilts (else the test shows nothing)";
  // stationary along the level directions: translation, and a turn about `up` (central
  // differences of chi2 over each node's increment), against the same gradient at the start
  const double h = 1e-6;
  auto levelGradient = [&](const PoseGraph& g) {
    double max_grad = 0;
    for (int i = 1; i < n; ++i)
      for (int k = 0; k < 4; ++k) {
        Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
        if (k < 3) d(k) = h;
        else d.tail<3>() = h * up;
        PoseGraph p = g, m = g;
        p.setNode(i, PoseGraph::retract(g.nodes()[static_cast<std::size_t>(i)], d));
        m.setNode(i, PoseGraph::retract(g.nodes()[static_cast<std::size_t>(i)], -d));
        max_grad = std::max(max_grad, std::fabs(p.chi2() - m.chi2()) / (2 * h));
      }
    return max_grad;
  };
  const double grad_start = levelGradient(start), grad_end = levelGradient(level);
  EXPECT_GT(grad_start, 1e5);
  EXPECT_LT(grad_end, 1e-7 * grad_start) << "chi2 " << before << " -> " << after;
  // no variance in the tilt: a rotation about any axis orthogonal to `up`
  const Matrix6d cov = level.marginalCovariance(n - 1);
  const Eigen::Vector3d side = up.cross(Eigen::Vector3d::UnitX()).normalized();
  EXPECT_LT(std::fabs(side.dot(cov.bottomRightCorner<3, 3>() * side)), 1e-12);
  EXPECT_GT(up.dot(cov.bottomRightCorner<3, 3>() * up), 1e-8);
  EXPECT_GT(cov(0, 0), 1e-8);
  RecordProperty("free_tilt_urad", static_cast<int>(1e6 * free_tilt));
}

// fixed_height: the same kind of level loop with height errors in its measurements; with the
// height held every node keeps its height and stays level, the gradient along the three
// remaining directions (x, y and the turn about `up`) vanishes, and the marginal covariance has
// no height variance; the 4-dof graph moves the heights.
TEST(PoseGraph, FixedHeightHoldsEveryNodesHeight) {
  const Eigen::Matrix3d M = mounting();
  const Eigen::Vector3d up = M.row(2).transpose();
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = 12;
  const double h = 0.3;
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    truth.push_back(levelPose(M, 2 * std::sin(a), 2 - 2 * std::cos(a), h, a));
  }
  auto measured = [&](int a, int b) {
    Eigen::Isometry3d Tb = truth[static_cast<std::size_t>(b)];
    Tb.linear() = Eigen::AngleAxisd(0.02 * noise(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() * Tb.linear();
    Tb.translation() += Eigen::Vector3d(0.03 * noise(rng), 0.03 * noise(rng), 0.02 * noise(rng));
    return Eigen::Isometry3d(truth[static_cast<std::size_t>(a)].inverse() * Tb);
  };
  PoseGraph fixed;
  for (int i = 0; i < n; ++i) fixed.addNode(truth[static_cast<std::size_t>(i)]);  // at the true height
  for (int i = 1; i < n; ++i) fixed.addEdge({i - 1, i, measured(i - 1, i), pointInformation(rng), false});
  fixed.addEdge({n - 1, 0, measured(n - 1, 0), 4 * pointInformation(rng), true});
  PoseGraph four = fixed;
  fixed.setLevelAxis(up, true);
  four.setLevelAxis(up);
  const double before = fixed.chi2();
  EXPECT_LT(fixed.optimize(50), before);
  four.optimize(50);
  double max_dz = 0, four_dz = 0;
  for (int i = 0; i < n; ++i) {
    max_dz = std::max(max_dz, std::fabs(fixed.nodes()[static_cast<std::size_t>(i)].translation().z() - h));
    four_dz = std::max(four_dz, std::fabs(four.nodes()[static_cast<std::size_t>(i)].translation().z() - h));
    EXPECT_LT(tiltOf(fixed.nodes()[static_cast<std::size_t>(i)], M), 1e-9) << i;
  }
  EXPECT_LT(max_dz, 1e-12);
  EXPECT_GT(four_dz, 1e-3) << "the 4-dof graph moves the heights (else the test shows nothing)";
  double max_grad = 0;
  const double step = 1e-6;
  for (int i = 1; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
      // the horizontal translations in the node's frame, and the turn about `up`
      const Eigen::Matrix3d R = fixed.nodes()[static_cast<std::size_t>(i)].linear();
      if (k == 0) d.head<3>() = step * R.transpose() * Eigen::Vector3d::UnitX();
      else if (k == 1) d.head<3>() = step * R.transpose() * Eigen::Vector3d::UnitY();
      else d.tail<3>() = step * up;
      PoseGraph p = fixed, m = fixed;
      p.setNode(i, PoseGraph::retract(fixed.nodes()[static_cast<std::size_t>(i)], d));
      m.setNode(i, PoseGraph::retract(fixed.nodes()[static_cast<std::size_t>(i)], -d));
      max_grad = std::max(max_grad, std::fabs(p.chi2() - m.chi2()) / (2 * step));
    }
  EXPECT_LT(max_grad, 1e-7 * before / 0.03) << "the gradient along the free directions";
  const Matrix6d cov = fixed.marginalCovariance(n - 1);
  EXPECT_LT(std::fabs(up.dot(cov.topLeftCorner<3, 3>() * up)), 1e-12);
  EXPECT_GT((cov.topLeftCorner<3, 3>().trace()), 1e-8);
}

namespace {

// A dense symmetric matrix of 6x6 blocks from a block pattern: random blocks, made diagonally
// dominant (positive definite) unless `indefinite`.
Eigen::MatrixXd blockMatrix(int n, const std::vector<std::pair<int, int>>& blocks, BlockCholesky::Blocks* values,
                            std::mt19937* rng, bool indefinite = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  values->clear();
  for (const auto& [r, c] : blocks) {
    BlockCholesky::Block b;
    for (int i = 0; i < 36; ++i) b(i) = u(*rng);
    if (r == c) b = b * b.transpose() + (indefinite && r == n / 2 ? -80.0 : 40.0) * BlockCholesky::Block::Identity();
    values->push_back(b);
    A.block<6, 6>(6 * r, 6 * c) = b;
    A.block<6, 6>(6 * c, 6 * r) = b.transpose();
  }
  return A;
}

}  // namespace

// The block factorisation the optimiser solves with, against a dense solve of the same matrix:
// a chain with long-range blocks (a pose graph's loop closures), damped and undamped.
TEST(BlockCholesky, SolvesAChainWithLoopClosuresLikeADenseSolve) {
  std::mt19937 rng(7);
  const int n = 40;
  std::vector<std::pair<int, int>> blocks;
  for (int k = 0; k < n; ++k) blocks.emplace_back(k, k);
  for (int k = 1; k < n; ++k) blocks.emplace_back(k, k - 1);
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{25, 3}, {39, 0}, {30, 12}, {17, 6}})
    blocks.emplace_back(a, b);
  BlockCholesky::Blocks values;
  const Eigen::MatrixXd A = blockMatrix(n, blocks, &values, &rng);
  Eigen::VectorXd b(6 * n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < b.size(); ++i) b(i) = u(rng);
  BlockCholesky chol;
  chol.analyze(n, blocks);
  ASSERT_TRUE(chol.factorize(values));
  const Eigen::VectorXd x = chol.solve(b), x_dense = A.llt().solve(b);
  EXPECT_LT((x - x_dense).norm(), 1e-10 * x_dense.norm());
  EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm());
  // LM damping: lambda (1 + A_ii) on every diagonal entry
  const double lambda = 0.3;
  Eigen::MatrixXd D = A;
  for (int i = 0; i < D.rows(); ++i) D(i, i) += lambda * (1.0 + A(i, i));
  ASSERT_TRUE(chol.factorize(values, lambda));
  EXPECT_LT((chol.solve(b) - D.llt().solve(b)).norm(), 1e-10 * b.norm());
}

// The ordering keeps the factor sparse: a hub joined to every other node (node 0, as a pose
// graph's first keyframe seen again and again) is eliminated last, leaving no fill; in the
// natural order eliminating the hub first would fill the whole triangle.
TEST(BlockCholesky, HubIsOrderedLastWithoutFill) {
  std::mt19937 rng(3);
  const int n = 30;
  std::vector<std::pair<int, int>> blocks;
  for (int k = 0; k < n; ++k) blocks.emplace_back(k, k);
  for (int k = 1; k < n; ++k) blocks.emplace_back(k, 0);
  BlockCholesky::Blocks values;
  const Eigen::MatrixXd A = blockMatrix(n, blocks, &values, &rng);
  BlockCholesky chol;
  chol.analyze(n, blocks);
  EXPECT_EQ(chol.factorBlocks(), static_cast<std::size_t>(n - 1));  // only A's own off-diagonal blocks
  ASSERT_TRUE(chol.factorize(values));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(6 * n, -1.0, 2.0);
  EXPECT_LT((A * chol.solve(b) - b).norm(), 1e-10 * b.norm());
}

TEST(BlockCholesky, IndefiniteMatrixAndBadPatternAreReported) {
  std::mt19937 rng(5);
  const int n = 8;
  std::vector<std::pair<int, int>> blocks;
  for (int k = 0; k < n; ++k) blocks.emplace_back(k, k);
  for (int k = 1; k < n; ++k) blocks.emplace_back(k, k - 1);
  BlockCholesky::Blocks values;
  blockMatrix(n, blocks, &values, &rng, true);
  BlockCholesky chol;
  chol.analyze(n, blocks);
  EXPECT_FALSE(chol.factorize(values));
  EXPECT_THROW(chol.analyze(n, {{0, 0}, {1, 3}}), std::invalid_argument);  // upper triangle
  EXPECT_THROW(chol.analyze(n, {{0, 0}, {8, 0}}), std::invalid_argument);  // out of range
}

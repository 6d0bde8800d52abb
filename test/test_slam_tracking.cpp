// RGB-D tracking on frames rendered by sim_ode: Kabsch and RANSAC on known transforms, the
// pose between two rendered frames, and a tracker that turns LOST in front of a plain wall and
// recovers. The tracker sees only images, depth and wheel odometry; the truth is for checking.
// The ORB matchers against OpenCV's brute force and a reference guided search.
#include <algorithm>
#include <cstring>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "acslam/sim/simulator.h"
#include "acslam/sim/slam_adapters.h"
#include "acslam/metrics/map_quality.h"
#include "acslam/slam/agent_slam.h"
#include "acslam/slam/depth_icp.h"
#include "acslam/slam/svd3.h"
#include "acslam/slam/tracker.h"
#include "sim_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

PinholeCamera cameraOf(const sim::CameraSpec& s) { return sim::pinholeCamera(s); }

Eigen::Isometry3d basePose(double x, double y, double yaw) { return sim::planarIsometry(x, y, yaw); }

double angleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

// One lap of corridor_loop (28 m) for robot 0, by a pure-pursuit script on the true pose (the
// test's driver, not the SLAM); false if it did not finish within 120 s.
bool driveCorridorLap(sim::Simulator& sim) {
  const std::vector<Point2D> route = {{9.15, 0.85}, {9.15, 6.15}, {0.85, 6.15}, {0.85, 0.85}, {4.0, 0.85}};
  std::size_t next = 0;
  for (int k = 0; k < 12000 && next < route.size(); ++k) {
    const sim::BodyState s = sim.truth(0);
    const double dx = route[next].x - s.x, dy = route[next].y - s.y;
    if (std::hypot(dx, dy) < 0.15) {
      ++next;
      continue;
    }
    const double err = std::remainder(std::atan2(dy, dx) - s.yaw, 2 * M_PI);
    sim.setCommand(0, std::fabs(err) < 0.3 ? 0.4 : 0.05, std::clamp(2.0 * err, -1.0, 1.0));
    sim.step();
  }
  return next == route.size();
}

// The pose-graph view built from scratch from the tracker's keyframes and edges (the
// reference for AgentSlam::graphView, which keeps its view and rewrites it in place).
PoseGraphView viewFromScratch(const Tracker& t) {
  PoseGraphView v;
  for (const Keyframe& k : t.keyframes()) {
    v.nodes.push_back({k.id, k.world_T_camera.matrix()});
    for (std::size_t j = 0; j < k.frame.points.size(); ++j)
      if (k.frame.hasDepth(j)) v.points.push_back({k.world_T_camera * k.frame.points[j], {k.id}});
  }
  for (const auto& e : t.edges()) v.edges.push_back({e.from, e.to, e.type == PoseGraphEdge::Type::LoopClosure, e.information});
  return v;
}

::testing::AssertionResult sameView(const PoseGraphView& a, const PoseGraphView& b) {
  if (a.nodes.size() != b.nodes.size() || a.points.size() != b.points.size() || a.edges.size() != b.edges.size())
    return ::testing::AssertionFailure() << "sizes " << a.nodes.size() << "/" << a.points.size() << "/" << a.edges.size()
                                         << " vs " << b.nodes.size() << "/" << b.points.size() << "/" << b.edges.size();
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    if (a.nodes[i].id != b.nodes[i].id || a.nodes[i].pose != b.nodes[i].pose)
      return ::testing::AssertionFailure() << "node " << i;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (a.points[i].position != b.points[i].position || a.points[i].observed_by != b.points[i].observed_by)
      return ::testing::AssertionFailure() << "point " << i;
  for (std::size_t i = 0; i < a.edges.size(); ++i)
    if (a.edges[i].from != b.edges[i].from || a.edges[i].to != b.edges[i].to ||
        a.edges[i].loop_closure != b.edges[i].loop_closure || a.edges[i].information != b.edges[i].information)
      return ::testing::AssertionFailure() << "edge " << i;
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(PoseEstimation, KabschAndRansacOnAKnownTransform) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1.0, -0.3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 100; ++i) {
    src.emplace_back(u(rng), u(rng), 2 + u(rng));
    dst.push_back(T * src.back());
  }
  Eigen::Isometry3d E;
  ASSERT_TRUE(kabsch(src, dst, &E));
  EXPECT_LT((E.matrix() - T.matrix()).norm(), 1e-9);
  EXPECT_FALSE(kabsch({src[0], src[0], src[0]}, {dst[0], dst[0], dst[0]}, &E)) << "degenerate sample accepted";
  // 30 % outliers
  for (int i = 0; i < 30; ++i) dst[static_cast<std::size_t>(i)] += Eigen::Vector3d(u(rng), u(rng), u(rng));
  const RigidEstimate r = estimateRigidRansac(src, dst);
  ASSERT_TRUE(r.ok);
  EXPECT_LT((r.T.translation() - T.translation()).norm(), 1e-6);
  EXPECT_GE(r.inliers.size(), 70u);
  EXPECT_LE(r.inliers.size(), 72u);
  EXPECT_GT(r.information(0, 0), 0.0);
  EXPECT_TRUE(r.information.isApprox(r.information.transpose()));
  // too few consistent points: not ok
  std::vector<Eigen::Vector3d> few_s(src.begin() + 30, src.begin() + 40), few_d(dst.begin() + 30, dst.begin() + 40);
  EXPECT_FALSE(estimateRigidRansac(few_s, few_d).ok);
}

// The level fit (RansacParams::level): exact on a level motion seen through a tilted mounting,
// degenerate on points stacked vertically, RANSAC through 30 % outliers, and the estimate is
// level: a turn about the world's z after the mounting, whatever the data.
TEST(PoseEstimation, LevelFitAndRansacOnAKnownLevelMotion) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-2, 2);
  // a camera looking down (the UAV's): base <- optical
  const Eigen::Matrix3d M = sim::CameraPose{0, 0, 0, 0, -M_PI / 2}.toIsometry().linear();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // world <- camera, level
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix() * M;
  T.translation() = Eigen::Vector3d(1.2, -0.4, 5.0);
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 100; ++i) {
    src.emplace_back(u(rng), u(rng), 4 + 0.5 * u(rng));
    dst.push_back(T * src.back());
  }
  auto tilt = [&](const Eigen::Isometry3d& E) {
    const Eigen::Matrix3d A = E.linear() * M.transpose();
    return std::fabs(A(2, 2) - 1.0) + std::fabs(A(0, 2)) + std::fabs(A(1, 2));
  };
  Eigen::Isometry3d E;
  ASSERT_TRUE(kabschLevel(src, dst, M, &E));
  EXPECT_LT((E.matrix() - T.matrix()).norm(), 1e-9);
  // points on one vertical line of the world: no yaw
  std::vector<Eigen::Vector3d> line_s, line_d;
  for (int i = 0; i < 5; ++i) {
    line_s.push_back(T.inverse() * Eigen::Vector3d(1, 1, 0.3 * i));
    line_d.push_back(T * line_s.back());
  }
  EXPECT_FALSE(kabschLevel(line_s, line_d, M, &E)) << "degenerate sample accepted";
  // a tilted truth: the fit stays level
  Eigen::Isometry3d tilted = T;
  tilted.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix() * T.linear();
  std::vector<Eigen::Vector3d> tilted_d;
  for (const auto& p : src) tilted_d.push_back(tilted * p);
  ASSERT_TRUE(kabschLevel(src, tilted_d, M, &E));
  EXPECT_LT(tilt(E), 1e-12);
  // 30 % outliers
  for (int i = 0; i < 30; ++i) dst[static_cast<std::size_t>(i)] += Eigen::Vector3d(u(rng), u(rng), u(rng));
  RansacParams p;
  p.level = true;
  p.level_R_src = M;
  const RigidEstimate r = estimateRigidRansac(src, dst, p);
  ASSERT_TRUE(r.ok);
  EXPECT_LT((r.T.matrix() - T.matrix()).norm(), 1e-6);
  EXPECT_GE(r.inliers.size(), 70u);
  EXPECT_LE(r.inliers.size(), 72u);
  EXPECT_LT(tilt(r.T), 1e-12);
  EXPECT_TRUE(r.information.isApprox(estimateRigidRansac(src, dst).information, 1e-6))
      << "the same information as the 6-dof estimate of the same inliers";
  // a fixed height: the fit keeps the yaw and horizontal position and takes the given z; RANSAC
  // with the true height finds the motion through the outliers
  std::vector<Eigen::Vector3d> clean_s(src.begin() + 30, src.end()), clean_d(dst.begin() + 30, dst.end());
  Eigen::Isometry3d H;
  ASSERT_TRUE(kabschLevel(clean_s, clean_d, M, &H, 4.5));
  EXPECT_EQ(H.translation().z(), 4.5);
  EXPECT_LT((H.linear() - T.linear()).norm(), 1e-9);
  EXPECT_LT((H.translation().head<2>() - T.translation().head<2>()).norm(), 1e-9);
  p.level_z = T.translation().z();
  const RigidEstimate h = estimateRigidRansac(src, dst, p);
  ASSERT_TRUE(h.ok);
  EXPECT_EQ(h.T.translation().z(), T.translation().z());
  EXPECT_LT((h.T.matrix() - T.matrix()).norm(), 1e-6);
  EXPECT_EQ(h.inliers.size(), r.inliers.size());
}

// Why the UAV tracks level: from 5 m the floor's depth noise (k z^2, 3 cm) tilts a 6-dof
// estimate, and a tilt moves it sideways by z times the tilt. On frames rendered over the house
// (a 0.2 m move, the UAV's motion per SLAM frame), the level fit's error is well below the
// 6-dof RANSAC's (35 and 6 mm on 60 poses when this was written: `scripts/acslam bench orb
// --agent uav`).
TEST(PoseEstimation, LevelFitOnTheUavsRenderedFramesBeatsTheSixDofFit) {
  const auto w = sim::openWorld(sourceDir() + "/worlds/house.yaml");
  const sim::RobotSpec* uav = nullptr;
  for (const auto& r : w->spec.robots)
    if (r.type == sim::AgentType::Uav) uav = &r;
  ASSERT_NE(uav, nullptr);
  sim::CameraSpec spec = uav->camera;
  spec.depth_noise = 0.0012;
  spec.blur_sigma = 0.9;
  spec.max_range = 8.0;
  const PinholeCamera cam = cameraOf(spec);
  const Eigen::Matrix3d M = sim::baseToCamera(*uav).linear();
  sim::Renderer renderer(*w->geometry);
  OrbExtractor orb;
  std::mt19937_64 rng(2);
  const auto bounds = w->geometry->bounds();
  std::uniform_real_distribution<double> ux(bounds.min_x + 2, bounds.max_x - 2), uy(bounds.min_y + 2, bounds.max_y - 2),
      uyaw(-M_PI, M_PI);
  auto frame = [&](const sim::CameraPose& p) {
    sim::CameraFrame f;
    renderer.render(spec, p, &f);
    sim::applyBlur(spec, &f);
    sim::applyDepthNoise(spec, rng, &f);
    return orb.extract(f.intensity, f.depth, cam, 0.0);
  };
  double err6 = 0, err4 = 0;
  int n = 0;
  for (int k = 0; k < 40 && n < 20; ++k) {
    const sim::CameraPose p1{ux(rng), uy(rng), uav->altitude, uyaw(rng), spec.pitch_deg * M_PI / 180};
    const sim::CameraPose p2{p1.x + 0.2 * std::cos(p1.yaw), p1.y + 0.2 * std::sin(p1.yaw), p1.z, p1.yaw + 0.03, p1.pitch};
    const RgbdFrame a = frame(p1), b = frame(p2);
    // camera 1's points in the world (camera 1 at its true pose; the world's z is up)
    const Eigen::Isometry3d w1 = p1.toIsometry(), w2 = p2.toIsometry();
    std::vector<Eigen::Vector3d> src, dst;
    for (const auto& [ia, ib] : matchOrb(a.descriptors, b.descriptors)) {
      if (!a.hasDepth(static_cast<std::size_t>(ia)) || !b.hasDepth(static_cast<std::size_t>(ib))) continue;
      src.push_back(b.points[static_cast<std::size_t>(ib)]);
      dst.push_back(w1 * a.points[static_cast<std::size_t>(ia)]);
    }
    RansacParams p6, p4;
    p6.min_inliers = p4.min_inliers = 20;
    p4.level = true;
    p4.level_R_src = M;
    const RigidEstimate e6 = estimateRigidRansac(src, dst, p6), e4 = estimateRigidRansac(src, dst, p4);
    if (!e6.ok || !e4.ok) continue;
    err6 += (e6.T.translation() - w2.translation()).norm();
    err4 += (e4.T.translation() - w2.translation()).norm();
    ++n;
  }
  ASSERT_GE(n, 15);
  err6 /= n;
  err4 /= n;
  EXPECT_LT(err4, 0.5 * err6);
  RecordProperty("six_dof_mm", static_cast<int>(1000 * err6));
  RecordProperty("level_mm", static_cast<int>(1000 * err4));
}

// The four-lane SVD against Eigen::JacobiSVD, bit for bit (U, V, singular values), on the
// matrices RANSAC fits (correlations of random and near-degenerate point triples) and on hard
// ones: rank 0 - 2, exact ties, signed zeros, diagonal and permuted, integers, scales from 1e-300
// to 1e300, lanes of different sweep counts side by side, batches of 1 - 4, a NaN lane.
TEST(Svd3, FourLanesAreEigensJacobiSvdToTheBit) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> small(-2, 2);
  auto randomTripleH = [&](double noise, bool degenerate) {
    Eigen::Vector3d p[3], q[3];
    for (int i = 0; i < 3; ++i) {
      p[i] = Eigen::Vector3d(g(rng), g(rng), 2 + g(rng));
      if (degenerate && i == 2) p[i] = p[0] + (p[1] - p[0]) * 0.5 + Eigen::Vector3d::Constant(noise * g(rng));
      q[i] = Eigen::AngleAxisd(g(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized()) * p[i] +
             Eigen::Vector3d(g(rng), g(rng), g(rng)) * noise;
    }
    const Eigen::Vector3d ms = (p[0] + p[1] + p[2]) / 3.0, md = (q[0] + q[1] + q[2]) / 3.0;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) H += (p[i] - ms) * (q[i] - md).transpose();
    return H;
  };
  std::vector<Eigen::Matrix3d> cases;
  for (int k = 0; k < 20000; ++k) cases.push_back(randomTripleH(k % 3 == 0 ? 0.0 : 0.01, k % 7 == 0));
  for (int k = 0; k < 4000; ++k) {
    Eigen::Matrix3d M;
    for (int i = 0; i < 9; ++i) M.data()[i] = g(rng);
    switch (k % 10) {
      case 0: M = M.col(0) * M.row(1); break;                                  // rank 1
      case 1: M = M.col(0) * M.row(0) + M.col(1) * M.row(2); break;            // rank 2
      case 2: M = Eigen::Matrix3d(Eigen::Vector3d(g(rng), g(rng), g(rng)).asDiagonal()); break;
      case 3: for (int i = 0; i < 9; ++i) M.data()[i] = small(rng); break;      // integers, zeros
      case 4: M *= std::pow(10.0, static_cast<double>(static_cast<int>(rng() % 600) - 300)); break;
      case 5: M = M + M.transpose(); break;                                    // symmetric
      case 6: M.setIdentity(); M(0, 0) = M(1, 1) = 2.0; M.row(static_cast<int>(rng() % 3)).swap(M.row(2)); break;
      case 7: for (int i = 0; i < 9; ++i) if (rng() % 2) M.data()[i] = (rng() % 2) ? 0.0 : -0.0; break;
      case 8: M = Eigen::Matrix3d::Identity() * (rng() % 2 ? 1.0 : -1.0); M(2, 2) = -0.0; break;
      default: break;
    }
    cases.push_back(M);
  }
  // entries of independent magnitudes 1e-320 - 1e300 (tiny 2 x 2 blocks after the scaling,
  // Jacobi rotations of exactly (1, 0)), and small integers with signed zeros
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix3d M;
    for (int i = 0; i < 9; ++i) {
      const unsigned t = static_cast<unsigned>(rng() % 8);
      M.data()[i] = t == 0 ? 0.0 : t == 1 ? -0.0 : t < 5 ? static_cast<double>(small(rng))
                  : g(rng) * std::pow(10.0, static_cast<double>(static_cast<int>(rng() % 621) - 320));
    }
    if (k % 2) M = M + M.transpose();
    cases.push_back(M);
  }
  cases.push_back(Eigen::Matrix3d::Zero());
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const auto same = [](const Svd3& a, const Svd3& b) {
    return std::memcmp(a.U.data(), b.U.data(), sizeof(double) * 9) == 0 &&
           std::memcmp(a.V.data(), b.V.data(), sizeof(double) * 9) == 0 &&
           std::memcmp(a.sv.data(), b.sv.data(), sizeof(double) * 3) == 0;
  };
  std::size_t checked = 0;
  for (std::size_t i = 0; i < cases.size();) {
    const int n = 1 + static_cast<int>(rng() % 4);
    Eigen::Matrix3d in[4];
    for (int l = 0; l < n; ++l) in[l] = cases[(i + static_cast<std::size_t>(l)) % cases.size()];
    if (i % 997 == 0) in[static_cast<int>(rng() % static_cast<unsigned>(n))] = nan;
    Svd3 out[4];
    jacobiSvd3(in, n, out);
    for (int l = 0; l < n; ++l) {
      Svd3 ref;
      jacobiSvd3Eigen(in[l], &ref);
      if (in[l].allFinite()) {
        Eigen::JacobiSVD<Eigen::Matrix3d> e(in[l], Eigen::ComputeFullU | Eigen::ComputeFullV);
        ASSERT_TRUE(e.singularValues() == ref.sv && e.matrixU() == ref.U && e.matrixV() == ref.V);
      } else {
        ASSERT_TRUE(out[l].sv.hasNaN());
        continue;
      }
      ASSERT_TRUE(same(out[l], ref)) << "case " << i + static_cast<std::size_t>(l) << ":\n" << in[l] << "\nsv " << out[l].sv.transpose()
                                     << " / " << ref.sv.transpose();
      ++checked;
    }
    i += static_cast<std::size_t>(n);
  }
  EXPECT_GT(checked, cases.size() - 100);
  if (!jacobiSvd3Batched()) GTEST_SKIP() << "no AVX2: jacobiSvd3 is Eigen's own here";
}

// RANSAC with its hypotheses fitted four at a time gives what one at a time gives: the same
// transform, inliers, information and rmse, over outlier ratios from 0 to 90 %, iteration
// limits from 1 to 300, fixed and per-pair thresholds.
TEST(PoseEstimation, RansacBatchedEqualsOneHypothesisAtATime) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-2, 2);
  int ok = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    const int n = 3 + static_cast<int>(rng() % 150);
    const double outliers = (trial % 10) * 0.1;
    std::vector<Eigen::Vector3d> src, dst;
    std::vector<double> thr2;
    for (int i = 0; i < n; ++i) {
      src.emplace_back(u(rng), u(rng), 2.5 + u(rng));
      dst.push_back(T * src.back() + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.005);
      if (u(rng) < 4 * outliers - 2) dst.back() += Eigen::Vector3d(u(rng), u(rng), u(rng));
      thr2.push_back(std::pow(0.02 + 0.02 * src.back().z(), 2));
    }
    RansacParams p;
    p.iterations = 1 + static_cast<int>(rng() % 300);
    p.seed = rng();
    p.min_inliers = 3 + static_cast<int>(rng() % 10);
    RansacParams one = p;
    one.hypothesis_batch = 1;
    for (bool per_pair : {false, true}) {
      const RigidEstimate a = per_pair ? estimateRigidRansac(src, dst, p, thr2) : estimateRigidRansac(src, dst, p);
      const RigidEstimate b = per_pair ? estimateRigidRansac(src, dst, one, thr2) : estimateRigidRansac(src, dst, one);
      ASSERT_EQ(a.ok, b.ok) << "trial " << trial;
      ASSERT_EQ(a.inliers, b.inliers) << "trial " << trial;
      ASSERT_TRUE(a.T.matrix() == b.T.matrix()) << "trial " << trial;
      ASSERT_TRUE(a.information == b.information) << "trial " << trial;
      ASSERT_EQ(a.rmse, b.rmse) << "trial " << trial;
      ok += a.ok;
    }
  }
  EXPECT_GT(ok, 200);
  EXPECT_LT(ok, 790);
}

// Per-correspondence thresholds (the tracker's depth-scaled inliers): far pairs displaced by
// 8 cm are outliers at the fixed 4 cm and inliers at their own 15 cm; near pairs keep 4 cm.
TEST(PoseEstimation, PerPairThresholdsKeepNoisyFarPointsAndRejectNearOutliers) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, 0.0, 0.2);
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<double> thr2;
  for (int i = 0; i < 120; ++i) {
    const bool far = i % 2 == 0;
    src.emplace_back(u(rng), u(rng), far ? 5.0 : 1.5);
    Eigen::Vector3d d = T * src.back();
    if (far && i % 4 == 0) d += 0.08 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();  // far noise
    if (!far && i % 10 == 1) d += Eigen::Vector3d(0.0, 0.0, 0.08);                              // a near outlier
    dst.push_back(d);
    thr2.push_back(far ? 0.15 * 0.15 : 0.04 * 0.04);
  }
  const RigidEstimate fixed = estimateRigidRansac(src, dst);
  const RigidEstimate scaled = estimateRigidRansac(src, dst, RansacParams{}, thr2);
  ASSERT_TRUE(fixed.ok);
  ASSERT_TRUE(scaled.ok);
  auto has = [](const RigidEstimate& e, int i) { return std::find(e.inliers.begin(), e.inliers.end(), i) != e.inliers.end(); };
  int far_noisy_fixed = 0, far_noisy_scaled = 0, near_out_scaled = 0;
  for (int i = 0; i < 120; ++i) {
    if (i % 4 == 0) far_noisy_fixed += has(fixed, i), far_noisy_scaled += has(scaled, i);
    if (i % 10 == 1) near_out_scaled += has(scaled, i);
  }
  EXPECT_EQ(far_noisy_scaled, 30);
  EXPECT_LT(far_noisy_fixed, 10);
  EXPECT_EQ(near_out_scaled, 0);
  // a threshold list of the wrong length: no estimate
  EXPECT_FALSE(estimateRigidRansac(src, dst, RansacParams{}, std::vector<double>(3, 1.0)).ok);
}

TEST(OrbMatching, BruteForceEqualsOpenCvKnnWithRatioTest) {
  // descriptors with few set bits: many equal distances, so the tie order is checked too
  std::mt19937_64 rng(7);
  std::bernoulli_distribution bit(0.04);
  auto random = [&](int rows) {
    cv::Mat d(rows, 32, CV_8UC1);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < 32; ++c) {
        uint8_t v = 0;
        for (int b = 0; b < 8; ++b) v = static_cast<uint8_t>(v | (bit(rng) << b));
        d.at<uint8_t>(r, c) = v;
      }
    return d;
  };
  auto reference = [](const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance) {
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_HAMMING).knnMatch(a, b, knn, 2);
    std::vector<std::pair<int, int>> out;
    for (const auto& m : knn) {
      if (m.empty() || m[0].distance > max_distance) continue;
      if (m.size() > 1 && m[0].distance > ratio * m[1].distance) continue;
      out.emplace_back(m[0].queryIdx, m[0].trainIdx);
    }
    return out;
  };
  // both matchers: the vectorised one (where the CPU has AVX-512 VPOPCNTQ) and the portable one
  for (const bool simd : {true, false}) {
    SCOPED_TRACE(simd ? "vectorised where available" : "portable");
    setSimdMatching(simd);
    bit = std::bernoulli_distribution(0.04);
    const cv::Mat a = random(300), b = random(250);
    for (const auto& [ratio, cap] : std::vector<std::pair<double, int>>{{0.8, 64}, {1.0, 256}, {0.9, 6}}) {
      const auto got = matchOrb(a, b, ratio, cap);
      EXPECT_EQ(got, reference(a, b, ratio, cap)) << "ratio " << ratio << ", cap " << cap;
      EXPECT_GT(got.size(), 20u);
    }
    EXPECT_EQ(matchOrb(a, b.row(0)), reference(a, b.row(0), 0.8, 64)) << "a single train descriptor: no ratio test";
    // every length of the vectorised loop's last block (eight train descriptors per step), with ties
    // and without (dense bits), and a train set that is a view into a larger matrix
    for (const int rows : {1, 2, 3, 7, 8, 9, 16, 17, 301}) {
      const cv::Mat t = random(rows);
      EXPECT_EQ(matchOrb(a, t, 0.9, 64), reference(a, t, 0.9, 64)) << rows << " train descriptors";
    }
    bit = std::bernoulli_distribution(0.5);
    const cv::Mat dense_a = random(64), dense_b = random(97);
    EXPECT_EQ(matchOrb(dense_a, dense_b, 1.0, 256), reference(dense_a, dense_b, 1.0, 256));
    EXPECT_EQ(matchOrb(dense_a, dense_b.rowRange(5, 60), 1.0, 256), reference(dense_a, dense_b.rowRange(5, 60), 1.0, 256));
    EXPECT_TRUE(matchOrb(a, cv::Mat()).empty());
  }
  setSimdMatching(true);
}

TEST(OrbMatching, GuidedMatchingComparesOnlyKeypointsWithinTheRadius) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> px(0.0f, 150.0f);
  const int n = 200;
  cv::Mat a(n, 32, CV_8UC1), b(n, 32, CV_8UC1);
  std::vector<cv::KeyPoint> bk;
  std::vector<cv::Point2f> pred;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 32; ++c) b.at<uint8_t>(i, c) = static_cast<uint8_t>(byte(rng));
    b.row(i).copyTo(a.row(i));
    a.at<uint8_t>(i, i % 32) ^= 0x11;  // a[i] is 2 bits from b[i]
    bk.emplace_back(px(rng), px(rng), 7.0f);
    // every third point predicted off its keypoint by 5 px, the rest far away or unpredicted
    if (i % 3 == 0) pred.emplace_back(bk.back().pt.x + 3.0f, bk.back().pt.y + 4.0f);
    else if (i % 3 == 1) pred.emplace_back(std::fmod(bk.back().pt.x + 60.0f, 150.0f), bk.back().pt.y);
    else pred.emplace_back(-1.0f, -1.0f);
  }
  // the reference: for each predicted a, the best two among the b keypoints within the radius
  const double radius = 12.0;
  std::vector<int> best_for_b(n, -1), best_dist(n, 1 << 30);
  for (int i = 0; i < n; ++i) {
    if (pred[static_cast<std::size_t>(i)].x < 0) continue;
    int best = 1 << 30, second = 1 << 30, bj = -1;
    for (int j = 0; j < n; ++j) {
      const cv::Point2f d = bk[static_cast<std::size_t>(j)].pt - pred[static_cast<std::size_t>(i)];
      if (d.dot(d) > radius * radius) continue;
      const int h = static_cast<int>(cv::norm(a.row(i), b.row(j), cv::NORM_HAMMING));
      if (h < best) {
        second = best;
        best = h;
        bj = j;
      } else if (h < second) {
        second = h;
      }
    }
    if (bj < 0 || best > 64 || (second < (1 << 30) && best > 0.8 * second)) continue;
    if (best < best_dist[static_cast<std::size_t>(bj)]) {
      best_dist[static_cast<std::size_t>(bj)] = best;
      best_for_b[static_cast<std::size_t>(bj)] = i;
    }
  }
  std::vector<std::pair<int, int>> expected;
  for (int j = 0; j < n; ++j)
    if (best_for_b[static_cast<std::size_t>(j)] >= 0) expected.emplace_back(best_for_b[static_cast<std::size_t>(j)], j);
  const auto got = matchOrbGuided(a, pred, b, bk, radius, 0.8, 64);
  EXPECT_EQ(got, expected);
  int correct = 0;
  for (const auto& [i, j] : got) correct += i == j;
  EXPECT_GE(correct, n / 3 - 3) << "the points predicted near their keypoint are matched";
}

TEST(PoseEstimation, RecoversTheTransformBetweenTwoRenderedFrames) {
  const auto w = sim::openWorld(sourceDir() + "/worlds/house.yaml");
  sim::Renderer r(*w->geometry);
  const sim::CameraSpec spec = w->spec.robots[0].camera;
  const PinholeCamera cam = cameraOf(spec);
  OrbExtractor orb;
  // robot_0's spawn point looking +y (a textured wall ~2 m away), then 0.19 m and 5 deg on
  const sim::CameraPose p1{2.1, 2.9, 0.3, M_PI / 2, 0.0}, p2{2.04, 3.08, 0.3, M_PI / 2 + 0.09, 0.0};
  sim::CameraFrame f1, f2;
  r.render(spec, p1, &f1);
  r.render(spec, p2, &f2);
  const RgbdFrame a = orb.extract(f1.intensity, f1.depth, cam, 0.0), b = orb.extract(f2.intensity, f2.depth, cam, 0.1);
  ASSERT_GT(a.validPoints(), 100);
  std::vector<Eigen::Vector3d> src, dst;
  for (const auto& [ia, ib] : matchOrb(a.descriptors, b.descriptors)) {
    if (!a.hasDepth(static_cast<std::size_t>(ia)) || !b.hasDepth(static_cast<std::size_t>(ib))) continue;
    src.push_back(b.points[static_cast<std::size_t>(ib)]);
    dst.push_back(a.points[static_cast<std::size_t>(ia)]);
  }
  ASSERT_GT(src.size(), 25u);
  RecordProperty("matches", static_cast<int>(src.size()));
  const RigidEstimate e = estimateRigidRansac(src, dst);
  ASSERT_TRUE(e.ok);
  const Eigen::Isometry3d truth = p1.toIsometry().inverse() * p2.toIsometry();  // camera1 <- camera2
  EXPECT_LT((e.T.translation() - truth.translation()).norm(), 0.02);
  EXPECT_LT(angleDeg(e.T.linear().transpose() * truth.linear()), 1.0);
  RecordProperty("inliers", static_cast<int>(e.inliers.size()));
  RecordProperty("error_mm", static_cast<int>(1000 * (e.T.translation() - truth.translation()).norm()));
}

TEST(Tracker, TurnsLostInFrontOfAPlainWallAndRecovers) {
  const auto w = sim::openWorld(sourceDir() + "/worlds/bare_wall_room.yaml");
  sim::Simulator sim(*w, {0.01, 5});
  const sim::CameraSpec spec = w->spec.robots[0].camera;
  const Eigen::Isometry3d base_T_cam = sim::CameraPose{0, 0, spec.mount_height, 0, 0}.toIsometry();
  const Pose2D spawn = w->spec.robots[0].pose;
  Tracker tracker(cameraOf(spec));
  OrbExtractor orb;
  std::vector<SlamState> states;
  double max_err = 0.0, err_ok = 0.0;
  sim.onCamera([&](std::size_t i, const sim::CameraFrame& f) {
    if (i != 0) return;
    const Pose2D o = sim.odometry(0);
    const Eigen::Isometry3d odom_T_cam = basePose(o.x, o.y, o.yaw) * base_T_cam;
    const TrackResult res = tracker.track(orb.extract(f.intensity, f.depth, cameraOf(spec), f.stamp), &odom_T_cam);
    states.push_back(res.state);
    // truth in the odometry frame of the spawn pose
    const sim::BodyState s = sim.truth(0);
    const Eigen::Isometry3d truth = basePose(spawn.x, spawn.y, spawn.yaw).inverse() * basePose(s.x, s.y, s.yaw) * base_T_cam;
    const double err = (res.world_T_camera.translation() - truth.translation()).norm();
    max_err = std::max(max_err, err);
    if (res.state == SlamState::Ok) err_ok = err;
  });
  auto drive = [&](double v, double om, double seconds) {
    for (int k = 0; k < static_cast<int>(seconds / 0.01); ++k) {
      sim.setCommand(0, v, om);
      sim.step();
    }
  };
  drive(0.0, 0.0, 0.5);         // initialise facing the bare wall 2.4 m away (floor in view)
  drive(0.0, 1.0, M_PI);        // turn to the textured west wall
  drive(0.0, -1.0, M_PI);       // and back
  const int lost_before = tracker.lostEvents();
  drive(0.4, 0.0, 4.5);         // up to 0.6 m from the bare wall: nothing but a plain wall in view
  const bool lost_at_wall = tracker.state() == SlamState::Lost;
  drive(-0.4, 0.0, 4.5);        // back
  drive(0.0, 1.0, M_PI);        // face the textured wall again
  drive(0.0, 0.0, 0.5);
  EXPECT_TRUE(lost_at_wall) << "tracking did not turn LOST facing the plain wall";
  EXPECT_GT(tracker.lostEvents(), lost_before);
  EXPECT_EQ(tracker.state(), SlamState::Ok) << "did not recover";
  EXPECT_GE(tracker.relocalizations(), 1);
  EXPECT_LT(err_ok, 0.10) << "final tracked pose error (m)";
  EXPECT_GE(tracker.keyframes().size(), 3u);
  EXPECT_EQ(tracker.edges().size() + 1, tracker.keyframes().size());
  RecordProperty("lost_events", tracker.lostEvents());
  RecordProperty("relocalizations", tracker.relocalizations());
  RecordProperty("keyframes", static_cast<int>(tracker.keyframes().size()));
  RecordProperty("final_error_mm", static_cast<int>(1000 * err_ok));
}

// A turn in place at the path follower's top rate (1.2 rad/s, 14 deg per 5 Hz frame) leaves
// the reference keyframe up to 29 deg behind; the previous-frame fallback tracks against the last
// frame instead. Two trackers see the same frames, one without the fallback.
TEST(Tracker, PreviousFrameFallbackKeepsAFastTurnTracked) {
  auto w = sim::openWorld(sourceDir() + "/worlds/house.yaml");
  for (auto& r : w->spec.robots) {
    r.camera.rate_hz = 5.0;
    r.camera.blur_sigma = 0.9;  // the experiment's camera
  }
  sim::Simulator sim(*w, {0.01, 7});
  const sim::CameraSpec spec = w->spec.robots[0].camera;
  const Eigen::Isometry3d base_T_cam = sim::CameraPose{0, 0, spec.mount_height, 0, 0}.toIsometry();
  const Pose2D spawn = w->spec.robots[0].pose;
  TrackerParams without;
  without.previous_frame_fallback = false;
  Tracker with_fallback(cameraOf(spec)), no_fallback(cameraOf(spec), without);
  OrbExtractor orb;
  double err = 0.0;
  sim.onCamera([&](std::size_t i, const sim::CameraFrame& f) {
    if (i != 0) return;
    const Pose2D o = sim.odometry(0);
    const Eigen::Isometry3d odom_T_cam = basePose(o.x, o.y, o.yaw) * base_T_cam;
    const RgbdFrame frame = orb.extract(f.intensity, f.depth, cameraOf(spec), f.stamp);
    const TrackResult res = with_fallback.track(frame, &odom_T_cam);
    no_fallback.track(frame, &odom_T_cam);
    const sim::BodyState s = sim.truth(0);
    const Eigen::Isometry3d truth = basePose(spawn.x, spawn.y, spawn.yaw).inverse() * basePose(s.x, s.y, s.yaw) * base_T_cam;
    err = (res.world_T_camera.translation() - truth.translation()).norm();
  });
  for (int k = 0; k < 50; ++k) sim.step();  // initialise
  for (int k = 0; k < static_cast<int>(2 * 2 * M_PI / 1.2 / 0.01); ++k) {  // two full turns
    sim.setCommand(0, 0.0, 1.2);
    sim.step();
  }
  RecordProperty("lost_with_fallback", with_fallback.lostEvents());
  RecordProperty("lost_without_fallback", no_fallback.lostEvents());
  EXPECT_LT(with_fallback.lostEvents(), no_fallback.lostEvents());
  EXPECT_LE(with_fallback.lostEvents(), 1);
  std::size_t tracking_edges = 0;
  for (const auto& e : with_fallback.edges()) tracking_edges += e.type != PoseGraphEdge::Type::LoopClosure;
  EXPECT_EQ(tracking_edges + 1, with_fallback.keyframes().size()) << "one tracking edge per keyframe";
  EXPECT_LT(err, 0.10) << "final pose error (m)";
}

TEST(Tracker, LoopClosureOnTheCorridorLoopReducesTheEndPointError) {
  // One lap around the corridor loop (28 m) with noisy odometry, driven by a pure-pursuit
  // script on the true pose (the test's driver, not the SLAM). Two trackers see the same
  // frames and odometry, one with loop closure and one without.
  // corridor_loop with Kinect-like depth noise, so that visual odometry drifts as it does on a
  // real RGB-D camera
  std::ifstream in(sourceDir() + "/worlds/corridor_loop.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const auto w = sim::openWorld(writeWorld(text.str() + "camera: {depth_noise: 0.0012}\n"));
  ASSERT_GT(w->spec.robots[0].camera.depth_noise, 0.0);
  sim::Simulator sim(*w, {0.01, 11});
  const sim::CameraSpec spec = w->spec.robots[0].camera;
  const Eigen::Isometry3d base_T_cam = sim::CameraPose{0, 0, spec.mount_height, 0, 0}.toIsometry();
  const Pose2D spawn = w->spec.robots[0].pose;
  TrackerParams with, without, level;
  without.loop_closure = false;
  // a third tracker with level motion (TrackerParams::level_motion): its keyframes stay level
  // through the fusion and the loop closures' optimisation
  level.level_motion = true;
  level.base_R_camera = base_T_cam.linear();
  // and a fourth that also keeps the camera's height (fixed_height: 3-dof)
  TrackerParams planar = level;
  planar.fixed_height = true;
  planar.camera_height = base_T_cam.translation().z();
  // and one whose loop closures' information is scaled (TrackerParams::loop_information_scale)
  TrackerParams scaled = with;
  scaled.loop_information_scale = 0.25;
  // and the fixed-height tracker with its loop closures refined by the depth (loop_icp)
  TrackerParams refined = planar;
  refined.depth_icp = refined.loop_icp = true;
  refined.icp.depth_noise = refined.loop_icp_params.depth_noise = spec.depth_noise;
  // and two that see the same images with depth clouds of another scene (fronto-parallel blocks
  // at random depths, new ones every frame): with loop_icp_verify (the default) the depth refuses
  // the closures that the ORB matches accepted, without it they close
  TrackerParams trusting = refined;
  trusting.loop_icp_verify = false;
  Tracker lc(cameraOf(spec), with), nolc(cameraOf(spec), without), lv(cameraOf(spec), level), fh(cameraOf(spec), planar),
      sc(cameraOf(spec), scaled), ri(cameraOf(spec), refined), wrong_depth(cameraOf(spec), refined),
      wrong_depth_trusted(cameraOf(spec), trusting);
  std::mt19937 blocks_rng(5);
  std::map<double, Eigen::Isometry3d> truth_at;  // camera pose by frame stamp
  OrbExtractor orb;
  Eigen::Isometry3d truth_cam = Eigen::Isometry3d::Identity();
  Pose2D last_odom = sim.odometry(0);
  sim.onCamera([&](std::size_t i, const sim::CameraFrame& f) {
    if (i != 0) return;
    const Pose2D o = sim.odometry(0);
    const Eigen::Isometry3d odom_T_cam = basePose(o.x, o.y, o.yaw) * base_T_cam;
    const RgbdFrame rf = orb.extract(f.intensity, f.depth, cameraOf(spec), f.stamp);
    lc.track(rf, &odom_T_cam);
    nolc.track(rf, &odom_T_cam);
    sc.track(rf, &odom_T_cam);
    // the level tracker fuses the odometry too (the fusion's 6-dof step is levelled again)
    const Matrix6d info = odometryIncrementInformation(last_odom, o, base_T_cam, AgentSlamParams::OdometryNoiseModel{});
    lv.track(rf, &odom_T_cam, &info);
    fh.track(rf, &odom_T_cam, &info);
    RgbdFrame with_cloud = rf;
    with_cloud.cloud = buildDepthCloud(f.depth, cameraOf(spec), refined.icp.cloud_step, spec.depth_noise);
    ri.track(with_cloud, &odom_T_cam, &info);
    cv::Mat blocks(f.depth.size(), CV_32FC1);
    std::uniform_real_distribution<float> block_depth(1.0f, 3.0f);
    for (int r = 0; r < blocks.rows; r += 16)
      for (int c = 0; c < blocks.cols; c += 16)
        blocks(cv::Rect(c, r, std::min(16, blocks.cols - c), std::min(16, blocks.rows - r))).setTo(block_depth(blocks_rng));
    RgbdFrame other_scene = rf;
    other_scene.cloud = buildDepthCloud(blocks, cameraOf(spec), refined.icp.cloud_step, spec.depth_noise);
    wrong_depth.track(other_scene, &odom_T_cam, &info);
    wrong_depth_trusted.track(other_scene, &odom_T_cam, &info);
    last_odom = o;
    const sim::BodyState s = sim.truth(0);
    truth_cam = basePose(spawn.x, spawn.y, spawn.yaw).inverse() * basePose(s.x, s.y, s.yaw) * base_T_cam;
    truth_at[f.stamp] = truth_cam;
  });
  ASSERT_TRUE(driveCorridorLap(sim)) << "the script did not finish the lap";
  const double e_lc = (lc.pose().translation() - truth_cam.translation()).norm();
  const double e_nolc = (nolc.pose().translation() - truth_cam.translation()).norm();
  EXPECT_GE(lc.loopClosures(), 1);
  EXPECT_EQ(nolc.loopClosures(), 0);
  EXPECT_LT(e_lc, e_nolc) << "loop closure did not reduce the end-point error";
  // up to the first loop closure the scaled tracker is the same: its first loop edge is the
  // same estimate with a quarter of the information; its other edges keep theirs
  auto firstLoop = [](const Tracker& t) {
    for (const PoseGraphEdge& e : t.edges())
      if (e.type == PoseGraphEdge::Type::LoopClosure) return e;
    return PoseGraphEdge{};
  };
  ASSERT_GE(sc.loopClosures(), 1);
  const PoseGraphEdge l1 = firstLoop(lc), s1 = firstLoop(sc);
  EXPECT_EQ(s1.from, l1.from);
  EXPECT_EQ(s1.to, l1.to);
  EXPECT_TRUE(s1.from_T_to.isApprox(l1.from_T_to, 1e-12));
  EXPECT_EQ(s1.information, 0.25 * l1.information);
  EXPECT_EQ(sc.edges().front().information, lc.edges().front().information);
  const double e_lv = (lv.pose().translation() - truth_cam.translation()).norm();
  EXPECT_GE(lv.loopClosures(), 1);
  EXPECT_LT(e_lv, e_nolc) << "level tracking with loop closure";
  double tilt = 0;
  for (const Keyframe& k : lv.keyframes()) {
    const Eigen::Matrix3d A = k.world_T_camera.linear() * base_T_cam.linear().transpose();
    tilt = std::max(tilt, std::hypot(A(0, 2), A(1, 2)));
  }
  EXPECT_LT(tilt, 1e-9) << "a keyframe of the level tracker tilted";
  EXPECT_GE(fh.loopClosures(), 1);
  double dz = 0, fh_tilt = 0;
  for (const Keyframe& k : fh.keyframes()) {
    dz = std::max(dz, std::fabs(k.world_T_camera.translation().z() - planar.camera_height));
    const Eigen::Matrix3d A = k.world_T_camera.linear() * base_T_cam.linear().transpose();
    fh_tilt = std::max(fh_tilt, std::hypot(A(0, 2), A(1, 2)));
  }
  EXPECT_LT(dz, 1e-12) << "a keyframe of the fixed-height tracker changed its height";
  EXPECT_LT(fh_tilt, 1e-9);
  double lv_dz = 0;
  for (const Keyframe& k : lv.keyframes()) lv_dz = std::max(lv_dz, std::fabs(k.world_T_camera.translation().z() - planar.camera_height));
  EXPECT_GT(lv_dz, 1e-4) << "the 4-dof tracker's heights vary (else the fixed height shows nothing)";
  // the refined tracker: its loop closures' edges moved by the depth alignment and gained its
  // information (the sum of the RANSAC's and the depth's)
  ASSERT_GE(ri.icpLoops(), 1);
  EXPECT_LE(ri.icpLoops(), ri.loopClosures());
  EXPECT_EQ(fh.icpLoops(), 0);
  const PoseGraphEdge r1 = firstLoop(ri), f1 = firstLoop(fh);
  // no LOST frame on the lap: the two trackers are the same up to the first closure, which the
  // depth moved and whose information it added to (a positive semi-definite difference)
  ASSERT_EQ(ri.icpFrames(), 0);
  ASSERT_EQ(r1.from, f1.from);
  ASSERT_EQ(r1.to, f1.to);
  EXPECT_FALSE(r1.from_T_to.isApprox(f1.from_T_to, 1e-9));
  const Matrix6d added = r1.information - f1.information;
  EXPECT_GT(added.trace(), 0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(added).eigenvalues().minCoeff(), -1e-6 * added.trace());
  auto yawError = [&](const Tracker& t, const PoseGraphEdge& e) {
    const Eigen::Isometry3d truth = truth_at.at(t.keyframes()[static_cast<std::size_t>(e.from)].stamp).inverse() *
                                    truth_at.at(t.keyframes()[static_cast<std::size_t>(e.to)].stamp);
    return angleDeg(truth.linear().transpose() * e.from_T_to.linear());
  };
  RecordProperty("first_loop_yaw_error_mdeg", static_cast<int>(1000 * yawError(fh, f1)));
  RecordProperty("first_loop_yaw_error_refined_mdeg", static_cast<int>(1000 * yawError(ri, r1)));
  EXPECT_EQ(ri.loopsRejected(), 0) << "the corridor's closures agree with its depth";
  EXPECT_GE(wrong_depth_trusted.loopClosures(), 1);
  EXPECT_EQ(wrong_depth_trusted.loopsRejected(), 0);
  EXPECT_EQ(wrong_depth.loopClosures(), 0);
  EXPECT_GE(wrong_depth.loopsRejected(), 1);
  const double e_ri = (ri.pose().translation() - truth_cam.translation()).norm();
  EXPECT_LT(e_ri, e_nolc) << "fixed-height tracking with refined loop closures";
  RecordProperty("end_error_refined_mm", static_cast<int>(1000 * e_ri));
  RecordProperty("end_error_level_mm", static_cast<int>(1000 * e_lv));
  RecordProperty("loop_closures", lc.loopClosures());
  RecordProperty("end_error_lc_mm", static_cast<int>(1000 * e_lc));
  RecordProperty("end_error_no_lc_mm", static_cast<int>(1000 * e_nolc));
  RecordProperty("keyframes", static_cast<int>(lc.keyframes().size()));
}

TEST(OdometryFusion, IncrementInformationFollowsTheNoiseModelThroughTheCameraMount) {
  // camera 0.3 m above the base origin looking forward (optical z = base x, x = -base y,
  // y = -base z); 0.16 m straight ahead, no turn: base sigmas x 0.02 sqrt(0.16) = 0.008 m,
  // y 0.002 m (the floor), yaw 0.002 rad (the floor), height 0.005 m, roll and pitch 0.005 rad
  const Eigen::Isometry3d base_T_cam = sim::CameraPose{0, 0, 0.3, 0, 0}.toIsometry();
  const AgentSlamParams::OdometryNoiseModel noise;
  const Matrix6d info = odometryIncrementInformation({1.0, 2.0, M_PI / 2}, {1.0, 2.16, M_PI / 2}, base_T_cam, noise);
  const Matrix6d cov = info.inverse();
  // along the optical axis: the forward error plus the camera's swing under pitch (0.3 m lever)
  EXPECT_NEAR(cov(2, 2), 0.008 * 0.008 + 0.09 * 0.005 * 0.005, 1e-10);
  // sideways: the lateral floor plus the swing under roll
  EXPECT_NEAR(cov(0, 0), 0.002 * 0.002 + 0.09 * 0.005 * 0.005, 1e-10);
  // vertical: the height sigma; rotation about the optical y axis (the base's vertical): yaw
  EXPECT_NEAR(cov(1, 1), 0.005 * 0.005, 1e-10);
  EXPECT_NEAR(cov(4, 4), 0.002 * 0.002, 1e-12);
  // the lever arm's sign: pitch swings the camera forward, roll sideways
  EXPECT_NEAR(cov(2, 3), -0.3 * 0.005 * 0.005, 1e-12);
  EXPECT_NEAR(cov(0, 5), 0.3 * 0.005 * 0.005, 1e-12);
  // forward while turning 0.5 rad: the sigmas are along the earlier heading, the perturbation in
  // the later one (forward 0.16 m: 0.008 m along, 0.002 m across the earlier heading)
  const Matrix6d arc = odometryIncrementInformation({0, 0, 0}, {0.16, 0, 0.5}, base_T_cam, noise).inverse();
  const double c = std::cos(0.5), s = std::sin(0.5);
  EXPECT_NEAR(arc(2, 2), c * c * 0.008 * 0.008 + s * s * 0.002 * 0.002 + 0.09 * 0.005 * 0.005, 1e-10);
  EXPECT_NEAR(arc(0, 0), s * s * 0.008 * 0.008 + c * c * 0.002 * 0.002 + 0.09 * 0.005 * 0.005, 1e-10);
  EXPECT_NEAR(arc(4, 4), 0.01 * 0.01 * 0.5, 1e-12);
  // a turn of 1 rad in place: yaw sigma 0.01 rad
  const Matrix6d turn = odometryIncrementInformation({0, 0, 0}, {0, 0, 1.0}, base_T_cam, noise).inverse();
  EXPECT_NEAR(turn(4, 4), 0.01 * 0.01, 1e-12);
}

TEST(OdometryFusion, FusedTrackingDriftsLessThanVisualOrOdometryAlone) {
  // One lap of the corridor loop (28 m) with Kinect-like depth noise and the default odometry
  // noise, no loop closure: the tracker with the odometry's increment information against the
  // same tracker without it, and against the odometry itself (RMSE of the position over the lap).
  std::ifstream in(sourceDir() + "/worlds/corridor_loop.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const auto w = sim::openWorld(writeWorld(text.str() + "camera: {depth_noise: 0.0012}\n"));
  sim::Simulator sim(*w, {0.01, 11});
  const sim::CameraSpec spec = w->spec.robots[0].camera;
  const Eigen::Isometry3d base_T_cam = sim::CameraPose{0, 0, spec.mount_height, 0, 0}.toIsometry();
  const Pose2D spawn = w->spec.robots[0].pose;
  TrackerParams params;
  params.loop_closure = false;
  TrackerParams shut = params;
  shut.odom_fusion_gate = 0.0;  // every frame gated: the visual estimate alone
  Tracker fused(cameraOf(spec), params), visual(cameraOf(spec), params), gated(cameraOf(spec), shut);
  double gated_apart = 0;
  long skipped_fused = -1, after_gap_fused = -1, resumed_fused = -1;
  double gap_error[2] = {0, 0};  // the fused position's error before and after the gap
  OrbExtractor orb;
  AgentSlamParams::OdometryNoiseModel noise;
  noise.per_m = w->spec.odometry_noise.per_m;
  noise.per_rad = w->spec.odometry_noise.per_rad;
  double se_fused = 0, se_visual = 0, se_odom = 0;
  long n = 0, frames = 0;
  bool have_last = false;
  Pose2D last, fused_last;
  sim.onCamera([&](std::size_t i, const sim::CameraFrame& f) {
    if (i != 0 || frames++ % 2) return;  // 5 Hz, as the experiment
    const Pose2D o = sim.odometry(0);
    const Eigen::Isometry3d odom_T_cam = basePose(o.x, o.y, o.yaw) * base_T_cam;
    const RgbdFrame rf = orb.extract(f.intensity, f.depth, cameraOf(spec), f.stamp);
    const Matrix6d info = have_last ? odometryIncrementInformation(last, o, base_T_cam, noise) : Matrix6d::Identity();
    if (n == 70) {  // one frame without odometry (tracked OK around it)
      const long before = fused.fusedFrames();
      fused.track(rf, nullptr);
      skipped_fused = fused.fusedFrames() - before;
    } else {
      // after the gap the caller passes the increment from its last reading, two frames back:
      // the tracker predicts from its pose at that reading, not from the gap frame's
      const Matrix6d info_f = have_last ? odometryIncrementInformation(fused_last, o, base_T_cam, noise) : info;
      const long before = fused.fusedFrames();
      fused.track(rf, &odom_T_cam, have_last ? &info_f : nullptr);
      if (n == 71) after_gap_fused = fused.fusedFrames() - before;
      if (n == 72) resumed_fused = fused.fusedFrames() - before;
      fused_last = o;
    }
    visual.track(rf, &odom_T_cam);
    gated.track(rf, &odom_T_cam, have_last ? &info : nullptr);
    gated_apart = std::max(gated_apart, (gated.pose().translation() - visual.pose().translation()).norm());
    last = o;
    have_last = true;
    const sim::BodyState s = sim.truth(0);
    const Eigen::Vector3d truth = (basePose(spawn.x, spawn.y, spawn.yaw).inverse() * basePose(s.x, s.y, s.yaw) * base_T_cam).translation();
    se_fused += (fused.pose().translation() - truth).head<2>().squaredNorm();
    if (n == 69 || n == 71) gap_error[n == 71] = (fused.pose().translation() - truth).head<2>().norm();
    se_visual += (visual.pose().translation() - truth).head<2>().squaredNorm();
    se_odom += (odom_T_cam.translation() - truth).head<2>().squaredNorm();
    ++n;
  });
  ASSERT_TRUE(driveCorridorLap(sim)) << "the script did not finish the lap";
  ASSERT_GT(n, 100);
  const double r_fused = std::sqrt(se_fused / n), r_visual = std::sqrt(se_visual / n), r_odom = std::sqrt(se_odom / n);
  RecordProperty("rmse_fused_mm", static_cast<int>(1000 * r_fused));
  RecordProperty("rmse_visual_mm", static_cast<int>(1000 * r_visual));
  RecordProperty("rmse_odometry_mm", static_cast<int>(1000 * r_odom));
  EXPECT_LT(r_fused, r_visual);
  EXPECT_LT(r_fused, r_odom);
  EXPECT_GT(fused.fusedFrames(), 100);
  EXPECT_EQ(fused.gatedFrames(), 0);
  EXPECT_EQ(gated.fusedFrames(), 0);
  EXPECT_GT(gated.gatedFrames(), 100);
  EXPECT_EQ(gated_apart, 0.0);  // a closed gate is the visual-only tracker, frame for frame
  // no fusion on the frame without odometry; the next frame fuses the two-frame increment from
  // the frame before the gap, and tracking goes on
  EXPECT_EQ(skipped_fused, 0);
  EXPECT_EQ(after_gap_fused, 1);
  EXPECT_EQ(resumed_fused, 1);
  // the gap frame's motion is counted once: the error does not jump across the gap
  EXPECT_LT(gap_error[1], gap_error[0] + 0.01) << gap_error[0] << " -> " << gap_error[1];
}

TEST(AgentSlam, MapOfTwoRoomsMatchesTheGroundTruth) {
  // robot_0 looks around in room A, crosses the door, looks around in room B and comes back;
  // its OctoMap projected in the ground band is compared with the true reachable-space grid.
  const auto w = sim::openWorld(sourceDir() + "/worlds/two_rooms.yaml");
  sim::Simulator sim(*w, {0.01, 3});
  const sim::RobotSpec& r = w->spec.robots[0];
  AgentSlam slam(sim::pinholeCamera(r.camera), sim::baseToCamera(r));
  AgentSlamParams rebuild_params;
  rebuild_params.rebuild_min_shift = 0.0;
  rebuild_params.rebuild_min_interval = 0.0;
  AgentSlam rebuilding(sim::pinholeCamera(r.camera), sim::baseToCamera(r), rebuild_params);
  double last_view_check = -1e9;
  int view_checks = 0, views_after_closure = 0;
  sim.onCamera([&](std::size_t i, const sim::CameraFrame& f) {
    if (i != 0) return;
    const Pose2D o = sim.odometry(0);
    slam.process(f.intensity, f.depth, f.stamp, &o);
    rebuilding.process(f.intensity, f.depth, f.stamp, &o);
    // the per-edge cache of the D-optimality, asked between frames as the executor does
    if (slam.tracker().keyframes().size() % 4 == 0) {
      std::vector<Matrix6d> infos;
      for (const auto& e : slam.tracker().edges()) infos.push_back(e.information);
      ASSERT_EQ(slam.dOptimality(), meanEdgeDOptimality(infos)) << slam.tracker().edges().size() << " edges";
    }
    // the view kept across frames (appended, rewritten in place after loop closures) is the
    // view built from scratch; asked on some frames only, as the decision cycles ask
    if (f.stamp - last_view_check >= 1.0) {
      last_view_check = f.stamp;
      ASSERT_TRUE(sameView(slam.graphView(), viewFromScratch(slam.tracker())));
      ++view_checks;
      views_after_closure += slam.tracker().loopClosures() > 0;
    }
  });
  auto spin = [&]() {
    for (int k = 0; k < static_cast<int>(2 * M_PI / 0.8 / 0.01); ++k) {
      sim.setCommand(0, 0.0, 0.8);
      sim.step();
    }
  };
  auto go = [&](double x, double y) {
    for (int k = 0; k < 4000; ++k) {
      const sim::BodyState s = sim.truth(0);
      if (std::hypot(x - s.x, y - s.y) < 0.1) return;
      const double err = std::remainder(std::atan2(y - s.y, x - s.x) - s.yaw, 2 * M_PI);
      sim.setCommand(0, std::fabs(err) < 0.3 ? 0.4 : 0.0, std::clamp(2.0 * err, -1.0, 1.0));
      sim.step();
    }
  };
  spin();
  go(3.0, 2.0);
  go(5.0, 2.0);
  go(6.0, 2.0);
  spin();
  go(3.0, 2.0);
  go(1.5, 2.0);
  slam.updateGrid();
  const MapQuality q = compareMaps(slam.grid(), w->ground_truth, r.pose, 0.3);
  const MapQuality blank = compareMaps(GridMap(10, 10, 0.05), w->ground_truth, r.pose, 0.3);
  // Stated thresholds (measured: SSIM 0.557, MSE 0.049, NCC 0.711; an empty map: SSIM 0.515,
  // MSE 0.25). SSIM rewards even a blank map in uniform regions, so MSE and NCC carry the test.
  EXPECT_GT(q.ssim, 0.53);
  EXPECT_GT(q.ssim, blank.ssim);
  EXPECT_LT(q.mse, 0.4 * blank.mse);
  EXPECT_GT(q.ncc, 0.6);
  EXPECT_EQ(slam.tracker().state(), SlamState::Ok);
  EXPECT_GT(slam.tracker().loopClosures(), 0) << "the cache must have seen loop-closure edges";
  EXPECT_GT(views_after_closure, 5) << view_checks << " view checks";
  // no closure here moved a keyframe by rebuild_min_shift: no rebuild, and none counted; a twin
  // that rebuilds after every closure counts its rebuilds' time, within its mapping time
  EXPECT_EQ(slam.timing().rebuilds, 0);
  EXPECT_EQ(slam.timing().rebuild_s, 0.0);
  const AgentSlamTiming& tm = rebuilding.timing();
  EXPECT_GT(tm.rebuilds, 0);
  EXPECT_GT(tm.rebuild_s, 0.0);
  EXPECT_LE(tm.rebuild_s, tm.mapping_s);
  RecordProperty("ssim_x1000", static_cast<int>(1000 * q.ssim));
  RecordProperty("mse_x1000", static_cast<int>(1000 * q.mse));
  RecordProperty("ncc_x1000", static_cast<int>(1000 * q.ncc));
  RecordProperty("blank_ssim_x1000", static_cast<int>(1000 * blank.ssim));
}

// Map merging, the IoU map (one test per cell rule of the paper's algorithm 1, the overlap
// rectangle, N robots) and edge D-optimality on hand-computed matrices.
#include <cmath>

#include "acslam/mapping/grid_merge.h"
#include "acslam/slam/uncertainty.h"
#include "test_helpers.h"

using namespace acslam;

namespace {

GridMap single(int8_t v) {
  GridMap m(1, 1, 0.1);
  m.set(0, 0, v);
  return m;
}

}  // namespace

TEST(IouMap, BothFreeGivesFree) {
  const IouMap r = computeIou(single(0), single(0));
  ASSERT_EQ(r.map.width(), 1);
  EXPECT_EQ(r.map.at(0, 0), 0);
  EXPECT_DOUBLE_EQ(r.intersection_m2, 0.0);
  EXPECT_DOUBLE_EQ(r.union_m2, 0.0);
  EXPECT_DOUBLE_EQ(r.score, 0.0);
  EXPECT_NEAR(r.overlap_m2, 0.01, 1e-12);
}

TEST(IouMap, BothOccupiedCountsInIntersectionAndUnion) {
  const IouMap r = computeIou(single(100), single(100));
  EXPECT_EQ(r.map.at(0, 0), 100);
  EXPECT_NEAR(r.intersection_m2, 0.01, 1e-12);
  EXPECT_NEAR(r.union_m2, 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(r.score, 1.0);
}

TEST(IouMap, OneOccupiedCountsInTheUnionOnly) {
  for (const auto& [a, b] : {std::make_pair(100, 0), std::make_pair(0, 100)}) {
    const IouMap r = computeIou(single(static_cast<int8_t>(a)), single(static_cast<int8_t>(b)));
    EXPECT_EQ(r.map.at(0, 0), 100);
    EXPECT_DOUBLE_EQ(r.intersection_m2, 0.0);
    EXPECT_NEAR(r.union_m2, 0.01, 1e-12);
    EXPECT_DOUBLE_EQ(r.score, 0.0);
  }
}

TEST(IouMap, AnyUnknownGivesUnknown) {
  for (const auto& [a, b] : {std::make_pair(-1, 100), std::make_pair(100, -1), std::make_pair(-1, 0), std::make_pair(-1, -1)}) {
    const IouMap r = computeIou(single(static_cast<int8_t>(a)), single(static_cast<int8_t>(b)));
    EXPECT_EQ(r.map.at(0, 0), -1) << a << " " << b;
    EXPECT_DOUBLE_EQ(r.union_m2, 0.0);
    EXPECT_DOUBLE_EQ(r.overlap_m2, 0.0);
  }
}

TEST(IouMap, OverlapRectangleAndCoarserResolution) {
  GridMap a(10, 10, 0.1, {0.0, 0.0, 0.0}, 0), b(10, 10, 0.1, {0.5, 0.3, 0.0}, 0);
  IouMap r = computeIou(a, b);
  EXPECT_EQ(r.map.width(), 5);   // x in [0.5, 1.0]
  EXPECT_EQ(r.map.height(), 7);  // y in [0.3, 1.0]
  EXPECT_DOUBLE_EQ(r.map.origin().x, 0.5);
  EXPECT_NEAR(r.overlap_m2, 0.35, 1e-9);
  // a wall across both maps at y in [0.6, 0.7): 5 cells occupied in both
  for (int x = 0; x < 10; ++x) {
    a.set(x, 6, 100);
    b.set(x, 3, 100);
  }
  r = computeIou(a, b);
  EXPECT_NEAR(r.intersection_m2, 0.05, 1e-9);
  EXPECT_NEAR(r.score, 1.0, 1e-12);
  // coarser of the two resolutions
  GridMap c(5, 5, 0.2, {0.0, 0.0, 0.0}, 0);
  EXPECT_DOUBLE_EQ(computeIou(a, c).map.resolution(), 0.2);
  // no overlap
  GridMap far(5, 5, 0.1, {10.0, 10.0, 0.0}, 0);
  EXPECT_EQ(computeIou(a, far).map.size(), 0u);
}

TEST(IouMap, NRobotsCellsKnownToAtLeastTwo) {
  GridMap a(3, 1, 1.0, {0, 0, 0}, -1), b(3, 1, 1.0, {0, 0, 0}, -1), c(3, 1, 1.0, {0, 0, 0}, -1);
  a.set(0, 0, 0);
  b.set(0, 0, 0);    // cell 0: known to a and b, free
  a.set(1, 0, 100);  // cell 1: known only to a
  b.set(2, 0, 100);
  c.set(2, 0, 0);    // cell 2: b occupied, c free -> occupied, union only
  const IouMap r = computeIou({&a, &b, &c}, 2);
  EXPECT_EQ(r.map.at(0, 0), 0);
  EXPECT_EQ(r.map.at(1, 0), -1);
  EXPECT_EQ(r.map.at(2, 0), 100);
  EXPECT_DOUBLE_EQ(r.union_m2, 1.0);
  EXPECT_DOUBLE_EQ(r.intersection_m2, 0.0);
  // with two maps and min_known 2 it is algorithm 1
  const IouMap two = computeIou({&b, &c}, 2);
  EXPECT_EQ(two.map.at(2, 0), 100);
  EXPECT_EQ(two.map.at(0, 0), -1);
}

TEST(MergeGrids, RelativePosesAndConflictRule) {
  // robot_1's grid: 2 x 1 cells of 1 m, frame rotated by +90 deg and shifted by (5, 0) in robot_0's frame
  GridMap g0(2, 2, 1.0, {0, 0, 0}, -1), g1(2, 1, 1.0, {0, 0, 0}, -1);
  g0.set(0, 0, 0);
  g0.set(1, 0, 0);
  g1.set(0, 0, 100);  // covers x in [0,1) of g1 = y in [0,1) in front of (5, 0)... see below
  g1.set(1, 0, 0);
  const GridMap m = mergeGrids({{&g0, {0, 0, 0}}, {&g1, {5.0, 0.0, M_PI / 2}}});
  EXPECT_DOUBLE_EQ(m.resolution(), 1.0);
  // g1 cell (0,0) spans g1-frame x in [0,1), y in [0,1) -> target x in (4,5], y in [0,1)
  Cell c;
  ASSERT_TRUE(m.worldToCell({4.5, 0.5}, &c));
  EXPECT_EQ(m.at(c), 100);
  ASSERT_TRUE(m.worldToCell({4.5, 1.5}, &c));
  EXPECT_EQ(m.at(c), 0);
  ASSERT_TRUE(m.worldToCell({0.5, 0.5}, &c));
  EXPECT_EQ(m.at(c), 0);
  ASSERT_TRUE(m.worldToCell({0.5, 1.5}, &c));
  EXPECT_EQ(m.at(c), -1);
  // conflict: occupied wins over free, free over unknown
  GridMap f(1, 1, 1.0, {0, 0, 0}, 0), o(1, 1, 1.0, {0, 0, 0}, 100), u(1, 1, 1.0, {0, 0, 0}, -1);
  EXPECT_EQ(mergeGrids({{&f, {}}, {&o, {}}}).at(0, 0), 100);
  EXPECT_EQ(mergeGrids({{&o, {}}, {&f, {}}}).at(0, 0), 100);
  EXPECT_EQ(mergeGrids({{&u, {}}, {&f, {}}}).at(0, 0), 0);
  EXPECT_EQ(mergeGrids({{&u, {}}, {&u, {}}}).at(0, 0), -1);
}

TEST(DOptimality, HandComputedMatrices) {
  EXPECT_NEAR(dOptimality(Matrix6d::Identity()), 1.0, 1e-12);
  EXPECT_NEAR(dOptimality(2.0 * Matrix6d::Identity()), 2.0, 1e-12);
  Matrix6d d = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) d(i, i) = i + 1.0;
  EXPECT_NEAR(dOptimality(d), std::pow(720.0, 1.0 / 6.0), 1e-9);  // det = 6! = 720
  // rotation does not change eigenvalues
  Matrix6d R = Matrix6d::Identity();
  R(0, 0) = R(1, 1) = std::cos(0.3);
  R(0, 1) = -std::sin(0.3);
  R(1, 0) = std::sin(0.3);
  EXPECT_NEAR(dOptimality(R * d * R.transpose()), std::pow(720.0, 1.0 / 6.0), 1e-9);
  // a singular direction is skipped, n stays 6: eigenvalues (e, e, e, e, e, 0) -> e^(5/6)
  Matrix6d s = std::exp(1.0) * Matrix6d::Identity();
  s(5, 5) = 0.0;
  EXPECT_NEAR(dOptimality(s), std::exp(5.0 / 6.0), 1e-9);
  EXPECT_DOUBLE_EQ(dOptimality(Matrix6d::Zero()), 0.0);
  Matrix6d bad = Matrix6d::Identity();
  bad(2, 2) = NAN;
  EXPECT_DOUBLE_EQ(dOptimality(bad), 0.0);
  // from information: covariance = inverse
  EXPECT_NEAR(edgeDOptimalityFromInformation(4.0 * Matrix6d::Identity()), 0.25, 1e-12);
  EXPECT_NEAR(edgeDOptimalityFromInformation(d), std::pow(720.0, -1.0 / 6.0), 1e-9);
  // more information, less uncertainty
  EXPECT_LT(edgeDOptimalityFromInformation(100 * Matrix6d::Identity()), edgeDOptimalityFromInformation(Matrix6d::Identity()));
  EXPECT_NEAR(meanEdgeDOptimality({Matrix6d::Identity(), 4.0 * Matrix6d::Identity()}), (1.0 + 0.25) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(meanEdgeDOptimality({}), 0.0);
}

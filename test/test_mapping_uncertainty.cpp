// Map merging, the IoU map (one test per cell rule of the paper's algorithm 1, the overlap
// rectangle, N robots), edge D-optimality on hand-computed matrices, and the trajectory error.
#include <algorithm>
#include <cmath>
#include <random>

#include <octomap/OcTree.h>

#include "acslam/mapping/grid_merge.h"
#include "acslam/mapping/octo_mapper.h"
#include "acslam/metrics/coverage.h"
#include "acslam/metrics/map_quality.h"
#include "acslam/metrics/trajectory_error.h"
#include "acslam/errors.h"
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

namespace {

// mergeGrids as it was before its axis-aligned fast path: every output cell of every grid by
// the incremental affine walk (the reference the fast path must equal bit for bit)
GridMap mergeByWalk(const std::vector<GridInFrame>& grids) {
  const GridMap shape = mergeGrids(grids);  // extent and resolution (not under test here)
  GridMap out(shape.width(), shape.height(), shape.resolution(), shape.origin(), GridMap::kUnknown);
  const double res = out.resolution(), x0 = out.origin().x, y0 = out.origin().y;
  for (int y = 0; y < out.height(); ++y) {
    const double Y = y0 + (y + 0.5) * res;
    for (const auto& g : grids) {
      const double c = std::cos(g.pose.yaw), s = std::sin(g.pose.yaw);
      const Pose2D& o = g.map->origin();
      const double oc = std::cos(o.yaw), os = std::sin(o.yaw), r = 1.0 / g.map->resolution();
      const double gxX = c, gxY = s, gx0 = -c * g.pose.x - s * g.pose.y - o.x;
      const double gyX = -s, gyY = c, gy0 = s * g.pose.x - c * g.pose.y - o.y;
      const double ax = r * (oc * gxX + os * gyX), bx = r * (oc * gxY + os * gyY), cx = r * (oc * gx0 + os * gy0);
      const double ay = r * (-os * gxX + oc * gyX), by = r * (-os * gxY + oc * gyY), cy = r * (-os * gx0 + oc * gy0);
      double u = ax * (x0 + 0.5 * res) + bx * Y + cx, v = ay * (x0 + 0.5 * res) + by * Y + cy;
      for (int x = 0; x < out.width(); ++x, u += ax * res, v += ay * res) {
        const int cu = static_cast<int>(std::floor(u)), cv = static_cast<int>(std::floor(v));
        if (cu < 0 || cv < 0 || cu >= g.map->width() || cv >= g.map->height()) continue;
        const int8_t m = g.map->at(cu, cv);
        if (m >= 65) out.set(x, y, GridMap::kOccupied);
        else if (m >= 0 && out.at(x, y) != GridMap::kOccupied) out.set(x, y, GridMap::kFree);
      }
    }
  }
  return out;
}

}  // namespace

TEST(MergeGrids, AxisAlignedFastPathEqualsTheWalk) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> size(5, 60), value(0, 3);
  const int8_t values[4] = {-1, 0, 30, 70};
  const double res = 0.05;
  int grids_checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<GridMap> maps;
    std::vector<Pose2D> poses;
    for (int k = 0; k < 3; ++k) {
      // origins a whole number of cells apart, or a fraction of a cell: the cell centres then
      // fall within 1e-7 of a cell boundary of the grid (the fast path hands those rows to the
      // walk), within 2e-6 or 1e-4 of one (the fast path's), or on one (0.5); start poses
      // like a world's
      const double frac = std::vector<double>{0.0, 0.25, 0.5, 0.5 - 1e-7, 0.5 + 1e-7, 0.5 + 1e-4, 0.5 - 2e-6}
          [static_cast<std::size_t>((trial + k) % 7)];
      // the third grid sometimes coarser or finer than the target's cells (the UAV's 0.1 m map
      // over the ground robots' 0.05 m: the per-grid column table, or the walk)
      const double r = k == 2 ? std::vector<double>{res, 0.1, 0.07, 0.1}[static_cast<std::size_t>(trial % 4)] : res;
      GridMap m(size(rng), size(rng), r, {(size(rng) - 30 + frac) * res, (size(rng) - 30) * res, 0.0}, -1);
      for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) m.set(x, y, values[value(rng)]);
      maps.push_back(std::move(m));
      poses.push_back({std::vector<double>{2.1, 2.1, 4.0}[static_cast<std::size_t>(k)], 2.9 + 0.6 * k,
                       trial % 5 == 4 && k == 2 ? 0.3 : 0.0});  // sometimes a rotated one
    }
    std::vector<GridInFrame> in;
    for (int k = 0; k < 3; ++k) in.push_back({&maps[static_cast<std::size_t>(k)], poses[static_cast<std::size_t>(k)]});
    const GridMap fast = mergeGrids(in), walk = mergeByWalk(in);
    ASSERT_EQ(fast.width(), walk.width());
    ASSERT_EQ(fast.height(), walk.height());
    EXPECT_TRUE(fast.data() == walk.data()) << "trial " << trial;
    grids_checked += 3;
  }
  EXPECT_EQ(grids_checked, 120);
}

namespace {
// computeIou as the cell-by-cell loop it replaced: every cell centre looked up in every map.
IouMap iouByLookup(const std::vector<const GridMap*>& m, int min_known, int occupied_from) {
  double res = 0, x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const GridMap* g : m) {
    res = std::max(res, g->resolution());
    x0 = std::min(x0, g->origin().x);
    y0 = std::min(y0, g->origin().y);
    x1 = std::max(x1, g->origin().x + g->width() * g->resolution());
    y1 = std::max(y1, g->origin().y + g->height() * g->resolution());
  }
  if (m.size() == 2 && min_known == 2) {
    x0 = std::max(m[0]->origin().x, m[1]->origin().x);
    y0 = std::max(m[0]->origin().y, m[1]->origin().y);
    x1 = std::min(m[0]->origin().x + m[0]->width() * m[0]->resolution(), m[1]->origin().x + m[1]->width() * m[1]->resolution());
    y1 = std::min(m[0]->origin().y + m[0]->height() * m[0]->resolution(), m[1]->origin().y + m[1]->height() * m[1]->resolution());
  }
  IouMap r;
  if (x1 <= x0 || y1 <= y0) {
    r.map = GridMap(0, 0, res);
    return r;
  }
  const int w = static_cast<int>(std::floor((x1 - x0) / res + 1e-9)), h = static_cast<int>(std::floor((y1 - y0) / res + 1e-9));
  r.map = GridMap(w, h, res, {x0, y0, 0.0}, GridMap::kUnknown);
  long inter = 0, uni = 0, known = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double wx = x0 + (x + 0.5) * res, wy = y0 + (y + 0.5) * res;
      int n_known = 0, n_occ = 0;
      for (const GridMap* g : m) {
        const double lx = (wx - g->origin().x) / g->resolution(), ly = (wy - g->origin().y) / g->resolution();
        if (lx < 0 || ly < 0 || !g->inBounds(static_cast<int>(lx), static_cast<int>(ly))) continue;
        const int8_t v = g->at(static_cast<int>(lx), static_cast<int>(ly));
        if (v < 0) continue;
        ++n_known;
        n_occ += v >= occupied_from ? 1 : 0;
      }
      if (n_known < min_known) continue;
      ++known;
      r.map.set(x, y, n_occ == 0 ? GridMap::kFree : GridMap::kOccupied);
      if (n_occ > 0) ++uni;
      if (n_occ > 0 && n_occ == n_known) ++inter;
    }
  r.intersection_m2 = inter * (res * res);
  r.union_m2 = uni * (res * res);
  r.overlap_m2 = known * (res * res);
  return r;
}
}  // namespace

TEST(IouMap, PerRowAndColumnSamplingEqualsTheCellLookup) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> size(3, 50), value(0, 3), count(2, 4);
  const int8_t values[4] = {-1, 0, 30, 70};
  int cells = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<GridMap> maps;
    const int n = count(rng);
    for (int k = 0; k < n; ++k) {
      // aligned, fractionally shifted and coarser grids (centres on and near cell boundaries)
      const double res = (trial + k) % 4 == 3 ? 0.1 : 0.05;
      const double frac = std::vector<double>{0.0, 0.5, 0.25, 1e-9}[static_cast<std::size_t>((trial * 3 + k) % 4)];
      GridMap m(size(rng), size(rng), res, {(size(rng) - 25 + frac) * 0.05, (size(rng) - 25 - frac) * 0.05, 0.0}, -1);
      for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x) m.set(x, y, values[value(rng)]);
      maps.push_back(std::move(m));
    }
    std::vector<const GridMap*> ptr;
    for (const GridMap& m : maps) ptr.push_back(&m);
    const int min_known = 2 + trial % (n - 1);
    const IouMap got = computeIou(ptr, min_known, 65), want = iouByLookup(ptr, min_known, 65);
    ASSERT_EQ(got.map.width(), want.map.width()) << "trial " << trial;
    ASSERT_EQ(got.map.height(), want.map.height()) << "trial " << trial;
    EXPECT_TRUE(got.map.data() == want.map.data()) << "trial " << trial;
    EXPECT_EQ(got.intersection_m2, want.intersection_m2) << "trial " << trial;
    EXPECT_EQ(got.union_m2, want.union_m2) << "trial " << trial;
    EXPECT_EQ(got.overlap_m2, want.overlap_m2) << "trial " << trial;
    cells += got.map.width() * got.map.height();
  }
  EXPECT_GT(cells, 10000);  // the trials overlap: most compare real cells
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

namespace {

// A wall (the plane x = 2, y in [-1, 1], z in [0, 2.5]) and the floor in front of it, sampled
// like a depth camera at the origin would see them.
std::vector<Eigen::Vector3d> wallAndFloor() {
  std::vector<Eigen::Vector3d> pts;
  for (double y = -1.0; y <= 1.0; y += 0.025) {
    for (double z = 0.0; z <= 2.5; z += 0.05) pts.emplace_back(2.0, y, z);
    for (double x = 0.4; x < 1.95; x += 0.025) pts.emplace_back(x, y, 0.0);
  }
  return pts;
}

int8_t cellAt(const GridMap& g, double x, double y) {
  Cell c;
  return g.worldToCell({x, y}, &c) ? g.at(c) : GridMap::kUnknown;
}

}  // namespace

TEST(OctoMapper, KnownSceneProjectsToTheGrid) {
  OctoMapper m;  // ground band 0.05 - 0.5 m
  m.insert(wallAndFloor(), {0.0, 0.0, 0.3});
  EXPECT_GT(m.updateGrid(), 100u);
  const GridMap& g = m.grid();
  EXPECT_EQ(cellAt(g, 2.025, 0.0), GridMap::kOccupied);  // the wall's voxel column
  EXPECT_EQ(cellAt(g, 1.0, 0.0), GridMap::kFree);        // rays to the floor clear the band
  EXPECT_EQ(cellAt(g, 1.0, 0.5), GridMap::kFree);
  EXPECT_EQ(cellAt(g, 3.0, 0.0), GridMap::kUnknown);     // behind the wall
  EXPECT_EQ(cellAt(g, 1.0, 3.0), GridMap::kUnknown);     // never seen
  // the floor itself (z = 0) is below the band: not an obstacle
  std::size_t occ = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) occ += g.at(x, y) == GridMap::kOccupied && g.cellCenter(x, y).x < 1.95;
  EXPECT_EQ(occ, 0u);
  // nothing changed: nothing to update
  EXPECT_EQ(m.updateGrid(), 0u);
}

TEST(OctoMapper, HeightBandsOfGroundRobotsAndUav) {
  // a table top at 0.8 m (points at x in [1, 1.4]) and the wall
  std::vector<Eigen::Vector3d> pts = wallAndFloor();
  for (double x = 1.0; x <= 1.4; x += 0.025)
    for (double y = -0.3; y <= 0.3; y += 0.025) pts.emplace_back(x, y, 0.8);
  OctoMapper ground;
  ground.insert(pts, {0.0, 0.0, 0.3});
  ground.updateGrid();
  EXPECT_NE(cellAt(ground.grid(), 1.2, 0.0), GridMap::kOccupied) << "a table top above 0.5 m is not a ground obstacle";
  OctoMapperParams up;
  up.z_min = 1.0;
  up.z_max = 100.0;
  up.max_range = 10.0;
  OctoMapper uav(up);
  uav.insert(pts, {1.0, 0.0, 5.0});
  uav.updateGrid();
  EXPECT_EQ(cellAt(uav.grid(), 2.025, 0.0), GridMap::kOccupied);  // wall above 1 m
  EXPECT_NE(cellAt(uav.grid(), 1.2, 0.0), GridMap::kOccupied) << "below the UAV's band";
  EXPECT_EQ(cellAt(uav.grid(), 1.2, 0.0), GridMap::kFree);  // the rays to the top cross the band
}

TEST(OctoMapper, IncrementalUpdatesAndGrowth) {
  OctoMapper m;
  m.insert(wallAndFloor(), {0.0, 0.0, 0.3});
  const std::size_t first = m.updateGrid();
  // a small new observation far away: the grid grows, old cells are kept, few columns change
  std::vector<Eigen::Vector3d> far;
  for (double y = 9.0; y <= 9.2; y += 0.025) far.emplace_back(10.0, y, 0.2);
  m.insert(far, {9.0, 9.0, 0.3});
  const std::size_t second = m.updateGrid();
  EXPECT_LT(second, first);
  EXPECT_EQ(cellAt(m.grid(), 10.025, 9.1), GridMap::kOccupied);
  EXPECT_EQ(cellAt(m.grid(), 2.025, 0.0), GridMap::kOccupied);
  EXPECT_EQ(cellAt(m.grid(), 1.0, 0.0), GridMap::kFree);
  m.clear();
  EXPECT_EQ(m.leafCount(), 0u);
  EXPECT_TRUE(m.grid().empty());
}

// OctoMapper inserts scans itself (and batches write each voxel once); the tree must be the one
// octomap's insertPointCloud(discretize = true) builds from the same scans, incremental or batch.
TEST(OctoMapper, RadixSortOfMortonCodes) {
  std::mt19937_64 rng(5);
  for (const std::size_t n : {0, 1, 255, 256, 257, 5000, 100000}) {
    for (const int spread : {48, 20, 9}) {  // keys over all 48 bits, or with equal high bytes
      std::vector<uint64_t> keys(n);
      const uint64_t base = (rng() & ((uint64_t{1} << 48) - 1)) & ~((uint64_t{1} << spread) - 1);
      for (auto& k : keys) k = spread == 48 ? rng() >> 16 : base | (rng() & ((uint64_t{1} << spread) - 1));
      if (n > 10) keys[3] = keys[7];  // duplicates too
      std::vector<uint64_t> expected = keys;
      std::sort(expected.begin(), expected.end());
      sortKeys48(&keys);
      EXPECT_EQ(keys, expected) << n << " keys over " << spread << " bits";
    }
  }
}

TEST(OctoMapper, SameTreeAsOctomapInsertPointCloud) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::pair<std::vector<Eigen::Vector3d>, Eigen::Vector3d>> scans;
  for (int s = 0; s < 40; ++s) {
    const Eigen::Vector3d origin(0.1 * s, 0.05 * s, 0.3);
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 200; ++i) {
      // a wall at x = 3 (some beyond max_range) and floor points, overlapping between scans
      if (i % 2) pts.emplace_back(3.0 + 0.01 * u(rng), 2.0 * u(rng), 0.4 + 0.4 * u(rng));
      else pts.emplace_back(origin.x() + 2.5 * u(rng), origin.y() + 2.5 * u(rng), 0.0);
    }
    pts.emplace_back(origin + Eigen::Vector3d(7.0, 0.0, 0.0));  // beyond max_range: free ray only
    scans.emplace_back(pts, origin);
  }
  OctoMapperParams params;
  params.max_range = 4.0;
  params.band_only = false;  // every voxel, as octomap stores them (the band's: the test below)
  octomap::OcTree ref(params.resolution);
  OctoMapper incremental(params), batch(params);
  for (std::size_t s = 0; s < scans.size(); ++s) {
    octomap::Pointcloud cloud;
    for (const auto& p : scans[s].first)
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    const auto& o = scans[s].second;
    ref.insertPointCloud(cloud, octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z())),
                         params.max_range, false, true);
    incremental.insert(scans[s].first, o);
    batch.insert(scans[s].first, o, /*lazy=*/s >= 10);  // a batch on top of a non-empty tree
    if (s == 29) batch.finishBatch();  // and a second one, its table sized by the first
  }
  batch.finishBatch();
  std::size_t leaves = 0;
  for (auto it = ref.begin_leafs(); it != ref.end_leafs(); ++it, ++leaves) {
    const octomap::point3d c = it.getCoordinate();
    for (const OctoMapper* m : {&incremental, &batch}) {
      const octomap::OcTreeNode* n = m->tree().search(c);
      ASSERT_NE(n, nullptr) << c;
      EXPECT_FLOAT_EQ(n->getLogOdds(), it->getLogOdds()) << c;
    }
  }
  EXPECT_GT(leaves, 1000u);
  std::size_t pruned = 0;
  for (auto it = ref.begin_leafs(); it != ref.end_leafs(); ++it) pruned += it.getDepth() < ref.getTreeDepth();
  EXPECT_GT(pruned, 10u) << "the scene must make octomap prune";
  // and nothing more: both trees have the reference's leaves, pruned the same, and its inner
  // nodes' occupancy (the maximum of the children)
  for (const OctoMapper* m : {&incremental, &batch}) {
    EXPECT_EQ(m->tree().getNumLeafNodes(), ref.getNumLeafNodes());
    EXPECT_EQ(m->tree().size(), ref.size());
    for (auto it = ref.begin_tree(); it != ref.end_tree(); ++it) {
      // search's depth 0 means the deepest level
      const octomap::OcTreeNode* n = it.getDepth() == 0 ? m->tree().getRoot() : m->tree().search(it.getKey(), it.getDepth());
      ASSERT_NE(n, nullptr) << it.getCoordinate() << " depth " << it.getDepth();
      EXPECT_EQ(n->getLogOdds(), it->getLogOdds()) << it.getCoordinate() << " depth " << it.getDepth();
    }
  }
}

// band_only keeps only the band's voxels; the grid must be the whole tree's at every update
// (values, and the geometry the grid grows to, also where only voxels above or below the band
// reach beyond it), incremental, in a batch on a non-empty tree, and in a rebuild.
TEST(OctoMapper, BandOnlyTreeGivesTheWholeTreesGrid) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  struct Case {
    OctoMapperParams params;
    double dz;  // heights of the scene and the origins shifted by this
  };
  Case ground{}, uav{}, odd{}, uav_frame{};
  uav.params.z_min = 0.6;
  uav.params.z_max = 100.0;
  odd.params.z_min = 0.13;
  odd.params.z_max = 0.71;
  // the experiment's UAV: its SLAM frame at 5 m of altitude, 0.1 m voxels, band from 1 m up
  uav_frame.params.resolution = 0.1;
  uav_frame.params.z_min = 1.0 - 5.0;
  uav_frame.params.z_max = 100.0 - 5.0;
  uav_frame.dz = -5.0;
  for (Case c : {ground, uav, odd, uav_frame}) {
    OctoMapperParams params = c.params;
    params.max_range = 4.0;
    params.grow_margin = 1.0;
    OctoMapperParams whole_params = params;
    whole_params.band_only = false;
    OctoMapper band(params), whole(whole_params);
    auto points = [&](const Eigen::Vector3d& origin, double reach) {
      std::vector<Eigen::Vector3d> pts;
      for (int i = 0; i < 300; ++i) {
        const double a = 0.6 * u(rng), d = 0.5 + reach * (0.5 + 0.5 * u(rng));
        // heights from below the floor to well above every band (rays up and down)
        pts.emplace_back(origin.x() + d * std::cos(a), origin.y() + d * std::sin(a), c.dz + 1.5 + 1.8 * u(rng));
      }
      return pts;
    };
    auto scan = [&](const Eigen::Vector3d& origin, double reach, bool lazy) {
      const std::vector<Eigen::Vector3d> pts = points(origin, reach);
      band.insert(pts, origin, lazy);
      whole.insert(pts, origin, lazy);
    };
    const std::string name = "band " + std::to_string(params.z_min) + " - " + std::to_string(params.z_max) + ": ";
    auto compare = [&](const std::string& when) {
      band.updateGrid();
      whole.updateGrid();
      const GridMap &a = band.grid(), &b = whole.grid();
      ASSERT_FALSE(b.empty()) << name << when;
      EXPECT_EQ(a.width(), b.width()) << name << when;
      EXPECT_EQ(a.height(), b.height()) << name << when;
      EXPECT_EQ(a.origin().x, b.origin().x) << name << when;
      EXPECT_EQ(a.origin().y, b.origin().y) << name << when;
      EXPECT_TRUE(a.data() == b.data()) << name << when;
    };
    const std::vector<Eigen::Vector3d> origins = {{0.0, 0.0, 0.3 + c.dz}, {1.5, 0.5, 0.3 + c.dz}, {0.5, -1.0, 1.5 + c.dz}};
    for (int round = 0; round < 3; ++round)
      for (const auto& o : origins) {
        scan(o, 3.0, false);
        compare("incremental, round " + std::to_string(round));
      }
    // far away, long rays that leave the band soon: only voxels outside it reach past the grid
    scan({12.0, 12.0, 0.3 + c.dz}, 6.0, false);
    compare("far scan");
    // a direct scan through the columns of an open batch, far away again: it creates those
    // voxels (the batch writes only when finished) and so reports their columns itself
    const Eigen::Vector3d far(-14.0, 10.0, 0.3 + c.dz);
    const std::vector<Eigen::Vector3d> pts = points(far, 6.0);
    for (const bool lazy : {true, false}) {
      band.insert(pts, far, lazy);
      whole.insert(pts, far, lazy);
    }
    compare("a direct scan while a batch is open");
    band.finishBatch();
    whole.finishBatch();
    compare("that batch finished");
    for (const auto& o : origins) scan(o + Eigen::Vector3d(0.2, 0.1, 0.0), 3.0, true);
    band.finishBatch();
    whole.finishBatch();
    compare("batch on a non-empty tree");
    band.clear();
    whole.clear();
    for (const auto& o : origins) scan(o, 3.0, true);
    scan({-9.0, 4.0, 0.3 + c.dz}, 6.0, true);
    band.finishBatch();
    whole.finishBatch();
    compare("rebuild");
    EXPECT_LT(band.leafCount(), whole.leafCount()) << name << "the band-only tree holds fewer voxels";
    std::printf("%s%zu leaves, whole tree %zu\n", name.c_str(), band.leafCount(), whole.leafCount());
  }
}

// The leaf walk that updateGrid projects with must give the grid one tree lookup per column and
// voxel height gives, also where pruned nodes span several columns, heights and the band's ends.
TEST(OctoMapper, LeafWalkProjectionEqualsPerColumnLookups) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // boxes of points (every voxel of a box an endpoint, so occupied) and clutter; scans repeated
  // from a few origins saturate the log-odds, so octomap prunes free space and box interiors
  std::vector<Eigen::Vector3d> scene;
  for (int b = 0; b < 12; ++b) {
    const double x0 = -3.0 + 6.0 * u(rng), y0 = -3.0 + 6.0 * u(rng), z0 = -0.2 + 1.2 * u(rng);
    const double sx = 0.1 + 0.5 * u(rng), sy = 0.1 + 0.5 * u(rng), sz = 0.1 + 0.6 * u(rng);
    for (double x = x0; x < x0 + sx; x += 0.025)
      for (double y = y0; y < y0 + sy; y += 0.025)
        for (double z = z0; z < z0 + sz; z += 0.025) scene.emplace_back(x, y, z);
  }
  for (int i = 0; i < 3000; ++i) scene.emplace_back(-4.0 + 8.0 * u(rng), -4.0 + 8.0 * u(rng), -0.1 + 1.5 * u(rng));
  // the UAV band (z_top from the highest point) and one whose ends cut voxels of pruned nodes
  OctoMapperParams ground, uav, odd;
  uav.z_min = 0.6;
  uav.z_max = 100.0;
  odd.z_min = 0.13;
  odd.z_max = 0.71;
  // band-only trees (the default) and whole ones, whose pruned nodes also span the band's ends
  std::vector<OctoMapperParams> cases;
  for (const OctoMapperParams& p : {ground, uav, odd})
    for (const bool band_only : {true, false}) {
      cases.push_back(p);
      cases.back().band_only = band_only;
    }
  for (const OctoMapperParams& params : cases) {
    OctoMapper m(params);
    auto compare = [&](const char* when) {
      const GridMap walk = m.reprojected(false), lookups = m.reprojected(true);
      ASSERT_FALSE(lookups.empty()) << when;
      EXPECT_EQ(walk.data(), lookups.data()) << when;
      EXPECT_EQ(m.grid().data(), lookups.data()) << when << ": the incremental grid";
      std::size_t free = 0, occ = 0;
      for (int8_t v : lookups.data()) {
        free += v == GridMap::kFree;
        occ += v == GridMap::kOccupied;
      }
      EXPECT_GT(free, 1000u) << when;
      EXPECT_GT(occ, 100u) << when;
    };
    const std::vector<Eigen::Vector3d> origins = {{0.0, 0.0, 0.8}, {2.0, 1.0, 0.4}, {-2.0, -1.5, 1.2}};
    for (int round = 0; round < 4; ++round)
      for (const auto& o : origins) {
        m.insert(scene, o);
        m.updateGrid();
      }
    // pruned leaves (coarser than a voxel) in the band
    std::size_t coarse = 0;
    for (auto it = m.tree().begin_leafs(); it != m.tree().end_leafs(); ++it)
      coarse += it.getDepth() < m.tree().getTreeDepth() && std::abs(it.getZ() - 0.5) < 0.5;
    EXPECT_GT(coarse, 100u);
    compare("incremental");
    // two small scans far apart: few columns in a large box, projected one column at a time
    for (const double d : {-12.0, 12.0}) {
      std::vector<Eigen::Vector3d> wall;
      for (double y = -0.3; y <= 0.3; y += 0.025)
        for (double z = 0.0; z <= 1.5; z += 0.025) wall.emplace_back(d + 1.0, d + y, z);
      m.insert(wall, {d, d, 0.8});
    }
    m.updateGrid();
    compare("sparse columns");
    // a rebuild: one batch into the emptied tree, every column reported as changed
    m.clear();
    for (int round = 0; round < 2; ++round)
      for (const auto& o : origins) m.insert(scene, o, /*lazy=*/true);
    m.finishBatch();
    m.updateGrid();
    compare("rebuild");
  }
}

// The meter keeps each true free cell's map cell while the map's geometry stays: it must equal
// the direct count at every step, also after the map grew or moved.
TEST(CoverageMeter, EqualsTheDirectCountAsTheMapChangesAndGrows) {
  GridMap truth(60, 40, 0.05, {-1.0, -0.5, 0.0}, 100);
  for (int y = 5; y < 35; ++y)
    for (int x = 3; x < 57; ++x) truth.set(x, y, 0);
  const double free_area = 54 * 30 * truth.cellArea();
  const Pose2D truth_in_map{0.4, -0.2, 0.3};
  auto direct = [&](const GridMap& map, bool free_only) {
    const double c = std::cos(truth_in_map.yaw), s = std::sin(truth_in_map.yaw);
    long seen = 0;
    for (int y = 0; y < truth.height(); ++y)
      for (int x = 0; x < truth.width(); ++x) {
        if (truth.at(x, y) != 0) continue;
        const Point2D p = truth.cellCenter(x, y);
        Cell k;
        if (!map.worldToCell({truth_in_map.x + c * p.x - s * p.y, truth_in_map.y + s * p.x + c * p.y}, &k)) continue;
        seen += map.at(k) >= 0 && (!free_only || map.at(k) < 25);
      }
    return std::min(100.0, 100.0 * seen * truth.cellArea() / free_area);
  };
  CoverageMeter meter(truth, truth_in_map, free_area);
  EXPECT_EQ(meter(GridMap()), 0.0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> value(-1, 100);
  GridMap map(30, 30, 0.05, {-0.5, -0.5, 0.0});
  for (int step = 0; step < 12; ++step) {
    for (int k = 0; k < 200; ++k) {  // new observations
      const int x = static_cast<int>(rng() % static_cast<unsigned>(map.width())),
                y = static_cast<int>(rng() % static_cast<unsigned>(map.height()));
      map.set(x, y, static_cast<int8_t>(value(rng)));
    }
    for (bool free_only : {false, true}) EXPECT_EQ(meter(map, free_only), direct(map, free_only)) << "step " << step;
    if (step % 3 == 2) {  // the map grows by 10 cells to the left and below, its cells kept
      GridMap grown(map.width() + 10, map.height() + 10, 0.05, {map.origin().x - 0.5, map.origin().y - 0.5, 0.0});
      for (int y = 0; y < map.height(); ++y)
        for (int x = 0; x < map.width(); ++x) grown.set(x + 10, y + 10, map.at(x, y));
      map = grown;
    }
    if (step == 7) map = GridMap(map.width(), map.height(), 0.05, {0.1, 0.0, 0.2}, 0);  // moved and rotated
  }
  EXPECT_GT(meter(map), 5.0);
  EXPECT_LT(meter(map), 100.0);
}

TEST(MapQuality, HandComputedImages) {
  // a 40 x 30 room: walls on the border, free inside
  GridMap truth(40, 30, 0.1, {0, 0, 0}, 0);
  for (int x = 0; x < 40; ++x) truth.set(x, 0, 100), truth.set(x, 29, 100);
  for (int y = 0; y < 30; ++y) truth.set(0, y, 100), truth.set(39, y, 100);
  MapQuality q = compareMaps(truth, truth, {}, 0.0);
  EXPECT_EQ(q.width, 38);   // crop: the free cells' bounding box
  EXPECT_EQ(q.height, 28);
  EXPECT_DOUBLE_EQ(q.mse, 0.0);
  EXPECT_NEAR(q.ssim, 1.0, 1e-6);
  EXPECT_NEAR(q.ncc, 1.0, 1e-6);
  EXPECT_NEAR(q.cs, 1.0, 1e-6);
  // nothing known: every cell differs by 0.5
  const GridMap unknown(40, 30, 0.1, {0, 0, 0}, -1);
  q = compareMaps(unknown, truth, {}, 0.1);
  EXPECT_NEAR(q.mse, 0.25, 1e-9);
  // a map shifted by 3 cells scores lower, with a wall in the wrong place
  GridMap shifted(40, 30, 0.1, {0.3, 0, 0}, 0);
  shifted.data() = truth.data();
  const MapQuality qs = compareMaps(shifted, truth, {}, 0.1);
  EXPECT_GT(qs.mse, 0.0);
  EXPECT_LT(qs.ssim, 0.95);
  EXPECT_LT(qs.ncc, 0.95);
  // the same map expressed in a rotated frame, with its pose given: identical scores
  GridMap rotated(30, 40, 0.1, {0, 0, 0}, 0);  // the room rotated by +90 deg about the origin
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) rotated.set(29 - y, x, truth.at(x, y));
  // rotated frame: x' = y, y' = -x + 3 (cells): truth point (x, y) = R(-90) * (x', y') + (0, 3)
  const MapQuality qr = compareMaps(rotated, truth, {0.0, 3.0, -M_PI / 2}, 0.1);
  EXPECT_LT(qr.mse, 0.01);
  EXPECT_GT(qr.ssim, 0.97);
  EXPECT_THROW(compareMaps(truth, GridMap(), {}), MapError);
}

TEST(TrajectoryError, AlignedAteRemovesARigidMotionOnly) {
  // a true L-shaped path, and the estimate: that path turned by 2 deg about its start (a heading
  // error made at the start) and moved 0.3 m
  std::vector<Point2D> truth, est;
  for (int i = 0; i <= 40; ++i) truth.push_back(i <= 20 ? Point2D{0.25 * i, 0.0} : Point2D{5.0, 0.25 * (i - 20)});
  const double a = 2.0 * M_PI / 180, c = std::cos(a), s = std::sin(a);
  for (const Point2D& p : truth) est.push_back({c * p.x - s * p.y + 0.3, s * p.x + c * p.y - 0.1});
  EXPECT_GT(rmse2D(est, truth), 0.2);  // in the start frame the whole offset counts
  const AlignedAte al = alignedAte2D(est, truth);
  EXPECT_NEAR(al.rmse, 0.0, 1e-9);
  EXPECT_NEAR(al.yaw, -a, 1e-9);  // the inverse motion
  EXPECT_EQ(al.n, truth.size());
  // applying the alignment to an estimated position gives its true one
  const double ca = std::cos(al.yaw), sa = std::sin(al.yaw);
  EXPECT_NEAR(ca * est[30].x - sa * est[30].y + al.translation.x, truth[30].x, 1e-9);
  EXPECT_NEAR(sa * est[30].x + ca * est[30].y + al.translation.y, truth[30].y, 1e-9);
  // a shape error stays: an estimate stretched by 2 along a line (-1, 0, 1 -> -2, 0, 2) is
  // best left unturned, and its residuals are 1, 0, 1: RMSE sqrt(2 / 3)
  const AlignedAte st = alignedAte2D({{-2, 0}, {0, 0}, {2, 0}}, {{-1, 0}, {0, 0}, {1, 0}});
  EXPECT_NEAR(st.rmse, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(st.yaw, 0.0, 1e-12);
  // the alignment never raises the error; noise leaves it between zero and the unaligned one
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  for (Point2D& p : est) p.x += n(rng), p.y += n(rng);
  const double aligned = alignedAte2D(est, truth).rmse;
  EXPECT_GT(aligned, 0.02);
  EXPECT_LT(aligned, 0.08);
  EXPECT_LT(aligned, rmse2D(est, truth));
  // hand-computed: one point off by (3, 4) of two gives 5 / sqrt(2) unaligned
  EXPECT_NEAR(rmse2D({{3, 4}, {1, 1}}, {{0, 0}, {1, 1}}), 5.0 / std::sqrt(2.0), 1e-12);
  EXPECT_THROW(alignedAte2D({{0, 0}}, {}), std::invalid_argument);
  EXPECT_THROW(rmse2D({}, {{0, 0}}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(alignedAte2D({}, {}).rmse, 0.0);
  // one position: no rotation to fit, the identity, the plain error
  const AlignedAte one = alignedAte2D({{1, 2}}, {{0, 0}});
  EXPECT_NEAR(one.rmse, std::sqrt(5.0), 1e-12);
  EXPECT_DOUBLE_EQ(one.yaw, 0.0);
}

// The baselines' plugins (MEXP, DCM) and the RRT detector on hand-computed cases: the
// spanning-tree count against Kirchhoff's theorem (and a brute-force enumeration), the
// hallucinated graph, edge D-optimality, DCM's cost, the Hungarian assignment against brute
// force, the decentralized allocator, explORB-SLAM's recovery, mean shift, and the RRT trees.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

#include "acslam/errors.h"
#include "acslam/exploration/assignment.h"
#include "acslam/exploration/map_measures.h"
#include "acslam/plugins/allocators.h"
#include "acslam/plugins/exploration_filters.h"
#include "acslam/plugins/relocalization.h"
#include "acslam/plugins/rrt_frontier_detector.h"
#include "acslam/plugins/spanning_tree_utility.h"
#include "acslam/plugins/utilities.h"
#include "test_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

Frontier pointFrontier(double x, double y) {
  Frontier f;
  f.point = f.centroid = {x, y};
  f.size = 1;
  return f;
}

GoalCandidate candidate(double x, double y, double u) {
  GoalCandidate c;
  c.frontier = pointFrontier(x, y);
  c.reachable = true;
  c.utility = u;
  return c;
}

RobotState robot(const std::string& name, double x, double y, double yaw = 0.0) {
  RobotState r;
  r.name = name;
  r.pose = {x, y, yaw};
  r.slam_state = SlamState::Ok;
  return r;
}

// Number of spanning trees (weighted: sum of weight products) by enumerating edge subsets.
double bruteForceTrees(int n, const std::vector<WeightedEdge>& edges) {
  const int m = static_cast<int>(edges.size());
  double total = 0.0;
  for (int mask = 0; mask < (1 << m); ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) != n - 1) continue;
    std::vector<int> parent(static_cast<std::size_t>(n));
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) { return parent[static_cast<std::size_t>(x)] == x ? x : parent[static_cast<std::size_t>(x)] = find(parent[static_cast<std::size_t>(x)]); };
    bool tree = true;
    double product = 1.0;
    for (int e = 0; e < m && tree; ++e) {
      if (!(mask & (1 << e))) continue;
      const int a = find(edges[static_cast<std::size_t>(e)].a), b = find(edges[static_cast<std::size_t>(e)].b);
      if (a == b) tree = false;
      parent[static_cast<std::size_t>(a)] = b;
      product *= edges[static_cast<std::size_t>(e)].weight;
    }
    if (tree) total += product;
  }
  return total;
}

}  // namespace

// --- spanning trees ---------------------------------------------------------------------------

TEST(SpanningTrees, KirchhoffOnSmallGraphs) {
  // triangle: 3 trees; 4-cycle: 4; K4: 16 (Cayley: n^(n-2)); a path (a tree): 1
  EXPECT_NEAR(logDetAnchoredLaplacian(3, {{0, 1, 1}, {1, 2, 1}, {0, 2, 1}}), std::log(3.0), 1e-12);
  EXPECT_NEAR(logDetAnchoredLaplacian(4, {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}}), std::log(4.0), 1e-12);
  std::vector<WeightedEdge> k4;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) k4.push_back({a, b, 1.0});
  EXPECT_NEAR(logDetAnchoredLaplacian(4, k4), std::log(16.0), 1e-12);
  EXPECT_NEAR(logDetAnchoredLaplacian(4, {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}}), 0.0, 1e-12);
  // K5: 125 trees, whichever node is the anchor
  std::vector<WeightedEdge> k5;
  for (int a = 0; a < 5; ++a)
    for (int b = a + 1; b < 5; ++b) k5.push_back({a, b, 1.0});
  for (int anchor = 0; anchor < 5; ++anchor) EXPECT_NEAR(logDetAnchoredLaplacian(5, k5, 0.0, anchor), std::log(125.0), 1e-10);
}

TEST(SpanningTrees, WeightedMatrixTreeTheoremAgainstEnumeration) {
  // weighted triangle: ab + bc + ca
  EXPECT_NEAR(logDetAnchoredLaplacian(3, {{0, 1, 2.0}, {1, 2, 3.0}, {0, 2, 5.0}}), std::log(2 * 3 + 3 * 5 + 5 * 2.0), 1e-12);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> w(0.1, 10.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 5;
    std::vector<WeightedEdge> edges;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (rng() % 3 != 0) edges.push_back({a, b, w(rng)});
    const double brute = bruteForceTrees(n, edges);
    const double ld = logDetAnchoredLaplacian(n, edges);
    if (brute == 0.0) EXPECT_EQ(ld, -std::numeric_limits<double>::infinity());
    else EXPECT_NEAR(std::exp(ld), brute, 1e-8 * brute) << "trial " << trial;
  }
}

TEST(SpanningTrees, DisconnectedGraphIsSingularUnlessRegularised) {
  const std::vector<WeightedEdge> two_pieces = {{0, 1, 1.0}, {2, 3, 1.0}};
  EXPECT_EQ(logDetAnchoredLaplacian(4, two_pieces), -std::numeric_limits<double>::infinity());
  const double reg = logDetAnchoredLaplacian(4, two_pieces, 1e-3);
  EXPECT_TRUE(std::isfinite(reg));
  EXPECT_LT(reg, std::log(1e-2));  // one nearly free direction: det about epsilon * ...
  EXPECT_THROW(logDetAnchoredLaplacian(3, {{0, 1, 1}}, 0.0, 5), PluginError);
}

TEST(SpanningTrees, NormalisedCountAndEdgeDopt) {
  // S = n^(1/n) exp(log det / n): triangle 3^(1/3) * 3^(1/3)
  EXPECT_NEAR(normalizedSpanningTrees(3, std::log(3.0)), std::pow(3.0, 2.0 / 3.0), 1e-12);
  using M6 = Eigen::Matrix<double, 6, 6>;
  EXPECT_NEAR(edgeInformationDopt(M6::Identity()), 1.0, 1e-12);
  M6 d = M6::Zero();
  for (int i = 0; i < 6; ++i) d(i, i) = i + 1;
  EXPECT_NEAR(edgeInformationDopt(d), std::pow(720.0, 1.0 / 6.0), 1e-9);
  EXPECT_EQ(edgeInformationDopt(M6::Zero()), 1.0);  // no eigenvalue above 1e-8
  // n stays 6 when some eigenvalues are dropped: diag(4, 0, 0, 0, 0, 0) -> 4^(1/6)
  M6 one = M6::Zero();
  one(0, 0) = 4.0;
  EXPECT_NEAR(edgeInformationDopt(one), std::pow(4.0, 1.0 / 6.0), 1e-12);
  M6 bad = M6::Identity() * 2.0;
  bad(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isfinite(edgeInformationDopt(bad)));
}

namespace {
// Two keyframes at the origin looking along +x (camera 0.3 m up), a cloud of points 2 m
// ahead that both observe; the robot at the origin.
struct GraphScene {
  PoseGraphView graph;
  GridMap map;
  ExplorationContext ctx;
  GraphScene() {
    for (int k = 0; k < 2; ++k) {
      PoseGraphView::Node n;
      n.id = k;
      Eigen::Matrix3d R;
      R.col(0) = Eigen::Vector3d(0, -1, 0);
      R.col(1) = Eigen::Vector3d(0, 0, -1);
      R.col(2) = Eigen::Vector3d(1, 0, 0);
      n.pose.block<3, 3>(0, 0) = R;
      n.pose.block<3, 1>(0, 3) = Eigen::Vector3d(0.1 * k, 0, 0.3);
      graph.nodes.push_back(n);
    }
    PoseGraphView::Edge e;
    e.from = 0;
    e.to = 1;
    e.information = Eigen::Matrix<double, 6, 6>::Identity() * 100.0;
    graph.edges.push_back(e);
    for (int i = 0; i < 200; ++i) {
      PoseGraphView::MapPoint p;
      p.position = Eigen::Vector3d(2.0, -0.5 + 0.005 * i, 0.1 + 0.002 * i);
      p.observed_by = {0, 1};
      graph.points.push_back(p);
    }
    // 8 x 8 m, origin at (-4, -4): known free within 1 m of the origin, unknown elsewhere
    map = GridMap(80, 80, 0.1, {-4, -4, 0});
    for (int y = 0; y < 80; ++y)
      for (int x = 0; x < 80; ++x)
        if (distance(map.cellCenter(x, y), {0, 0}) < 1.0) map.set(x, y, 0);
    RobotState r = robot("robot_0", 0, 0);
    r.pose_graph = &graph;
    r.local_map = &map;
    ctx.robots.push_back(r);
  }
};
}  // namespace

TEST(SpanningTreeUtility, HallucinatesNodesAlongThePathAndLinksCovisibleKeyframes) {
  GraphScene s;
  auto u = makePlugin<SpanningTreeUtility>("acslam::UtilityFunction", "acslam::SpanningTreeUtility");
  GoalCandidate ahead = candidate(1.5, 0.0, 0.0);  // towards the points: sees them
  ahead.path = {{0, 0, 0}, {1.5, 0, 0}};
  GoalCandidate behind = candidate(-7.0, 0.0, 0.0);  // away from them, 7 m: ceil(7 / 3) = 3 nodes
  behind.path = {{0, 0, M_PI}, {-7.0, 0, M_PI}};
  const auto ha = u->hallucinate(s.ctx, ahead);
  const auto hb = u->hallucinate(s.ctx, behind);
  EXPECT_EQ(ha.new_nodes, 1);
  EXPECT_EQ(ha.nodes, 3);
  EXPECT_EQ(ha.covisibility_edges, 2);  // both keyframes share >= 60 points with the new node
  EXPECT_EQ(hb.new_nodes, 3);
  EXPECT_EQ(hb.covisibility_edges, 0);  // facing away: only the odometry chain
  EXPECT_EQ(hb.edges.size(), 1u + 3u);
  std::vector<GoalCandidate> c = {ahead, behind};
  u->score(s.ctx, c);
  EXPECT_GT(c[0].utility, c[1].utility);  // the better connected graph wins
  // the score is S of the hallucinated graph
  const double expected = normalizedSpanningTrees(ha.nodes, logDetAnchoredLaplacian(ha.nodes, ha.edges));
  EXPECT_NEAR(c[0].utility, expected, 1e-9 * expected);
}

TEST(SpanningTreeUtility, KnownFrontierAddsNoEdgesAndLostScoresZero) {
  GraphScene s;
  auto u = makePlugin<SpanningTreeUtility>("acslam::UtilityFunction", "acslam::SpanningTreeUtility");
  GoalCandidate known = candidate(0.2, 0.0, 0.0);  // sigma = 0 inside the known disc... 
  known.path = {{0, 0, 0}, {0.2, 0, 0}};
  // ... is not fully known at 0.5 m: make the disc fully known
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 80; ++x)
      if (distance(s.map.cellCenter(x, y), {0.2, 0}) < 0.8) s.map.set(x, y, 0);
  const auto h = u->hallucinate(s.ctx, known);
  EXPECT_EQ(h.new_nodes, 1);
  EXPECT_EQ(h.edges.size(), 1u);  // only the graph's own edge: the new node stays disconnected
  std::vector<GoalCandidate> c = {known};
  u->score(s.ctx, c);
  EXPECT_TRUE(std::isfinite(c[0].utility));  // regularised, not -inf
  s.ctx.robots[0].slam_state = SlamState::Lost;
  u->score(s.ctx, c);
  EXPECT_EQ(c[0].utility, 0.0);
}

TEST(SpanningTreeUtility, SkippingPointsOutsideTheFrustumChangesNothing) {
  // 60 keyframes of 150 points each, scattered over a 16 x 16 m floor: keyframe k's points lie
  // within 1 m of a random spot, and every 7th keyframe's are spread over the whole floor (so
  // that consecutive points fall in cells far apart). A few points have a non-finite
  // coordinate (the grid cannot place them; the exact tests keep some). Candidates in every
  // direction, paths of 1 - 12 m. Culled and full visits must give the same graph, bit for bit.
  GraphScene s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-8.0, 8.0), near(-1.0, 1.0), h(0.0, 0.6);
  s.graph = PoseGraphView{};
  for (int k = 0; k < 60; ++k) {
    PoseGraphView::Node n;
    n.id = 10 + k;
    n.pose(2, 3) = 0.3;
    s.graph.nodes.push_back(n);
    if (k > 0) {
      PoseGraphView::Edge e;
      e.from = 10 + k - 1;
      e.to = 10 + k;
      e.information = Eigen::Matrix<double, 6, 6>::Identity() * (50.0 + k);
      s.graph.edges.push_back(e);
    }
    const double cx = U(rng), cy = U(rng);
    for (int i = 0; i < 150; ++i) {
      PoseGraphView::MapPoint p;
      p.position = k % 7 == 3 ? Eigen::Vector3d(U(rng), U(rng), h(rng)) : Eigen::Vector3d(cx + near(rng), cy + near(rng), h(rng));
      p.observed_by = {10 + k};
      if (i % 3 == 0) p.observed_by.push_back(10 + (k + 1) % 60);
      s.graph.points.push_back(p);
    }
    if (k % 20 == 5) {
      const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& q : {Eigen::Vector3d(nan, cy, 0.3), Eigen::Vector3d(cx, cy, nan), Eigen::Vector3d(inf, cy, 0.3)}) {
        PoseGraphView::MapPoint p;
        p.position = q;
        p.observed_by = {10 + k};
        s.graph.points.push_back(p);
      }
    }
  }
  s.map = GridMap(200, 200, 0.1, {-10, -10, 0});  // all unknown: sigma = 1 everywhere
  s.ctx.robots[0].pose_graph = &s.graph;
  s.ctx.robots[0].local_map = &s.map;
  // min_covisible 1: every point a node sees moves some edge's weight, so a point wrongly
  // skipped shows
  auto u = makePlugin<SpanningTreeUtility>("acslam::UtilityFunction", "acslam::SpanningTreeUtility",
                                           {{"min_covisible", int64_t{1}}});
  int linked = 0;
  for (int c = 0; c < 40; ++c) {
    const double yaw = 2 * M_PI * c / 40.0, len = 1.0 + 11.0 * (c % 5) / 4.0;
    const double sx = near(rng), sy = near(rng);
    GoalCandidate g = candidate(sx + len * std::cos(yaw), sy + len * std::sin(yaw), 0.0);
    g.path = {{sx, sy, yaw},
              {sx + 0.5 * len * std::cos(yaw), sy + 0.5 * len * std::sin(yaw), yaw},
              {sx + len * std::cos(yaw), sy + len * std::sin(yaw), yaw}};
    const auto culled = u->hallucinate(s.ctx, g, true), full = u->hallucinate(s.ctx, g, false);
    ASSERT_EQ(culled.nodes, full.nodes) << "candidate " << c;
    ASSERT_EQ(culled.covisibility_edges, full.covisibility_edges) << "candidate " << c;
    ASSERT_EQ(culled.edges.size(), full.edges.size()) << "candidate " << c;
    for (std::size_t e = 0; e < full.edges.size(); ++e) {
      EXPECT_EQ(culled.edges[e].a, full.edges[e].a);
      EXPECT_EQ(culled.edges[e].b, full.edges[e].b);
      EXPECT_EQ(culled.edges[e].weight, full.edges[e].weight) << "candidate " << c << " edge " << e;  // bitwise
    }
    linked += full.covisibility_edges;
  }
  EXPECT_GT(linked, 200);  // the scene links hallucinated nodes to keyframes: the check has teeth
}

TEST(SpanningTreeUtility, PointsSpanningAHugeExtentAreStillAllVisited) {
  // two points 3.4e308 m apart (their extent overflows: no grid, every point is visited) next
  // to a cluster in front of the robot: culled and full visits agree, and the cluster links the
  // new node
  GraphScene s;
  s.graph = PoseGraphView{};
  for (int k = 0; k < 2; ++k) {
    PoseGraphView::Node n;
    n.id = k;
    n.pose(2, 3) = 0.3;
    s.graph.nodes.push_back(n);
  }
  PoseGraphView::Edge e;
  e.from = 0;
  e.to = 1;
  e.information = Eigen::Matrix<double, 6, 6>::Identity() * 50.0;
  s.graph.edges.push_back(e);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> near(-0.5, 0.5), h(0.0, 0.6);
  for (int i = 0; i < 200; ++i) {
    PoseGraphView::MapPoint p;
    p.position = i == 0 ? Eigen::Vector3d(-1.7e308, 0, 0.3) : i == 1 ? Eigen::Vector3d(1.7e308, 1.7e308, 0.3)
                        : Eigen::Vector3d(2.0 + near(rng), near(rng), h(rng));
    p.observed_by = {i % 2};
    s.graph.points.push_back(p);
  }
  s.map = GridMap(100, 100, 0.1, {-5, -5, 0});
  s.ctx.robots[0].pose_graph = &s.graph;
  s.ctx.robots[0].local_map = &s.map;
  auto u = makePlugin<SpanningTreeUtility>("acslam::UtilityFunction", "acslam::SpanningTreeUtility",
                                           {{"min_covisible", int64_t{1}}});
  GoalCandidate g = candidate(1.0, 0.0, 0.0);
  g.path = {{0, 0, 0}, {1.0, 0, 0}};
  const auto culled = u->hallucinate(s.ctx, g, true), full = u->hallucinate(s.ctx, g, false);
  ASSERT_EQ(culled.edges.size(), full.edges.size());
  for (std::size_t i = 0; i < full.edges.size(); ++i) EXPECT_EQ(culled.edges[i].weight, full.edges[i].weight) << i;
  EXPECT_GE(full.covisibility_edges, 1);
}

// --- DCM ----------------------------------------------------------------------------------------

TEST(DcmUtility, CostOfDistanceGoalProximityAndGain) {
  GridMap known(100, 100, 0.1, {-5, -5, 0}, 0);
  ExplorationContext ctx;
  ctx.robots = {robot("robot_0", 0, 0), robot("robot_1", 3, 4)};
  ctx.robots[1].has_goal = true;
  ctx.robots[1].goal = {3, 4};
  ctx.merged_map = &known;
  auto u = makePlugin<DcmUtility>("acslam::UtilityFunction", "acslam::DcmUtility");
  std::vector<GoalCandidate> c = {candidate(3, 0, 0)};  // no path: Euclidean 3 m
  u->score(ctx, c);
  // 1.5 * 3 + 20 exp(-16 / 128) - 2 * 0
  EXPECT_NEAR(c[0].utility, -(4.5 + 20.0 * std::exp(-16.0 / 128.0)), 1e-9);
  EXPECT_EQ(DcmUtility::goalProximity({0, 0}, {9, 0}, 20, 8), 0.0);  // beyond r_f
  auto own = makePlugin<DcmUtility>("acslam::UtilityFunction", "acslam::DcmUtility", {{"goal_term", std::string("own")}});
  own->score(ctx, c);
  EXPECT_NEAR(c[0].utility, -4.5, 1e-9);  // robot_0 has no goal of its own
  // information gain: all unknown within 1 m -> pi m2 (minus discretisation), lambda_u 2
  GridMap unknown(100, 100, 0.1, {-5, -5, 0});
  ctx.merged_map = &unknown;
  auto big = makePlugin<DcmUtility>("acslam::UtilityFunction", "acslam::DcmUtility",
                                    {{"info_radius", 1.0}, {"lambda_f", 0.0}});
  big->score(ctx, c);
  EXPECT_NEAR(c[0].utility, -std::max(0.0, 4.5 - 2.0 * unknownAreaDisc(unknown, {3, 0}, 1.0)), 1e-9);
  EXPECT_NEAR(unknownAreaDisc(unknown, {3, 0}, 1.0), M_PI, 0.1);
}

TEST(Assignment, HungarianMatchesBruteForce) {
  EXPECT_EQ(minCostAssignment({{4, 1, 3}, {2, 0, 5}, {3, 2, 2}}), (std::vector<int>{1, 0, 2}));
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 4), cols = 1 + static_cast<int>(rng() % 4);
    std::vector<std::vector<double>> cost(static_cast<std::size_t>(rows), std::vector<double>(static_cast<std::size_t>(cols)));
    for (auto& r : cost)
      for (auto& v : r) v = static_cast<double>(rng() % 100) - 30.0;
    const auto a = minCostAssignment(cost);
    ASSERT_EQ(a.size(), static_cast<std::size_t>(rows));
    double total = 0;
    int assigned = 0;
    std::vector<int> used;
    for (int r = 0; r < rows; ++r)
      if (a[static_cast<std::size_t>(r)] >= 0) {
        total += cost[static_cast<std::size_t>(r)][static_cast<std::size_t>(a[static_cast<std::size_t>(r)])];
        used.push_back(a[static_cast<std::size_t>(r)]);
        ++assigned;
      }
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::unique(used.begin(), used.end()), used.end());
    EXPECT_EQ(assigned, std::min(rows, cols));
    // brute force over injective maps of the smaller side
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> perm(static_cast<std::size_t>(std::max(rows, cols)));
    std::iota(perm.begin(), perm.end(), 0);
    do {
      double s = 0;
      for (int r = 0; r < rows; ++r)
        if (perm[static_cast<std::size_t>(r)] < cols) s += cost[static_cast<std::size_t>(r)][static_cast<std::size_t>(perm[static_cast<std::size_t>(r)])];
      best = std::min(best, s);
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_NEAR(total, best, 1e-9) << "trial " << trial;
  }
  EXPECT_THROW(minCostAssignment({{1, 2}, {3}}), std::invalid_argument);
}

TEST(DecentralizedAllocator, JointAssignmentInsteadOfTwoGreedyChoices) {
  ExplorationContext ctx;
  ctx.robots = {robot("robot_0", 0, 0), robot("robot_1", 5, 0)};
  // both prefer A, but robot_1 loses little by taking B: total -1 - 2 beats -1.5 - 9
  std::vector<std::vector<GoalCandidate>> c = {{candidate(1, 0, -1.0), candidate(4, 0, -9.0)},
                                               {candidate(1, 0, -1.5), candidate(4, 0, -2.0)}};
  auto greedy = makePlugin<GreedyAllocator>("acslam::GoalAllocator", "acslam::GreedyAllocator");
  const auto g = greedy->allocate(ctx, c);
  EXPECT_NEAR(g[0].goal->x, 1.0, 1e-12);
  EXPECT_NEAR(g[1].goal->x, 1.0, 1e-12);  // both go to A
  auto dec = makePlugin<DecentralizedAllocator>("acslam::GoalAllocator", "acslam::DecentralizedAllocator");
  const auto d = dec->allocate(ctx, c);
  ASSERT_TRUE(d[0].goal && d[1].goal);
  EXPECT_NEAR(d[0].goal->x, 1.0, 1e-12);
  EXPECT_NEAR(d[1].goal->x, 4.0, 1e-12);
  // each robot alone reaches the same decision (no shared state)
  auto dec2 = makePlugin<DecentralizedAllocator>("acslam::GoalAllocator", "acslam::DecentralizedAllocator");
  EXPECT_NEAR(dec2->decideFor(1, ctx, c).goal->x, 4.0, 1e-12);
  // a busy robot's goal excludes the candidates next to it
  ctx.robots[1].has_goal = true;
  ctx.robots[1].goal = {1.2, 0};
  const auto busy = dec->allocate(ctx, {c[0], {}});
  ASSERT_TRUE(busy[0].goal);
  EXPECT_NEAR(busy[0].goal->x, 4.0, 1e-12);
  EXPECT_FALSE(busy[1].goal);
  // every candidate forbidden: no goal
  std::vector<std::vector<GoalCandidate>> none = {{candidate(1, 0, -std::numeric_limits<double>::infinity())}, {}};
  EXPECT_FALSE(dec->allocate(ctx, none)[0].goal);
}

// --- explORB-SLAM recovery --------------------------------------------------------------------

TEST(ExplorbRecoveryPolicy, TurnThenTheRingKeyframeWithMostPoints) {
  PoseGraphView g;
  // keyframes at planar distance 0.3 (d2 0.09: too near), 1.0 and 1.2 (in the ring), 2.0 (too far)
  const std::vector<std::pair<double, int>> kfs = {{0.3, 500}, {1.0, 50}, {1.2, 80}, {2.0, 900}};
  int id = 0;
  for (const auto& [x, points] : kfs) {
    PoseGraphView::Node n;
    n.id = id;
    n.pose.block<3, 1>(0, 3) = Eigen::Vector3d(x, 0, 0.3);
    g.nodes.push_back(n);
    for (int i = 0; i < points; ++i) {
      PoseGraphView::MapPoint p;
      p.observed_by = {id};
      g.points.push_back(p);
    }
    ++id;
  }
  ExplorationContext ctx;
  ctx.robots = {robot("robot_0", 0, 0)};
  ctx.robots[0].pose_graph = &g;
  auto p = makePlugin<ExplorbRecoveryPolicy>("acslam::RelocalizationPolicy", "acslam::ExplorbRecoveryPolicy",
                                             {{"max_attempts", int64_t{3}}});
  EXPECT_EQ(p->decide(ctx).action, RelocalizationDecision::Action::None);  // OK
  ctx.robots[0].slam_state = SlamState::Lost;
  EXPECT_EQ(p->decide(ctx).action, RelocalizationDecision::Action::TurnInPlace);
  const auto go = p->decide(ctx);  // still lost after the turn
  ASSERT_EQ(go.action, RelocalizationDecision::Action::GoTo);
  EXPECT_NEAR(go.target.x, 1.2, 1e-9);
  EXPECT_EQ(p->decide(ctx).action, RelocalizationDecision::Action::TurnInPlace);  // third attempt
  EXPECT_EQ(p->decide(ctx).action, RelocalizationDecision::Action::None);         // gives up: explores on
  ctx.robots[0].slam_state = SlamState::Ok;
  EXPECT_EQ(p->decide(ctx).action, RelocalizationDecision::Action::None);
  ctx.robots[0].slam_state = SlamState::Lost;  // a new episode starts with a turn again
  EXPECT_EQ(p->decide(ctx).action, RelocalizationDecision::Action::TurnInPlace);
  // the ring is in the common frame: the robot's SLAM frame is shifted by +10 m in x
  ctx.robots[0].slam_origin = {10, 0, 0};
  ctx.robots[0].pose = {10, 0, 0};
  const auto shifted = p->decide(ctx);
  ASSERT_EQ(shifted.action, RelocalizationDecision::Action::GoTo);
  EXPECT_NEAR(shifted.target.x, 11.2, 1e-9);
  EXPECT_THROW(makePlugin<ExplorbRecoveryPolicy>("acslam::RelocalizationPolicy", "acslam::ExplorbRecoveryPolicy",
                                                 {{"min_d2", 3.0}, {"max_d2", 2.0}}),
               PluginError);
}

// --- mean shift ----------------------------------------------------------------------------------

TEST(MeanShiftFilter, TwoClustersGiveTwoCentresAtTheirMeans) {
  Frontiers pts;
  for (int i = 0; i < 5; ++i) pts.push_back(pointFrontier(1.0 + 0.02 * i, 1.0));  // mean 1.04
  for (int i = 0; i < 3; ++i) pts.push_back(pointFrontier(3.0, 3.0 + 0.05 * i));  // mean 3.05
  const Frontiers c = MeanShiftFilter::meanShift(pts, 0.3);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].point.x, 1.04, 1e-9);
  EXPECT_EQ(c[0].size, 5);
  EXPECT_NEAR(c[1].point.y, 3.05, 1e-9);
  EXPECT_EQ(c[1].size, 3);
  // one wide bandwidth: a single centre at the mean of all
  EXPECT_EQ(MeanShiftFilter::meanShift(pts, 10.0).size(), 1u);
}

namespace {
// A 6 x 6 m unknown map with a wall along the cell column `wall_x`, as the merged map of a
// one-robot context.
struct WalledUnknown {
  GridMap m{60, 60, 0.1, {0, 0, 0}};
  ExplorationContext ctx;
  explicit WalledUnknown(int wall_x) {
    for (int y = 0; y < 60; ++y) m.set(wall_x, y, 100);
    ctx.robots = {robot("robot_0", 0, 0)};
    ctx.merged_map = &m;
  }
};
}  // namespace

TEST(MeanShiftFilter, DeletesCentresNearObstaclesOrWithoutGain) {
  WalledUnknown w(15);  // a wall at x = 1.55
  GridMap& m = w.m;
  const ExplorationContext& ctx = w.ctx;
  auto f = makePlugin<MeanShiftFilter>("acslam::FrontierFilter", "acslam::MeanShiftFilter");
  Frontiers out = f->filter(ctx, {pointFrontier(1.5, 3.0), pointFrontier(4.0, 3.0)});
  ASSERT_EQ(out.size(), 1u);  // the one at the wall is deleted
  EXPECT_NEAR(out[0].point.x, 4.0, 1e-9);
  for (int y = 0; y < 60; ++y)
    for (int x = 30; x < 60; ++x) m.set(x, y, 0);  // the right part becomes known free
  EXPECT_TRUE(f->filter(ctx, {pointFrontier(4.5, 3.0)}).empty());  // no unknown area left there
}

TEST(MeanShiftFilter, RepairMovesABlockedCentreToItsNearestFreeMember) {
  WalledUnknown w(30);  // a wall at x = 3.05
  GridMap& m = w.m;
  const ExplorationContext& ctx = w.ctx;
  // one cluster (bandwidth 1.5) whose mean (3.05, 3.0) lies on the wall; members at 2.2, 2.7, 3.5, 3.8
  const Frontiers pts = {pointFrontier(2.2, 3.0), pointFrontier(2.7, 3.0), pointFrontier(3.5, 3.0), pointFrontier(3.8, 3.0)};
  auto del = makePlugin<MeanShiftFilter>("acslam::FrontierFilter", "acslam::MeanShiftFilter", {{"bandwidth", 1.5}});
  EXPECT_TRUE(del->filter(ctx, pts).empty()) << "rrt_exploration's rule deletes the centre";
  auto rep = makePlugin<MeanShiftFilter>("acslam::FrontierFilter", "acslam::MeanShiftFilter",
                                         {{"bandwidth", 1.5}, {"blocked", std::string("repair")}});
  Frontiers out = rep->filter(ctx, pts);
  ASSERT_EQ(out.size(), 1u);
  // the nearest member, 2.7 (0.35 m away, and 0.35 m from the wall: clear of the 0.2 m clearance)
  EXPECT_NEAR(out[0].point.x, 2.7, 1e-9);
  EXPECT_NEAR(out[0].point.y, 3.0, 1e-9);
  EXPECT_EQ(out[0].size, 4) << "the cluster keeps its member count";
  // every member blocked too: deleted
  for (int y = 0; y < 60; ++y)
    for (int x = 20; x < 40; ++x) m.set(x, y, 100);
  EXPECT_TRUE(rep->filter(ctx, pts).empty());
}

// --- RRT frontier detector ---------------------------------------------------------------------

namespace {
// A 6 x 4 m walled area: left half known free, right half unknown.
GridMap halfKnown() {
  GridMap m(60, 40, 0.1, {0, 0, 0});
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) {
      const bool wall = x == 0 || y == 0 || x == 59 || y == 39;
      if (wall) m.set(x, y, 100);
      else if (x < 30) m.set(x, y, 0);
    }
  return m;
}
}  // namespace

TEST(RrtFrontierDetector, DetectsPointsOnTheBorderOfUnknownSpace) {
  GridMap m = halfKnown();
  ExplorationContext ctx;
  ctx.robots = {robot("robot_0", 1.0, 2.0)};
  ctx.merged_map = &m;
  auto d = makePlugin<RrtFrontierDetector>("acslam::FrontierDetector", "acslam::RrtFrontierDetector");
  const Frontiers f = d->detect(ctx);
  ASSERT_FALSE(f.empty());
  for (const Frontier& p : f) {
    Cell c;
    ASSERT_TRUE(m.worldToCell(p.point, &c));
    EXPECT_TRUE(OccupancyThresholds::isUnknown(m.at(c)));
    EXPECT_EQ(c.x, 30) << "the march stops at the first unknown cell";
  }
  EXPECT_GT(d->globalTreeSize("robot_0"), 1u);
  // deterministic per seed, different with another seed
  auto d2 = makePlugin<RrtFrontierDetector>("acslam::FrontierDetector", "acslam::RrtFrontierDetector");
  const Frontiers f2 = d2->detect(ctx);
  ASSERT_EQ(f2.size(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_EQ(f[i].point.y, f2[i].point.y);
  auto d3 = makePlugin<RrtFrontierDetector>("acslam::FrontierDetector", "acslam::RrtFrontierDetector", {{"seed", int64_t{9}}});
  const Frontiers f3 = d3->detect(ctx);
  bool differ = f3.size() != f.size();
  for (std::size_t i = 0; !differ && i < f.size(); ++i) differ = f[i].point.y != f3[i].point.y;
  EXPECT_TRUE(differ);
  // once the right half is mapped, the remembered points are dropped
  for (int y = 1; y < 39; ++y)
    for (int x = 30; x < 59; ++x) m.set(x, y, 0);
  EXPECT_TRUE(d->detect(ctx).empty());
}

TEST(RrtFrontierDetector, NearestVertexIsTheLastOfLeastDistance) {
  // against the plain scan with distance() (std::hypot), including exact ties, duplicates,
  // near-ties one ulp apart, tiny and huge coordinates
  const auto plain = [](const std::vector<Point2D>& tree, const Point2D& p) {
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < tree.size(); ++i)
      if (distance(tree[i], p) <= best) {
        best = distance(tree[i], p);
        nearest = i;
      }
    return nearest;
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-10.0, 10.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = trial % 4 == 0 ? 1e-155 : trial % 4 == 1 ? 1e150 : 1.0;
    std::vector<Point2D> tree;
    const int n = 1 + trial % 50;
    for (int i = 0; i < n; ++i) tree.push_back({scale * U(rng), scale * U(rng)});
    const Point2D p{scale * U(rng), scale * U(rng)};
    if (trial % 3 == 0) tree.push_back(tree[static_cast<std::size_t>(trial) % tree.size()]);  // a duplicate
    if (trial % 5 == 0) tree.push_back({2 * p.x - tree[0].x, 2 * p.y - tree[0].y});          // a mirrored tie
    if (trial % 7 == 0) tree.push_back({std::nextafter(tree[0].x, 1e300), tree[0].y});        // one ulp off
    ASSERT_EQ(RrtFrontierDetector::nearestVertex(tree, p), plain(tree, p)) << "trial " << trial;
  }
  const std::vector<Point2D> ties = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {2, 0}};
  EXPECT_EQ(RrtFrontierDetector::nearestVertex(ties, {0, 0}), 3u);  // four at distance 1: the last
  const std::vector<Point2D> bad = {{std::nan(""), 0}, {std::nan(""), 1}};
  EXPECT_EQ(RrtFrontierDetector::nearestVertex(bad, {0, 0}), plain(bad, {0, 0}));
}

// The bucket index gives the scan's vertex: trees grown one vertex at a time with queries in
// between (inside the vertices' spread and far outside it), on a lattice (exact ties at every
// distance), with duplicates and one-ulp near-ties, tiny and huge coordinates (the scan takes
// over), a NaN vertex (likewise), and after clear().
TEST(RrtFrontierDetector, VertexIndexFindsTheScansVertex) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 120; ++trial) {
    const double scale = trial % 10 == 7 ? 1e-155 : trial % 10 == 8 ? 1e150 : 1.0;
    const bool lattice = trial % 3 == 1;
    std::uniform_real_distribution<double> U(-12.0, 12.0), far(-200.0, 200.0);
    std::uniform_int_distribution<int> L(-20, 20);
    RrtVertexIndex index(0.5);
    std::vector<Point2D> tree;
    const int n = 1 + (trial * 37) % 2500;
    for (int i = 0; i < n; ++i) {
      Point2D v = lattice ? Point2D{0.25 * L(rng), 0.25 * L(rng)} : Point2D{scale * U(rng), scale * U(rng)};
      if (i > 0 && i % 17 == 0) v = tree[static_cast<std::size_t>(i) / 2];                      // a duplicate
      if (i > 0 && i % 23 == 0) v = {std::nextafter(tree[0].x, 1e300), tree[0].y};               // one ulp off
      if (trial == 9 && i == n / 2) v = {std::nan(""), 1.0};                                     // not finite
      tree.push_back(v);
      index.add(v, tree.size() - 1);
      if (i % 7 == 0 || i == n - 1) {
        for (int q = 0; q < 6; ++q) {
          const Point2D p = q == 0   ? Point2D{scale * far(rng), scale * far(rng)}
                            : lattice ? Point2D{0.125 * L(rng), 0.125 * L(rng)}
                                      : Point2D{scale * U(rng), scale * U(rng)};
          ASSERT_EQ(index.nearest(tree, p), RrtFrontierDetector::nearestVertex(tree, p))
              << "trial " << trial << ", " << tree.size() << " vertices, query (" << p.x << ", " << p.y << ")";
        }
      }
    }
    index.clear();
    tree.assign(1, {0.3, -0.2});
    index.add(tree[0], 0);
    EXPECT_EQ(index.nearest(tree, {5, 5}), 0u);
  }
}

TEST(RrtFrontierDetector, WallsStopTheTreesAndSteerCapsTheStep) {
  GridMap m = halfKnown();
  for (int y = 0; y < 40; ++y) m.set(29, y, 100);  // a wall seals the unknown half off
  ExplorationContext ctx;
  ctx.robots = {robot("robot_0", 1.0, 2.0)};
  ctx.merged_map = &m;
  auto d = makePlugin<RrtFrontierDetector>("acslam::FrontierDetector", "acslam::RrtFrontierDetector",
                                           {{"iterations", int64_t{500}}});
  EXPECT_TRUE(d->detect(ctx).empty());
  EXPECT_GT(d->globalTreeSize("robot_0"), 50u);  // the tree filled the known half
  Point2D reached;
  EXPECT_EQ(d->march(m, {2.5, 2.0}, {3.5, 2.0}, &reached), RrtFrontierDetector::March::Obstacle);
  EXPECT_LT(reached.x, 3.0);
  const Point2D s = RrtFrontierDetector::steer({0, 0}, {3, 4}, 1.0);
  EXPECT_NEAR(s.x, 0.6, 1e-12);
  EXPECT_NEAR(s.y, 0.8, 1e-12);
  EXPECT_NEAR(RrtFrontierDetector::steer({0, 0}, {0.3, 0.4}, 1.0).x, 0.3, 1e-12);
}

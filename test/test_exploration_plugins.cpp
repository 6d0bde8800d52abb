// The exploration plugins on hand-computed cases: map measures (entropy, unknown fractions),
// the IoU filter (algorithm 2), merge points (RAD / PER_UNK loop), the choose-goals reward
// update, the path-entropy utility, the re-localization trigger, and the OMPL planner.
// Plugins are used directly (no pluginlib) with their declared defaults.
#include <cmath>
#include <limits>

#include <random>

#include <opencv2/imgproc.hpp>

#include "acslam/clearance.h"
#include "acslam/errors.h"
#include "acslam/exploration/laser_layer.h"
#include "acslam/exploration/map_measures.h"
#include "acslam/map_io.h"
#include "acslam/plugins/allocators.h"
#include "acslam/plugins/exploration_filters.h"
#include "acslam/plugins/ompl_planner.h"
#include "acslam/plugins/relocalization.h"
#include "acslam/plugins/utilities.h"
#include "test_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

template <class T>
std::unique_ptr<T> make(const std::string& base, const std::string& type,
                        const std::vector<std::pair<std::string, ParamValue>>& overrides = {}) {
  return makePlugin<T>(base, type, overrides);
}

Frontier pointFrontier(double x, double y, const std::string& source = "own") {
  Frontier f;
  f.point = f.centroid = {x, y};
  f.size = 1;
  f.source = source;
  return f;
}

ExplorationContext oneRobot(const Pose2D& pose, const GridMap* merged) {
  ExplorationContext c;
  RobotState r;
  r.name = "robot_0";
  r.pose = pose;
  c.robots.push_back(r);
  c.merged_map = merged;
  return c;
}

GoalCandidate candidate(double x, double y, double u) {
  GoalCandidate c;
  c.frontier = pointFrontier(x, y);
  c.reachable = true;
  c.utility = u;
  return c;
}

}  // namespace

// --- map measures --------------------------------------------------------------------------

TEST(MapMeasures, BinaryEntropyOfTheAuthorsProbabilities) {
  EXPECT_NEAR(binaryEntropy(kEntropyPUnknown), 0.4690, 1e-4);
  EXPECT_NEAR(binaryEntropy(kEntropyPKnown), 0.9928, 1e-4);
  EXPECT_DOUBLE_EQ(binaryEntropy(0.0), 0.0);
  EXPECT_DOUBLE_EQ(binaryEntropy(1.0), 0.0);
}

TEST(MapMeasures, FourConnectedWalkVisitsOnePlusDxPlusDyCells) {
  const auto cells = walkCells({0, 0}, {5, -3});
  ASSERT_EQ(cells.size(), 9u);
  EXPECT_EQ(cells.front(), (Cell{0, 0}));
  EXPECT_EQ(cells.back(), (Cell{5, -3}));
  for (std::size_t i = 1; i < cells.size(); ++i)
    EXPECT_EQ(std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y), 1);
}

TEST(MapMeasures, RayEntropyOnKnownAndUnknownHalves) {
  // 10 x 1 cells at 0.1 m: 4 free cells, then 6 unknown
  const GridMap m = gridFromAscii({"....??????"});
  const PathEntropy e = rayEntropy(m, {0.05, 0.05}, {0.95, 0.05});
  EXPECT_EQ(e.cells, 10);
  EXPECT_NEAR(e.mean_entropy, (4 * 0.992774 + 6 * 0.468996) / 10, 1e-5);
  EXPECT_NEAR(e.length, 0.9, 1e-12);
  // along a two-segment path the shared corner cell is counted once
  const Path p = {{0.05, 0.05, 0}, {0.45, 0.05, 0}, {0.95, 0.05, 0}};
  const PathEntropy pe = pathEntropy(m, p);
  EXPECT_EQ(pe.cells, 10);
  EXPECT_NEAR(pe.mean_entropy, e.mean_entropy, 1e-12);
}

TEST(MapMeasures, UnknownPercentInTheSquareWindow) {
  // 5 x 5 cells, left two columns unknown: the 3 x 3 window (radius 0.1 m) at the centre has
  // 3 unknown of 9 cells; at a corner only in-bounds cells count.
  const GridMap m = gridFromAscii({"??...", "??...", "??...", "??...", "??..."});
  EXPECT_NEAR(unknownPercentSquare(m, {0.25, 0.25}, 0.1), 100.0 * 3 / 9, 1e-9);
  EXPECT_NEAR(unknownPercentSquare(m, {0.05, 0.05}, 0.1), 100.0, 1e-9);
  EXPECT_NEAR(unknownPercentSquare(m, {0.45, 0.45}, 0.1), 0.0, 1e-9);
  // itself, up, down, right, and left outside the map (counted as unknown)
  EXPECT_NEAR(unknownAreaDisc(m, {0.05, 0.25}, 0.1), 5 * 0.01, 1e-9);
  EXPECT_NEAR(unknownAreaDisc(m, {0.45, 0.25}, 0.1), 1 * 0.01, 1e-9);  // only the right one, outside
}

// --- IoU frontier filter (algorithm 2) -------------------------------------------------------

TEST(IouFrontierFilter, KeepsOwnPointsFarFromIouPoints) {
  const auto kept = IouFrontierFilter::frontFil({pointFrontier(0, 0)}, {pointFrontier(3, 0, "iou")}, 1.0);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].source, "own");
  EXPECT_EQ(kept[1].source, "iou");
}

TEST(IouFrontierFilter, DropsIouPointsTooCloseToOwnOnes) {
  const auto kept = IouFrontierFilter::frontFil({pointFrontier(0, 0)}, {pointFrontier(0.6, 0.6, "iou")}, 1.0);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].source, "own");
}

TEST(IouFrontierFilter, DeduplicatesOwnPointsAndKeepsTheFirst) {
  // 0.99 m apart: too close; 1.0 m apart: kept (dist < DIST_THRESH drops)
  const auto kept = IouFrontierFilter::frontFil({pointFrontier(0, 0), pointFrontier(0.99, 0), pointFrontier(0, 1.0)}, {}, 1.0);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(kept[1].point.y, 1.0);
}

TEST(IouFrontierFilter, WithoutAnIouMapOnlyOwnPointsPass) {
  auto f = make<IouFrontierFilter>("acslam::FrontierFilter", "acslam::IouFrontierFilter");
  ExplorationContext c = oneRobot({}, nullptr);
  const auto out = f->filter(c, {pointFrontier(0, 0), pointFrontier(5, 5)});
  EXPECT_EQ(out.size(), 2u);
}

TEST(IouFrontierFilter, AddsFrontiersDetectedOnTheIouMap) {
  // IoU map: a free room whose right half is unknown -> one frontier along the border
  std::vector<std::string> rows;
  for (int r = 0; r < 30; ++r) rows.push_back(r == 0 || r == 29 ? std::string(40, '#') : "#" + std::string(19, '.') + std::string(20, '?'));
  const GridMap iou = gridFromAscii(rows);
  auto f = make<IouFrontierFilter>("acslam::FrontierFilter", "acslam::IouFrontierFilter");
  ExplorationContext c = oneRobot({}, nullptr);
  c.iou_map = &iou;
  const auto out = f->filter(c, {pointFrontier(-10, -10)});
  ASSERT_GE(out.size(), 2u);
  EXPECT_EQ(out[0].source, "own");
  EXPECT_EQ(out[1].source, "IouFrontierFilter");  // the filter's id
  EXPECT_NEAR(out[1].point.x, 1.95, 0.15);  // the free/unknown border at x = 2.0 m
}

// --- merge points ---------------------------------------------------------------------------

namespace {
// 60 x 20 cells at 0.1 m: columns 0-29 free, 30-59 unknown.
GridMap halfKnown() {
  std::vector<std::string> rows(20, std::string(30, '.') + std::string(30, '?'));
  return gridFromAscii(rows);
}
}  // namespace

TEST(MergePointsFilter, KeepsPointsWithEnoughUnknownAround) {
  const GridMap m = halfKnown();
  auto f = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter",
                                   {{"rad", 0.5}, {"per_unk", 40.0}});
  // window 11 x 11 cells: at x = 2.95 (column 29) 5 of 11 columns are unknown (45 %), at x = 2.55
  // (column 25) 1 of 11 (9 %), at x = 0.55 none
  const auto out = f->select(m, {pointFrontier(2.95, 1.05), pointFrontier(2.55, 1.05), pointFrontier(0.55, 1.05)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].point.x, 2.95);
}

TEST(MergePointsFilter, RemovesDuplicatesInOneCell) {
  const GridMap m = halfKnown();
  auto f = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter", {{"per_unk", 10.0}});
  const auto out = f->select(m, {pointFrontier(2.95, 1.05), pointFrontier(2.96, 1.04)});
  EXPECT_EQ(out.size(), 1u);
}

TEST(MergePointsFilter, GrowsTheWindowWhileMoreThanMaxPtsRemain) {
  const GridMap m = halfKnown();
  auto f = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter",
                                   {{"rad", 0.3}, {"per_unk", 30.0}, {"max_pts", 2}, {"rad_step", 0.2}});
  // points on the border column 29 at rows 3, 6, 9, 12, 15 all pass with R = 0.3 (3 of 7
  // columns unknown = 43 %); growing R lowers the share for points near the top and bottom
  // edges less than... all stay equal in x, so the share depends on the window clipping:
  // rows near the map edge lose in-bounds cells symmetrically, keeping 43-45 %.
  Frontiers in;
  for (int r : {3, 6, 9, 12, 15}) in.push_back(pointFrontier(2.95, r * 0.1 + 0.05));
  double R = 0;
  const auto out = f->select(m, in, &R);
  EXPECT_EQ(out.size(), 2u);              // truncated to max_pts after the steps
  EXPECT_NEAR(R, 0.3 + 8 * 0.2, 1e-9);    // every one of the 8 steps was taken
}

TEST(MergePointsFilter, TighteningDropsPointsThatLoseUnknownShare) {
  // a point 0.4 m left of the border: R = 0.5 (11 columns) sees 1 unknown column (9 %), R = 1.0
  // (21 columns) sees 6 (29 %); a point on the border keeps about 48 %. per_unk 25 % and
  // max_pts 1: at R = 0.5 only the border point passes -> result after no growth.
  const GridMap m = halfKnown();
  auto f = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter",
                                   {{"rad", 0.5}, {"per_unk", 25.0}, {"max_pts", 1}});
  double R = 0;
  const auto out = f->select(m, {pointFrontier(2.55, 1.05), pointFrontier(2.95, 1.05)}, &R);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].point.x, 2.95);
  EXPECT_DOUBLE_EQ(R, 0.5);
}

TEST(MergePointsFilter, NeverEmptyKeepsTheBestPointAndMinPtsRefills) {
  const GridMap m = halfKnown();
  auto strict = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter", {{"per_unk", 99.0}});
  const auto out = strict->select(m, {pointFrontier(2.55, 1.05), pointFrontier(2.95, 1.05)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].point.x, 2.95);
  auto none = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter",
                                      {{"per_unk", 99.0}, {"never_empty", false}});
  EXPECT_TRUE(none->select(m, {pointFrontier(2.55, 1.05)}).empty());
  auto refill = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter",
                                        {{"per_unk", 99.0}, {"min_pts", 2}});
  EXPECT_EQ(refill->select(m, {pointFrontier(2.55, 1.05), pointFrontier(2.95, 1.05), pointFrontier(0.5, 1.05)}).size(), 2u);
}

TEST(MergePointsFilter, MinPtsAboveMaxPtsIsRejected) {
  EXPECT_THROW(make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter", {{"min_pts", 6}}),
               PluginError);
}

// --- choose goals ---------------------------------------------------------------------------

TEST(RewardMatrixAllocator, FirstRequestTakesTheArgmax) {
  auto a = make<RewardMatrixAllocator>("acslam::GoalAllocator", "acslam::RewardMatrixAllocator");
  const auto out = a->allocate({}, {{candidate(0, 0, 1.0), candidate(5, 0, 3.0)}});
  ASSERT_TRUE(out[0].goal);
  EXPECT_DOUBLE_EQ(out[0].goal->x, 5.0);
  EXPECT_DOUBLE_EQ(out[0].utility, 3.0);
}

TEST(RewardMatrixAllocator, RewardUpdateAgainstIssuedGoals) {
  auto a = make<RewardMatrixAllocator>("acslam::GoalAllocator", "acslam::RewardMatrixAllocator");
  a->allocate({}, {{candidate(0, 0, 4.0)}});  // issues (0, 0)
  // K = max U / |C| = 4 / 1. (0.5, 0): within DIST_THRESH 1 m -> -inf. (2, 0): 4 - 4/4 = 3.
  // (4, 0): 3.5 - 4/16 = 3.25 -> the argmax, although it started lower than (2, 0).
  const std::vector<GoalCandidate> c = {candidate(0.5, 0, 4.0), candidate(2, 0, 4.0), candidate(4, 0, 3.5)};
  const auto u = a->updatedUtilities(c);
  EXPECT_TRUE(std::isinf(u[0]) && u[0] < 0);
  EXPECT_DOUBLE_EQ(u[1], 3.0);
  EXPECT_DOUBLE_EQ(u[2], 3.25);
  const auto out = a->allocate({}, {c});
  ASSERT_TRUE(out[0].goal);
  EXPECT_DOUBLE_EQ(out[0].goal->x, 4.0);
  EXPECT_EQ(a->issued().size(), 2u);
}

TEST(RewardMatrixAllocator, RequestsOfOneCycleSeeEachOthersGoals) {
  auto a = make<RewardMatrixAllocator>("acslam::GoalAllocator", "acslam::RewardMatrixAllocator");
  // both robots like (3, 0) best; robot 1 is served after robot 0 and must take another
  const std::vector<GoalCandidate> c = {candidate(3, 0, 5.0), candidate(-3, 0, 1.0)};
  const auto out = a->allocate({}, {c, c});
  ASSERT_TRUE(out[0].goal && out[1].goal);
  EXPECT_DOUBLE_EQ(out[0].goal->x, 3.0);
  EXPECT_DOUBLE_EQ(out[1].goal->x, -3.0);
}

TEST(RewardMatrixAllocator, SquaredDistanceAsTheAuthorsCode) {
  auto a = make<RewardMatrixAllocator>("acslam::GoalAllocator", "acslam::RewardMatrixAllocator",
                                       {{"dist_thresh", 5.0}, {"squared_distance", true}});
  a->allocate({}, {{candidate(0, 0, 1.0)}});
  const auto u = a->updatedUtilities({candidate(2.2, 0, 1.0), candidate(2.3, 0, 1.0)});
  EXPECT_TRUE(std::isinf(u[0]));   // 4.84 < 5
  EXPECT_FALSE(std::isinf(u[1]));  // 5.29 >= 5
}

TEST(GreedyAllocator, EachRobotTakesItsOwnBest) {
  auto a = make<GreedyAllocator>("acslam::GoalAllocator", "acslam::GreedyAllocator");
  const std::vector<GoalCandidate> c = {candidate(3, 0, 5.0), candidate(-3, 0, 1.0)};
  const auto out = a->allocate({}, {c, c, {}});
  EXPECT_DOUBLE_EQ(out[0].goal->x, 3.0);
  EXPECT_DOUBLE_EQ(out[1].goal->x, 3.0);
  EXPECT_FALSE(out[2].goal);
}

// --- path entropy utility -------------------------------------------------------------------

TEST(PathEntropyUtility, EtaIsTenToTheNumberOfIntegerDigits) {
  EXPECT_DOUBLE_EQ(PathEntropyUtility::etaFor(0.0), 10.0);
  EXPECT_DOUBLE_EQ(PathEntropyUtility::etaFor(0.7), 10.0);
  EXPECT_DOUBLE_EQ(PathEntropyUtility::etaFor(1.0), 10.0);
  EXPECT_DOUBLE_EQ(PathEntropyUtility::etaFor(9.99), 10.0);
  EXPECT_DOUBLE_EQ(PathEntropyUtility::etaFor(12.3), 100.0);
  EXPECT_DOUBLE_EQ(PathEntropyUtility::etaFor(123.0), 1000.0);
}

TEST(PathEntropyUtility, ScoresAKnownPath) {
  const GridMap m = gridFromAscii({"....??????"});
  auto u = make<PathEntropyUtility>("acslam::UtilityFunction", "acslam::PathEntropyUtility");
  ExplorationContext c = oneRobot({0.05, 0.05, 0}, &m);
  std::vector<GoalCandidate> cands = {candidate(0.95, 0.05, 0)};
  cands[0].path = {{0.05, 0.05, 0}, {0.95, 0.05, 0}};
  u->score(c, cands);
  const double hbar = (4 * 0.992774 + 6 * 0.468996) / 10;
  EXPECT_NEAR(cands[0].utility, 10.0 * (1 - hbar) + std::exp(-0.9), 1e-5);
  // a fully known path of the same length scores lower: exploration prefers unknown rays
  const GridMap known = gridFromAscii({".........."});
  ExplorationContext ck = oneRobot({0.05, 0.05, 0}, &known);
  std::vector<GoalCandidate> ck_c = cands;
  u->score(ck, ck_c);
  EXPECT_LT(ck_c[0].utility, cands[0].utility);
}

// --- re-localization (algorithm 3) ----------------------------------------------------------

namespace {
struct RelocFixture {
  GridMap map = gridFromAscii(std::vector<std::string>(50, std::string(50, '.')));
  ExplorationContext ctx;
  RelocFixture() {
    ctx = oneRobot({2.5, 2.5, 0}, &map);
    ctx.saved_goals = {{0.5, 0.5}, {4.5, 4.5}};
    ctx.robots[0].slam_state = SlamState::Ok;
  }
};
}  // namespace

TEST(SavedGoalEntropyPolicy, LostTriggersAGoalToASavedGoal) {
  RelocFixture f;
  // unknown band on the ray to (4.5, 4.5): its 1 - H-bar is the larger
  for (int x = 30; x < 40; ++x)
    for (int y = 30; y < 40; ++y) f.map.set(x, y, -1);
  auto p = make<SavedGoalEntropyPolicy>("acslam::RelocalizationPolicy", "acslam::SavedGoalEntropyPolicy");
  f.ctx.robots[0].slam_state = SlamState::Lost;
  const auto d = p->decide(f.ctx);
  ASSERT_EQ(d.action, RelocalizationDecision::Action::GoTo);
  EXPECT_DOUBLE_EQ(d.target.x, 4.5);
  EXPECT_EQ(d.reason, "LOST");
}

TEST(SavedGoalEntropyPolicy, DoptBelowAndAboveDmax) {
  RelocFixture f;
  auto p = make<SavedGoalEntropyPolicy>("acslam::RelocalizationPolicy", "acslam::SavedGoalEntropyPolicy");
  f.ctx.robots[0].dopt = 2e-4;  // the first value: the reference, ratio 1
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::None);
  f.ctx.robots[0].dopt = 2.9e-4;  // ratio 1.45 <= 1.5
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::None);
  f.ctx.robots[0].dopt = 3.1e-4;  // ratio 1.55 > 1.5
  const auto d = p->decide(f.ctx);
  EXPECT_EQ(d.action, RelocalizationDecision::Action::GoTo);
  EXPECT_NE(d.reason.find("D_MAX"), std::string::npos);
  // cooldown: the next cycle does not trigger again
  f.ctx.time = 1.0;
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::None);
  f.ctx.time = 31.0;
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::GoTo);
}

// With a pose graph in the context the reference waits for reference_edges edges: the first
// edges (a turn on the spot at a close wall) are far more certain than the average ever is again.
TEST(SavedGoalEntropyPolicy, ReferenceWaitsForReferenceEdges) {
  RelocFixture f;
  PoseGraphView g;
  f.ctx.robots[0].pose_graph = &g;
  auto p = make<SavedGoalEntropyPolicy>("acslam::RelocalizationPolicy", "acslam::SavedGoalEntropyPolicy",
                                        {{"reference_edges", 5}});
  g.edges.resize(4);
  f.ctx.robots[0].dopt = 1e-6;  // 4 edges: no reference yet, no D-opt trigger
  EXPECT_EQ(p->scaledDopt(f.ctx), 0.0);
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::None);
  g.edges.resize(5);
  f.ctx.robots[0].dopt = 2e-4;  // the reference
  EXPECT_DOUBLE_EQ(p->scaledDopt(f.ctx), 1.0);
  f.ctx.robots[0].dopt = 2.9e-4;
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::None);
  f.ctx.robots[0].dopt = 3.1e-4;
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::GoTo);
  // a LOST robot triggers before the reference exists
  RelocFixture l;
  PoseGraphView empty;
  l.ctx.robots[0].pose_graph = &empty;
  l.ctx.robots[0].slam_state = SlamState::Lost;
  auto q = make<SavedGoalEntropyPolicy>("acslam::RelocalizationPolicy", "acslam::SavedGoalEntropyPolicy");
  EXPECT_EQ(q->decide(l.ctx).action, RelocalizationDecision::Action::GoTo);
}

TEST(SavedGoalEntropyPolicy, AbsoluteScaleAndSavedGoalMinimum) {
  RelocFixture f;
  auto p = make<SavedGoalEntropyPolicy>("acslam::RelocalizationPolicy", "acslam::SavedGoalEntropyPolicy",
                                        {{"dopt_reference", std::string("absolute")}, {"min_saved_goals", 3}});
  f.ctx.robots[0].dopt = 2.0;
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::None);  // 2 saved goals < 3
  f.ctx.saved_goals.push_back({1.0, 4.0});
  EXPECT_EQ(p->decide(f.ctx).action, RelocalizationDecision::Action::GoTo);
  // saved goals under the robot are not eligible
  RelocFixture g;
  g.ctx.saved_goals = {{2.6, 2.5}};
  g.ctx.robots[0].slam_state = SlamState::Lost;
  auto q = make<SavedGoalEntropyPolicy>("acslam::RelocalizationPolicy", "acslam::SavedGoalEntropyPolicy");
  EXPECT_EQ(q->decide(g.ctx).action, RelocalizationDecision::Action::None);
}

// --- OMPL planner ---------------------------------------------------------------------------

namespace {
// 6 x 4 m room at 0.05 m with a wall from x = 3 m, y = 0 to 3 m: the path must go round it
GridMap wallRoom() {
  GridMap m(120, 80, 0.05, {0, 0, 0}, 0);
  for (int x = 0; x < 120; ++x) m.set(x, 0, 100), m.set(x, 79, 100);
  for (int y = 0; y < 80; ++y) m.set(0, y, 100), m.set(119, y, 100);
  for (int y = 0; y < 60; ++y) m.set(60, y, 100), m.set(61, y, 100);
  return m;
}
}  // namespace

TEST(OmplPlanner, PlansRoundAWallWithClearance) {
  const GridMap m = wallRoom();
  auto p = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner");
  const PlanResult r = p->plan(m, {1.0, 1.0, 0}, {5.0, 1.0, 0});
  ASSERT_EQ(r.status, PlanStatus::Solved) << toString(r.status);
  EXPECT_GT(r.length, 2 * std::hypot(2.0, 2.0) - 0.01);  // over the wall's end at y = 3 m
  EXPECT_NEAR(r.path.front().x, 1.0, 1e-9);
  EXPECT_NEAR(r.path.back().x, 5.0, 0.05);
  // every segment keeps the 0.2 m inflation from the wall [3.0, 3.1] x [0, 3.0] (less a cell of
  // discretisation: validity is checked at cell centres)
  double closest = 1e9;
  for (std::size_t k = 1; k < r.path.size(); ++k)
    for (double s = 0; s <= 1.0; s += 0.005) {
      const double x = r.path[k - 1].x + s * (r.path[k].x - r.path[k - 1].x);
      const double y = r.path[k - 1].y + s * (r.path[k].y - r.path[k - 1].y);
      const double dx = std::max({3.0 - x, 0.0, x - 3.1}), dy = std::max(0.0, y - 3.0);
      closest = std::min(closest, std::hypot(dx, dy));
    }
  EXPECT_GT(closest, 0.2 - 0.05);
}

TEST(OmplPlanner, RrtStarSolvesWithinAnIterationBudget) {
  const GridMap m = wallRoom();
  auto a = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner", {{"planner", std::string("rrtstar")},
                                                                          {"max_iterations", 300}, {"time_limit", 10.0}});
  const PlanResult r = a->plan(m, {1.0, 1.0, 0}, {5.0, 1.0, 0});
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r.path.size(), 2u);
}

TEST(OmplPlanner, InvalidGoalAndUnknownSpace) {
  GridMap m = wallRoom();
  auto p = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner");
  // a goal inside the wall is moved to the nearest valid cell (0.5 m search), or rejected
  const PlanResult moved = p->plan(m, {1.0, 1.0, 0}, {3.02, 1.0, 0});
  ASSERT_TRUE(moved.ok());
  EXPECT_LT(moved.path.back().x, 2.8 + 0.03);
  auto strict = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner", {{"goal_search_radius", 0.0}});
  EXPECT_EQ(strict->plan(m, {1.0, 1.0, 0}, {3.02, 1.0, 0}).status, PlanStatus::InvalidGoal);
  // a start on the wall's face is moved to the nearest valid cell
  EXPECT_TRUE(p->plan(m, {2.9, 1.0, 0}, {1.0, 1.0, 0}).ok());
  // unknown right half: traversable by default (as navfn), not with allow_unknown false
  for (int y = 1; y < 79; ++y)
    for (int x = 62; x < 119; ++x) m.set(x, y, -1);
  EXPECT_TRUE(p->plan(m, {1.0, 1.0, 0}, {5.0, 1.0, 0}).ok());
  auto u = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner", {{"allow_unknown", false}});
  EXPECT_FALSE(u->plan(m, {1.0, 1.0, 0}, {5.0, 1.0, 0}).ok());
}

TEST(OmplPlanner, SingleCellSpeckleIsNotAnObstacle) {
  GridMap m(60, 20, 0.05, {0, 0, 0}, 0);
  for (int y = 0; y < 20; ++y) m.set(30, y, 100);  // a full wall across the room ...
  auto p = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner");
  EXPECT_FALSE(p->plan(m, {0.5, 0.5, 0}, {2.5, 0.5, 0}).ok());
  GridMap dots(60, 20, 0.05, {0, 0, 0}, 0);
  for (int y = 0; y < 20; y += 2) dots.set(30, y, 100);  // ... and isolated dots of noise
  EXPECT_TRUE(p->plan(dots, {0.5, 0.5, 0}, {2.5, 0.5, 0}).ok());
  auto strict = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner", {{"obstacle_min_neighbours", 0}});
  EXPECT_FALSE(strict->plan(dots, {0.5, 0.5, 0}, {2.5, 0.5, 0}).ok());
}

namespace {
// clearOfObstacles against what it replaces: cv::distanceTransform (L2, precise) > radius
void expectClearanceAsOpenCv(const cv::Mat& obstacle, float radius, const std::string& what) {
  cv::Mat inverted = cv::Mat(obstacle.rows, obstacle.cols, CV_8U, cv::Scalar(255));
  inverted.setTo(0, obstacle);
  cv::Mat dist;
  cv::distanceTransform(inverted, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<std::uint8_t> clear;
  const cv::Mat o = obstacle.isContinuous() ? obstacle : obstacle.clone();
  clearOfObstacles(o.ptr<std::uint8_t>(), o.cols, o.rows, radius, &clear);
  ASSERT_EQ(clear.size(), o.total()) << what;
  int wrong = 0, first_x = -1, first_y = -1;
  for (int y = 0; y < o.rows; ++y)
    for (int x = 0; x < o.cols; ++x)
      if ((clear[static_cast<std::size_t>(y) * o.cols + x] != 0) != (dist.at<float>(y, x) > radius)) {
        if (wrong++ == 0) first_x = x, first_y = y;
      }
  EXPECT_EQ(wrong, 0) << what << " radius " << radius << ": first at (" << first_x << ", " << first_y << ")";
}
}  // namespace

// rasterizeScan against the executor's per-beam loop as it was (d += step per point, each
// point located with GridMap::worldToCell): random layers (resolutions 0.05 / 0.1 / 0.07 m,
// rotated origins too), poses inside and outside, scans with returns, no returns (inf, NaN),
// negative and over-range values, and poses and beams on cell borders (integral quotients,
// the scalar path of the four-at-a-time one). Every cell of the layer must be the same.
TEST(LaserLayer, RasterizeScanIsThePerBeamLoop) {
  auto reference = [](GridMap* layer, const Pose2D& pose, const RangeScan& scan, double range, double step) {
    const double res = layer->resolution();
    for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
      const double r = scan.ranges[k];
      const bool hit = std::isfinite(r) && r <= scan.range_max && r <= range;
      const double clear_to = hit ? r - res : std::min(range, scan.range_max);
      const double a = pose.yaw + scan.angle_min + static_cast<double>(k) * scan.angle_increment;
      const double c = std::cos(a), sn = std::sin(a);
      Cell cell;
      for (double d = 0.0; d < clear_to; d += step)
        if (layer->worldToCell({pose.x + d * c, pose.y + d * sn}, &cell)) layer->set(cell, 0);
      if (hit && layer->worldToCell({pose.x + r * c, pose.y + r * sn}, &cell)) layer->set(cell, 1);
    }
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> scratch;
  int differing_from_blank = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double res = trial % 3 == 0 ? 0.05 : trial % 3 == 1 ? 0.1 : 0.07;
    const int w = 20 + static_cast<int>(rng() % 120), h = 20 + static_cast<int>(rng() % 120);
    const double yaw = trial % 5 == 4 ? u(rng) * 6.28 - 3.14 : 0.0;
    const bool on_borders = trial % 4 == 1;
    const Pose2D origin{on_borders ? -2.0 : -u(rng) * w * res, on_borders ? -1.5 : -u(rng) * h * res, yaw};
    GridMap a(w, h, res, origin, -1);
    GridMap b = a;
    Pose2D pose{(u(rng) - 0.5) * w * res * 1.4, (u(rng) - 0.5) * h * res * 1.4, u(rng) * 6.28 - 3.14};
    RangeScan scan;
    scan.range_max = trial % 7 == 0 ? 1.0 : 6.0;
    const int beams = 1 + static_cast<int>(rng() % 360);
    scan.angle_min = -M_PI;
    scan.angle_increment = 2 * M_PI / beams;
    if (on_borders) {  // on a cell corner, beams along the axes and diagonals
      pose = {0.0, 0.0, 0.0};
      scan.angle_min = 0.0;
      scan.angle_increment = M_PI / 4;
    }
    for (int k = 0; k < beams; ++k) {
      const unsigned t = static_cast<unsigned>(rng() % 10);
      scan.ranges.push_back(t < 6 ? static_cast<float>(u(rng) * 7.0)
                            : t == 6 ? std::numeric_limits<float>::infinity()
                            : t == 7 ? std::numeric_limits<float>::quiet_NaN()
                            : t == 8 ? -0.5f : static_cast<float>(res * static_cast<int>(rng() % 40)));
    }
    const double range = trial % 6 == 0 ? 5.0 : 2.5;
    const double step = 0.5 * res;
    reference(&a, pose, scan, range, step);
    rasterizeScan(&b, pose, scan, range, step, 0, 1, &scratch);
    ASSERT_EQ(a.data(), b.data()) << "trial " << trial;
    differing_from_blank += a.countUnknown() < a.size();
  }
  EXPECT_GT(differing_from_blank, 200);
  // Poses whose x (or y) floors differently by the inverse's product and by the division (the
  // scalar path's case): the first point of the beam away from it is the robot's own cell.
  const GridMap::Locator at = GridMap(10, 10, 0.05).locator();
  int found = 0;
  for (int m = 1; m < 4000 && found < 6; ++m)
    for (int ulps = -2; ulps <= 2 && found < 6; ++ulps) {
      double v = m * 0.05;
      for (int k = 0; k < std::abs(ulps); ++k) v = std::nextafter(v, ulps < 0 ? -1e9 : 1e9);
      if (std::floor(v * at.inv_resolution) == std::floor(v / at.resolution)) continue;
      ++found;
      for (const bool along_y : {false, true}) {
        const Pose2D origin{along_y ? -1.0 : 0.0, along_y ? 0.0 : -1.0, 0.0};
        GridMap a(static_cast<int>(v / 0.05) + 200, static_cast<int>(v / 0.05) + 200, 0.05, origin, -1);
        GridMap b = a;
        const Pose2D pose{along_y ? 0.0 : v, along_y ? v : 0.0, 0.0};
        RangeScan scan;
        scan.range_max = 6.0;
        scan.angle_min = along_y ? M_PI / 2 : 0.0;
        scan.angle_increment = 0.1;
        scan.ranges = {std::numeric_limits<float>::infinity()};
        reference(&a, pose, scan, 2.5, 0.025);
        rasterizeScan(&b, pose, scan, 2.5, 0.025, 0, 1, &scratch);
        ASSERT_EQ(a.data(), b.data()) << "x " << v << (along_y ? " (as y)" : "");
      }
    }
  EXPECT_EQ(found, 6);
}

TEST(Clearance, AsOpenCvsPreciseDistanceTransform) {
  std::mt19937 rng(7);
  const float radii[] = {0.0f, 0.5f, 1.0f, 1.41421356f, 1.5f, 2.0f, 2.2360679f, 3.0f, 3.9999f, 4.0f, 4.0001f, 4.5f, 7.3f, 40.0f};
  for (const double density : {0.0005, 0.01, 0.05, 0.3}) {
    for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(64, 48), cv::Size(201, 99)}) {
      cv::Mat o(size, CV_8U, cv::Scalar(0));
      std::bernoulli_distribution hit(density);
      for (int y = 0; y < o.rows; ++y)
        for (int x = 0; x < o.cols; ++x) o.at<std::uint8_t>(y, x) = hit(rng) ? 1 : 0;
      for (const float r : radii)
        expectClearanceAsOpenCv(o, r, "random " + std::to_string(density) + " " + std::to_string(size.width) + "x" +
                                          std::to_string(size.height));
    }
  }
  // no obstacle at all: everything clear; obstacles everywhere: nothing
  expectClearanceAsOpenCv(cv::Mat(30, 20, CV_8U, cv::Scalar(0)), 4.0f, "empty");
  expectClearanceAsOpenCv(cv::Mat(30, 20, CV_8U, cv::Scalar(1)), 4.0f, "full");
  // a radius larger than the grid: one obstacle blocks every cell
  cv::Mat one(30, 20, CV_8U, cv::Scalar(0));
  one.at<std::uint8_t>(29, 19) = 1;
  expectClearanceAsOpenCv(one, 1000.0f, "one obstacle, radius beyond the grid");
  // the occupied cells of the shared maps, at the planner's default 0.2 m over 0.05 m cells
  for (const std::string& path : {houseMap(), warehouseMap()}) {
    const GridMap m = loadMap(path);
    cv::Mat o(m.height(), m.width(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < m.height(); ++y)
      for (int x = 0; x < m.width(); ++x) o.at<std::uint8_t>(y, x) = m.at(x, y) >= 65 ? 1 : 0;
    for (const float r : {static_cast<float>(0.2 / m.resolution()), 2.5f, 6.0f}) expectClearanceAsOpenCv(o, r, path);
  }
  // a negative radius leaves everything clear (every distance is above it)
  std::vector<std::uint8_t> c;
  clearOfObstacles(one.ptr<std::uint8_t>(), one.cols, one.rows, -1.0f, &c);
  EXPECT_EQ(std::count(c.begin(), c.end(), 1), static_cast<long>(c.size()));
}

TEST(OmplPlanner, UnknownPlannerNameIsRejectedAtInitialize) {
  const PluginCatalog cat = packageCatalog();
  const auto* d = cat.find("acslam::PathPlanner", "acslam::OmplPlanner");
  ASSERT_NE(d, nullptr);
  // the declaration lists the accepted names; the config loader rejects others before loading
  bool found = false;
  for (const auto& s : d->params)
    if (s.name == "planner") found = !s.check(std::string("astar")).empty();
  EXPECT_TRUE(found);
}


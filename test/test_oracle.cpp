// The oracle bound (acslam/metrics/oracle.h): hand-made grids whose answer is known by hand
// (a corridor, one room seen from its corner, two robots splitting two symmetric wings, a
// sealed pocket), the invariants on the shipped worlds, and bad input.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "acslam/metrics/oracle.h"
#include "sim_helpers.h"

using namespace acslam;
using namespace acslam_test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A map of obstacles with a rectangle of free cells [x0, x1] x [y0, y1] (inclusive).
GridMap walled(int w, int h, double res, int x0, int y0, int x1, int y1) {
  GridMap m(w, h, res, {}, GridMap::kOccupied);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) m.set(x, y, GridMap::kFree);
  return m;
}

Pose2D atCell(const GridMap& m, int x, int y, double yaw) {
  const Point2D p = m.cellCenter(x, y);
  return {p.x, p.y, yaw};
}

// A one-cell-wide corridor along x at 0.1 m: `cells` free cells from x = 1, walls around.
GridMap corridor(int cells) { return walled(cells + 2, 3, 0.1, 1, 1, cells, 1); }

double polylineLength(const std::vector<Point2D>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += distance(p[i - 1], p[i]);
  return s;
}

// Checks that hold for every result: tours consistent with their times and paths, the chosen
// viewpoints and the start views see every coverable cell, and the bounds ordered.
void expectConsistent(const GridMap& truth, const std::vector<Pose2D>& starts, const OracleCamera& cam,
                      const OracleParams& p, const OracleResult& r) {
  ASSERT_EQ(r.tours.size(), starts.size());
  double makespan = 0;
  std::set<std::size_t> visited;
  for (const auto& t : r.tours) {
    ASSERT_EQ(t.stops.size(), t.arrival_s.size());
    for (std::size_t i = 1; i < t.arrival_s.size(); ++i) EXPECT_GE(t.arrival_s[i], t.arrival_s[i - 1]);
    EXPECT_DOUBLE_EQ(t.time_s, t.arrival_s.empty() ? 0.0 : t.arrival_s.back());
    EXPECT_NEAR(t.time_s, t.length_m / p.max_linear_speed + t.turn_rad / p.max_angular_speed, 1e-6);
    EXPECT_NEAR(polylineLength(t.path), t.length_m, 1e-6);
    makespan = std::max(makespan, t.time_s);
    for (std::size_t s : t.stops) EXPECT_TRUE(visited.insert(s).second) << "viewpoint " << s << " visited twice";
  }
  EXPECT_EQ(visited.size(), r.viewpoints.size());
  EXPECT_NEAR(r.t_oracle_s, makespan, 1e-9);
  EXPECT_LE(r.t_oracle90_s, r.t_oracle_s);
  EXPECT_LE(r.t_lower_bound_s, r.t_oracle_s);
  EXPECT_LE(r.t_lower_bound90_s, r.t_oracle90_s);
  EXPECT_LE(r.t_lower_bound90_s, r.t_lower_bound_s);
  EXPECT_EQ(r.coverable_cells + r.uncoverable.size(), r.free_cells);
  // how many views (start views and viewpoints) see each cell
  std::map<std::pair<int, int>, int> seen;
  for (std::size_t i = 0; i < starts.size(); ++i)
    for (const Cell& c : visibleFreeCells(truth, r.tours[i].start, cam, p.thresholds)) ++seen[{c.x, c.y}];
  for (const auto& v : r.viewpoints) {
    const std::vector<Cell> cells = visibleFreeCells(truth, v.pose, cam, p.thresholds);
    EXPECT_EQ(cells.size(), v.cells);
    for (const Cell& c : cells) ++seen[{c.x, c.y}];
  }
  EXPECT_EQ(seen.size(), r.coverable_cells);
  // no viewpoint is redundant: each sees a cell that no other view sees
  for (std::size_t i = 0; i < r.viewpoints.size(); ++i) {
    bool own = false;
    for (const Cell& c : visibleFreeCells(truth, r.viewpoints[i].pose, cam, p.thresholds)) own |= seen[{c.x, c.y}] == 1;
    EXPECT_TRUE(own) << "viewpoint " << i << " is redundant";
  }
  ASSERT_FALSE(r.coverage.empty());
  EXPECT_NEAR(r.coverage.back().seen_m2, r.coverable_m2, 1e-9);
}

}  // namespace

// 200 cells (20 m) of corridor, a camera looking along it that sees 20 cells (itself and 19
// ahead: max range 1.95 m), the robot at the west end facing east. The start sees cells 0..19;
// the other 180 need 9 views, at cells 20, 40, ..., 180 facing east: 18 m of driving, 36 s.
// 90 % (180 cells) is seen at the view of cell 160: 16 m, 32 s.
TEST(Oracle, CorridorNeedsOneViewPerCameraLength) {
  const GridMap m = corridor(200);
  const std::vector<Pose2D> starts = {atCell(m, 1, 1, 0.0)};
  const OracleCamera cam{90.0, 0.0, 1.95};
  OracleParams p;
  p.spacing = 0.1;
  p.headings = 2;
  p.robot_radius = 0.04;
  const OracleResult r = computeOracle(m, starts, cam, p);
  EXPECT_EQ(r.free_cells, 200u);
  EXPECT_EQ(r.reachable_cells, 200u);
  EXPECT_EQ(r.coverable_cells, 200u);
  EXPECT_EQ(r.seen_at_start_cells, 20u);
  ASSERT_EQ(r.viewpoints.size(), 9u);
  ASSERT_EQ(r.tours[0].stops.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    const auto& v = r.viewpoints[r.tours[0].stops[i]];
    EXPECT_EQ(v.cell.x, static_cast<int>(21 + 20 * i)) << i;
    EXPECT_NEAR(v.pose.yaw, 0.0, 1e-12);
    EXPECT_EQ(v.gain, 20u);
  }
  EXPECT_NEAR(r.tours[0].length_m, 18.0, 1e-9);
  EXPECT_NEAR(r.tours[0].turn_rad, 0.0, 1e-12);
  EXPECT_NEAR(r.t_oracle_s, 36.0, 1e-9);
  EXPECT_NEAR(r.t_oracle90_s, 32.0, 1e-9);
  // the farthest cell is 19.9 m away: 19.9 / 1.0824 - 1.95 - 0.2 m of driving at least
  EXPECT_NEAR(r.t_lower_bound_s, (19.9 / 1.0823922002923940 - 2.15) / 0.5, 1e-6);
  expectConsistent(m, starts, cam, p, r);
}

// A 2 x 2 m room; the robot stands in its south-west corner cell looking into the corner. The
// walls are nearer than the camera's min range there, so it sees nothing; turned by pi to 45
// degrees it sees the whole room: one viewpoint, no driving, T = pi / 1.5 s.
TEST(Oracle, RoomSeenFromItsCornerAfterATurn) {
  const GridMap m = walled(42, 42, 0.05, 1, 1, 40, 40);
  const std::vector<Pose2D> starts = {atCell(m, 1, 1, -0.75 * kPi)};
  const OracleCamera cam{120.0, 0.3, 5.0};
  EXPECT_TRUE(visibleFreeCells(m, starts[0], cam).empty());
  EXPECT_EQ(visibleFreeCells(m, atCell(m, 1, 1, 0.25 * kPi), cam).size(), 1600u);
  OracleParams p;
  p.robot_radius = 0.01;
  const OracleResult r = computeOracle(m, starts, cam, p);
  EXPECT_EQ(r.seen_at_start_cells, 0u);
  EXPECT_EQ(r.coverable_cells, 1600u);
  ASSERT_EQ(r.viewpoints.size(), 1u);
  EXPECT_EQ(r.viewpoints[0].cell, (Cell{1, 1}));
  EXPECT_NEAR(r.viewpoints[0].pose.yaw, 0.25 * kPi, 1e-12);
  EXPECT_NEAR(r.tours[0].length_m, 0.0, 1e-12);
  EXPECT_NEAR(r.t_oracle_s, kPi / 1.5, 1e-9);
  EXPECT_NEAR(r.t_oracle90_s, kPi / 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(r.t_lower_bound_s, 0.0);  // every cell is within range of the start
  expectConsistent(m, starts, cam, p, r);
}

// A 40 m corridor, two robots back to back in the middle with an all-round camera that sees
// 1.95 m each way (39 cells). Each wing has 180 unseen cells: 5 views per wing, and each robot
// takes its own wing, driving 18 m to its end (36 s). One robot alone must do one wing and
// come back through the middle for the other: at least twice as long.
TEST(Oracle, TwoRobotsSplitTwoSymmetricWings) {
  const GridMap m = corridor(400);
  const std::vector<Pose2D> starts = {atCell(m, 200, 1, 0.0), atCell(m, 201, 1, 0.0)};
  const OracleCamera cam{360.0, 0.0, 1.95};
  OracleParams p;
  p.spacing = 0.1;
  p.headings = 1;
  p.robot_radius = 0.04;
  const OracleResult r = computeOracle(m, starts, cam, p);
  EXPECT_EQ(r.seen_at_start_cells, 40u);
  EXPECT_EQ(r.coverable_cells, 400u);
  EXPECT_EQ(r.viewpoints.size(), 10u);
  for (std::size_t robot = 0; robot < 2; ++robot) {
    const auto& t = r.tours[robot];
    EXPECT_EQ(t.stops.size(), 5u) << robot;
    for (std::size_t s : t.stops) EXPECT_EQ(r.viewpoints[s].cell.x < 200, robot == 0) << robot;
    EXPECT_NEAR(t.length_m, 18.0, 1e-9) << robot;
    EXPECT_NEAR(t.time_s, 36.0, 1e-9) << robot;
  }
  EXPECT_NEAR(r.t_oracle_s, 36.0, 1e-9);
  expectConsistent(m, starts, cam, p, r);

  const OracleResult alone = computeOracle(m, {starts[0]}, cam, p);
  EXPECT_GE(alone.t_oracle_s, 2.0 * r.t_oracle_s);
  expectConsistent(m, {starts[0]}, cam, p, alone);
}

// A sealed closet of free cells inside a room: no viewpoint sees it, and it is reported.
TEST(Oracle, SealedPocketIsNeverCoverable) {
  GridMap m = walled(62, 62, 0.05, 1, 1, 60, 60);  // 3 x 3 m room
  for (int y = 40; y <= 51; ++y)                    // closet walls: cells 40..51, inside 41..50
    for (int x = 40; x <= 51; ++x)
      if (x == 40 || x == 51 || y == 40 || y == 51) m.set(x, y, GridMap::kOccupied);
  const std::vector<Pose2D> starts = {atCell(m, 10, 10, 0.0)};
  const OracleCamera cam;
  const OracleParams p;
  const OracleResult r = computeOracle(m, starts, cam, p);
  EXPECT_EQ(r.free_cells, 60u * 60u - 44u);
  EXPECT_EQ(r.uncoverable.size(), 100u);
  for (const Cell& c : r.uncoverable) {
    EXPECT_TRUE(c.x >= 41 && c.x <= 50 && c.y >= 41 && c.y <= 50) << c.x << ", " << c.y;
  }
  EXPECT_NEAR(r.uncoverable_m2, 100 * 0.0025, 1e-9);
  EXPECT_EQ(r.coverable_cells, r.free_cells - 100u);
  EXPECT_GT(r.viewpoints.size(), 1u);
  expectConsistent(m, starts, cam, p, r);
}

// The shipped worlds with their robots and cameras: the bounds are ordered, nearly all of the
// free floor is coverable, the plan is consistent, and the run takes seconds.
TEST(Oracle, ShippedWorlds) {
  for (const char* name : {"house", "warehouse"}) {
    const auto w = sim::openWorld(sourceDir() + "/worlds/" + name + ".yaml");
    std::vector<Pose2D> starts;
    for (const auto& rb : w->spec.robots)
      if (rb.type == sim::AgentType::Ground) starts.push_back(rb.pose);
    ASSERT_EQ(starts.size(), 2u) << name;
    const auto& c = w->spec.robots[0].camera;
    const OracleCamera cam{c.hfov_deg, c.min_range, c.max_range};
    const OracleParams p;
    const OracleResult r = computeOracle(w->ground_truth, starts, cam, p);
    EXPECT_NEAR(r.free_area_m2, w->free_area_m2, 1e-9) << name;
    EXPECT_GT(r.coverable_m2, 0.95 * r.free_area_m2) << name;
    EXPECT_GT(r.t_lower_bound_s, 0.0) << name;
    EXPECT_GT(r.t_oracle90_s, 0.0) << name;
    EXPECT_LT(r.t_oracle_s, 900.0) << name;  // the runs' duration
    for (const auto& t : r.tours) EXPECT_FALSE(t.stops.empty()) << name;
    expectConsistent(w->ground_truth, starts, cam, p, r);
    // the local search shortens the insertion tours (same viewpoints), and is deterministic
    OracleParams built = p;
    built.improve_tours = false;
    const OracleResult raw = computeOracle(w->ground_truth, starts, cam, built);
    EXPECT_EQ(raw.viewpoints.size(), r.viewpoints.size()) << name;
    EXPECT_LT(r.t_oracle_s, raw.t_oracle_s) << name;
    expectConsistent(w->ground_truth, starts, cam, built, raw);
    if (std::string(name) != "house") continue;
    const OracleResult again = computeOracle(w->ground_truth, starts, cam, p);
    EXPECT_EQ(again.t_oracle_s, r.t_oracle_s) << name << ": not deterministic";
    EXPECT_EQ(again.viewpoints.size(), r.viewpoints.size()) << name;
  }
}

TEST(Oracle, BadInputIsAnOracleError) {
  const GridMap m = walled(22, 22, 0.05, 1, 1, 20, 20);
  const std::vector<Pose2D> starts = {atCell(m, 10, 10, 0.0)};
  auto error = [&](const std::vector<Pose2D>& s, const OracleCamera& cam, const OracleParams& p) -> std::string {
    try {
      computeOracle(m, s, cam, p);
    } catch (const OracleError& e) {
      return e.what();
    }
    return "no error";
  };
  OracleParams p;
  p.spacing = 0.0;
  EXPECT_NE(error(starts, {}, p).find("spacing = 0, expected > 0 m"), std::string::npos) << error(starts, {}, p);
  p = {};
  p.headings = 0;
  EXPECT_NE(error(starts, {}, p).find("headings"), std::string::npos);
  OracleCamera cam;
  cam.max_range = 0.2;  // below min_range 0.3
  EXPECT_NE(error(starts, cam, {}).find("max_range"), std::string::npos);
  EXPECT_NE(error({}, {}, {}).find("no start pose"), std::string::npos);
  EXPECT_NE(error({{5.0, 5.0, 0.0}}, {}, {}).find("outside the map"), std::string::npos);
  // a start in the wall corner is 4 cells from the nearest cell with clearance for the robot
  EXPECT_NE(error({atCell(m, 0, 0, 0.0)}, {}, {}).find("clears the obstacles"), std::string::npos);
  EXPECT_THROW(computeOracle(GridMap(), starts, {}, {}), OracleError);
}

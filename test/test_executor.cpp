// The executor on a kinematic stand-in for the simulator: robots move exactly as commanded and
// map what a 360-degree 3 m sensor sees of a ground-truth grid (revealFrom), so these tests
// check the decision loop itself, without SLAM. Covered: exploration of two rooms to >= 95 %
// with 1, 2 and 4 robots (it never stops with "no frontiers" while unknown space remains), and a
// robot whose wheels do not turn (no progress -> blacklist -> next goal).
#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "acslam/errors.h"
#include "executor_fixtures.h"

using namespace acslam;
using namespace acslam_test;


class ExploresTwoRooms : public ::testing::TestWithParam<int> {};

TEST_P(ExploresTwoRooms, ToNinetyFivePercentWithoutStopping) {
  const int n = GetParam();
  std::vector<Pose2D> start;
  for (int i = 0; i < n; ++i) start.push_back({1.0 + 0.5 * i, 1.0, 0.0});
  FakeTeam world(twoRooms(), start);
  Ours ours;
  Executor ex(team(static_cast<std::size_t>(n)), ours.plugins());
  const double t = world.run(ex, 600.0, 95.0);
  std::string states;
  for (int i = 0; i < n; ++i) {
    const auto& r = ex.record(static_cast<std::size_t>(i));
    states += "; robot_" + std::to_string(i) + " " + toString(r.mode) + " (" + std::to_string(r.goals_issued.size()) +
              " goals, " + std::to_string(r.goals_failed) + " failed, blacklist " + std::to_string(r.blacklist.size()) +
              ", latest " + std::to_string(r.latest.size()) + "): " + r.last_event;
  }
  if (t < 0) {
    cv::Mat img = renderMap(ex.groundMap(), 6);
    for (int i = 0; i < n; ++i) {
      const auto& r = ex.record(static_cast<std::size_t>(i));
      for (const auto& g : r.goals_issued) drawMarker(img, ex.groundMap(), g, {0, 0, 255}, 6);
      for (const auto& f : r.latest) drawMarker(img, ex.groundMap(), f.point, {0, 200, 0}, 6);
      for (const auto& b : r.blacklist) drawMarker(img, ex.groundMap(), b.first, {255, 0, 0}, 6);
      drawMarker(img, ex.groundMap(), world.pose[static_cast<std::size_t>(i)].position(), {0, 0, 0}, 6);
    }
    cv::imwrite("/tmp/executor_failure_" + std::to_string(n) + ".png", img);
  }
  EXPECT_GT(t, 0.0) << n << " robot(s) reached only " << world.coverage() << " % in 600 s" << states;
  long goals = 0;
  for (int i = 0; i < n; ++i) goals += static_cast<long>(ex.record(static_cast<std::size_t>(i)).goals_issued.size());
  EXPECT_GE(goals, 2);
  EXPECT_GT(ex.frontiersDetected(), 0);
  EXPECT_LE(ex.frontiersAfterServer(), 5 * ex.cycles() * n);  // MAX_PTS per request
}

INSTANTIATE_TEST_SUITE_P(Team, ExploresTwoRooms, ::testing::Values(1, 2, 4));

TEST(Executor, AStuckRobotBlacklistsItsGoalAndMovesOn) {
  FakeTeam world(twoRooms(), {{1.0, 1.0, 0.0}});
  world.wheels_blocked[0] = true;
  Ours ours;
  ExecutorParams p;
  p.progress_window = 10.0;
  Executor ex(team(1), ours.plugins(), p);
  world.run(ex, 60.0, 101.0);
  const RobotRecord& r = ex.record(0);
  EXPECT_GE(r.goals_failed, 2) << r.last_event;
  EXPECT_GE(r.goals_issued.size(), 2u);
  EXPECT_GE(r.blacklist.size(), 1u);
  // every failed goal was blacklisted: no goal is issued twice within the expiry
  for (std::size_t a = 0; a < r.goals_issued.size(); ++a)
    for (std::size_t b = a + 1; b < r.goals_issued.size(); ++b)
      EXPECT_GT(distance(r.goals_issued[a], r.goals_issued[b]), 0.01);
}

// The sparse ORB map misses textureless walls and has speckle in open floor: the laser layer
// marks what the scan hits and frees what it sees through, in the map the robot plans on only.
TEST(Executor, TheLaserLayerMarksWallsTheMapMissesAndClearsSpeckle) {
  GridMap known(100, 50, 0.1, {0, 0, 0}, 0);  // all free: the wall at x = 3 m is not in it
  for (int y = 24; y <= 25; ++y)
    for (int x = 15; x <= 16; ++x) known.set(x, y, 100);  // speckle 0.5 m ahead of the robot
  Ours ours;
  Executor ex(team(1), ours.plugins());
  AgentInput in;
  in.pose = {1.0, 2.5, 0.0};
  in.state = SlamState::Ok;
  in.grid = &known;
  in.scan.angle_min = -M_PI;
  in.scan.angle_increment = M_PI / 180.0;
  in.scan.range_max = 6.0;
  for (int k = 0; k < 360; ++k) {
    const double c = std::cos(in.scan.angle_min + k * in.scan.angle_increment);
    const double r = c > 1e-6 ? 2.0 / c : INFINITY;  // the wall at x = 3 m
    in.scan.ranges.push_back(r <= in.scan.range_max ? static_cast<float>(r) : INFINITY);
  }
  ex.maybeDecide(0.0, {in});  // the first map: the layer is fitted to it
  ex.control(0, 0.0, in);      // the scan goes into the layer
  ex.maybeDecide(1.0, {in});   // and into the planning map
  const auto value = [](const GridMap& m, double x, double y) {
    Cell c;
    EXPECT_TRUE(m.worldToCell({x, y}, &c));
    return static_cast<int>(m.at(c));
  };
  EXPECT_EQ(value(ex.groundMap(), 3.02, 2.52), 0);
  EXPECT_GE(value(ex.planningMap(0), 3.02, 2.52), 65);   // the wall, within laser_layer_range
  EXPECT_GE(value(ex.planningMap(0), 3.02, 3.82), 65);   // 1.3 m aside: 2.4 m away
  EXPECT_EQ(value(ex.planningMap(0), 3.02, 4.52), 0);     // 2.8 m away: beyond the range
  EXPECT_GE(value(ex.groundMap(), 1.55, 2.45), 65);
  EXPECT_EQ(value(ex.planningMap(0), 1.55, 2.45), 0);     // the speckle the laser saw through
  ExecutorParams off;
  off.laser_layer_range = 0;
  Executor ex_off(team(1), ours.plugins(), off);
  ex_off.maybeDecide(0.0, {in});
  ex_off.control(0, 0.0, in);
  ex_off.maybeDecide(1.0, {in});
  EXPECT_EQ(value(ex_off.planningMap(0), 3.02, 2.52), 0);
}

TEST(Executor, RejectsAnIncompleteSetOfPlugins) {
  Ours ours;
  ExecutorPlugins p = ours.plugins();
  p.planner = nullptr;
  EXPECT_THROW(Executor(team(2), p), PluginError);
  p = ours.plugins();
  p.detectors.clear();
  EXPECT_THROW(Executor(team(2), p), PluginError);
  Executor ex(team(2), ours.plugins());
  FakeTeam world(twoRooms(), {{1.0, 1.0, 0.0}});
  EXPECT_THROW(ex.maybeDecide(0.0, world.inputs()), PluginError);  // 1 input for a team of 2
}

// sim_ode physics and odometry: wall contact without tunnelling, speed limits, odometry noise
// statistics, the UAV's waypoints and altitude, lawnmower coverage, determinism per seed.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "acslam/sim/simulator.h"
#include "sim_helpers.h"

using namespace acslam;
using namespace acslam::sim;
using namespace acslam_test;

namespace {

std::string room(const std::string& robots, const std::string& extra = "") {
  return "name: room\n" + roomWalls() + extra + "robots:\n" + robots;
}

}  // namespace

TEST(Physics, RobotDrivenAtAWallStopsAtIt) {
  // facing the west wall (inner face x = 0.1) at full speed for 10 s
  const auto w = worldFrom(room("  - {name: r, pose: [1.5, 2.5, 3.14159265]}\n"));
  Simulator sim(*w);
  double min_x = 1e9;
  for (int k = 0; k < 1000; ++k) {
    sim.setCommand(0, 0.5, 0.0);
    sim.step();
    min_x = std::min(min_x, sim.truth(0).x);
  }
  const double half = 0.5 * kGroundRobotSize;
  EXPECT_GT(min_x, 0.1 + half - 0.01) << "robot penetrated the wall";
  EXPECT_NEAR(sim.truth(0).x, 0.1 + half, 0.01);
  EXPECT_NEAR(sim.truth(0).y, 2.5, 0.01);
  EXPECT_GT(sim.contacts(0), 0);
}

TEST(Physics, NoTunnellingThroughAThinBoxAtFullSpeed) {
  const auto w = worldFrom(room("  - {name: r, pose: [1.0, 2.5, 0.0]}\n",
                                "  - {name: thin, center: [3.0, 2.5, 0.5], size: [0.02, 3.0, 1.0]}\n"));
  Simulator sim(*w);
  for (int k = 0; k < 800; ++k) {
    sim.setCommand(0, 0.5, 0.0);
    sim.step();
    ASSERT_LT(sim.truth(0).x, 3.0 - 0.01 - 0.5 * kGroundRobotSize + 0.01) << "through the thin box at step " << k;
  }
}

TEST(Physics, SpeedLimitsAreEnforced) {
  const auto w = worldFrom(room("  - {name: r, pose: [1.0, 2.5, 0.0]}\n"));
  Simulator sim(*w);
  for (int k = 0; k < 200; ++k) {
    sim.setCommand(0, 3.0, 0.0);
    sim.step();
  }
  EXPECT_NEAR(sim.truth(0).x, 1.0 + 2.0 * kMaxLinearSpeed, 0.01);
  Simulator spin(*w);
  for (int k = 0; k < 100; ++k) {
    spin.setCommand(0, 0.0, 10.0);
    spin.step();
  }
  EXPECT_NEAR(spin.truth(0).yaw, kMaxAngularSpeed * 1.0, 0.01);
}

TEST(Physics, OdometryWithoutNoiseMatchesTheTruth) {
  const auto w = worldFrom("name: room\nodometry_noise: {per_m: 0, per_rad: 0}\n" + roomWalls() +
                           "robots: [{name: r, pose: [2.0, 2.0, 0.5]}]\n");
  Simulator sim(*w);
  for (int k = 0; k < 500; ++k) {
    sim.setCommand(0, 0.3, 0.4);
    sim.step();
  }
  const BodyState t = sim.truth(0);
  const Pose2D o = sim.odometry(0);
  // odom frame = spawn pose
  const double c = std::cos(0.5), s = std::sin(0.5);
  EXPECT_NEAR(o.x, c * (t.x - 2.0) + s * (t.y - 2.0), 1e-3);
  EXPECT_NEAR(o.y, -s * (t.x - 2.0) + c * (t.y - 2.0), 1e-3);
  EXPECT_NEAR(o.yaw, std::remainder(t.yaw - 0.5, 2 * M_PI), 1e-3);
}

TEST(Physics, OdometryNoiseStatistics) {
  // per_m = 0.05: after 2 m the translation error has std 0.05 * sqrt(2) = 0.0707 m.
  const auto w = worldFrom("name: room\nodometry_noise: {per_m: 0.05, per_rad: 0.02}\n" + roomWalls() +
                           "robots: [{name: r, pose: [1.0, 2.5, 0.0]}]\n");
  std::vector<double> ex, eth;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    Simulator sim(*w, {0.01, seed});
    for (int k = 0; k < 400; ++k) {
      sim.setCommand(0, 0.5, 0.0);
      sim.step();
    }
    ex.push_back(sim.odometry(0).x - (sim.truth(0).x - 1.0));
    // then 2 rad of rotation in place
    Simulator rot(*w, {0.01, seed + 1000});
    for (int k = 0; k < 200; ++k) {
      rot.setCommand(0, 0.0, 1.0);
      rot.step();
    }
    eth.push_back(rot.odometry(0).yaw - rot.truth(0).yaw);
  }
  auto stats = [](const std::vector<double>& v, double* mean, double* sd) {
    *mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    double ss = 0;
    for (double x : v) ss += (x - *mean) * (x - *mean);
    *sd = std::sqrt(ss / (v.size() - 1));
  };
  double m, sd;
  stats(ex, &m, &sd);
  EXPECT_NEAR(sd, 0.05 * std::sqrt(2.0), 0.3 * 0.05 * std::sqrt(2.0));
  EXPECT_LT(std::fabs(m), 3 * sd / std::sqrt(60.0) + 1e-3);
  stats(eth, &m, &sd);
  EXPECT_NEAR(sd, 0.02 * std::sqrt(2.0), 0.3 * 0.02 * std::sqrt(2.0));
}

TEST(Physics, UavHoldsAltitudeAndReachesWaypoints) {
  const auto w = worldFrom(room("  - {name: r, pose: [1.0, 1.0, 0.0]}\n  - {name: uav_0, type: uav, pose: [3.0, 2.5, 0.0], altitude: 4.0}\n"));
  Simulator sim(*w);
  sim.setWaypoint(1, 5.0, 4.0, 1.0);
  for (int k = 0; k < 400 && !sim.waypointReached(1); ++k) {
    sim.step();
    ASSERT_NEAR(sim.truth(1).z, 4.0, 1e-6);
  }
  EXPECT_TRUE(sim.waypointReached(1));
  EXPECT_NEAR(sim.truth(1).x, 5.0, 0.05);
  // 2.5 m at 1 m/s
  EXPECT_NEAR(sim.time(), std::hypot(2.0, 1.5) / 1.0, 0.1);
}

// face_travel = false: the UAV flies to the waypoint sideways, its heading unchanged, in the
// same time; by default it turns toward the direction of flight.
TEST(Physics, UavHoldsItsHeadingWhenAskedTo) {
  for (bool face_travel : {true, false}) {
    const auto w = worldFrom(room("  - {name: r, pose: [1.0, 1.0, 0.0]}\n  - {name: uav_0, type: uav, pose: [3.0, 2.5, 0.3], altitude: 4.0}\n"));
    Simulator sim(*w);
    sim.setWaypoint(1, 5.0, 4.0, 1.0, face_travel);
    double max_turn = 0;
    for (int k = 0; k < 400 && !sim.waypointReached(1); ++k) {
      sim.step();
      max_turn = std::max(max_turn, std::fabs(std::remainder(sim.truth(1).yaw - 0.3, 2 * M_PI)));
    }
    EXPECT_TRUE(sim.waypointReached(1)) << face_travel;
    EXPECT_NEAR(sim.time(), std::hypot(2.0, 1.5) / 1.0, 0.1) << face_travel;
    if (face_travel) EXPECT_NEAR(sim.truth(1).yaw, std::atan2(1.5, 2.0), 0.05);  // 0.64 rad: turned
    else EXPECT_LT(max_turn, 1e-9);
  }
}

TEST(Patterns, LawnmowerCoversTheBoundsWithTheSpacing) {
  const auto wp = lawnmower({0, 0, 10, 6}, 2.0, 1.0);
  ASSERT_EQ(wp.size(), 10u);  // x = 1, 3, 5, 7, 9; two ends each
  EXPECT_DOUBLE_EQ(wp[0].x, 1.0);
  EXPECT_DOUBLE_EQ(wp[0].y, 1.0);
  EXPECT_DOUBLE_EQ(wp[1].y, 5.0);
  EXPECT_DOUBLE_EQ(wp[2].x, 3.0);
  EXPECT_DOUBLE_EQ(wp[2].y, 5.0);  // boustrophedon
  EXPECT_DOUBLE_EQ(wp.back().x, 9.0);
  EXPECT_TRUE(lawnmower({0, 0, 1, 1}, 2.0, 1.0).empty());
}

TEST(Determinism, SameSeedSameTrajectoriesAndImages) {
  const auto w = openWorld(sourceDir() + "/worlds/two_rooms.yaml");
  auto run = [&](uint64_t seed, std::vector<TrajectoryPoint>* traj, cv::Mat* img, Pose2D* odom) {
    Simulator sim(*w, {0.01, seed});
    WanderController wander(seed);
    sim.onScan([&](std::size_t i, const LaserScanData& s) {
      double v, om;
      wander.update(s, sim.time(), &v, &om);
      if (i == 0) sim.setCommand(0, v, om);
    });
    sim.runFor(30.0);
    *traj = sim.trajectory(0);
    CameraFrame f;
    sim.renderCamera(0, &f);
    *img = f.intensity.clone();
    *odom = sim.odometry(0);
  };
  std::vector<TrajectoryPoint> a, b, c;
  cv::Mat ia, ib, ic;
  Pose2D oa, ob, oc;
  run(7, &a, &ia, &oa);
  run(7, &b, &ib, &ob);
  run(8, &c, &ic, &oc);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].x, b[k].x) << k;
    ASSERT_EQ(a[k].y, b[k].y) << k;
    ASSERT_EQ(a[k].yaw, b[k].yaw) << k;
  }
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_L1), 0.0);
  EXPECT_EQ(oa.x, ob.x);
  EXPECT_NE(oa.x, oc.x);  // another seed, other odometry noise and other wander choices
  EXPECT_GT(std::hypot(a.back().x - a.front().x, a.back().y - a.front().y), 0.3) << "the robot did not move";
}

// ODE's QuickStep draws from ODE's one global random generator; each world keeps its own
// state of it, so a simulator's motion does not depend on what other simulators in the process
// did before (the tests, bench orb and the tools run several in one process).
TEST(Determinism, SameSeedSameMotionWhateverRanBeforeInTheProcess) {
  const auto w = worldFrom(room("  - {name: r, pose: [1.5, 2.5, 3.0]}\n  - {name: s, pose: [1.5, 1.5, 3.3]}\n"));
  auto drive = [&]() {
    Simulator sim(*w, {0.01, 5});
    std::vector<double> xs;
    for (int k = 0; k < 800; ++k) {  // into the west wall at an angle, then sliding along it
      sim.setCommand(0, 0.5, k < 400 ? 0.0 : 0.6);
      sim.setCommand(1, 0.5, -0.2);
      sim.step();
      xs.push_back(sim.truth(0).x);
      xs.push_back(sim.truth(0).y);
      xs.push_back(sim.truth(1).yaw);
    }
    EXPECT_GT(sim.contacts(0), 0);
    return xs;
  };
  const std::vector<double> first = drive();
  {  // another world steps in between, with contacts
    const auto other = worldFrom(room("  - {name: r, pose: [3.0, 2.5, 0.0]}\n"));
    Simulator sim(*other, {0.01, 9});
    for (int k = 0; k < 777; ++k) {
      sim.setCommand(0, 0.5, 0.3);
      sim.step();
    }
  }
  const std::vector<double> second = drive();
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) ASSERT_EQ(first[k], second[k]) << "value " << k;
}

TEST(Faults, WheelSlipUnresponsiveAndCameraBlackout) {
  const auto w = worldFrom(room("  - {name: a, pose: [1.0, 1.5, 0.0]}\n  - {name: b, pose: [1.0, 3.5, 0.0]}\n",
                                "odometry_noise: {per_m: 0.0, per_rad: 0.0}\n"
                                "faults:\n"
                                "  - {type: wheel_slip, agent: a, start: 0, duration: 4, slip: 0.5}\n"
                                "  - {type: unresponsive, agent: b, start: 0, duration: 3}\n"));
  Simulator sim(*w);
  sim.setFaults({});  // keeps the world's own faults
  ASSERT_EQ(sim.faults().size(), 2u);
  std::vector<int> frames(2, 0);
  int black = 0;
  sim.onCamera([&](std::size_t i, const CameraFrame& f) {
    ++frames[i];
    black += cv::countNonZero(f.intensity) == 0 && cv::countNonZero(f.depth) == 0;
  });
  for (int k = 0; k < 400; ++k) {  // 4 s at 0.25 m/s
    sim.setCommand(0, 0.25, 0.0);
    sim.setCommand(1, 0.25, 0.0);
    sim.step();
  }
  // a: the body covered half of the commanded 1 m, the wheel odometry reports all of it
  EXPECT_NEAR(sim.truth(0).x - 1.0, 0.5, 0.03);
  EXPECT_NEAR(sim.odometryDistance(0), 1.0, 0.06);
  // b: stood still and delivered nothing for 3 s, then drove for 1 s
  EXPECT_NEAR(sim.truth(1).x - 1.0, 0.25, 0.03);
  EXPECT_GT(frames[0], 30);
  EXPECT_LE(frames[1], 11);
  EXPECT_EQ(black, 0);
  // a camera blackout on a for 1 s: black frames without depth, then images again
  Fault blackout;
  blackout.type = Fault::Type::CameraBlackout;
  blackout.agent = "a";
  blackout.agent_index = 0;
  blackout.start = sim.time();
  blackout.duration = 1.0;
  sim.setFaults({blackout});
  EXPECT_TRUE(sim.faultActive(0, Fault::Type::CameraBlackout));
  frames = {0, 0};
  sim.runFor(1.0);
  EXPECT_GT(black, 5);
  EXPECT_EQ(black, frames[0]);
  const int black_in_window = black;
  sim.runFor(1.0);
  EXPECT_EQ(black, black_in_window);  // no black frame after the window
  EXPECT_GT(frames[0], black + 5);
}

TEST(Faults, BadFaultsNameTheKeyAndValue) {
  const std::string robots = "  - {name: a, pose: [1.0, 1.5, 0.0]}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  - {type: meltdown, agent: a, start: 0, duration: 1}\n", "faults[0].type' = 'meltdown' is not one of"},
      {"  - {type: wheel_slip, agent: zz, start: 0, duration: 1}\n", "faults[0].agent' = 'zz' is not a robot of the world (a)"},
      {"  - {type: camera_blackout, agent: a, start: 0, duration: 1, slip: 0.2}\n", "faults[0].slip' = '0.2' is only accepted"},
      {"  - {type: camera_blackout, agent: a, duration: 1}\n", "missing key 'faults[0].start'"},
      {"  - {type: wheel_slip, agent: a, start: 0, duration: 1, slip: 1.5}\n", "faults[0].slip' = '1.5' is out of range"},
      {"  - {type: unresponsive, agent: a, start: 0, duration: 1, when: 3}\n", "unknown key 'faults[0].when'"}};
  for (const auto& [fault, needle] : cases) {
    const std::string e = worldError(room(robots, "faults:\n" + fault));
    EXPECT_NE(e.find(needle), std::string::npos) << needle << "\n" << e;
  }
  const std::string not_list = worldError(room(robots, "faults: {type: unresponsive}\n"));
  EXPECT_NE(not_list.find("key 'faults' = "), std::string::npos) << not_list;
  EXPECT_NE(not_list.find("must be a list of faults"), std::string::npos) << not_list;
  // a faults file
  const std::string dir = makeTempDir();
  writeFile(dir + "/f.yaml", "faults:\n  - {type: unresponsive, agent: b, start: 1, duration: 2}\n");
  const auto w = worldFrom(room(robots));
  try {
    loadFaults(dir + "/f.yaml", w->spec.robots);
    ADD_FAILURE() << "unknown agent accepted";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("faults " + dir + "/f.yaml: line 2"), std::string::npos) << e.what();
  }
  writeFile(dir + "/g.yaml", "faults:\n  - {type: unresponsive, agent: a, start: 1, duration: 2}\n");
  const auto f = loadFaults(dir + "/g.yaml", w->spec.robots);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].type, Fault::Type::Unresponsive);
  EXPECT_DOUBLE_EQ(f[0].start + f[0].duration, 3.0);
  EXPECT_THROW(loadFaults(dir + "/none.yaml", w->spec.robots), WorldError);
}

// An agent whose sensors are off renders no frame and no scan, yet still moves and keeps its
// odometry; the other agent's sensors are unaffected, and switching back on resumes them.
TEST(Simulator, SensorsOffRenderNothingButTheAgentStillMoves) {
  const auto w = worldFrom(room("  - {name: a, pose: [1.0, 2.5, 0.0]}\n  - {name: b, pose: [1.0, 1.5, 0.0]}\n"));
  Simulator sim(*w);
  int frames[2] = {0, 0}, scans[2] = {0, 0};
  sim.onCamera([&](std::size_t i, const CameraFrame&) { ++frames[i]; });
  sim.onScan([&](std::size_t i, const LaserScanData&) { ++scans[i]; });
  EXPECT_TRUE(sim.sensorsEnabled(0));
  sim.setSensorsEnabled(0, false);
  EXPECT_FALSE(sim.sensorsEnabled(0));
  for (int k = 0; k < 200; ++k) {
    sim.setCommand(0, 0.3, 0.0);
    sim.step();
  }
  EXPECT_EQ(frames[0], 0);
  EXPECT_EQ(scans[0], 0);
  EXPECT_GT(frames[1], 10);
  EXPECT_GT(scans[1], 10);
  EXPECT_GT(sim.truth(0).x, 1.4);
  EXPECT_GT(sim.odometry(0).x, 0.4);
  sim.setSensorsEnabled(0, true);
  for (int k = 0; k < 100; ++k) sim.step();
  EXPECT_GT(frames[0], 5);
  EXPECT_GT(scans[0], 5);
  EXPECT_THROW(sim.setSensorsEnabled(5, false), std::out_of_range);
}

// sim_ode physics and odometry: wall contact without tunnelling, speed limits, odometry noise
// statistics, the UAV's waypoints and altitude, lawnmower coverage, determinism per seed.
#include <cmath>
#include <numeric>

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

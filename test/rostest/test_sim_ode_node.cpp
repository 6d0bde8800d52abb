// rostest: sim_ode publishes /clock every 10 ms of sim time, odom -> base_link tf at the
// configured 50 Hz, the static map/camera frames, camera images at 10 Hz and scans, all
// stamped in sim time; cmd_vel moves the robot; the UAV keeps its heading (~uav_hold_heading).
#include <algorithm>
#include <cmath>
#include <vector>

#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

namespace {

double medianStep(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return -1;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

}  // namespace

TEST(SimOdeNode, PublishesClockTfAndSensorsAtTheirSimRates) {
  ros::NodeHandle nh;
  std::vector<double> clock, tf_robot, static_seen, depth, scans;
  double odom_x0 = 0, odom_x = 0;
  bool odom_first = true;
  auto c = nh.subscribe<rosgraph_msgs::Clock>("/clock", 2000, [&](const rosgraph_msgs::Clock::ConstPtr& m) {
    clock.push_back(m->clock.toSec());
  });
  auto t = nh.subscribe<tf2_msgs::TFMessage>("/tf", 2000, [&](const tf2_msgs::TFMessage::ConstPtr& m) {
    for (const auto& x : m->transforms)
      if (x.header.frame_id == "robot_0/odom" && x.child_frame_id == "robot_0/base_link")
        tf_robot.push_back(x.header.stamp.toSec());
  });
  auto ts = nh.subscribe<tf2_msgs::TFMessage>("/tf_static", 10, [&](const tf2_msgs::TFMessage::ConstPtr& m) {
    for (const auto& x : m->transforms)
      if (x.header.frame_id == "map" && x.child_frame_id == "robot_0/odom") static_seen.push_back(x.transform.translation.x);
  });
  auto d = nh.subscribe<sensor_msgs::Image>("/robot_0/camera/depth/image_raw", 200, [&](const sensor_msgs::Image::ConstPtr& m) {
    EXPECT_EQ(m->encoding, "32FC1");
    EXPECT_EQ(m->width, 160u);
    EXPECT_EQ(m->header.frame_id, "robot_0/camera_optical_frame");
    depth.push_back(m->header.stamp.toSec());
  });
  auto s = nh.subscribe<sensor_msgs::LaserScan>("/robot_0/scan", 200, [&](const sensor_msgs::LaserScan::ConstPtr& m) {
    scans.push_back(m->header.stamp.toSec());
  });
  auto o = nh.subscribe<nav_msgs::Odometry>("/robot_0/odom", 500, [&](const nav_msgs::Odometry::ConstPtr& m) {
    if (odom_first) odom_x0 = m->pose.pose.position.x;
    odom_first = false;
    odom_x = m->pose.pose.position.x;
  });
  // the UAV's true pose (~uav_hold_heading is true in sim_ode.test): it moves, its yaw does not
  double uav_x0 = 0, uav_y0 = 0, uav_travel = 0, uav_max_yaw = 0;
  bool uav_first = true;
  auto u = nh.subscribe<nav_msgs::Odometry>("/uav_0/ground_truth", 500, [&](const nav_msgs::Odometry::ConstPtr& m) {
    const auto& p = m->pose.pose;
    if (uav_first) uav_x0 = p.position.x, uav_y0 = p.position.y;
    uav_first = false;
    uav_travel = std::max(uav_travel, std::hypot(p.position.x - uav_x0, p.position.y - uav_y0));
    const double yaw = 2.0 * std::atan2(p.orientation.z, p.orientation.w);
    uav_max_yaw = std::max(uav_max_yaw, std::fabs(std::remainder(yaw, 2 * M_PI)));
  });
  ros::Publisher cmd = nh.advertise<geometry_msgs::Twist>("/robot_0/cmd_vel", 1);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(4.0);
  geometry_msgs::Twist fwd;
  fwd.linear.x = 0.3;
  while (ros::WallTime::now() < end) {
    cmd.publish(fwd);
    ros::spinOnce();
    ros::WallDuration(0.005).sleep();
  }
  ASSERT_GT(clock.size(), 200u) << "too few /clock messages";
  EXPECT_NEAR(medianStep(clock), 0.01, 1e-6);
  ASSERT_GT(tf_robot.size(), 50u);
  EXPECT_NEAR(medianStep(tf_robot), 1.0 / 50.0, 1e-6);
  ASSERT_GT(depth.size(), 10u);
  EXPECT_NEAR(medianStep(depth), 0.1, 1e-6);
  ASSERT_GT(scans.size(), 10u);
  EXPECT_NEAR(medianStep(scans), 0.1, 1e-6);
  ASSERT_FALSE(static_seen.empty()) << "no static map -> robot_0/odom";
  EXPECT_DOUBLE_EQ(static_seen.front(), 1.5);  // robot_0 spawns at x = 1.5 in empty_room
  EXPECT_GT(odom_x - odom_x0, 0.3) << "cmd_vel did not move the robot";
  ASSERT_FALSE(uav_first) << "no /uav_0/ground_truth";
  EXPECT_GT(uav_travel, 2.0) << "the UAV did not fly its lawnmower";
  EXPECT_LT(uav_max_yaw, 0.05) << "the UAV turned although ~uav_hold_heading is true";  // it spawns at yaw 0
  // sim time runs about 10x faster than wall time
  const double sim_span = clock.back() - clock.front();
  EXPECT_GT(sim_span, 15.0);
  EXPECT_LT(sim_span, 45.0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_ode");
  return RUN_ALL_TESTS();
}

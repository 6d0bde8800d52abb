// rostest: frontier_node loads the plugins its YAML lists (checked via ~loaded_plugins) and
// publishes the frontiers of a map sent to it.
#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "acslam/ros/conversions.h"

namespace {

// 20 x 12 room with walls and a 4-cell door in the right wall opening to unknown space.
acslam::GridMap roomWithDoor() {
  acslam::GridMap m(30, 12, 0.1);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 20; ++x) {
      const bool wall = x == 0 || y == 0 || y == 11 || (x == 19 && (y < 4 || y > 7));
      m.set(x, y, wall ? 100 : 0);
    }
  return m;
}

}  // namespace

TEST(FrontierNode, LoadsListedPluginsAndPublishesFrontiers) {
  ros::NodeHandle nh;
  std::vector<std::string> loaded;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!nh.getParam("/frontier_node/loaded_plugins", loaded) && ros::WallTime::now() < deadline)
    ros::WallDuration(0.05).sleep();
  EXPECT_EQ(loaded, (std::vector<std::string>{"cv=acslam::OpenCvFrontierDetector", "wf=acslam::WavefrontFrontierDetector",
                                              "big_enough=acslam::MinSizeFilter", "pass=acslam::PassThroughFilter"}));

  geometry_msgs::PoseArray filtered, detected;
  bool got_filtered = false, got_detected = false;
  auto s1 = nh.subscribe<geometry_msgs::PoseArray>("/frontier_node/frontiers", 1, [&](const geometry_msgs::PoseArray::ConstPtr& m) {
    filtered = *m;
    got_filtered = true;
  });
  auto s2 = nh.subscribe<geometry_msgs::PoseArray>("/frontier_node/frontiers_detected", 1,
                                                   [&](const geometry_msgs::PoseArray::ConstPtr& m) {
                                                     detected = *m;
                                                     got_detected = true;
                                                   });
  ros::Publisher pub = nh.advertise<nav_msgs::OccupancyGrid>("/map", 1, true);
  pub.publish(acslam::toOccupancyGrid(roomWithDoor(), "map", ros::Time::now()));
  while (!(got_filtered && got_detected) && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_TRUE(got_filtered && got_detected) << "no frontiers published";
  // one door frontier from each detector, both kept by min_size 3 (the door has 4 cells)
  ASSERT_EQ(detected.poses.size(), 2u);
  ASSERT_EQ(filtered.poses.size(), 2u);
  EXPECT_EQ(filtered.header.frame_id, "map");
  for (const auto& p : filtered.poses) {
    EXPECT_NEAR(p.position.x, 1.95, 1e-6);
    EXPECT_NEAR(p.position.y, 0.55, 0.11);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_frontier_node");
  return RUN_ALL_TESTS();
}

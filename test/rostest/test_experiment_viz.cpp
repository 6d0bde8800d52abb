// rostest: an experiment with visualize:=true publishes what rviz shows, with the right types and
// frames. Parameters: ~node (the experiment node, e.g. /viz/experiment), ~duration (its
// simulated seconds), ~timeout (wall s). Waits for the run's ~summary, then checks the maps,
// trajectories, frontiers, goals, plans, pose graphs, /clock and the tf tree
// map -> robot_0/map -> robot_0/base_link (uav_0's SLAM frame at its altitude).
#include <map>
#include <string>

#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

namespace {

using visualization_msgs::Marker;

struct Seen {
  std::map<std::string, nav_msgs::OccupancyGrid> maps;
  std::map<std::string, nav_msgs::Path> paths;
  std::map<std::string, std::size_t> max_path_poses;
  std::map<std::string, std::size_t> marker_points;  // largest point count per "ns type frame"
  long frontier_messages = 0, graph_messages = 0, robot_messages = 0, goal_messages = 0;
  double clock = 0.0;
  std::string summary;
};

std::string key(const Marker& m) { return m.ns + " " + std::to_string(m.type) + " " + m.header.frame_id; }

}  // namespace

TEST(ExperimentVisualize, PublishesMapsPathsMarkersClockAndTf) {
  ros::NodeHandle nh, pnh("~");
  std::string node;
  ASSERT_TRUE(pnh.getParam("node", node)) << "~node is required";
  double duration = 0.0, timeout = 60.0;
  pnh.param("duration", duration, 0.0);
  pnh.param("timeout", timeout, 60.0);
  tf2_ros::Buffer tf(ros::Duration(600.0));
  tf2_ros::TransformListener listener(tf);
  Seen seen;
  std::vector<ros::Subscriber> subs;
  for (const std::string topic : {"merged_map", "ground_map", "iou_map", "robot_0/map", "uav_0/map"})
    subs.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(node + "/" + topic, 5, [&seen, topic](const auto& m) {
      seen.maps[topic] = *m;
    }));
  for (const std::string topic : {"robot_0/trajectory", "uav_0/trajectory", "robot_0/plan", "robot_1/plan"})
    subs.push_back(nh.subscribe<nav_msgs::Path>(node + "/" + topic, 5, [&seen, topic](const auto& m) {
      seen.paths[topic] = *m;
      seen.max_path_poses[topic] = std::max(seen.max_path_poses[topic], m->poses.size());
    }));
  auto markers = [&seen](long* count) {
    return [&seen, count](const visualization_msgs::MarkerArray::ConstPtr& a) {
      ++*count;
      for (const Marker& m : a->markers)
        if (m.action == Marker::ADD) seen.marker_points[key(m)] = std::max(seen.marker_points[key(m)], m.points.size());
    };
  };
  subs.push_back(nh.subscribe<visualization_msgs::MarkerArray>(node + "/frontiers", 5, markers(&seen.frontier_messages)));
  subs.push_back(nh.subscribe<visualization_msgs::MarkerArray>(node + "/pose_graph", 5, markers(&seen.graph_messages)));
  subs.push_back(nh.subscribe<visualization_msgs::MarkerArray>(node + "/robots", 5, markers(&seen.robot_messages)));
  subs.push_back(nh.subscribe<geometry_msgs::PoseArray>(node + "/goals", 5, [&seen](const auto& m) {
    EXPECT_EQ(m->header.frame_id, "map");
    ++seen.goal_messages;
  }));
  subs.push_back(nh.subscribe<rosgraph_msgs::Clock>("/clock", 50, [&seen](const auto& m) {
    EXPECT_GE(m->clock.toSec(), seen.clock) << "/clock went back";
    seen.clock = m->clock.toSec();
  }));
  subs.push_back(nh.subscribe<std_msgs::String>(node + "/summary", 1, [&seen](const auto& m) { seen.summary = m->data; }));

  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && seen.summary.empty() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_FALSE(seen.summary.empty()) << "no summary within " << timeout << " s";
  ASSERT_EQ(seen.summary.find("\"error\""), std::string::npos) << seen.summary;
  // latched topics arrive on subscription: give the last ones a moment
  const ros::WallTime settle = ros::WallTime::now() + ros::WallDuration(1.0);
  while (ros::ok() && ros::WallTime::now() < settle) {
    ros::spinOnce();
    ros::WallDuration(0.02).sleep();
  }

  for (const std::string topic : {"merged_map", "ground_map", "iou_map", "robot_0/map", "uav_0/map"}) {
    SCOPED_TRACE(topic);
    ASSERT_TRUE(seen.maps.count(topic));
    const auto& m = seen.maps[topic];
    EXPECT_EQ(m.header.frame_id, "map");
    EXPECT_GT(m.info.width * m.info.height, 0u);
    EXPECT_EQ(m.data.size(), static_cast<std::size_t>(m.info.width) * m.info.height);
    EXPECT_GT(m.info.resolution, 0.0f);
  }
  for (const std::string topic : {"robot_0/trajectory", "uav_0/trajectory", "robot_0/plan", "robot_1/plan"}) {
    SCOPED_TRACE(topic);
    ASSERT_TRUE(seen.paths.count(topic));
    EXPECT_EQ(seen.paths[topic].header.frame_id, "map");
  }
  // a trajectory sample per decision cycle (1 s); some plan while exploring
  EXPECT_GE(seen.max_path_poses["robot_0/trajectory"], static_cast<std::size_t>(duration * 0.9));
  EXPECT_GT(seen.max_path_poses["robot_0/plan"] + seen.max_path_poses["robot_1/plan"], 1u);
  EXPECT_NEAR(seen.paths["uav_0/trajectory"].poses.back().pose.position.z, 4.0, 1e-6);  // its altitude

  const auto points = [&seen](const std::string& ns, uint8_t type, const std::string& frame) {
    return seen.marker_points[ns + " " + std::to_string(type) + " " + frame];
  };
  EXPECT_GT(seen.frontier_messages, 0);
  EXPECT_GT(points("robot_0/detected", Marker::SPHERE_LIST, "map"), 0u);
  EXPECT_GT(points("robot_0/filtered", Marker::SPHERE_LIST, "map"), 0u);
  EXPECT_GT(seen.graph_messages, 0);
  EXPECT_GT(points("robot_0", Marker::SPHERE_LIST, "robot_0/map"), 1u) << "keyframes";
  EXPECT_GT(points("robot_0", Marker::LINE_LIST, "robot_0/map"), 1u) << "tracking edges";
  EXPECT_GT(points("uav_0", Marker::SPHERE_LIST, "uav_0/map"), 1u);
  EXPECT_GT(seen.robot_messages, 0);
  EXPECT_GT(seen.goal_messages, 0);
  EXPECT_GE(seen.clock, duration - 1.0 - 1e-6);

  for (const std::string agent : {"robot_0", "robot_1", "uav_0"}) {
    SCOPED_TRACE(agent);
    std::string why;
    ASSERT_TRUE(tf.canTransform("map", agent + "/base_link", ros::Time(0), &why)) << why;
  }
  const auto uav = tf.lookupTransform("map", "uav_0/base_link", ros::Time(0));
  EXPECT_NEAR(uav.transform.translation.z, 4.0, 1e-6);
  const auto r0 = tf.lookupTransform("map", "robot_0/base_link", ros::Time(0));
  EXPECT_NEAR(r0.header.stamp.toSec(), seen.clock, 1e-6) << "tf at the last published sim time";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_experiment_viz");
  return RUN_ALL_TESTS();
}

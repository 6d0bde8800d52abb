// rostests of the distributed nodes (each .test file runs one case with --gtest_filter):
//  - Distributed.TwoRobotsExploreTheTwoRooms: distributed.launch on two_rooms reaches the
//    coverage bound within the sim-time bound (~min_coverage_ground, ~max_t90).
//  - Distributed.AKilledAgentIsDroppedAndTheOtherFinishes: robot_1's agent_node is killed at
//    ~event_t s of sim time; the server drops it, robot_0 keeps getting goals, coverage bound.
//  - Distributed.ExplorationResumesAfterAServerRestart: server_node is killed at ~event_t
//    (respawn_server:=true); a new instance chooses goals and the run reaches the bound.
//  - Interop.AnExternalMapTfAndMoveBaseDriveAnAgentThroughAGoal: no simulator, no SLAM: a
//    static OccupancyGrid, a tf pose and a fake move_base action server; the agent sends a goal
//    to move_base in the map's frame, the fake drives there and the agent counts it reached.
//  - Interop.CorruptMessagesAreDroppedNotFatal: corrupt maps, statuses and frontiers, and a
//    request for an agent outside the team: every node keeps running.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include "acslam/AgentStatus.h"
#include "acslam/FrontierArray.h"
#include "acslam/MergePointsAction.h"
#include <actionlib/client/simple_action_client.h>
#include <algorithm>
#include <limits>

namespace {

// Spins until pred() or the wall timeout; returns pred().
template <class P>
bool waitFor(P pred, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && !pred() && ros::WallTime::now() < end) {
    ros::spinOnce();  // (the action server of the interop case executes goals in its own thread)
    ros::WallDuration(0.02).sleep();
  }
  return pred();
}

struct Session {
  ros::NodeHandle nh;
  std::string summary, server_status;
  std::map<std::string, acslam::AgentStatus> status;
  ros::Subscriber s1, s2, s3;
  Session() {
    s1 = nh.subscribe<std_msgs::String>("/experiment_monitor/summary", 1, [this](const std_msgs::String::ConstPtr& m) { summary = m->data; });
    s2 = nh.subscribe<std_msgs::String>("/acslam/server_status", 5, [this](const std_msgs::String::ConstPtr& m) { server_status = m->data; });
    s3 = nh.subscribe<acslam::AgentStatus>("/acslam/agent_status", 50, [this](const acslam::AgentStatus::ConstPtr& m) { status[m->robot] = *m; });
  }
  double simTime() const { return ros::Time::now().toSec(); }
  YAML::Node serverStatus() const { return server_status.empty() ? YAML::Node() : YAML::Load(server_status); }
  // checks of every run: the summary arrived, coverage bound, ground robots reached goals
  YAML::Node finish(double timeout) {
    ros::NodeHandle pnh("~");
    double min_cov = 90.0, max_t90 = 1e9;
    pnh.param("min_coverage_ground", min_cov, 90.0);
    pnh.param("max_t90", max_t90, 1e9);
    EXPECT_TRUE(waitFor([&] { return !summary.empty(); }, timeout)) << "no summary from experiment_monitor within " << timeout << " s";
    if (summary.empty()) return {};
    const YAML::Node s = YAML::Load(summary);
    EXPECT_GE(s["coverage_ground_pct"].as<double>(), min_cov) << summary;
    const YAML::Node t90 = s["time_to_coverage_ground_s"]["90"];
    EXPECT_TRUE(t90 && !t90.IsNull()) << "ground coverage never reached 90 %";
    if (t90 && !t90.IsNull()) {
      EXPECT_LE(t90.as<double>(), max_t90);
    }
    int reached = 0;
    for (const auto& kv : s["goals_reached"]) reached += kv.second.as<int>();
    EXPECT_GT(reached, 0);
    return s;
  }
};

double param(const char* name, double def) {
  double v = def;
  ros::NodeHandle("~").param(name, v, def);
  return v;
}

void killNode(const std::string& node) {
  const std::string cmd = "rosnode kill " + node + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

}  // namespace

TEST(Distributed, TwoRobotsExploreTheTwoRooms) {
  Session run;
  // robot_0's ORB map points (published while someone subscribes): the last cloud of the run
  sensor_msgs::PointCloud2 cloud;
  int clouds = 0;
  ros::Subscriber points = run.nh.subscribe<sensor_msgs::PointCloud2>("/robot_0/map_points", 2, [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
    cloud = *m;
    ++clouds;
  });
  const YAML::Node s = run.finish(param("timeout", 240));
  EXPECT_GT(clouds, 1);
  EXPECT_EQ(cloud.header.frame_id, "robot_0/map");
  EXPECT_GT(cloud.width * cloud.height, 500u);
  // the points lie in the two rooms: x 0 - 8, y 0 - 4 m in the world, walls 2.5 m high, seen
  // from robot_0's start (1.5, 2.0, yaw 0; worlds/two_rooms.yaml), 0.3 m of margin
  std::size_t inside = 0, n = 0;
  for (sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z"); x != x.end(); ++x, ++y, ++z, ++n)
    inside += *x > -1.8 && *x < 6.8 && *y > -2.3 && *y < 2.3 && *z > -0.5 && *z < 3.0;
  EXPECT_GT(inside, 0.95 * static_cast<double>(n));
  if (!s) return;
  EXPECT_EQ(s["world"].as<std::string>(), "two_rooms");
  for (const auto& kv : s["ate_rmse_m"]) EXPECT_LT(kv.second.as<double>(), 1.0) << kv.first.as<std::string>();
  for (const char* r : {"robot_0", "robot_1"}) EXPECT_GT(s["goals_issued"][r].as<int>(), 0) << r;
}

TEST(Distributed, AKilledAgentIsDroppedAndTheOtherFinishes) {
  Session run;
  const double event_t = param("event_t", 15.0);
  ASSERT_TRUE(waitFor([&] { return run.simTime() >= event_t && run.status.count("robot_1"); }, 120)) << "the run did not start";
  killNode("/robot_1_agent");
  const double killed_at = run.simTime();
  // the server drops it after its timeout (10 s of sim time) and says so
  ASSERT_TRUE(waitFor([&] {
    const YAML::Node st = run.serverStatus();
    if (!st.IsMap() || st["drops"].as<int>() < 1) return false;
    for (const auto& a : st["alive"]) if (a.as<std::string>() == "robot_1") return false;
    return true;
  }, 120)) << "robot_1 was not dropped: " << run.server_status;
  const YAML::Node s = run.finish(param("timeout", 300));
  if (!s) return;
  int later = 0;  // robot_0 kept getting goals after robot_1 was gone
  for (const auto& g : s["goals"]["robot_0"]) later += g["t"].as<double>() > killed_at + 10.0;
  EXPECT_GT(later, 0) << "robot_0 got no goal after robot_1 was dropped";
  for (const auto& g : s["goals"]["robot_1"]) EXPECT_LT(g["t"].as<double>(), killed_at + 1.0) << "a goal for the dead agent";
}

TEST(Distributed, ExplorationResumesAfterAServerRestart) {
  Session run;
  const double event_t = param("event_t", 15.0);
  double first_start = 0;
  ASSERT_TRUE(waitFor([&] {
    const YAML::Node st = run.serverStatus();
    if (st.IsMap()) first_start = st["started"].as<double>();
    return run.simTime() >= event_t && st.IsMap() && st["goals_chosen"].as<int>() > 0;
  }, 120)) << "the server chose no goal before the restart: " << run.server_status;
  killNode("/server");
  const double killed_at = run.simTime();
  ASSERT_TRUE(waitFor([&] {
    const YAML::Node st = run.serverStatus();
    return st.IsMap() && st["started"].as<double>() > first_start + 0.5 && st["goals_chosen"].as<int>() > 0;
  }, 120)) << "no new server instance chose a goal: " << run.server_status;
  const YAML::Node s = run.finish(param("timeout", 300));
  if (!s) return;
  int later = 0;
  for (const char* r : {"robot_0", "robot_1"})
    for (const auto& g : s["goals"][r]) later += g["t"].as<double>() > killed_at;
  EXPECT_GT(later, 0) << "no goal after the restart";
}

// --- interop: an external map, tf pose and move_base ---------------------------------------
TEST(Interop, AnExternalMapTfAndMoveBaseDriveAnAgentThroughAGoal) {
  ros::NodeHandle nh;
  // a 6 x 4 m room at 0.05 m in frame ext_map: walls around, the west 3 m known free, the east unknown
  nav_msgs::OccupancyGrid map;
  map.header.frame_id = "ext_map";
  map.info.resolution = 0.05;
  map.info.width = 120;
  map.info.height = 80;
  map.info.origin.position.x = -1.0;
  map.info.origin.position.y = -2.0;
  map.info.origin.orientation.w = 1.0;
  map.data.assign(120 * 80, -1);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 120; ++x) {
      const bool wall = x == 0 || y == 0 || y == 79 || x == 119;
      if (wall && x < 60) map.data[y * 120 + x] = 100;
      else if (x < 60) map.data[y * 120 + x] = 0;
    }
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("/ext/map", 1, true);
  std::mutex mu;
  double px = 0.0, py = 0.0, pyaw = 0.0;  // the fake robot in ext_map
  tf2_ros::TransformBroadcaster tf;
  int goals = 0;
  std::string goal_frame;
  actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction> mb(
      nh, "/fake_move_base",
      [&](const move_base_msgs::MoveBaseGoalConstPtr& g) {
        {
          std::lock_guard<std::mutex> l(mu);
          ++goals;
          goal_frame = g->target_pose.header.frame_id;
        }
        const double gx = g->target_pose.pose.position.x, gy = g->target_pose.pose.position.y;
        for (int k = 1; k <= 10; ++k) {  // drive there in 0.5 s
          {
            std::lock_guard<std::mutex> l(mu);
            px += (gx - px) / (11 - k);
            py += (gy - py) / (11 - k);
          }
          ros::WallDuration(0.05).sleep();
        }
        mb.setSucceeded();
      },
      false);
  mb.start();
  Session run;
  // the fake base also turns and drives on cmd_vel (the agent turns in place itself)
  double v = 0, w = 0;
  ros::Subscriber cmd = nh.subscribe<geometry_msgs::Twist>("/robot_0/cmd_vel", 5, [&](const geometry_msgs::Twist::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu);
    v = m->linear.x, w = m->angular.z;
  });
  ros::WallTime last = ros::WallTime::now();
  auto publishPose = [&] {
    const ros::WallTime now = ros::WallTime::now();
    {
      std::lock_guard<std::mutex> l(mu);
      const double dt = (now - last).toSec();
      pyaw = std::remainder(pyaw + w * dt, 2 * M_PI);
      px += v * dt * std::cos(pyaw);
      py += v * dt * std::sin(pyaw);
    }
    last = now;
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "ext_map";
    t.child_frame_id = "ext_base";
    {
      std::lock_guard<std::mutex> l(mu);
      t.transform.translation.x = px;
      t.transform.translation.y = py;
      t.transform.rotation.z = std::sin(0.5 * pyaw);
      t.transform.rotation.w = std::cos(0.5 * pyaw);
    }
    tf.sendTransform(t);
  };
  map_pub.publish(map);
  const bool reached = waitFor([&] {
    publishPose();
    return run.status.count("robot_0") && run.status["robot_0"].goals_reached >= 1;
  }, param("timeout", 60));
  std::lock_guard<std::mutex> l(mu);
  EXPECT_GE(goals, 1) << "move_base got no goal";
  EXPECT_EQ(goal_frame, "ext_map");
  std::string what = "(no status)";
  if (run.status.count("robot_0")) {
    const auto& st = run.status["robot_0"];
    what = st.last_event + "; pose (" + std::to_string(st.pose.x) + ", " + std::to_string(st.pose.y) + "), frontiers detected " +
           std::to_string(st.frontiers_detected) + ", after its filters " + std::to_string(st.frontiers_after_filter) +
           ", server failures " + std::to_string(st.server_failures) + ", slam state " + std::to_string(st.slam.state);
  }
  ASSERT_TRUE(reached) << "the agent counted no goal reached; last event: " << what;
  EXPECT_GT(px, 1.0) << "the goal was not towards the unknown east";
}

// After the first case (same launch): corrupt and unexpected messages are dropped with a log
// line, and every node keeps running and answering.
TEST(Interop, CorruptMessagesAreDroppedNotFatal) {
  ros::NodeHandle nh;
  Session run;
  ASSERT_TRUE(waitFor([&] { return run.status.count("robot_0") && !run.server_status.empty(); }, 30));
  nav_msgs::OccupancyGrid bad;  // 10 x 10 cells, 3 values
  bad.header.frame_id = "robot_0/map";
  bad.info.resolution = 0.05;
  bad.info.width = bad.info.height = 10;
  bad.info.origin.orientation.w = 1.0;
  bad.data.assign(3, 0);
  nav_msgs::OccupancyGrid nan_origin = bad;
  nan_origin.data.assign(100, 0);
  nan_origin.info.origin.position.x = std::nan("");
  acslam::AgentStatus st;
  st.robot = "robot_1";
  st.pose.x = std::nan("");
  acslam::AgentStatus stranger;
  stranger.robot = "robot_9";
  acslam::FrontierArray fa;
  fa.robot = "robot_1";
  fa.frontiers.resize(3);
  fa.frontiers[0].point.x = std::nan("");
  fa.frontiers[1].point.y = std::numeric_limits<double>::infinity();
  std::vector<ros::Publisher> pubs;
  for (const char* topic : {"/acslam/merged_map", "/acslam/team_map", "/acslam/iou_map", "/robot_0/map", "/ext/map"})
    pubs.push_back(nh.advertise<nav_msgs::OccupancyGrid>(topic, 1));
  ros::Publisher status_pub = nh.advertise<acslam::AgentStatus>("/acslam/agent_status", 5);
  ros::Publisher frontier_pub = nh.advertise<acslam::FrontierArray>("/robot_1/frontiers", 5);
  ASSERT_TRUE(waitFor([&] { return status_pub.getNumSubscribers() >= 2 && pubs[0].getNumSubscribers() >= 2; }, 10));
  for (int k = 0; k < 5; ++k) {
    for (auto& p : pubs) p.publish(k % 2 ? bad : nan_origin);
    status_pub.publish(st);
    status_pub.publish(stranger);
    frontier_pub.publish(fa);
    ros::spinOnce();
    ros::WallDuration(0.1).sleep();
  }
  // a merge-points request for an agent outside the team is refused, not fatal
  actionlib::SimpleActionClient<acslam::MergePointsAction> merge("/acslam/merge_points", true);
  ASSERT_TRUE(merge.waitForServer(ros::Duration(10.0)));
  acslam::MergePointsGoal g;
  g.robot = "robot_9";
  merge.sendGoal(g);
  ASSERT_TRUE(merge.waitForResult(ros::Duration(10.0)));
  EXPECT_EQ(merge.getState(), actionlib::SimpleClientGoalState::ABORTED);
  // everyone still runs: the agent still reports, the server still publishes
  const ros::Time before = run.status["robot_0"].header.stamp;
  const std::string server_before = run.server_status;
  EXPECT_TRUE(waitFor([&] { return run.status["robot_0"].header.stamp > before && run.server_status != server_before; }, 20))
      << "the agent or the server stopped after the corrupt messages";
  std::vector<std::string> nodes;
  ASSERT_TRUE(ros::master::getNodes(nodes));
  for (const char* n : {"/robot_0_agent", "/server", "/map_merger"})
    EXPECT_NE(std::find(nodes.begin(), nodes.end(), n), nodes.end()) << n << " died";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_distributed");
  return RUN_ALL_TESTS();
}

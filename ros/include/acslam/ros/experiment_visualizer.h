// Publishes a running experiment for rviz and rosbag: the experiment node's ~visualize. Plain
// ROS glue on what the runner's on_cycle gives (the executor and each agent's SLAM), only read.
//
// Frames: `map` is the common frame (robot_0's start); `<agent>/map` is an agent's SLAM frame
// (its start pose, at its frame height: a UAV's altitude), static on /tf_static;
// `<agent>/base_link` its SLAM estimate, on /tf. Stamps and /clock are the simulated time, so
// rviz and rosbag run with /use_sim_time. Topics (private namespace of the node):
//   merged_map, ground_map, iou_map, <agent>/map   nav_msgs/OccupancyGrid, frame map
//   <agent>/trajectory, <agent>/plan               nav_msgs/Path, frame map
//   frontiers                                      visualization_msgs/MarkerArray, frame map (ns <agent>/detected, <agent>/filtered)
//   goals                                          geometry_msgs/PoseArray, frame map
//   pose_graph                                     visualization_msgs/MarkerArray, frames <agent>/map (ns <agent>)
//   robots                                         visualization_msgs/MarkerArray, frames <agent>/base_link
// All latched, so that a viewer joining late sees the latest state. Everything is converted and
// published at most `rate` times per simulated second (the trajectories still sample every
// decision cycle), from the first cycle after t = 0 (time 0 is "no time yet" for ROS).
#pragma once

#include <string>
#include <vector>

#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "acslam/experiment/runner.h"

namespace acslam {

class ExperimentVisualizer {
 public:
  // rate: Hz of simulated time (> 0; throws acslam::Error otherwise).
  ExperimentVisualizer(ros::NodeHandle& pnh, double rate);

  // The runner's on_cycle.
  void onCycle(double t, const Executor& executor, const std::vector<experiment::AgentSlamView>& slam);

  long updates() const { return updates_; }           // publications so far
  double wallSeconds() const { return wall_s_; }      // spent in onCycle
  double period() const { return period_; }           // s of simulated time between updates

  // Waits (wall time, at most timeout_s) until /clock and /tf each have a subscriber: a recorder
  // started next to the node (rosbag record --regex polls the master) must be connected before a
  // short run publishes its few unlatched messages. Meanwhile it publishes /clock at 1 ns, the
  // valid time such a node (with /use_sim_time) waits for before it subscribes. True when both
  // have a subscriber.
  bool waitForSubscribers(double timeout_s) const;

 private:
  struct Agent {
    std::string name;
    bool is_uav = false;
    double height = 0.0;
    ros::Publisher map, trajectory, plan;
    nav_msgs::Path track;
  };
  void start(const Executor& executor, const std::vector<experiment::AgentSlamView>& slam);
  void publish(double t, const Executor& executor, const std::vector<experiment::AgentSlamView>& slam);

  ros::NodeHandle pnh_;
  double period_;
  double next_ = 0.0;
  long updates_ = 0;
  double wall_s_ = 0.0;
  ros::Publisher clock_, merged_, ground_, iou_, frontiers_, goals_, graph_, robots_;
  ros::Publisher tf_;  // /tf (tf2_msgs/TFMessage), what tf2_ros::TransformBroadcaster publishes, with a subscriber count
  tf2_ros::StaticTransformBroadcaster static_tf_;
  std::vector<Agent> agents_;
};

}  // namespace acslam

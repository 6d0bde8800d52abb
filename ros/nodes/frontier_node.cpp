// frontier_node: runs the configured frontier detectors and filter chain on a
// nav_msgs/OccupancyGrid topic. The robot position (for detectors that need it) comes from tf2
// (global_frame -> robot_frame), or from ~robot_x/~robot_y when no transform is available.
//
// Parameters: ~config (path of the plugin YAML, required), ~global_frame (map),
// ~robot_frame (base_link), ~robot_x, ~robot_y (0).
// Subscribes: map (nav_msgs/OccupancyGrid). Publishes: ~frontiers (geometry_msgs/PoseArray,
// after the filters), ~frontiers_detected (PoseArray, before), ~markers (MarkerArray).
// Sets ~loaded_plugins (list of "id=type") once every plugin is loaded.
#include <ros/ros.h>
#include <tf2_ros/transform_listener.h>

#include "acslam/errors.h"
#include "acslam/frontier_pipeline.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/plugin_host.h"

namespace {

class FrontierNode {
 public:
  FrontierNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, acslam::LoadedPlugins plugins)
      : plugins_(std::move(plugins)), tf_listener_(tf_buffer_) {
    pnh.param<std::string>("global_frame", global_frame_, "map");
    pnh.param<std::string>("robot_frame", robot_frame_, "base_link");
    pnh.param("robot_x", robot_x_, 0.0);
    pnh.param("robot_y", robot_y_, 0.0);
    pub_filtered_ = pnh.advertise<geometry_msgs::PoseArray>("frontiers", 1, true);
    pub_detected_ = pnh.advertise<geometry_msgs::PoseArray>("frontiers_detected", 1, true);
    pub_markers_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
    sub_ = nh.subscribe("map", 1, &FrontierNode::onMap, this);
  }

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    acslam::GridMap map;
    try {
      map = acslam::fromOccupancyGrid(*msg);
    } catch (const acslam::Error& e) {
      ROS_ERROR_THROTTLE(5.0, "frontier_node: ignoring map: %s", e.what());
      return;
    }
    acslam::RobotState robot;
    robot.name = robot_frame_;
    robot.pose = {robot_x_, robot_y_, 0.0};
    try {
      const auto t = tf_buffer_.lookupTransform(global_frame_, robot_frame_, ros::Time(0));
      robot.pose = {t.transform.translation.x, t.transform.translation.y, 0.0};
    } catch (const tf2::TransformException&) {
      // no tf: keep the configured position
    }
    robot.local_map = &map;
    acslam::ExplorationContext ctx;
    ctx.robots.push_back(robot);
    ctx.merged_map = &map;
    ctx.time = msg->header.stamp.toSec();
    try {
      const auto r = acslam::runFrontierPipeline(ctx, plugins_.detectorPtrs(), plugins_.filterPtrs());
      const std::string frame = msg->header.frame_id.empty() ? global_frame_ : msg->header.frame_id;
      pub_detected_.publish(acslam::toPoseArray(r.detected, frame, msg->header.stamp));
      pub_filtered_.publish(acslam::toPoseArray(r.filtered, frame, msg->header.stamp));
      pub_markers_.publish(acslam::toMarkers(map, r.filtered, frame, msg->header.stamp, "frontiers"));
      ROS_DEBUG("frontier_node: %zu detected, %zu after filters", r.detected.size(), r.filtered.size());
    } catch (const acslam::Error& e) {
      ROS_ERROR_THROTTLE(5.0, "frontier_node: %s", e.what());
    }
  }

  acslam::LoadedPlugins plugins_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::string global_frame_, robot_frame_;
  double robot_x_ = 0.0, robot_y_ = 0.0;
  ros::Publisher pub_filtered_, pub_detected_, pub_markers_;
  ros::Subscriber sub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "frontier_node");
  ros::NodeHandle nh, pnh("~");
  std::string config;
  if (!pnh.getParam("config", config) || config.empty()) {
    ROS_FATAL("frontier_node: parameter ~config (path of the plugin YAML) is required");
    return 2;
  }
  try {
    acslam::PluginHost host;
    acslam::ConfigOptions opt;
    opt.required_slots = {"frontier_detectors"};
    const auto cfg = acslam::loadConfig(config, host.catalog(), opt);
    acslam::LoadedPlugins plugins = host.load(cfg);
    pnh.setParam("loaded_plugins", plugins.summary);
    ROS_INFO("frontier_node: loaded %zu plugins from %s", plugins.summary.size(), config.c_str());
    FrontierNode node(nh, pnh, std::move(plugins));
    ros::spin();
  } catch (const acslam::Error& e) {
    ROS_FATAL("frontier_node: %s", e.what());
    return 2;
  }
  return 0;
}

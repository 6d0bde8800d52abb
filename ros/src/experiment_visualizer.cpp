#include "acslam/ros/experiment_visualizer.h"

#include <chrono>

#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include "acslam/errors.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/slam_conversions.h"
#include "acslam/slam/agent_slam.h"

namespace acslam {
namespace {

// The colours of map.png (runner.cpp), per agent in team order.
std_msgs::ColorRGBA agentColor(std::size_t i, float alpha = 1.0f) {
  static const float rgb[][3] = {{0.0f, 0.24f, 0.78f}, {1.0f, 0.55f, 0.0f}, {0.16f, 0.67f, 0.16f},
                                 {0.71f, 0.0f, 0.71f}, {0.78f, 0.0f, 0.0f}};
  std_msgs::ColorRGBA c;
  c.r = rgb[i % 5][0];
  c.g = rgb[i % 5][1];
  c.b = rgb[i % 5][2];
  c.a = alpha;
  return c;
}

// Messages a subscriber may lag behind before roscpp drops the oldest (the run publishes in
// bursts, far faster than real time; rosbag should get them all).
constexpr uint32_t kQueue = 20;

std::vector<Point2D> points(const Frontiers& frontiers) {
  std::vector<Point2D> p;
  p.reserve(frontiers.size());
  for (const Frontier& f : frontiers) p.push_back(f.point);
  return p;
}

bool isList(const visualization_msgs::Marker& m) {
  using M = visualization_msgs::Marker;
  return m.type == M::LINE_LIST || m.type == M::LINE_STRIP || m.type == M::SPHERE_LIST || m.type == M::CUBE_LIST ||
         m.type == M::POINTS;
}

}  // namespace

ExperimentVisualizer::ExperimentVisualizer(ros::NodeHandle& pnh, double rate) : pnh_(pnh) {
  if (!(rate > 0.0))
    throw Error("visualizer: rate " + std::to_string(rate) + " must be > 0 (Hz of simulated time)");
  period_ = 1.0 / rate;
  ros::NodeHandle nh;
  clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", kQueue);
  tf_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  merged_ = pnh_.advertise<nav_msgs::OccupancyGrid>("merged_map", kQueue, true);
  ground_ = pnh_.advertise<nav_msgs::OccupancyGrid>("ground_map", kQueue, true);
  iou_ = pnh_.advertise<nav_msgs::OccupancyGrid>("iou_map", kQueue, true);
  frontiers_ = pnh_.advertise<visualization_msgs::MarkerArray>("frontiers", kQueue, true);
  goals_ = pnh_.advertise<geometry_msgs::PoseArray>("goals", kQueue, true);
  graph_ = pnh_.advertise<visualization_msgs::MarkerArray>("pose_graph", kQueue, true);
  robots_ = pnh_.advertise<visualization_msgs::MarkerArray>("robots", kQueue, true);
}

bool ExperimentVisualizer::waitForSubscribers(double timeout_s) const {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  // A node with /use_sim_time (rosbag record) waits for a valid time before it subscribes to
  // anything else: give it one, 1 ns of simulated time (time 0 is "no time" for ROS), before the
  // run's first /clock at viz_rate.
  rosgraph_msgs::Clock start;
  start.clock = ros::Time(0, 1);
  while (clock_.getNumSubscribers() == 0 || tf_.getNumSubscribers() == 0) {
    if (!ros::ok() || std::chrono::steady_clock::now() >= until) return false;
    if (clock_.getNumSubscribers() > 0) clock_.publish(start);
    ros::WallDuration(0.02).sleep();
  }
  return true;
}

namespace {
Pose2D viewPose(const experiment::AgentSlamView& v) {
  if (v.slam) return v.slam->basePose();
  return v.survey ? v.survey->pose : Pose2D{};
}
}  // namespace

void ExperimentVisualizer::start(const Executor& e, const std::vector<experiment::AgentSlamView>& slam) {
  if (slam.size() != e.team().size())
    throw Error("visualizer: " + std::to_string(slam.size()) + " SLAM views for a team of " +
                std::to_string(e.team().size()));
  std::vector<geometry_msgs::TransformStamped> starts;
  for (std::size_t i = 0; i < e.team().size(); ++i) {
    const AgentSpec& a = e.team()[i];
    Agent g;
    g.name = a.name;
    g.is_uav = a.is_uav;
    g.height = slam[i].frame_height;
    g.map = pnh_.advertise<nav_msgs::OccupancyGrid>(a.name + "/map", kQueue, true);
    g.trajectory = pnh_.advertise<nav_msgs::Path>(a.name + "/trajectory", kQueue, true);
    if (!a.is_uav) g.plan = pnh_.advertise<nav_msgs::Path>(a.name + "/plan", kQueue, true);
    g.track.header.frame_id = "map";
    agents_.push_back(std::move(g));
    starts.push_back(toTransform(a.start, slam[i].frame_height, "map", a.name + "/map", ros::Time(0)));
  }
  static_tf_.sendTransform(starts);
}

void ExperimentVisualizer::onCycle(double t, const Executor& e, const std::vector<experiment::AgentSlamView>& slam) {
  const auto t0 = std::chrono::steady_clock::now();
  if (agents_.empty()) start(e, slam);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    geometry_msgs::PoseStamped p;
    p.header.frame_id = "map";
    p.header.stamp = ros::Time(t);
    p.pose = toPose(e.commonPose(i, viewPose(slam[i])), agents_[i].height);
    agents_[i].track.poses.push_back(p);
  }
  if (t > 0.0 && t + 1e-9 >= next_) {
    while (next_ <= t + 1e-9) next_ += period_;
    publish(t, e, slam);
    ++updates_;
  }
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void ExperimentVisualizer::publish(double t, const Executor& e, const std::vector<experiment::AgentSlamView>& slam) {
  const ros::Time stamp(t);
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_.publish(clock);

  std::vector<geometry_msgs::TransformStamped> tfs;
  visualization_msgs::MarkerArray frontiers, graph, robots;
  geometry_msgs::PoseArray goals;
  goals.header.frame_id = "map";
  goals.header.stamp = stamp;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& a = agents_[i];
    const AgentSlam* s = slam[i].slam;
    const std::string base = a.name + "/base_link";
    tfs.push_back(toTransform(viewPose(slam[i]), 0.0, a.name + "/map", base, stamp));

    a.track.header.stamp = stamp;
    a.trajectory.publish(a.track);
    if (!e.localMap(i).empty()) a.map.publish(toOccupancyGrid(e.localMap(i), "map", stamp));

    if (s) {  // (a UAV whose survey was read from a file has no pose graph in this run)
      const visualization_msgs::MarkerArray g =
          toPoseGraphMarkers(s->tracker().keyframes(), s->tracker().edges(), a.name + "/map", stamp, a.name);
      graph.markers.insert(graph.markers.end(), g.markers.begin(), g.markers.end());
    }

    visualization_msgs::Marker arrow;
    arrow.header.frame_id = base;
    arrow.header.stamp = stamp;
    arrow.ns = a.name;
    arrow.id = 0;
    arrow.type = visualization_msgs::Marker::ARROW;
    arrow.action = visualization_msgs::Marker::ADD;
    arrow.frame_locked = true;
    arrow.pose.orientation.w = 1.0;
    arrow.scale.x = 0.5;
    arrow.scale.y = arrow.scale.z = 0.12;
    arrow.color = agentColor(i);
    visualization_msgs::Marker label = arrow;
    label.id = 1;
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.pose.position.z = 0.4;
    label.scale.x = label.scale.y = 0.0;
    label.scale.z = 0.3;
    label.text = a.name;
    robots.markers.push_back(arrow);
    robots.markers.push_back(label);

    if (a.is_uav) continue;
    const RobotRecord& r = e.record(i);
    a.plan.publish(toPathMsg(r.path, "map", stamp));
    std_msgs::ColorRGBA dim;
    dim.r = dim.g = dim.b = 0.55f;
    dim.a = 0.8f;
    frontiers.markers.push_back(toSphereList(points(r.detected), 0.0, "map", stamp, a.name + "/detected", 0, 0.12, dim));
    frontiers.markers.push_back(
        toSphereList(points(r.latest), 0.05, "map", stamp, a.name + "/filtered", 0, 0.25, agentColor(i)));
    if (r.has_goal) goals.poses.push_back(toPose({r.goal.x, r.goal.y, 0.0}));
  }
  // rviz rejects list markers without points: delete the (ns, id) instead
  for (auto& m : graph.markers)
    if (isList(m) && m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
  tf2_msgs::TFMessage tf_msg;
  tf_msg.transforms = std::move(tfs);
  tf_.publish(tf_msg);
  if (!e.teamMap().empty()) merged_.publish(toOccupancyGrid(e.teamMap(), "map", stamp));
  if (!e.groundMap().empty()) ground_.publish(toOccupancyGrid(e.groundMap(), "map", stamp));
  if (!e.iou().map.empty()) iou_.publish(toOccupancyGrid(e.iou().map, "map", stamp));
  frontiers_.publish(frontiers);
  goals_.publish(goals);
  graph_.publish(graph);
  robots_.publish(robots);
}

}  // namespace acslam

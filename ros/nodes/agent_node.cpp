// agent_node: one robot's nodes of the paper's architecture in one process, over the same core
// and plugins as the lockstep runner: its ORB SLAM and OctoMap mapping on its RGB-D camera,
// local frontier detection and filters, the path follower, re-localization; the server stages
// through the MergePoints and ChooseGoals actions of server_node. A UAV's agent runs SLAM and
// mapping only. Time is ROS time (use_sim_time with sim_ode's /clock).
//
// Parameters (private): ~robot (its name in the world, required), ~world (world YAML: the team
// and the known initial poses, its camera; nothing of the geometry), ~method (preset or YAML,
// "ours"), ~server_timeout (wall s per action call, 1.0), ~status_period (s, 1.0), ~use_odom
// (true: wheel odometry <robot>/odom is the tracker's motion prior and its world frame; tracking
// starts with the first odometry message).
// Interop: ~map_topic (a nav_msgs/OccupancyGrid topic to take the map from instead of the
// internal SLAM; then ~pose_source must be tf), ~pose_source ("slam" or "tf": the pose from
// tf2, ~map_frame -> ~base_frame), ~map_frame (default: the map topic's frame, else
// <robot>/map), ~base_frame (<robot>/base_link), ~move_base (a move_base_msgs/MoveBaseAction
// name: goals go to it instead of the internal path follower; empty = internal).
// Subscribes: <robot>/camera/rgb/image_raw (mono8), <robot>/camera/depth/image_raw (32FC1),
// <robot>/odom, <robot>/scan, /acslam/agent_status, /acslam/merged_map, /acslam/team_map,
// /acslam/iou_map. Publishes: <robot>/map (its grid, frame <robot>/map, latched),
// <robot>/frontiers (acslam/FrontierArray, common frame), <robot>/pose_graph (acslam/SlamGraph),
// <robot>/map_points (sensor_msgs/PointCloud2: every keyframe's ORB map points at its current
// pose, frame <robot>/map, with the pose graph every fifth decision cycle while someone
// subscribes),
// <robot>/plan (nav_msgs/Path), <robot>/goal_events (acslam/GoalRecord: each goal when issued and
// when it ends), <robot>/cmd_vel, /acslam/agent_status (acslam/AgentStatus).
// Exit code 2 for a bad parameter or preset (the message names it), 1 for another error.
#include <cstdio>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <deque>
#include <map>
#include <memory>

#include "acslam/AgentStatus.h"
#include "acslam/GoalRecord.h"
#include "acslam/SlamGraph.h"
#include "acslam/errors.h"
#include "acslam/memory_tuning.h"
#include "acslam/experiment/runner.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/distributed.h"
#include "acslam/ros/experiment_launcher.h"
#include "acslam/ros/slam_conversions.h"
#include "acslam/sim/slam_adapters.h"
#include "acslam/slam/agent_slam.h"
#include "acslam/slam/uncertainty.h"

namespace {

using namespace acslam;

// The next time of a schedule with period p after t (O(1): under wall-clock ROS time the first
// call comes ~1.8e9 s after 0).
void advance(double& next, double t, double p) {
  if (next <= t) next += p * (std::floor((t - next) / p) + 1.0);
}

Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, std::remainder(a.yaw + b.yaw, 2 * M_PI)};
}
Point2D toLocal(const Pose2D& frame, const Point2D& p) {  // common -> the agent's frame
  const double c = std::cos(frame.yaw), s = std::sin(frame.yaw), dx = p.x - frame.x, dy = p.y - frame.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

uint8_t toMsgState(SlamState s) {
  return s == SlamState::Ok ? SlamStatus::OK : s == SlamState::Lost ? SlamStatus::LOST : SlamStatus::NOT_INITIALIZED;
}
SlamState fromMsgState(uint8_t s) {
  return s == SlamStatus::OK ? SlamState::Ok : s == SlamStatus::LOST ? SlamState::Lost : SlamState::NotInitialized;
}

struct Remote {  // another agent, as its status messages tell
  bool known = false;
  Pose2D slam_pose;
  SlamState state = SlamState::NotInitialized;
  double dopt = 0;
  bool has_goal = false;
  Point2D goal;
};

class Agent {
 public:
  Agent(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh) {
    pnh.param<std::string>("robot", robot_, "");
    pnh.param<std::string>("world", world_, "");
    pnh.param<std::string>("method", method_, "ours");
    pnh.param("server_timeout", server_timeout_, 1.0);
    pnh.param("status_period", status_period_, 1.0);
    pnh.param<std::string>("map_topic", map_topic_, "");
    pnh.param<std::string>("pose_source", pose_source_, "slam");
    pnh.param<std::string>("map_frame", map_frame_, "");
    pnh.param<std::string>("base_frame", base_frame_, "");
    pnh.param<std::string>("move_base", move_base_, "");
    pnh.param("use_odom", use_odom_, true);
    if (robot_.empty()) throw ConfigError("~robot", "is required (the agent's name in the world)");
    if (world_.empty()) throw ConfigError("~world", "is required (the world YAML with the team)");
    if (!(server_timeout_ > 0)) throw ConfigError("~server_timeout", "'" + std::to_string(server_timeout_) + "' must be > 0");
    if (!(status_period_ > 0)) throw ConfigError("~status_period", "'" + std::to_string(status_period_) + "' must be > 0");
    if (pose_source_ != "slam" && pose_source_ != "tf")
      throw ConfigError("~pose_source", "'" + pose_source_ + "' must be slam or tf");
    if (!map_topic_.empty() && pose_source_ != "tf")
      throw ConfigError("~pose_source", "'" + pose_source_ + "': with ~map_topic '" + map_topic_ +
                                            "' the pose must come from tf too (the internal SLAM is not run)");
    if (base_frame_.empty()) base_frame_ = robot_ + "/base_link";

    team_ = dist::loadTeam(world_);
    own_ = team_.index(robot_, "~robot");
    method_loaded_ = loadMethod(method_, host_);
    settings_ = method_loaded_.settings;
    experiment::configureCameras(team_.robots, settings_);
    const sim::RobotSpec& spec = team_.robots[own_];
    is_uav_ = spec.type == sim::AgentType::Uav;
    start_ = team_.agents[own_].start;
    remotes_.resize(team_.agents.size());

    if (map_topic_.empty())
      slam_ = std::make_unique<AgentSlam>(sim::pinholeCamera(spec.camera), sim::baseToCamera(spec),
                                          experiment::slamParams(spec, settings_, team_.odometry_noise));
    if (!is_uav_) {
      link_ = std::make_unique<dist::ActionServerLink>(robot_, server_timeout_);
      merge_ = std::make_unique<RemoteMergeFilter>(link_.get());
      alloc_ = std::make_unique<RemoteAllocator>(link_.get());
      merge_->initialize("server:merge_points", ParamSet{});
      alloc_->initialize("server:choose_goals", ParamSet{});
      ExecutorPlugins p = method_loaded_.plugins;
      p.server_filters = {merge_.get()};
      p.allocator = alloc_.get();
      executor_ = std::make_unique<Executor>(team_.agents, p, settings_.executor);
      executor_->setOwnAgent(own_);
      executor_->setSharedMaps({}, {}, {});
    }

    const std::string ns = robot_ + "/";
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>(ns + "map", 1, true);
    frontiers_pub_ = nh.advertise<FrontierArray>(ns + "frontiers", 2);
    graph_pub_ = nh.advertise<SlamGraph>(ns + "pose_graph", 1, true);
    // not latched: the cloud is built only while someone subscribes, so a latched one could be
    // any age for the next subscriber
    points_pub_ = nh.advertise<sensor_msgs::PointCloud2>(ns + "map_points", 1);
    plan_pub_ = nh.advertise<nav_msgs::Path>(ns + "plan", 1, true);
    goal_pub_ = nh.advertise<acslam::GoalRecord>(ns + "goal_events", 50);
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>(ns + "cmd_vel", 1);
    status_pub_ = nh.advertise<AgentStatus>(dist::kStatusTopic, 20);
    subs_.push_back(nh.subscribe<nav_msgs::Odometry>(ns + "odom", 5, &Agent::onOdom, this));
    subs_.push_back(nh.subscribe<sensor_msgs::LaserScan>(ns + "scan", 2, &Agent::onScan, this));
    subs_.push_back(nh.subscribe<AgentStatus>(dist::kStatusTopic, 20, &Agent::onStatus, this));
    subs_.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(dist::kMergedMapTopic, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
      if (dist::readGrid(*m, &merged_, "agent " + robot_ + ": " + dist::kMergedMapTopic)) maps_dirty_ = true;
    }));
    subs_.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(dist::kTeamMapTopic, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
      if (dist::readGrid(*m, &team_map_, "agent " + robot_ + ": " + dist::kTeamMapTopic)) maps_dirty_ = true;
    }));
    subs_.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(dist::kIouMapTopic, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
      if (dist::readGrid(*m, &iou_.map, "agent " + robot_ + ": " + dist::kIouMapTopic)) maps_dirty_ = true;
    }));
    if (map_topic_.empty()) {
      subs_.push_back(nh.subscribe<sensor_msgs::Image>(ns + "camera/rgb/image_raw", 2, [this](const sensor_msgs::Image::ConstPtr& m) {
        rgb_ = m;
        tryFrame();
      }));
      subs_.push_back(nh.subscribe<sensor_msgs::Image>(ns + "camera/depth/image_raw", 2, [this](const sensor_msgs::Image::ConstPtr& m) {
        depth_ = m;
        tryFrame();
      }));
    } else {
      subs_.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(map_topic_, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
        if (!dist::readGrid(*m, &external_map_, "agent " + robot_ + ": " + map_topic_)) return;
        if (map_frame_.empty()) map_frame_ = m->header.frame_id;
      }));
    }
    if (pose_source_ == "tf") {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    }
    if (map_frame_.empty() && map_topic_.empty()) map_frame_ = dist::slamFrame(robot_);
    std::string loaded;
    for (const auto& s : method_loaded_.loaded.summary) loaded += (loaded.empty() ? "" : ", ") + s;
    ROS_INFO("agent %s (%s): method %s (%s); map from %s, pose from %s, %s", robot_.c_str(), is_uav_ ? "uav" : "ground",
             method_.c_str(), loaded.c_str(), map_topic_.empty() ? "its SLAM" : map_topic_.c_str(), pose_source_.c_str(),
             is_uav_ ? "maps only" : !move_base_.empty() ? ("goals to " + move_base_).c_str() : "its own path follower");
  }

  void spin() {
    const double control_period = 1.0 / settings_.control_rate;
    double next_control = 0, next_status = 0;
    while (ros::ok()) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.001));
      const double t = ros::Time::now().toSec();
      if (t <= 0) continue;  // no /clock yet
      decideUpTo(t);
      if (executor_ && t >= next_control) {
        control(t);
        publishGoalEvents(t);
        advance(next_control, t, control_period);
      }
      if (t >= next_status) {
        publishStatus(t);
        advance(next_status, t, status_period_);
      }
    }
    if (executor_) cmd_pub_.publish(geometry_msgs::Twist());
  }

 private:
  // Runs the decision cycles due at or before t, each at its scheduled time. Called before a
  // frame is tracked too, so that a cycle due at t sees exactly the frames stamped before t, as
  // in the lockstep run (and the first cycle, at 0, sees no map: the robot turns in place first).
  void decideUpTo(double t) {
    if (t < next_decision_) return;
    const double due = next_decision_;
    advance(next_decision_, t, settings_.executor.decision_period);
    decide(due);
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    const Pose2D p = dist::pose2DOf(m->pose.pose);
    if (has_odom_) distance_ += std::hypot(p.x - odom_.x, p.y - odom_.y);
    odom_ = p;
    has_odom_ = true;
    odom_history_.emplace_back(m->header.stamp.toSec(), p);
    while (odom_history_.size() > 200) odom_history_.pop_front();
  }
  // the odometry of a frame's instant (the newest not after it): frames may be processed after
  // later odometry arrived, and a prior from the future misleads the tracker
  const Pose2D* odomAt(double stamp) const {
    const Pose2D* best = nullptr;
    for (const auto& [t, p] : odom_history_) {
      if (t > stamp + 1e-6) break;
      best = &p;
    }
    return best ? best : has_odom_ ? &odom_ : nullptr;
  }
  void onScan(const sensor_msgs::LaserScan::ConstPtr& m) { scan_ = dist::fromMsg(*m); }
  void onStatus(const AgentStatus::ConstPtr& m) {
    if (m->robot == robot_) return;
    std::size_t k = 0;
    for (; k < team_.agents.size() && team_.agents[k].name != m->robot; ++k) {}
    if (k == team_.agents.size()) {
      ROS_WARN_THROTTLE(10.0, "agent %s: status of '%s', who is not in the world's team: ignored", robot_.c_str(), m->robot.c_str());
      return;
    }
    if (!dist::finiteStatus(m->slam_pose, m->goal, m->slam.dopt)) {
      ROS_WARN_THROTTLE(10.0, "agent %s: status of %s with non-finite numbers: ignored", robot_.c_str(), m->robot.c_str());
      return;
    }
    Remote& r = remotes_[k];
    r.known = true;
    r.slam_pose = {m->slam_pose.x, m->slam_pose.y, m->slam_pose.theta};
    r.state = fromMsgState(m->slam.state);
    r.dopt = m->slam.dopt;
    r.has_goal = m->has_goal;
    r.goal = {m->goal.x, m->goal.y};
  }
  // one RGB-D frame = an intensity and a depth image of the same stamp; at the SLAM rate
  void tryFrame() {
    if (!rgb_ || !depth_ || rgb_->header.stamp != depth_->header.stamp) return;
    const double stamp = depth_->header.stamp.toSec();
    if (use_odom_ && !has_odom_) {
      // the SLAM's world frame is the odometry frame from its first frame on: no frame before it
      ROS_WARN_THROTTLE(5.0, "agent %s: waiting for %s/odom before tracking", robot_.c_str(), robot_.c_str());
      return;
    }
    if (last_frame_ >= 0 && stamp - last_frame_ < 1.0 / settings_.slam_rate - 1e-3) return;
    last_frame_ = stamp;
    decideUpTo(stamp);
    ++frames_;
    frame_lag_ = std::max(frame_lag_, ros::Time::now().toSec() - stamp);
    try {
      const cv::Mat gray = dist::toMat(*rgb_), depth = dist::toMat(*depth_);
      slam_->process(gray, depth, stamp, use_odom_ ? odomAt(stamp) : nullptr);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "agent %s: frame at %.2f s dropped: %s", robot_.c_str(), stamp, e.what());
    }
    rgb_.reset();
    depth_.reset();
  }
  bool tfPose(Pose2D* out) {
    if (map_frame_.empty()) return false;
    try {
      const auto tr = tf_buffer_->lookupTransform(map_frame_, base_frame_, ros::Time(0));
      geometry_msgs::Pose p;
      p.position.x = tr.transform.translation.x;
      p.position.y = tr.transform.translation.y;
      p.orientation = tr.transform.rotation;
      *out = dist::pose2DOf(p);
      return true;
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "agent %s: no pose from tf (%s -> %s): %s", robot_.c_str(), map_frame_.c_str(), base_frame_.c_str(), e.what());
      return false;
    }
  }
  AgentInput ownInput(bool with_graph) {
    AgentInput in;
    if (slam_) {
      in.pose = slam_->basePose();
      in.state = slam_->tracker().state();
      in.dopt = slam_->dOptimality();
      in.grid = &slam_->grid();
      if (with_graph) in.graph = &slam_->graphView();
    } else {
      in.state = external_map_.empty() ? SlamState::NotInitialized : SlamState::Ok;
      in.grid = external_map_.empty() ? nullptr : &external_map_;
    }
    if (pose_source_ == "tf") {
      Pose2D p;
      if (tfPose(&p)) in.pose = p, last_tf_pose_ = p;
      else in.pose = last_tf_pose_;
    }
    in.scan = scan_;
    return in;
  }
  std::vector<AgentInput> inputs(bool with_graph) {
    std::vector<AgentInput> in(team_.agents.size());
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (k == own_) continue;
      const Remote& r = remotes_[k];
      in[k].remote = true;
      in[k].pose = r.slam_pose;
      in[k].state = r.state;
      in[k].dopt = r.dopt;
      in[k].remote_has_goal = r.known && r.has_goal;
      in[k].remote_goal = r.goal;
    }
    in[own_] = ownInput(with_graph);
    return in;
  }

  void decide(double t) {
    if (slam_) slam_->updateGrid();
    const ros::Time now(t);
    const GridMap* grid = slam_ ? &slam_->grid() : (external_map_.empty() ? nullptr : &external_map_);
    if (grid && !grid->empty()) map_pub_.publish(toOccupancyGrid(*grid, dist::slamFrame(robot_), now));
    if (slam_ && ++cycles_ % 5 == 1) publishGraph(now);
    if (!executor_) return;
    if (maps_dirty_) {
      executor_->setSharedMaps(merged_, team_map_, iou_);
      maps_dirty_ = false;
    }
    const std::size_t goals_before = executor_->record(own_).goal_log.size();
    try {
      executor_->maybeDecide(t, inputs(true));
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "agent %s: decision cycle at %.1f s failed: %s", robot_.c_str(), t, e.what());
      return;
    }
    const RobotRecord& r = executor_->record(own_);
    FrontierArray fa;
    fa.header.stamp = now;
    fa.header.frame_id = team_.common_frame;
    fa.robot = robot_;
    fa.frontiers = dist::toMsg(r.latest);
    frontiers_pub_.publish(fa);
    if (r.goal_log.size() != goals_before) {
      plan_pub_.publish(toPathMsg(r.path, team_.common_frame, now));
      publishStatus(t);  // the server and the others learn the new goal now
    }
    publishGoalEvents(t);
  }

  void publishGoalEvents(double t) {
    const RobotRecord& r = executor_->record(own_);
    for (std::size_t k = 0; k < r.goal_log.size(); ++k) {
      const GoalEvent& g = r.goal_log[k];
      const std::string outcome = g.outcome.empty() ? "active" : g.outcome;
      if (k < goal_sent_.size() && goal_sent_[k].second == outcome) continue;
      if (k >= goal_sent_.size()) goal_sent_.resize(k + 1, {-2.0, ""});
      goal_sent_[k] = {g.t_end, outcome};
      acslam::GoalRecord m;
      m.header.stamp = ros::Time(t);
      m.header.frame_id = team_.common_frame;
      m.robot = robot_;
      m.seq = static_cast<int>(k);
      m.t_issued = g.t_issued;
      m.goal.x = g.goal.x, m.goal.y = g.goal.y;
      m.mode = toString(g.mode);
      m.t_end = g.t_end;
      m.outcome = outcome;
      m.reason = g.reason;
      goal_pub_.publish(m);
    }
  }

  void control(double t) {
    const AgentInput in = ownInput(false);
    const VelocityCommand c = executor_->control(own_, t, in);
    if (move_base_.empty()) {
      geometry_msgs::Twist tw;
      tw.linear.x = c.v;
      tw.angular.z = c.w;
      cmd_pub_.publish(tw);
      return;
    }
    // external move_base: it drives; the executor keeps supervising (reached, timeout, progress).
    // (created here, not in the constructor: actionlib waits for a valid ROS time)
    if (!mb_) mb_ = std::make_unique<actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>>(move_base_, true);
    const RobotRecord& r = executor_->record(own_);
    const bool active = r.has_goal && (r.mode == RobotMode::Exploring || r.mode == RobotMode::Relocalizing);
    if (mb_sent_) {
      const auto st = mb_->getState();
      if (st == actionlib::SimpleClientGoalState::SUCCEEDED && active && distance(r.goal, mb_goal_) < 1e-9) {
        executor_->endGoal(own_, t, Executor::GoalOutcome::Reached, "move_base: goal reached");
        mb_sent_ = false;
      } else if ((st == actionlib::SimpleClientGoalState::ABORTED || st == actionlib::SimpleClientGoalState::REJECTED) && active &&
                 distance(r.goal, mb_goal_) < 1e-9) {
        executor_->endGoal(own_, t, Executor::GoalOutcome::Failed, "move_base: " + st.toString());
        mb_sent_ = false;
      }
    }
    const RobotRecord& r2 = executor_->record(own_);
    const bool active2 = r2.has_goal && (r2.mode == RobotMode::Exploring || r2.mode == RobotMode::Relocalizing);
    if (active2 && (!mb_sent_ || distance(r2.goal, mb_goal_) > 1e-9)) {
      if (!mb_->isServerConnected()) {
        ROS_WARN_THROTTLE(5.0, "agent %s: move_base action '%s' is not available", robot_.c_str(), move_base_.c_str());
      } else {
        move_base_msgs::MoveBaseGoal g;
        g.target_pose.header.stamp = ros::Time(t);
        g.target_pose.header.frame_id = map_frame_;
        const Point2D local = toLocal(start_, r2.goal);
        g.target_pose.pose.position.x = local.x;
        g.target_pose.pose.position.y = local.y;
        g.target_pose.pose.orientation.w = 1.0;
        mb_->sendGoal(g);
        mb_goal_ = r2.goal;
        mb_sent_ = true;
        ++mb_goals_;
      }
    } else if (!active2 && mb_sent_) {
      if (!mb_->getState().isDone()) mb_->cancelGoal();
      mb_sent_ = false;
    }
    if (r2.mode == RobotMode::TurningInPlace) {  // the turn in place is the agent's own
      geometry_msgs::Twist tw;
      tw.angular.z = c.w;
      cmd_pub_.publish(tw);
    }
  }

  void publishGraph(const ros::Time& now) {
    const PoseGraphView& g = slam_->graphView();
    SlamGraph m;
    m.header.stamp = now;
    m.header.frame_id = dist::slamFrame(robot_);
    m.robot = robot_;
    for (const auto& n : g.nodes) {
      SlamGraphNode x;
      x.id = n.id;
      const Eigen::Matrix4d& T = n.pose;
      const Eigen::Quaterniond q(Eigen::Matrix3d(T.block<3, 3>(0, 0)));
      x.pose.position.x = T(0, 3), x.pose.position.y = T(1, 3), x.pose.position.z = T(2, 3);
      x.pose.orientation.x = q.x(), x.pose.orientation.y = q.y(), x.pose.orientation.z = q.z(), x.pose.orientation.w = q.w();
      m.nodes.push_back(x);
    }
    for (const auto& e : g.edges) {
      SlamGraphEdge x;
      x.from = e.from;
      x.to = e.to;
      x.loop_closure = e.loop_closure;
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) x.information[static_cast<std::size_t>(r * 6 + c)] = e.information(r, c);
      x.dopt = edgeDOptimalityFromInformation(e.information);
      m.edges.push_back(x);
    }
    graph_pub_.publish(m);
    if (points_pub_.getNumSubscribers() > 0) {
      // keyframes move only when a loop closure optimises the graph: the cloud is rebuilt when
      // keyframes were added or a closure happened, else the last one goes out again
      const Tracker& tr = slam_->tracker();
      const std::pair<std::size_t, int> version{tr.keyframes().size(), tr.loopClosures()};
      if (version != cloud_version_) {
        cloud_ = toPointCloud(mapPoints(tr.keyframes()), dist::slamFrame(robot_), now);
        cloud_version_ = version;
      }
      cloud_.header.stamp = now;
      points_pub_.publish(cloud_);
    }
  }

  void publishStatus(double t) {
    AgentStatus s;
    s.header.stamp = ros::Time(t);
    s.header.frame_id = team_.common_frame;
    s.robot = robot_;
    s.is_uav = is_uav_;
    const AgentInput in = ownInput(false);
    const Pose2D common = compose(start_, in.pose);
    s.pose.x = common.x, s.pose.y = common.y, s.pose.theta = common.yaw;
    s.slam_pose.x = in.pose.x, s.slam_pose.y = in.pose.y, s.slam_pose.theta = in.pose.yaw;
    s.slam.state = toMsgState(in.state);
    s.slam.dopt = in.dopt;
    if (slam_) {
      s.slam.keyframes = static_cast<int>(slam_->tracker().keyframes().size());
      s.slam.loop_closures = slam_->tracker().loopClosures();
      s.slam.lost_events = slam_->tracker().lostEvents();
      s.slam.frames = static_cast<int>(frames_);
      s.slam.frame_lag = frame_lag_;
      frame_lag_ = 0;
    }
    s.distance_m = distance_;
    if (executor_) {
      const RobotRecord& r = executor_->record(own_);
      s.mode = toString(r.mode);
      s.has_goal = r.has_goal;
      s.goal.x = r.goal.x, s.goal.y = r.goal.y;
      s.last_event = r.last_event;
      s.goals_issued = static_cast<int>(r.goals_issued.size());
      s.goals_reached = r.goals_reached;
      s.goals_failed = r.goals_failed;
      s.relocalizations = r.relocalizations;
      s.frontiers_detected = r.detected_total;
      s.frontiers_after_filter = r.filtered_total;
      s.server_failures = merge_->failures() + alloc_->failures();
    } else {
      s.mode = "mapping";
    }
    status_pub_.publish(s);
  }

  ros::NodeHandle& nh_;
  std::string robot_, world_, method_, map_topic_, pose_source_, map_frame_, base_frame_, move_base_;
  double server_timeout_ = 1.0, status_period_ = 1.0;
  PluginHost host_;
  LoadedMethod method_loaded_;
  experiment::Settings settings_;
  dist::Team team_;
  std::size_t own_ = 0;
  bool is_uav_ = false;
  Pose2D start_;
  std::unique_ptr<AgentSlam> slam_;
  std::unique_ptr<dist::ActionServerLink> link_;
  std::unique_ptr<RemoteMergeFilter> merge_;
  std::unique_ptr<RemoteAllocator> alloc_;
  std::unique_ptr<Executor> executor_;
  std::unique_ptr<actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>> mb_;
  bool mb_sent_ = false;
  Point2D mb_goal_;
  long mb_goals_ = 0;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  Pose2D last_tf_pose_;
  std::vector<Remote> remotes_;
  GridMap merged_, team_map_, external_map_;
  IouMap iou_;
  bool maps_dirty_ = false;
  sensor_msgs::Image::ConstPtr rgb_, depth_;
  double last_frame_ = -1, frame_lag_ = 0;
  long frames_ = 0;
  Pose2D odom_;
  std::deque<std::pair<double, Pose2D>> odom_history_;
  bool has_odom_ = false, use_odom_ = true;
  double distance_ = 0;
  RangeScan scan_;
  double next_decision_ = 0;
  long cycles_ = 0;
  ros::Publisher map_pub_, frontiers_pub_, graph_pub_, points_pub_, plan_pub_, goal_pub_, cmd_pub_, status_pub_;
  sensor_msgs::PointCloud2 cloud_;  // map_points: the last cloud and the (keyframes, loop closures) it was built at
  std::pair<std::size_t, int> cloud_version_{0, -1};
  std::vector<std::pair<double, std::string>> goal_sent_;  // per goal_log entry: t_end and outcome last published
  std::vector<ros::Subscriber> subs_;
};

}  // namespace

int main(int argc, char** argv) {
  acslam::keepFreedMemory();
  ros::init(argc, argv, "agent");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a piped terminal as they happen
  ros::NodeHandle nh, pnh("~");
  cv::setNumThreads(0);
  std::unique_ptr<Agent> agent;
  try {
    agent = std::make_unique<Agent>(nh, pnh);
  } catch (const acslam::ConfigError& e) {
    ROS_FATAL("agent: %s", e.what());
    return 2;
  } catch (const acslam::WorldError& e) {
    ROS_FATAL("agent: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_FATAL("agent: %s", e.what());
    return 1;
  }
  agent->spin();
  return 0;
}

// sim_ode node: runs the ODE world simulator and publishes what a Gazebo simulation would.
//
// Parameters: ~world (world YAML, required), ~seed (1), ~rtf (real-time factor to pace to;
// 0 = as fast as possible; default 1), ~tf_rate (Hz, sim time, 50), ~odom_rate (50),
// ~uav_pattern (true: UAVs fly a lawnmower over the world), ~uav_spacing (2.0 m), ~uav_speed (1.0 m/s),
// ~uav_hold_heading (false: a UAV turns toward each waypoint; true: it keeps its heading and
// flies sideways, as the experiment's `uav_hold_heading`),
// ~camera_rate (Hz; 0 = the world file's), ~depth_noise (m at 1 m; < 0 = the world file's),
// ~blur_sigma (px; < 0 = the world file's), ~uav_camera_range (m; 0 = the world file's): the
// distributed launch sets the lockstep experiment's values (5 Hz, 0.0012, 0.9 px, 8 m).
// ~wait_for_agents (false): hold the clock at 0 until every agent's depth image has a subscriber
// and every ground robot's cmd_vel a publisher (at most ~wait_timeout wall s, 60), so that a
// distributed run starts when its nodes are up, as the lockstep run does.
// Also <robot>/ground_truth (nav_msgs/Odometry in the world frame `map`, at ~odom_rate): for
// metrics only (the experiment monitor); no algorithm node subscribes to it.
// Publishes /clock every step (10 ms of sim time); tf: map -> <robot>/odom (spawn pose, static),
// <robot>/odom -> <robot>/base_link (wheel odometry), <robot>/base_link -> <robot>/camera_link
// -> <robot>/camera_optical_frame (static); <robot>/odom (nav_msgs/Odometry);
// <robot>/camera/depth/image_raw (32FC1), <robot>/camera/rgb/image_raw (mono8) and their
// camera_info; <robot>/scan (LaserScan). Subscribes <robot>/cmd_vel (geometry_msgs/Twist).
#include <cstdio>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2/LinearMath/Quaternion.h>

#include <chrono>
#include <thread>

#include "acslam/errors.h"
#include "acslam/ros/sim_conversions.h"
#include "acslam/sim/simulator.h"

namespace {

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child, double x, double y,
                                          double z, double yaw, const ros::Time& t) {
  geometry_msgs::TransformStamped m;
  m.header.frame_id = parent;
  m.header.stamp = t;
  m.child_frame_id = child;
  m.transform.translation.x = x;
  m.transform.translation.y = y;
  m.transform.translation.z = z;
  m.transform.rotation.z = std::sin(0.5 * yaw);
  m.transform.rotation.w = std::cos(0.5 * yaw);
  return m;
}

struct AgentIo {
  ros::Publisher odom, truth, depth, depth_info, rgb, rgb_info, scan;
  ros::Subscriber cmd;
  std::vector<acslam::Point2D> pattern;
  std::size_t next_wp = 0;
  ros::Time last_cmd;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_ode");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a piped terminal as they happen
  ros::NodeHandle nh, pnh("~");
  std::string world_path;
  if (!pnh.getParam("world", world_path) || world_path.empty()) {
    ROS_FATAL("sim_ode: parameter ~world (path of a world YAML) is required");
    return 2;
  }
  int seed = 1;
  double rtf = 1.0, tf_rate = 50.0, odom_rate = 50.0, spacing = 2.0, uav_speed = 1.0;
  bool uav_pattern = true;
  pnh.param("seed", seed, 1);
  pnh.param("rtf", rtf, 1.0);
  pnh.param("tf_rate", tf_rate, 50.0);
  pnh.param("odom_rate", odom_rate, 50.0);
  pnh.param("uav_pattern", uav_pattern, true);
  pnh.param("uav_spacing", spacing, 2.0);
  pnh.param("uav_speed", uav_speed, 1.0);
  bool uav_hold_heading = false;
  pnh.param("uav_hold_heading", uav_hold_heading, false);
  double camera_rate = 0.0, depth_noise = -1.0, blur_sigma = -1.0, uav_range = 0.0, wait_timeout = 60.0;
  bool wait_for_agents = false;
  pnh.param("wait_for_agents", wait_for_agents, false);
  pnh.param("wait_timeout", wait_timeout, 60.0);
  pnh.param("camera_rate", camera_rate, 0.0);
  pnh.param("depth_noise", depth_noise, -1.0);
  pnh.param("blur_sigma", blur_sigma, -1.0);
  pnh.param("uav_camera_range", uav_range, 0.0);
  struct Check {
    const char* name;
    double value;
    bool ok;
    const char* rule;
  };
  for (const Check& c : {Check{"seed", static_cast<double>(seed), seed >= 0, ">= 0"}, Check{"rtf", rtf, rtf >= 0, ">= 0"},
                         Check{"tf_rate", tf_rate, tf_rate > 0, "> 0"}, Check{"odom_rate", odom_rate, odom_rate > 0, "> 0"},
                         Check{"uav_spacing", spacing, spacing > 0, "> 0"}, Check{"uav_speed", uav_speed, uav_speed > 0, "> 0"},
                         Check{"camera_rate", camera_rate, camera_rate >= 0 && camera_rate <= 100, "in [0, 100]"},
                         Check{"blur_sigma", blur_sigma, blur_sigma <= 5, "<= 5 (< 0: the world file's)"},
                         Check{"uav_camera_range", uav_range, uav_range >= 0, ">= 0"},
                         Check{"wait_timeout", wait_timeout, wait_timeout > 0, "> 0"}}) {
    if (!c.ok) {
      ROS_FATAL("sim_ode: parameter ~%s = %g must be %s", c.name, c.value, c.rule);
      return 2;
    }
  }
  std::unique_ptr<acslam::sim::World> world;
  try {
    world = acslam::sim::openWorld(world_path);
  } catch (const acslam::Error& e) {
    ROS_FATAL("sim_ode: %s", e.what());
    return 2;
  }
  for (auto& r : world->spec.robots) {
    if (camera_rate > 0) r.camera.rate_hz = camera_rate;
    if (depth_noise >= 0) r.camera.depth_noise = depth_noise;
    if (blur_sigma >= 0) r.camera.blur_sigma = blur_sigma;
    if (uav_range > 0 && r.type == acslam::sim::AgentType::Uav) r.camera.max_range = uav_range;
  }
  acslam::sim::Simulator sim(*world, {0.01, static_cast<uint64_t>(seed)});
  ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 100);
  tf2_ros::TransformBroadcaster tf;
  tf2_ros::StaticTransformBroadcaster static_tf;
  std::vector<AgentIo> io(sim.agents());
  std::vector<geometry_msgs::TransformStamped> statics;
  for (std::size_t i = 0; i < sim.agents(); ++i) {
    const auto& r = sim.robot(i);
    const std::string ns = r.name + "/";
    AgentIo& a = io[i];
    a.odom = nh.advertise<nav_msgs::Odometry>(ns + "odom", 50);
    a.truth = nh.advertise<nav_msgs::Odometry>(ns + "ground_truth", 50);
    a.depth = nh.advertise<sensor_msgs::Image>(ns + "camera/depth/image_raw", 2);
    a.depth_info = nh.advertise<sensor_msgs::CameraInfo>(ns + "camera/depth/camera_info", 2);
    a.rgb = nh.advertise<sensor_msgs::Image>(ns + "camera/rgb/image_raw", 2);
    a.rgb_info = nh.advertise<sensor_msgs::CameraInfo>(ns + "camera/rgb/camera_info", 2);
    if (r.laser.enabled) a.scan = nh.advertise<sensor_msgs::LaserScan>(ns + "scan", 5);
    if (r.type == acslam::sim::AgentType::Ground) {
      a.cmd = nh.subscribe<geometry_msgs::Twist>(ns + "cmd_vel", 1, [&sim, i, &io](const geometry_msgs::Twist::ConstPtr& m) {
        sim.setCommand(i, m->linear.x, m->angular.z);
        io[i].last_cmd = ros::Time(sim.time());
      });
    } else if (uav_pattern) {
      a.pattern = acslam::sim::lawnmower(world->geometry->contentBounds(), spacing, 0.5);
    }
    const ros::Time t0(0.0);
    statics.push_back(transform("map", ns + "odom", r.pose.x, r.pose.y, 0.0, r.pose.yaw, t0));
    const double cam_z = r.type == acslam::sim::AgentType::Ground ? r.camera.mount_height : 0.0;
    auto cam = transform(ns + "base_link", ns + "camera_link", 0.0, 0.0, cam_z, 0.0, t0);
    // camera_link (x forward) -> optical frame (z forward, x right, y down), then the pitch
    const double p = r.camera.pitch_deg * M_PI / 180.0;
    tf2::Quaternion q_pitch, q_opt;
    q_pitch.setRPY(0.0, -p, 0.0);
    q_opt.setRPY(-M_PI / 2, 0.0, -M_PI / 2);
    const tf2::Quaternion q = q_pitch * q_opt;
    auto opt = transform(ns + "camera_link", ns + "camera_optical_frame", 0.0, 0.0, 0.0, 0.0, t0);
    opt.transform.rotation.x = q.x();
    opt.transform.rotation.y = q.y();
    opt.transform.rotation.z = q.z();
    opt.transform.rotation.w = q.w();
    statics.push_back(cam);
    statics.push_back(opt);
  }
  static_tf.sendTransform(statics);

  sim.onCamera([&](std::size_t i, const acslam::sim::CameraFrame& f) {
    const ros::Time t(f.stamp);
    const std::string frame = sim.robot(i).name + "/camera_optical_frame";
    io[i].depth.publish(acslam::toDepthImage(f, frame, t));
    io[i].rgb.publish(acslam::toIntensityImage(f, frame, t));
    const auto info = acslam::toCameraInfo(sim.robot(i).camera, frame, t);
    io[i].depth_info.publish(info);
    io[i].rgb_info.publish(info);
  });
  sim.onScan([&](std::size_t i, const acslam::sim::LaserScanData& s) {
    if (io[i].scan) io[i].scan.publish(acslam::toLaserScan(s, sim.robot(i).name + "/base_link", ros::Time(s.stamp),
                                                           1.0 / sim.robot(i).laser.rate_hz));
  });
  const long tf_every = std::max(1L, std::lround(1.0 / (tf_rate * sim.stepSize())));
  const long odom_every = std::max(1L, std::lround(1.0 / (odom_rate * sim.stepSize())));
  ROS_INFO("sim_ode: world '%s' (%zu agents, free area %.1f m2), rtf %.1f", world->spec.name.c_str(), sim.agents(),
           world->free_area_m2, rtf);
  if (wait_for_agents) {
    rosgraph_msgs::Clock c0;
    clock_pub.publish(c0);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_timeout);
    auto ready = [&] {
      for (std::size_t i = 0; i < sim.agents(); ++i) {
        if (io[i].depth.getNumSubscribers() == 0) return false;
        if (io[i].cmd && io[i].cmd.getNumPublishers() == 0) return false;
      }
      return true;
    };
    while (ros::ok() && !ready() && std::chrono::steady_clock::now() < until) {
      ros::spinOnce();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!ready()) ROS_WARN("sim_ode: not every agent is up after %.0f s (~wait_timeout): starting anyway", wait_timeout);
    else ROS_INFO("sim_ode: every agent is up: starting the clock");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // their other subscriptions connect
  }
  const auto wall0 = std::chrono::steady_clock::now();
  long k = 0;
  while (ros::ok()) {
    ros::spinOnce();
    for (std::size_t i = 0; i < sim.agents(); ++i) {
      AgentIo& a = io[i];
      if (!a.pattern.empty() && sim.waypointReached(i)) {
        const auto& p = a.pattern[a.next_wp++ % a.pattern.size()];
        sim.setWaypoint(i, p.x, p.y, uav_speed, /*face_travel=*/!uav_hold_heading);
      }
      // cmd_vel timeout (0.5 s of sim time), as robot bases do
      if (sim.robot(i).type == acslam::sim::AgentType::Ground && sim.time() - a.last_cmd.toSec() > 0.5)
        sim.setCommand(i, 0.0, 0.0);
    }
    sim.step();
    ++k;
    const ros::Time now(sim.time());
    rosgraph_msgs::Clock c;
    c.clock = now;
    clock_pub.publish(c);
    if (k % tf_every == 0 || k % odom_every == 0) {
      for (std::size_t i = 0; i < sim.agents(); ++i) {
        const auto& r = sim.robot(i);
        const acslam::Pose2D o = sim.odometry(i);
        const double z = r.type == acslam::sim::AgentType::Uav ? sim.truth(i).z : 0.0;
        if (k % tf_every == 0) tf.sendTransform(transform(r.name + "/odom", r.name + "/base_link", o.x, o.y, z, o.yaw, now));
        if (k % odom_every == 0) {
          nav_msgs::Odometry od;
          od.header.stamp = now;
          od.header.frame_id = r.name + "/odom";
          od.child_frame_id = r.name + "/base_link";
          od.pose.pose.position.x = o.x;
          od.pose.pose.position.y = o.y;
          od.pose.pose.position.z = z;
          od.pose.pose.orientation.z = std::sin(0.5 * o.yaw);
          od.pose.pose.orientation.w = std::cos(0.5 * o.yaw);
          const auto s = sim.truth(i);
          od.twist.twist.linear.x = s.v;
          od.twist.twist.angular.z = s.w;
          io[i].odom.publish(od);
          nav_msgs::Odometry gt;  // metrics only
          gt.header.stamp = now;
          gt.header.frame_id = "map";
          gt.child_frame_id = r.name + "/base_link";
          gt.pose.pose.position.x = s.x;
          gt.pose.pose.position.y = s.y;
          gt.pose.pose.position.z = s.z;
          gt.pose.pose.orientation.z = std::sin(0.5 * s.yaw);
          gt.pose.pose.orientation.w = std::cos(0.5 * s.yaw);
          gt.twist = od.twist;
          io[i].truth.publish(gt);
        }
      }
    }
    if (rtf > 0) {
      const auto target = wall0 + std::chrono::duration<double>(sim.time() / rtf);
      std::this_thread::sleep_until(target);
    }
  }
  return 0;
}

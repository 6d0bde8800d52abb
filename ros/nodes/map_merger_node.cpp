// map_merger_node: the paper's map merger. Merges every agent's grid (<robot>/map, in its SLAM
// frame) into the common frame from the known initial relative poses, with mergeGrids (the
// same code as the lockstep executor: occupied wins, then free, else unknown): the ground
// robots' map on /acslam/merged_map (what the agents plan and detect frontiers on) and the
// whole team's, UAV included, on /acslam/team_map. Also the static tf of every agent's SLAM
// frame in the common frame.
//
// Parameters (private): ~world (world YAML: the team, required), ~period (s of sim time between
// merges, 1.0). Maps older than ~max_age s (0 = keep forever, the default: a silent agent's
// map is still the team's knowledge) are left out.
#include <cstdio>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "acslam/errors.h"
#include "acslam/mapping/grid_merge.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/distributed.h"

int main(int argc, char** argv) {
  using namespace acslam;
  ros::init(argc, argv, "map_merger");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a piped terminal as they happen
  ros::NodeHandle nh, pnh("~");
  std::string world;
  double period = 1.0, max_age = 0.0;
  pnh.param<std::string>("world", world, "");
  pnh.param("period", period, 1.0);
  pnh.param("max_age", max_age, 0.0);
  dist::Team team;
  try {
    if (world.empty()) throw ConfigError("~world", "is required (the world YAML with the team)");
    if (!(period > 0)) throw ConfigError("~period", "'" + std::to_string(period) + "' must be > 0");
    if (max_age < 0) throw ConfigError("~max_age", "'" + std::to_string(max_age) + "' must be >= 0");
    team = dist::loadTeam(world);
  } catch (const std::exception& e) {
    ROS_FATAL("map_merger: %s", e.what());
    return 2;
  }
  const std::size_t n = team.agents.size();
  std::vector<GridMap> maps(n);
  std::vector<double> stamp(n, -1.0);
  std::vector<ros::Subscriber> subs;
  for (std::size_t i = 0; i < n; ++i)
    subs.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(team.agents[i].name + "/map", 1,
                                                         [&, i](const nav_msgs::OccupancyGrid::ConstPtr& m) {
                                                           GridMap g;
                                                           if (!dist::readGrid(*m, &g, "map_merger: " + team.agents[i].name + "/map")) return;
                                                           maps[i] = inCommonFrame(g, team.agents[i].start);
                                                           stamp[i] = m->header.stamp.toSec();
                                                         }));
  ros::Publisher merged_pub = nh.advertise<nav_msgs::OccupancyGrid>(dist::kMergedMapTopic, 1, true);
  ros::Publisher team_pub = nh.advertise<nav_msgs::OccupancyGrid>(dist::kTeamMapTopic, 1, true);
  tf2_ros::StaticTransformBroadcaster static_tf;
  std::vector<geometry_msgs::TransformStamped> frames;
  for (const auto& a : team.agents)
    if (dist::slamFrame(a.name) != team.common_frame)
      frames.push_back(toTransform(a.start, 0.0, team.common_frame, dist::slamFrame(a.name), ros::Time(0)));
  if (!frames.empty()) static_tf.sendTransform(frames);
  ros::Timer timer = nh.createTimer(ros::Duration(period), [&](const ros::TimerEvent&) {
    const double t = ros::Time::now().toSec();
    std::vector<GridInFrame> ground, all;
    for (std::size_t i = 0; i < n; ++i) {
      if (maps[i].empty() || (max_age > 0 && t - stamp[i] > max_age)) continue;
      all.push_back({&maps[i], {}});
      if (!team.agents[i].is_uav) ground.push_back({&maps[i], {}});
    }
    const ros::Time now = ros::Time::now();
    if (!ground.empty()) merged_pub.publish(toOccupancyGrid(mergeGrids(ground), team.common_frame, now));
    if (!all.empty()) team_pub.publish(toOccupancyGrid(mergeGrids(all), team.common_frame, now));
  });
  ROS_INFO("map_merger: %zu agents into %s every %.2f s", n, team.common_frame.c_str(), period);
  ros::spin();
  return 0;
}

// iou_mapper_node: the paper's IoU mapper (algorithm 1): the overlap of the ground robots' maps
// (<robot>/map, re-expressed in the common frame from the known initial poses) with
// computeIou, the same code as the lockstep executor; /acslam/iou_map (nav_msgs/OccupancyGrid,
// latched) and /acslam/iou_area (std_msgs/Float64: known cells of the IoU map, m2).
//
// Parameters (private): ~world (world YAML: the team, required), ~period (s, 1.0).
#include <cstdio>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>

#include "acslam/errors.h"
#include "acslam/mapping/grid_merge.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/distributed.h"

int main(int argc, char** argv) {
  using namespace acslam;
  ros::init(argc, argv, "iou_mapper");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a piped terminal as they happen
  ros::NodeHandle nh, pnh("~");
  std::string world;
  double period = 1.0;
  pnh.param<std::string>("world", world, "");
  pnh.param("period", period, 1.0);
  dist::Team team;
  try {
    if (world.empty()) throw ConfigError("~world", "is required (the world YAML with the team)");
    if (!(period > 0)) throw ConfigError("~period", "'" + std::to_string(period) + "' must be > 0");
    team = dist::loadTeam(world);
  } catch (const std::exception& e) {
    ROS_FATAL("iou_mapper: %s", e.what());
    return 2;
  }
  std::vector<std::size_t> ground;
  for (std::size_t i = 0; i < team.agents.size(); ++i)
    if (!team.agents[i].is_uav) ground.push_back(i);
  std::vector<GridMap> maps(team.agents.size());
  std::vector<ros::Subscriber> subs;
  for (std::size_t i : ground)
    subs.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(team.agents[i].name + "/map", 1,
                                                         [&, i](const nav_msgs::OccupancyGrid::ConstPtr& m) {
                                                           GridMap g;
                                                           if (!dist::readGrid(*m, &g, "iou_mapper: " + team.agents[i].name + "/map")) return;
                                                           maps[i] = inCommonFrame(g, team.agents[i].start);
                                                         }));
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>(dist::kIouMapTopic, 1, true);
  ros::Publisher area_pub = nh.advertise<std_msgs::Float64>("/acslam/iou_area", 1, true);
  ros::Timer timer = nh.createTimer(ros::Duration(period), [&](const ros::TimerEvent&) {
    std::vector<const GridMap*> have;
    for (std::size_t i : ground)
      if (!maps[i].empty()) have.push_back(&maps[i]);
    if (have.size() < 2) return;  // no overlap with fewer than two maps
    const IouMap iou = computeIou(have);
    map_pub.publish(toOccupancyGrid(iou.map, team.common_frame, ros::Time::now()));
    std_msgs::Float64 a;
    a.data = iou.overlap_m2;
    area_pub.publish(a);
  });
  ROS_INFO("iou_mapper: %zu ground robots, every %.2f s", ground.size(), period);
  ros::spin();
  return 0;
}

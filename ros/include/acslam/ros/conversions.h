// Conversions between acslam's plain types and ROS messages.
#pragma once

#include <string>

#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <visualization_msgs/MarkerArray.h>

#include "acslam/frontier.h"
#include "acslam/grid_map.h"

namespace acslam {

// Throws acslam::MapError if the message is inconsistent (data size != width * height,
// resolution <= 0).
GridMap fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg);
nav_msgs::OccupancyGrid toOccupancyGrid(const GridMap& map, const std::string& frame_id, const ros::Time& stamp);

geometry_msgs::PoseArray toPoseArray(const Frontiers& frontiers, const std::string& frame_id, const ros::Time& stamp);
// One POINTS marker with every frontier cell and one SPHERE_LIST with the frontier points.
visualization_msgs::MarkerArray toMarkers(const GridMap& map, const Frontiers& frontiers, const std::string& frame_id,
                                          const ros::Time& stamp, const std::string& ns);

}  // namespace acslam

// Conversions between acslam's plain types and ROS messages.
#pragma once

#include <string>

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <std_msgs/ColorRGBA.h>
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

// A planar pose at height z as a ROS pose (yaw about +z).
geometry_msgs::Pose toPose(const Pose2D& pose, double z = 0.0);
// parent <- child: `pose` is the child frame's pose in the parent frame, at height z.
geometry_msgs::TransformStamped toTransform(const Pose2D& pose, double z, const std::string& parent,
                                            const std::string& child, const ros::Time& stamp);
// Every pose of the path at height z, each stamped `stamp`.
nav_msgs::Path toPathMsg(const Path& path, const std::string& frame_id, const ros::Time& stamp, double z = 0.0);
// One SPHERE_LIST marker (ADD) of the points at height z, spheres of diameter `scale`; DELETE
// of the same ns and id when there are no points (rviz rejects an empty list).
visualization_msgs::Marker toSphereList(const std::vector<Point2D>& points, double z, const std::string& frame_id,
                                        const ros::Time& stamp, const std::string& ns, int id, double scale,
                                        const std_msgs::ColorRGBA& color);

}  // namespace acslam

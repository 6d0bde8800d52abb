// Conversions of SLAM and mapping results to ROS messages: the pose graph as markers (keyframes,
// tracking/odometry edges, loop closures), map points as PointCloud2, the tracking state.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "acslam/exploration_context.h"
#include "acslam/slam/tracker.h"

namespace acslam {

// Marker ids: 0 keyframes (SPHERE_LIST), 1 tracking and odometry edges (LINE_LIST, green),
// 2 loop closures (LINE_LIST, red).
visualization_msgs::MarkerArray toPoseGraphMarkers(const std::vector<Keyframe>& keyframes,
                                                   const std::vector<PoseGraphEdge>& edges,
                                                   const std::string& frame_id, const ros::Time& stamp,
                                                   const std::string& ns);
// x, y, z as FLOAT32.
sensor_msgs::PointCloud2 toPointCloud(const std::vector<Eigen::Vector3d>& points, const std::string& frame_id,
                                      const ros::Time& stamp);
// Every keyframe's 3D map points in the world frame.
std::vector<Eigen::Vector3d> mapPoints(const std::vector<Keyframe>& keyframes);
// "NOT_INITIALIZED", "OK", "LOST" (ORB-SLAM2's names).
const char* toString(SlamState s);

}  // namespace acslam

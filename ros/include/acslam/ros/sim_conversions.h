// Conversions of sim_ode sensor data to ROS messages (REP 118 depth: 32FC1 metres, NaN for
// no return; intensity mono8; CameraInfo with the plumb_bob model and zero distortion).
#pragma once

#include <string>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>

#include "acslam/sim/renderer.h"

namespace acslam {

sensor_msgs::Image toDepthImage(const sim::CameraFrame& f, const std::string& frame_id, const ros::Time& stamp);
sensor_msgs::Image toIntensityImage(const sim::CameraFrame& f, const std::string& frame_id, const ros::Time& stamp);
sensor_msgs::CameraInfo toCameraInfo(const sim::CameraSpec& spec, const std::string& frame_id, const ros::Time& stamp);
sensor_msgs::LaserScan toLaserScan(const sim::LaserScanData& s, const std::string& frame_id, const ros::Time& stamp,
                                   double scan_time);

}  // namespace acslam

#include "acslam/ros/sim_conversions.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace acslam {

sensor_msgs::Image toDepthImage(const sim::CameraFrame& f, const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::Image m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.height = static_cast<uint32_t>(f.depth.rows);
  m.width = static_cast<uint32_t>(f.depth.cols);
  m.encoding = "32FC1";
  m.is_bigendian = 0;
  m.step = m.width * 4;
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < f.depth.rows; ++v) {
    const float* src = f.depth.ptr<float>(v);
    float* dst = reinterpret_cast<float*>(&m.data[static_cast<std::size_t>(v) * m.step]);
    for (int u = 0; u < f.depth.cols; ++u) dst[u] = src[u] > 0.0f ? src[u] : nan;
  }
  return m;
}

sensor_msgs::Image toIntensityImage(const sim::CameraFrame& f, const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::Image m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.height = static_cast<uint32_t>(f.intensity.rows);
  m.width = static_cast<uint32_t>(f.intensity.cols);
  m.encoding = "mono8";
  m.step = m.width;
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int v = 0; v < f.intensity.rows; ++v)
    std::memcpy(&m.data[static_cast<std::size_t>(v) * m.step], f.intensity.ptr<uint8_t>(v), m.width);
  return m;
}

sensor_msgs::CameraInfo toCameraInfo(const sim::CameraSpec& spec, const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::CameraInfo c;
  c.header.frame_id = frame_id;
  c.header.stamp = stamp;
  c.width = static_cast<uint32_t>(spec.width);
  c.height = static_cast<uint32_t>(spec.height);
  c.distortion_model = "plumb_bob";
  c.D.assign(5, 0.0);
  c.K = {spec.fx(), 0, spec.cx(), 0, spec.fy(), spec.cy(), 0, 0, 1};
  c.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.P = {spec.fx(), 0, spec.cx(), 0, 0, spec.fy(), spec.cy(), 0, 0, 0, 1, 0};
  return c;
}

sensor_msgs::LaserScan toLaserScan(const sim::LaserScanData& s, const std::string& frame_id, const ros::Time& stamp,
                                   double scan_time) {
  sensor_msgs::LaserScan m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.angle_min = static_cast<float>(s.angle_min);
  m.angle_increment = static_cast<float>(s.angle_increment);
  m.angle_max = static_cast<float>(s.angle_min + s.angle_increment * (s.ranges.size() - 1));
  m.range_min = static_cast<float>(s.range_min);
  m.range_max = static_cast<float>(s.range_max);
  m.scan_time = static_cast<float>(scan_time);
  m.ranges = s.ranges;
  return m;
}

}  // namespace acslam

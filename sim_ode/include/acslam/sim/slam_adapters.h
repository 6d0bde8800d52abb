// What a SLAM consumer needs to know about a simulated agent's sensors, in acslam's plain
// types: the pinhole model of its camera and the camera's mounting on the base. (These are
// the sensor specification a real robot's URDF and CameraInfo would give, not ground truth.)
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "acslam/sim/renderer.h"
#include "acslam/slam/rgbd_frame.h"

namespace acslam {
namespace sim {

inline PinholeCamera pinholeCamera(const CameraSpec& s) {
  PinholeCamera c;
  c.fx = s.fx();
  c.fy = s.fy();
  c.cx = s.cx();
  c.cy = s.cy();
  c.width = s.width;
  c.height = s.height;
  c.min_depth = s.min_range;
  c.max_depth = s.max_range;
  return c;
}

// base_link <- camera optical frame.
inline Eigen::Isometry3d baseToCamera(const RobotSpec& r) {
  return CameraPose{0, 0, r.type == AgentType::Ground ? r.camera.mount_height : 0.0, 0,
                    r.camera.pitch_deg * M_PI / 180.0}
      .toIsometry();
}

// The UAV SLAM's keyframe translation (m): a tenth of its altitude, the same share of the
// scene depth as the ground robots' 0.25 m at their 2 - 3 m; with 0.25 m the UAV (1 m/s, 5 Hz,
// 5 m up) made a keyframe at nearly every frame. Never below the tracker's 0.25 m default.
inline double uavKeyframeTranslation(const RobotSpec& r) { return std::max(0.25, 0.1 * r.altitude); }

// A planar pose as an isometry (z = 0).
inline Eigen::Isometry3d planarIsometry(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace sim
}  // namespace acslam

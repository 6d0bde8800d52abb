// PathFollower: drives a differential robot along a planned path on its SLAM pose (pure
// pursuit with a look-ahead point), with local obstacle avoidance from a planar range scan:
// forward speed is scaled down as obstacles come close ahead and set to zero inside
// `stop_distance`, where the robot turns toward the more open side. Turns in place while the
// heading error exceeds `rotate_in_place`. Plain C++; the executor owns one per robot.
#pragma once

#include <vector>

#include "acslam/types.h"

namespace acslam {

// A planar range scan in the robot's base frame (sensor_msgs/LaserScan semantics; +inf or
// values > range_max mean no return).
struct RangeScan {
  double angle_min = 0.0, angle_increment = 0.0, range_max = 0.0;
  std::vector<float> ranges;
  bool empty() const { return ranges.empty(); }
};

struct VelocityCommand {
  double v = 0.0;  // m/s
  double w = 0.0;  // rad/s
};

struct PathFollowerParams {
  double max_speed = 0.4;         // m/s
  double max_turn_rate = 1.2;     // rad/s
  double lookahead = 0.5;         // m
  double rotate_in_place = 0.8;   // rad: heading error above which v = 0
  double heading_gain = 2.0;      // w = gain * heading error
  double stop_distance = 0.25;    // m from the base centre, in the +-35 deg sector ahead
  double slow_distance = 0.6;     // m: speed scales linearly from stop to slow distance
  double goal_tolerance = 0.35;   // m
};

class PathFollower {
 public:
  explicit PathFollower(PathFollowerParams params = {}) : p_(params) {}
  const PathFollowerParams& params() const { return p_; }

  void setPath(Path path);
  void clear() { path_.clear(); target_ = 0; }
  bool active() const { return !path_.empty(); }
  const Path& path() const { return path_; }
  // True once the pose came within goal_tolerance of the last pose of the path.
  bool reached(const Pose2D& pose) const;
  // Length of the path still to go from `pose`: to the current target pose, then along the rest.
  double remainingLength(const Pose2D& pose) const;
  // Command toward the path from `pose`; scan may be empty (no avoidance).
  VelocityCommand update(const Pose2D& pose, const RangeScan& scan);
  // Turning in place toward `heading` (used by turn-in-place recovery).
  VelocityCommand turnTo(const Pose2D& pose, double heading) const;
  // Nearest return in the sector |bearing| <= half_angle, or +inf.
  static double nearestAhead(const RangeScan& scan, double half_angle);

 private:
  PathFollowerParams p_;
  Path path_;
  std::size_t target_ = 0;  // index of the first path pose not yet passed
};

}  // namespace acslam

#include "acslam/exploration/path_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace acslam {

void PathFollower::setPath(Path path) {
  path_ = std::move(path);
  target_ = path_.size() > 1 ? 1 : 0;
}

bool PathFollower::reached(const Pose2D& pose) const {
  return !path_.empty() && distance(pose.position(), path_.back().position()) <= p_.goal_tolerance;
}

double PathFollower::remainingLength(const Pose2D& pose) const {
  if (path_.empty()) return 0.0;
  double len = distance(pose.position(), path_[target_].position());
  for (std::size_t k = target_; k + 1 < path_.size(); ++k) len += distance(path_[k].position(), path_[k + 1].position());
  return len;
}

double PathFollower::nearestAhead(const RangeScan& scan, double half_angle) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r > scan.range_max) continue;
    const double a = std::remainder(scan.angle_min + i * scan.angle_increment, 2 * M_PI);
    if (std::fabs(a) <= half_angle) best = std::min(best, r);
  }
  return best;
}

VelocityCommand PathFollower::turnTo(const Pose2D& pose, double heading) const {
  const double err = std::remainder(heading - pose.yaw, 2 * M_PI);
  return {0.0, std::clamp(p_.heading_gain * err, -p_.max_turn_rate, p_.max_turn_rate)};
}

VelocityCommand PathFollower::update(const Pose2D& pose, const RangeScan& scan) {
  if (path_.empty() || reached(pose)) return {};
  // advance past poses already within the look-ahead distance
  while (target_ + 1 < path_.size() && distance(pose.position(), path_[target_].position()) < p_.lookahead) ++target_;
  const Point2D t = path_[target_].position();
  const double bearing = std::atan2(t.y - pose.y, t.x - pose.x);
  const double err = std::remainder(bearing - pose.yaw, 2 * M_PI);
  VelocityCommand cmd;
  cmd.w = std::clamp(p_.heading_gain * err, -p_.max_turn_rate, p_.max_turn_rate);
  if (std::fabs(err) < p_.rotate_in_place) {
    cmd.v = p_.max_speed * std::cos(err);
    const double left_to_go = distance(pose.position(), path_.back().position());
    cmd.v = std::min(cmd.v, std::max(0.1, left_to_go));  // slow down on the last metre
  }
  if (!scan.empty() && cmd.v > 0) {
    const double ahead = nearestAhead(scan, 35.0 * M_PI / 180.0);
    if (ahead <= p_.stop_distance) {
      cmd.v = 0.0;
      // turn to the side with more room (unless already turning hard toward the path)
      if (std::fabs(err) < p_.rotate_in_place) {
        double left = 0, right = 0;
        for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
          const double a = std::remainder(scan.angle_min + i * scan.angle_increment, 2 * M_PI);
          const double r = std::isfinite(scan.ranges[i]) ? std::min<double>(scan.ranges[i], scan.range_max) : scan.range_max;
          if (a > 0 && a < M_PI / 2) left += r;
          if (a < 0 && a > -M_PI / 2) right += r;
        }
        cmd.w = (left >= right ? 1.0 : -1.0) * 0.6 * p_.max_turn_rate;
      }
    } else if (ahead < p_.slow_distance) {
      cmd.v *= (ahead - p_.stop_distance) / (p_.slow_distance - p_.stop_distance);
    }
  }
  return cmd;
}

}  // namespace acslam

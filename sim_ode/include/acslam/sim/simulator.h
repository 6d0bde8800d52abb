// Simulator: lockstep world of sim_ode. Every step() advances physics by a fixed step
// (default 10 ms), integrates each ground robot's noisy wheel odometry, records the true
// trajectories (for metrics only) and renders the sensors that are due and have a listener,
// at their rates in simulated time. Deterministic for a given world and seed.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "acslam/sim/geometry.h"
#include "acslam/sim/physics.h"
#include "acslam/sim/renderer.h"

namespace acslam {
namespace sim {

struct SimConfig {
  double step = 0.01;  // s
  uint64_t seed = 1;
};

struct TrajectoryPoint {
  double t = 0;
  double x = 0, y = 0, yaw = 0;
};

// The camera model on top of the geometric render, as renderCamera applies it: the optical blur
// (spec.blur_sigma, intensity only) and the depth noise (spec.depth_noise, sigma = k z^2).
void applyBlur(const CameraSpec& spec, CameraFrame* frame);
// The noise is N(0, 1) drawn from a table of kNormalTableSize equally likely quantiles (scaled
// to unit variance; |n| <= 4.3), indexed by a SplitMix64 stream that one draw of `rng` seeds.
void applyDepthNoise(const CameraSpec& spec, std::mt19937_64& rng, CameraFrame* frame);
constexpr std::size_t kNormalTableSize = 65536;
const std::vector<float>& normalQuantileTable();

class Simulator {
 public:
  using CameraCallback = std::function<void(std::size_t agent, const CameraFrame&)>;
  using ScanCallback = std::function<void(std::size_t agent, const LaserScanData&)>;

  Simulator(const World& world, SimConfig config = {});

  double time() const { return time_; }
  double stepSize() const { return config_.step; }
  std::size_t agents() const { return robots_.size(); }
  const RobotSpec& robot(std::size_t i) const { return robots_.at(i); }
  const World& world() const { return world_; }
  // Faults in effect (the world's `faults:` plus these); replaces earlier ones given here.
  void setFaults(std::vector<Fault> faults);
  const std::vector<Fault>& faults() const { return faults_; }
  // Is a fault of this type active for the agent now?
  bool faultActive(std::size_t agent, Fault::Type type) const;

  // Velocity command (cmd_vel semantics) / UAV waypoint; ignored while the agent is unresponsive,
  // scaled down during wheel slip (see Fault).
  void setCommand(std::size_t agent, double v, double w);
  void setWaypoint(std::size_t agent, double x, double y, double speed, bool face_travel = true);
  bool waypointReached(std::size_t agent) const { return physics_->waypointReached(agent); }

  // Sensors are rendered only when a callback is set.
  void onCamera(CameraCallback cb) { camera_cb_ = std::move(cb); }
  void onScan(ScanCallback cb) { scan_cb_ = std::move(cb); }
  // An agent whose sensors are off renders no camera frame and no scan (it still moves and
  // keeps its odometry): the experiment's UAV survey runs without the ground robots' cameras,
  // and the ground robots' exploration without the surveyed UAV's.
  void setSensorsEnabled(std::size_t agent, bool enabled) { sensors_on_.at(agent) = enabled; }
  bool sensorsEnabled(std::size_t agent) const { return sensors_on_.at(agent) != 0; }

  void step();
  void runFor(double seconds);

  // Odometry in the robot's odom frame (identity at spawn): wheel odometry for ground robots,
  // the flight controller's estimate for UAVs, with the world's odometry noise.
  Pose2D odometry(std::size_t agent) const { return odom_.at(agent); }
  double odometryDistance(std::size_t agent) const { return odom_dist_.at(agent); }
  // Ground truth, for metrics and tests only.
  BodyState truth(std::size_t agent) const { return physics_->state(agent); }
  const std::vector<TrajectoryPoint>& trajectory(std::size_t agent) const { return traj_.at(agent); }
  int contacts(std::size_t agent) const { return physics_->contacts(agent); }

  // Renders now, regardless of rates (used by demos and tests).
  CameraPose cameraPose(std::size_t agent) const;
  void renderCamera(std::size_t agent, CameraFrame* out);
  void renderScan(std::size_t agent, LaserScanData* out);

  std::size_t framesRendered() const { return frames_; }
  std::size_t scansRendered() const { return scans_; }
  // Wall time spent rendering cameras and scans so far (s), for benchmarks.
  double cameraSeconds() const { return camera_s_; }
  double scanSeconds() const { return scan_s_; }

 private:
  double slipFactor(std::size_t agent) const;  // 1 - slip, or 1

  const World& world_;
  SimConfig config_;
  std::vector<Fault> faults_;
  std::vector<RobotSpec> robots_;
  std::unique_ptr<Physics> physics_;
  Renderer renderer_;
  double time_ = 0;
  long step_count_ = 0;
  std::vector<std::mt19937_64> rng_;
  std::vector<Pose2D> odom_;
  std::vector<double> odom_dist_;
  std::vector<BodyState> last_;
  std::vector<std::vector<TrajectoryPoint>> traj_;
  std::vector<long> next_camera_, next_scan_;  // in steps
  std::vector<char> sensors_on_;
  CameraCallback camera_cb_;
  ScanCallback scan_cb_;
  CameraFrame frame_;
  LaserScanData scan_;
  std::size_t frames_ = 0, scans_ = 0;
  double camera_s_ = 0, scan_s_ = 0;
};

// Boustrophedon waypoints over `bounds` shrunk by `margin`, lines `spacing` apart along x.
std::vector<Point2D> lawnmower(const Bounds& bounds, double spacing, double margin);

// The scripted pattern of the demo and the benchmark: drive forward, turn away from what the
// laser sees ahead, change heading at random now and then. Uses only the robot's own scan.
class WanderController {
 public:
  explicit WanderController(uint64_t seed) : rng_(seed) {}
  void update(const LaserScanData& scan, double t, double* v, double* w);

 private:
  std::mt19937_64 rng_;
  double turn_until_ = -1, turn_dir_ = 1, next_change_ = 0, bias_ = 0, heading_ = 0, last_t_ = -1;
};

}  // namespace sim
}  // namespace acslam

#include "acslam/sim/simulator.h"

#include "acslam/sim/gaussian_blur.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace acslam {
namespace sim {
namespace {

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a < -M_PI) a += 2 * M_PI;
  return a;
}

long periodSteps(double rate_hz, double step) { return std::max(1L, std::lround(1.0 / (rate_hz * step))); }

}  // namespace

Simulator::Simulator(const World& world, SimConfig config)
    : world_(world), config_(config), faults_(world.spec.faults), robots_(world.spec.robots),
      physics_(std::make_unique<Physics>(*world.geometry, world.spec.robots, config.step)),
      renderer_(*world.geometry) {
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    std::seed_seq seq{static_cast<uint64_t>(config.seed), static_cast<uint64_t>(i), uint64_t{0xac51a}};
    rng_.emplace_back(seq);
    odom_.push_back({});
    odom_dist_.push_back(0.0);
    last_.push_back(physics_->state(i));
    traj_.push_back({{0.0, last_.back().x, last_.back().y, last_.back().yaw}});
    next_camera_.push_back(0);
    next_scan_.push_back(0);
    sensors_on_.push_back(1);
  }
}

void Simulator::setFaults(std::vector<Fault> faults) {
  faults_ = world_.spec.faults;
  faults_.insert(faults_.end(), faults.begin(), faults.end());
}

bool Simulator::faultActive(std::size_t agent, Fault::Type type) const {
  for (const Fault& f : faults_)
    if (f.agent_index == agent && f.type == type && f.active(time_)) return true;
  return false;
}

double Simulator::slipFactor(std::size_t agent) const {
  double k = 1.0;
  for (const Fault& f : faults_)
    if (f.agent_index == agent && f.type == Fault::Type::WheelSlip && f.active(time_)) k = std::min(k, 1.0 - f.slip);
  return k;
}

void Simulator::setCommand(std::size_t agent, double v, double w) {
  if (faultActive(agent, Fault::Type::Unresponsive)) v = w = 0.0;  // its drivers no longer take commands
  const double k = slipFactor(agent);
  physics_->setCommand(agent, k * v, k * w);
}

void Simulator::setWaypoint(std::size_t agent, double x, double y, double speed, bool face_travel) {
  if (faultActive(agent, Fault::Type::Unresponsive)) return;
  physics_->setWaypoint(agent, x, y, speed, face_travel);
}

void Simulator::step() {
  for (const Fault& f : faults_)  // an agent that stops responding halts where it is
    if (f.type == Fault::Type::Unresponsive && f.active(time_)) physics_->setCommand(f.agent_index, 0.0, 0.0);
  physics_->advance();
  ++step_count_;
  time_ = step_count_ * config_.step;
  const OdometryNoise& noise = world_.spec.odometry_noise;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const BodyState s = physics_->state(i);
    const BodyState& p = last_[i];
    {
      // Odometry: wheel encoders for ground robots, the flight controller's estimate for UAVs,
      // both modelled the same way: the true forward, lateral and turning increments of the
      // step (in the robot frame of the previous step) with Gaussian noise growing with
      // distance and angle.
      const double dx = s.x - p.x, dy = s.y - p.y;
      const double d = dx * std::cos(p.yaw) + dy * std::sin(p.yaw);
      const double lat = -dx * std::sin(p.yaw) + dy * std::cos(p.yaw);
      const double dth = wrap(s.yaw - p.yaw);
      std::normal_distribution<double> n01(0.0, 1.0);
      const double dn = d + noise.per_m * std::sqrt(std::fabs(d)) * n01(rng_[i]);
      const double ln = lat + noise.per_m * std::sqrt(std::fabs(lat)) * n01(rng_[i]);
      const double thn = dth + noise.per_rad * std::sqrt(std::fabs(dth)) * n01(rng_[i]);
      // wheel slip: the wheels turned as commanded, the body moved 1 - slip of it
      const double wheels = 1.0 / slipFactor(i);
      // The body moves along its heading at the start of the step (the velocity is set then),
      // so integrate the translation with the previous heading, then the rotation.
      Pose2D& o = odom_[i];
      o.x += wheels * (dn * std::cos(o.yaw) - ln * std::sin(o.yaw));
      o.y += wheels * (dn * std::sin(o.yaw) + ln * std::cos(o.yaw));
      o.yaw = wrap(o.yaw + wheels * thn);
      odom_dist_[i] += wheels * std::hypot(dn, ln);
    }
    last_[i] = s;
    if (step_count_ % 10 == 0) traj_[i].push_back({time_, s.x, s.y, s.yaw});
    const bool sensing = sensors_on_[i] && !faultActive(i, Fault::Type::Unresponsive);
    if (camera_cb_ && sensing && step_count_ >= next_camera_[i]) {
      next_camera_[i] = step_count_ + periodSteps(robots_[i].camera.rate_hz, config_.step);
      renderCamera(i, &frame_);
      camera_cb_(i, frame_);
    }
    if (scan_cb_ && sensing && robots_[i].laser.enabled && step_count_ >= next_scan_[i]) {
      next_scan_[i] = step_count_ + periodSteps(robots_[i].laser.rate_hz, config_.step);
      renderScan(i, &scan_);
      scan_cb_(i, scan_);
    }
  }
}

void Simulator::runFor(double seconds) {
  const long n = std::lround(seconds / config_.step);
  for (long k = 0; k < n; ++k) step();
}

CameraPose Simulator::cameraPose(std::size_t i) const {
  const BodyState s = physics_->state(i);
  const RobotSpec& r = robots_.at(i);
  CameraPose c;
  c.x = s.x;
  c.y = s.y;
  c.z = r.type == AgentType::Ground ? r.camera.mount_height : s.z;
  c.yaw = s.yaw;
  c.pitch = r.camera.pitch_deg * M_PI / 180.0;
  return c;
}

void applyBlur(const CameraSpec& spec, CameraFrame* frame) {
  if (spec.blur_sigma <= 0.0) return;
  cv::Mat blurred;  // a new buffer: the caller may still hold the previous frame's
  gaussianBlurExact(frame->intensity, blurred, spec.blur_sigma);  // cv::GaussianBlur's result
  frame->intensity = blurred;
}

namespace {

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// The standard normal's inverse CDF by bisection on erfc (for the table's first entry).
double normalQuantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (normalCdf(mid) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

const std::vector<float>& normalQuantileTable() {
  static const std::vector<float> table = [] {
    // Each quantile by Newton's method from the previous one (a few steps each: 5 ms for the
    // table, against 145 ms when every entry was bisected, with the same floats).
    std::vector<double> q(kNormalTableSize);
    double sum2 = 0.0, x = normalQuantile(0.5 / static_cast<double>(q.size()));
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double p = (static_cast<double>(i) + 0.5) / static_cast<double>(q.size());
      for (int it = 0; it < 20; ++it) {
        const double step = (normalCdf(x) - p) / (std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI));
        x -= step;
        if (std::fabs(step) < 1e-14) break;
      }
      q[i] = x;
      sum2 += q[i] * q[i];
    }
    const double scale = 1.0 / std::sqrt(sum2 / static_cast<double>(q.size()));  // unit variance
    std::vector<float> out(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) out[i] = static_cast<float>(q[i] * scale);
    return out;
  }();
  return table;
}

void applyDepthNoise(const CameraSpec& spec, std::mt19937_64& rng, CameraFrame* frame) {
  if (spec.depth_noise <= 0.0) return;
  // One draw of the agent's generator seeds a SplitMix64 stream for the frame; each 64-bit
  // output gives four 16-bit indices into the table of equally likely normal quantiles.
  // std::normal_distribution per pixel had cost 8 % of a whole experiment.
  const float* q = normalQuantileTable().data();
  uint64_t state = rng(), bits = 0;
  int left = 0;
  const float k = static_cast<float>(spec.depth_noise);
  for (int v = 0; v < frame->depth.rows; ++v) {
    float* d = frame->depth.ptr<float>(v);
    for (int u = 0; u < frame->depth.cols; ++u) {
      if (!(d[u] > 0.0f)) continue;
      if (left == 0) {
        uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        bits = z ^ (z >> 31);
        left = 4;
      }
      const float n = q[bits & 0xffffu];
      bits >>= 16;
      --left;
      d[u] = std::max(1e-3f, d[u] + k * d[u] * d[u] * n);
    }
  }
}

void Simulator::renderCamera(std::size_t i, CameraFrame* out) {
  const auto t0 = std::chrono::steady_clock::now();
  const CameraSpec& spec = robots_.at(i).camera;
  if (faultActive(i, Fault::Type::CameraBlackout)) {  // black frames, no depth
    out->intensity.create(spec.height, spec.width, CV_8UC1);
    out->intensity.setTo(0);
    out->depth.create(spec.height, spec.width, CV_32FC1);
    out->depth.setTo(0.0f);
  } else {
    renderer_.render(spec, cameraPose(i), out);
    applyBlur(spec, out);
  }
  applyDepthNoise(spec, rng_[i], out);
  camera_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out->stamp = time_;
  ++frames_;
}

void Simulator::renderScan(std::size_t i, LaserScanData* out) {
  const BodyState s = physics_->state(i);
  const LaserSpec& l = robots_.at(i).laser;
  const auto t0 = std::chrono::steady_clock::now();
  renderer_.scan(l, s.x, s.y, l.height, s.yaw, out);
  scan_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out->stamp = time_;
  ++scans_;
}

std::vector<Point2D> lawnmower(const Bounds& b, double spacing, double margin) {
  std::vector<Point2D> wp;
  const double x0 = b.min_x + margin, x1 = b.max_x - margin, y0 = b.min_y + margin, y1 = b.max_y - margin;
  if (x0 > x1 || y0 > y1 || spacing <= 0) return wp;
  bool up = true;
  for (double x = x0; x <= x1 + 1e-9; x += spacing) {
    wp.push_back({x, up ? y0 : y1});
    wp.push_back({x, up ? y1 : y0});
    up = !up;
  }
  return wp;
}

void WanderController::update(const LaserScanData& scan, double t, double* v, double* w) {
  // Follow-the-gap wandering: keep a preferred heading (re-drawn every 8-20 s), steer toward
  // the open beam nearest to it, and turn in place when something is close ahead.
  double front = 1e9, best_score = -1e9, best_angle = 0.0;
  std::uniform_real_distribution<double> heading(-M_PI, M_PI), period(8.0, 20.0);
  if (t >= next_change_) {
    bias_ = heading(rng_);
    next_change_ = t + period(rng_);
  }
  const double preferred = bias_ - heading_;  // relative to the robot
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double r = std::isfinite(scan.ranges[i]) ? scan.ranges[i] : scan.range_max;
    if (std::fabs(a) < 0.45) front = std::min(front, r);
    if (r < 1.2) continue;
    const double score = std::min(r, 4.0) - 1.5 * std::fabs(std::remainder(a - preferred, 2 * M_PI));
    if (score > best_score) {
      best_score = score;
      best_angle = a;
    }
  }
  if (t < turn_until_ || front < 0.5) {
    if (t >= turn_until_) {
      std::uniform_real_distribution<double> dur(0.5, 1.5);
      turn_dir_ = best_angle >= 0 ? 1.0 : -1.0;
      turn_until_ = t + dur(rng_);
    }
    *v = 0.0;
    *w = turn_dir_ * 1.2;
  } else {
    *v = front < 1.0 ? 0.25 : 0.45;
    *w = std::clamp(1.5 * best_angle, -1.0, 1.0);
  }
  // heading dead-reckoned from the commands (the controller sees no pose, only its scan)
  heading_ = std::remainder(heading_ + *w * (last_t_ >= 0 ? t - last_t_ : 0.0), 2 * M_PI);
  last_t_ = t;
}

}  // namespace sim
}  // namespace acslam

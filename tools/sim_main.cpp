// acslam_sim: world-info, the oracle bound, the simulator demo and the simulator benchmark
// (plain C++, no ROS).
// Bad input is one line on stderr and exit code 2.

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "acslam/errors.h"
#include "acslam/memory_tuning.h"
#include "acslam/report.h"
#include "acslam/map_tools.h"
#include "acslam/metrics/map_quality.h"
#include "acslam/metrics/oracle.h"
#include "acslam/metrics/trajectory_error.h"
#include "acslam/sim/simulator.h"
#include "acslam/mapping/grid_merge.h"
#include "acslam/sim/slam_adapters.h"
#include "acslam/sim/visualize.h"
#include "acslam/sim/world_generator.h"
#include "acslam/fs_utils.h"
#include "acslam/slam/agent_slam.h"
#include "acslam/experiment/runner.h"

namespace {

using acslam::jsonEscape;
using acslam::peakRssMb;

using Clock = std::chrono::steady_clock;
using acslam::sim::AgentType;

struct UsageError : acslam::Error {
  using acslam::Error::Error;
};

double toDouble(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) throw UsageError(flag + ": '" + s + "' is not a number");
  return v;
}



// gen-world --seed N [--out FILE]: a procedurally generated world (world_generator.h), checked
// by opening it; the file (or stdout) and its free area on stderr.
int cmdGenWorld(const std::vector<std::string>& args) {
  uint64_t seed = 1;
  std::string out;
  bool have_seed = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
    const std::string& v = args[++i];
    if (args[i - 1] == "--seed") {
      const double s = toDouble("--seed", v);
      if (s < 0 || s != std::floor(s) || s > 4294967295.0) throw UsageError("--seed '" + v + "' must be an integer in [0, 4294967295]");
      seed = static_cast<uint64_t>(s);
      have_seed = true;
    } else if (args[i - 1] == "--out") {
      out = v;
    } else {
      throw UsageError("unknown option '" + args[i - 1] + "' (gen-world --seed N [--out FILE])");
    }
  }
  if (!have_seed) throw UsageError("usage: gen-world --seed N [--out FILE]");
  const std::string text = acslam::sim::generateWorld(seed);
  if (out.empty()) {
    std::cout << text;
    return 0;
  }
  const auto slash = out.find_last_of('/');
  if (slash != std::string::npos && slash > 0) acslam::makeDirectories(out.substr(0, slash), "--out");
  acslam::writeFileAtomic(out, text);
  const auto w = acslam::sim::openWorld(out);  // the generator's own check
  std::cerr << "gen-world: " << out << ": " << w->spec.boxes.size() << " boxes, free area " << w->free_area_m2 << " m2"
            << std::endl;
  return 0;
}

int cmdWorldInfo(const std::vector<std::string>& args) {
  if (args.size() != 1) throw UsageError("usage: world-info WORLD.yaml");
  const auto t0 = Clock::now();
  auto w = acslam::sim::openWorld(args[0]);
  const auto b = w->geometry->bounds();
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  o << "{\"name\": \"" << jsonEscape(w->spec.name) << "\", \"file\": \"" << jsonEscape(args[0]) << "\", \"free_area_m2\": "
    << w->free_area_m2 << ", \"bounds\": [" << b.min_x << ", " << b.min_y << ", " << b.max_x << ", " << b.max_y
    << "], \"resolution\": " << w->geometry->resolution() << ", \"wall_height\": " << w->spec.wall_height
    << ", \"max_height\": " << w->geometry->maxHeight() << ", \"boxes\": " << w->spec.boxes.size()
    << ", \"plain_boxes\": ";
  int plain = 0;
  for (const auto& bx : w->spec.boxes) plain += bx.texture <= 0.0;
  o << plain << ", \"robots\": [";
  for (std::size_t i = 0; i < w->spec.robots.size(); ++i) {
    const auto& r = w->spec.robots[i];
    o << (i ? ", " : "") << "{\"name\": \"" << jsonEscape(r.name) << "\", \"type\": \""
      << (r.type == AgentType::Ground ? "ground" : "uav") << "\", \"pose\": [" << r.pose.x << ", " << r.pose.y << ", "
      << r.pose.yaw << "]";
    if (r.type == AgentType::Uav) o << ", \"altitude\": " << r.altitude;
    o << "}";
  }
  o << "], \"load_ms\": " << std::chrono::duration<double, std::milli>(Clock::now() - t0).count() << "}";
  std::cout << o.str() << std::endl;
  return 0;
}

// The oracle bound (acslam/metrics/oracle.h) for a world's ground robots and their camera.
struct OracleOptions {
  std::string world, out;
  acslam::OracleParams params;
};

OracleOptions parseOracle(const std::vector<std::string>& args) {
  OracleOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      if (!o.world.empty()) throw UsageError("oracle: one world only (got '" + o.world + "' and '" + a + "')");
      o.world = a;
      continue;
    }
    if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
    const std::string& v = args[++i];
    if (a == "--spacing") {
      o.params.spacing = toDouble(a, v);
      if (!(o.params.spacing > 0)) throw UsageError("--spacing '" + v + "' must be > 0 (m)");
    } else if (a == "--headings") {
      const double h = toDouble(a, v);
      if (h < 1 || h != std::floor(h) || h > 360) throw UsageError("--headings '" + v + "' must be an integer in [1, 360]");
      o.params.headings = static_cast<int>(h);
    } else if (a == "--out") {
      o.out = v;
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (o.world.empty()) throw UsageError("usage: oracle WORLD.yaml [--spacing M] [--headings N] [--out DIR]");
  return o;
}

cv::Mat renderOracle(const acslam::GridMap& truth, const acslam::OracleResult& r) {
  const int scale = std::max(2, 1000 / std::max(truth.width(), truth.height()));
  cv::Mat img = acslam::renderMap(truth, scale);
  auto px = [&](const acslam::Point2D& p) {
    acslam::Cell c = truth.worldToCellUnchecked(p);
    return cv::Point(c.x * scale + scale / 2, (truth.height() - 1 - c.y) * scale + scale / 2);
  };
  for (const acslam::Cell& c : r.uncoverable)
    cv::rectangle(img, cv::Rect(c.x * scale, (truth.height() - 1 - c.y) * scale, scale, scale), cv::Scalar(0, 0, 255),
                  cv::FILLED);
  const cv::Scalar colours[] = {{200, 80, 0}, {0, 150, 0}, {150, 0, 150}, {0, 140, 255}, {120, 120, 0}};
  for (std::size_t t = 0; t < r.tours.size(); ++t) {
    const auto& tour = r.tours[t];
    const cv::Scalar col = colours[t % 5];
    for (std::size_t i = 1; i < tour.path.size(); ++i) cv::line(img, px(tour.path[i - 1]), px(tour.path[i]), col, 2);
    const cv::Point s = px(tour.start.position());
    cv::rectangle(img, s - cv::Point(5, 5), s + cv::Point(5, 5), col, cv::FILLED);
    for (std::size_t v : tour.stops) {
      const auto& vp = r.viewpoints[v].pose;
      const cv::Point p = px(vp.position());
      const double len = 0.4 / truth.resolution() * scale;
      cv::circle(img, p, 4, col, cv::FILLED);
      cv::line(img, p, p + cv::Point(static_cast<int>(len * std::cos(vp.yaw)), static_cast<int>(-len * std::sin(vp.yaw))), col,
               1);
    }
  }
  return img;
}

std::string oracleJson(const std::string& world, const acslam::OracleResult& r, const std::vector<std::string>& names,
                       const OracleOptions& o, const acslam::OracleCamera& cam, double load_s, double wall_s,
                       bool detailed) {
  std::ostringstream j;
  j << std::fixed << std::setprecision(3);
  j << "{\"world\": \"" << jsonEscape(world) << "\", \"free_area_m2\": " << r.free_area_m2 << ", \"reachable_m2\": "
    << r.reachable_m2 << ", \"coverable_m2\": " << r.coverable_m2 << ", \"uncoverable_m2\": " << r.uncoverable_m2
    << ", \"seen_at_start_m2\": " << r.seen_at_start_m2
    << ", \"candidates\": " << r.candidates << ", \"viewpoints\": " << r.viewpoints.size() << ", \"t_oracle_s\": "
    << r.t_oracle_s << ", \"t_oracle90_s\": " << r.t_oracle90_s << ", \"t_lower_bound_s\": " << r.t_lower_bound_s
    << ", \"t_lower_bound90_s\": " << r.t_lower_bound90_s << ", \"robots\": [";
  for (std::size_t i = 0; i < r.tours.size(); ++i) {
    const auto& t = r.tours[i];
    j << (i ? ", " : "") << "{\"name\": \"" << jsonEscape(names[i]) << "\", \"stops\": " << t.stops.size()
      << ", \"length_m\": " << t.length_m << ", \"turn_rad\": " << t.turn_rad << ", \"time_s\": " << t.time_s;
    if (detailed) {
      j << ", \"tour\": [";
      for (std::size_t s = 0; s < t.stops.size(); ++s)
        j << (s ? ", " : "") << "{\"viewpoint\": " << t.stops[s] << ", \"arrival_s\": " << t.arrival_s[s] << "}";
      j << "]";
    }
    j << "}";
  }
  j << "], \"params\": {\"spacing_m\": " << o.params.spacing << ", \"headings\": " << o.params.headings
    << ", \"hfov_deg\": " << cam.hfov_deg << ", \"min_range_m\": " << cam.min_range << ", \"max_range_m\": "
    << cam.max_range << ", \"v_max\": " << o.params.max_linear_speed << ", \"w_max\": " << o.params.max_angular_speed
    << ", \"robot_radius_m\": " << o.params.robot_radius << "}";
  if (detailed) {
    j << ", \"viewpoint_poses\": [";
    for (std::size_t i = 0; i < r.viewpoints.size(); ++i) {
      const auto& v = r.viewpoints[i];
      j << (i ? ", " : "") << "{\"x\": " << v.pose.x << ", \"y\": " << v.pose.y << ", \"yaw\": " << v.pose.yaw
        << ", \"cells\": " << v.cells << ", \"gain\": " << v.gain << "}";
    }
    j << "], \"coverage\": [";
    for (std::size_t i = 0; i < r.coverage.size(); ++i)
      j << (i ? ", " : "") << "[" << r.coverage[i].t_s << ", " << r.coverage[i].seen_m2 << "]";
    j << "]";
  }
  j << ", \"load_s\": " << load_s << ", \"wall_s\": " << wall_s << "}";
  return j.str();
}

int cmdOracle(const std::vector<std::string>& args) {
  OracleOptions o = parseOracle(args);
  const auto t0 = Clock::now();
  auto w = acslam::sim::openWorld(o.world);
  std::vector<acslam::Pose2D> starts;
  std::vector<std::string> names;
  const acslam::sim::CameraSpec* cam = nullptr;
  for (const auto& r : w->spec.robots) {
    if (r.type != AgentType::Ground) continue;
    if (cam && (cam->hfov_deg != r.camera.hfov_deg || cam->min_range != r.camera.min_range ||
                cam->max_range != r.camera.max_range))
      throw UsageError("oracle: " + o.world + ": the ground robots' cameras differ ('" + names.front() + "' and '" + r.name +
                       "'); the oracle models one camera for the team");
    cam = &r.camera;
    starts.push_back(r.pose);
    names.push_back(r.name);
  }
  if (!cam) throw UsageError("oracle: " + o.world + " has no ground robot");
  const acslam::OracleCamera camera{cam->hfov_deg, cam->min_range, cam->max_range};
  o.params.max_linear_speed = acslam::sim::kMaxLinearSpeed;
  o.params.max_angular_speed = acslam::sim::kMaxAngularSpeed;
  o.params.robot_radius = 0.5 * acslam::sim::kGroundRobotSize * std::sqrt(2.0);  // as the spawn check
  const double load = std::chrono::duration<double>(Clock::now() - t0).count();
  const acslam::OracleResult r = acslam::computeOracle(w->ground_truth, starts, camera, o.params);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();  // load + oracle
  std::cout << oracleJson(w->spec.name, r, names, o, camera, load, wall, false) << std::endl;
  if (!o.out.empty()) {
    acslam::makeDirectories(o.out);
    acslam::writeFileAtomic(o.out + "/oracle.json", oracleJson(w->spec.name, r, names, o, camera, load, wall, true) + "\n");
    if (!cv::imwrite(o.out + "/oracle.png", renderOracle(w->ground_truth, r)))
      throw acslam::Error("oracle: cannot write " + o.out + "/oracle.png");
  }
  return 0;
}

struct RunOptions {
  std::string world, out = "results/sim";
  double duration = 60;
  uint64_t seed = 1;
  double lawnmower_spacing = 2.0, uav_speed = 1.0;
  bool uav_face_travel = true;  // --uav-heading travel (turn toward each waypoint) | hold
};

RunOptions parseRun(const std::vector<std::string>& args, bool need_out) {
  RunOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
    const std::string& v = args[++i];
    if (a == "--world") o.world = v;
    else if (a == "--out" && need_out) o.out = v;
    else if (a == "--duration") o.duration = toDouble(a, v);
    else if (a == "--seed") {
      const double s = toDouble(a, v);
      if (s < 0 || s != std::floor(s)) throw UsageError("--seed '" + v + "' must be a non-negative integer");
      o.seed = static_cast<uint64_t>(s);
    } else if (a == "--spacing") o.lawnmower_spacing = toDouble(a, v);
    else if (a == "--uav-heading") {
      if (v != "travel" && v != "hold") throw UsageError("--uav-heading '" + v + "': must be travel or hold");
      o.uav_face_travel = v == "travel";
    } else throw UsageError("unknown option '" + a + "'");
  }
  if (o.world.empty()) throw UsageError("--world WORLD.yaml is required");
  if (!(o.duration > 0)) throw UsageError("--duration must be > 0");
  if (!(o.lawnmower_spacing > 0)) throw UsageError("--spacing must be > 0");
  return o;
}

// Drives every agent: ground robots wander on their laser, UAVs fly a lawnmower pattern.
class ScriptedDriver {
 public:
  ScriptedDriver(acslam::sim::Simulator& sim, const RunOptions& o) : sim_(sim), face_travel_(o.uav_face_travel) {
    for (std::size_t i = 0; i < sim.agents(); ++i) {
      wander_.emplace_back(o.seed * 7919 + i);
      if (sim.robot(i).type == AgentType::Uav)
        pattern_.push_back(acslam::sim::lawnmower(sim.world().geometry->contentBounds(), o.lawnmower_spacing, 0.5));
      else
        pattern_.push_back({});
      next_wp_.push_back(0);
    }
    sim.onScan([this](std::size_t i, const acslam::sim::LaserScanData& scan) {
      double v = 0, w = 0;
      wander_[i].update(scan, sim_.time(), &v, &w);
      sim_.setCommand(i, v, w);
    });
  }
  void update(double uav_speed) {
    for (std::size_t i = 0; i < sim_.agents(); ++i) {
      if (sim_.robot(i).type != AgentType::Uav || pattern_[i].empty()) continue;
      if (sim_.waypointReached(i)) {
        const auto& p = pattern_[i][next_wp_[i] % pattern_[i].size()];
        sim_.setWaypoint(i, p.x, p.y, uav_speed, face_travel_);
        ++next_wp_[i];
      }
    }
  }

 private:
  acslam::sim::Simulator& sim_;
  bool face_travel_ = true;
  std::vector<acslam::sim::WanderController> wander_;
  std::vector<std::vector<acslam::Point2D>> pattern_;
  std::vector<std::size_t> next_wp_;
};

int cmdRun(const std::vector<std::string>& args) {
  const RunOptions o = parseRun(args, true);
  auto world = acslam::sim::openWorld(o.world);
  acslam::makeDirectories(o.out);
  acslam::sim::Simulator sim(*world, {0.01, o.seed});
  ScriptedDriver driver(sim, o);
  std::cout << "world " << world->spec.name << ": free area " << std::fixed << std::setprecision(1) << world->free_area_m2
            << " m2, " << sim.agents() << " agents, " << o.duration << " s simulated, seed " << o.seed << std::endl;
  const auto t0 = Clock::now();
  const long steps = std::lround(o.duration / sim.stepSize());
  for (long k = 1; k <= steps; ++k) {
    driver.update(o.uav_speed);
    sim.step();
    if (k % std::max(1L, steps / 10) == 0)
      std::cout << "  t = " << std::setprecision(0) << sim.time() << " s (" << 100 * k / steps << " %)" << std::endl;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<std::vector<acslam::sim::TrajectoryPoint>> traj;
  std::vector<std::string> names;
  std::ofstream csv(o.out + "/trajectories.csv");
  csv << "agent,t,x,y,yaw\n" << std::setprecision(3);
  for (std::size_t i = 0; i < sim.agents(); ++i) {
    traj.push_back(sim.trajectory(i));
    names.push_back(sim.robot(i).name);
    for (const auto& p : sim.trajectory(i)) csv << sim.robot(i).name << "," << p.t << "," << p.x << "," << p.y << "," << p.yaw << "\n";
  }
  cv::imwrite(o.out + "/top_view.png", acslam::sim::renderTopView(*world, traj, names));
  std::cout << std::setprecision(2);
  for (std::size_t i = 0; i < sim.agents(); ++i) {
    acslam::sim::CameraFrame f;
    sim.renderCamera(i, &f);
    const auto kp = acslam::sim::detectOrb(f.intensity);
    cv::Mat gray_bgr, with_kp;
    cv::cvtColor(f.intensity, gray_bgr, cv::COLOR_GRAY2BGR);
    cv::drawKeypoints(gray_bgr, kp, with_kp, cv::Scalar(0, 255, 0));
    cv::Mat big_kp, big_depth;
    cv::resize(with_kp, big_kp, cv::Size(), 3, 3, cv::INTER_NEAREST);
    cv::resize(acslam::sim::colorizeDepth(f.depth, sim.robot(i).camera.max_range), big_depth, cv::Size(), 3, 3,
               cv::INTER_NEAREST);
    cv::imwrite(o.out + "/" + sim.robot(i).name + "_intensity.png", big_kp);
    cv::imwrite(o.out + "/" + sim.robot(i).name + "_depth.png", big_depth);
    const auto s = sim.truth(i);
    const auto od = sim.odometry(i);
    std::cout << "  " << sim.robot(i).name << ": at (" << s.x << ", " << s.y << "), odometry travelled "
              << sim.odometryDistance(i) << " m, " << kp.size() << " ORB keypoints in the last frame" << std::endl;
    (void)od;
  }
  std::cout << "simulated " << o.duration << " s in " << std::setprecision(3) << wall << " s wall (rtf "
            << std::setprecision(0) << o.duration / wall << "), wrote " << o.out << "/top_view.png, per-agent *_depth.png "
            << "and *_intensity.png, trajectories.csv" << std::endl;
  return 0;
}

int cmdBench(const std::vector<std::string>& args) {
  const RunOptions o = parseRun(args, false);
  auto world = acslam::sim::openWorld(o.world);
  acslam::sim::Simulator sim(*world, {0.01, o.seed});
  ScriptedDriver driver(sim, o);
  std::size_t frames = 0;
  long valid_px = 0;
  sim.onCamera([&](std::size_t, const acslam::sim::CameraFrame& f) {
    ++frames;
    valid_px += cv::countNonZero(f.depth);
  });
  std::cerr << "bench sim: " << world->spec.name << ", " << sim.agents() << " agents, " << o.duration
            << " s simulated" << std::endl;
  const auto t0 = Clock::now();
  const long steps = std::lround(o.duration / sim.stepSize());
  for (long k = 1; k <= steps; ++k) {
    driver.update(o.uav_speed);
    sim.step();
    if (k % std::max(1L, steps / 10) == 0)
      std::cerr << "  t = " << std::fixed << std::setprecision(0) << sim.time() << " s of " << o.duration << " ("
                << std::setprecision(1)
                << std::chrono::duration<double>(Clock::now() - t0).count() << " s wall)" << std::endl;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cam = sim.cameraSeconds(), scan = sim.scanSeconds();
  const double physics = wall - cam - scan;  // physics, odometry, controllers and bookkeeping
  const double rtf = o.duration / wall;
  const double cam_ms = frames ? 1000.0 * cam / frames : 0.0;
  const double scan_ms = sim.scansRendered() ? 1000.0 * scan / sim.scansRendered() : 0.0;
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "world " << world->spec.name << ", " << sim.agents() << " agents, " << o.duration << " s simulated in "
            << sim.stepSize() * 1000 << " ms steps, seed " << o.seed << "\n";
  std::cout << "wall " << wall << " s: cameras " << cam << " s, lasers " << scan << " s, physics and the rest "
            << physics << " s\n";
  std::cout << "real-time factor " << std::setprecision(1) << rtf << " (physics alone " << o.duration / physics
            << ")\n" << std::setprecision(3);
  std::cout << "camera frames " << frames << " (" << sim.robot(0).camera.width << "x" << sim.robot(0).camera.height
            << " at " << sim.robot(0).camera.rate_hz << " Hz), " << cam_ms << " ms per frame; scans "
            << sim.scansRendered() << ", " << scan_ms << " ms per scan\n";
  std::cout << "valid depth pixels per frame " << (frames ? valid_px / static_cast<long>(frames) : 0) << "\n";
  std::cout << "peak RSS " << std::setprecision(1) << peakRssMb() << " MB\n";
  std::cout << std::setprecision(4) << "BENCH {\"bench\": \"sim\", \"world\": \"" << jsonEscape(world->spec.name)
            << "\", \"agents\": " << sim.agents() << ", \"sim_s\": " << o.duration << ", \"wall_s\": " << wall
            << ", \"rtf\": " << rtf << ", \"physics_rtf\": " << o.duration / physics << ", \"frames\": " << frames
            << ", \"camera_ms\": " << cam_ms << ", \"scan_ms\": " << scan_ms << ", \"peak_rss_mb\": " << peakRssMb()
            << "}" << std::endl;
  return 0;
}


// A scripted tour (worlds/routes/*.yaml): waypoints per robot, followed by pure pursuit on the
// true pose -- the experimenter's script, not the SLAM.
std::map<std::string, std::vector<acslam::Point2D>> loadRoute(const std::string& path) {
  std::map<std::string, std::vector<acslam::Point2D>> out;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw UsageError("--route " + path + ": " + e.what());
  }
  if (!root["robots"] || !root["robots"].IsMap()) throw UsageError("--route " + path + ": missing key 'robots'");
  for (const auto& kv : root["robots"]) {
    std::vector<acslam::Point2D> pts;
    for (const auto& p : kv.second) {
      if (!p.IsSequence() || p.size() != 2) throw UsageError("--route " + path + ": waypoints must be [x, y]");
      pts.push_back({p[0].as<double>(), p[1].as<double>()});
    }
    out[kv.first.as<std::string>()] = pts;
  }
  return out;
}

// SLAM benchmark: every agent runs AgentSlam (with loop closure) and a twin without loop
// closure on the same frames; ATE against the true trajectory in each agent's start frame.
// ORB repeatability on rendered frames: at poses drawn from the reachable free floor, the
// ground camera renders a frame and a second one after a known motion (forward or a turn);
// ORB matches (brute force, ratio 0.8), those within 15 cm of where the true motion puts them,
// and RANSAC inliers (4 cm). What the tracker can expect between a keyframe and a frame.
int cmdBenchOrb(const std::vector<std::string>& args) {
  std::string world_file;
  double blur = 0.9, noise = 0.0012;
  int features = 300, poses = 40;
  uint64_t seed = 1;
  std::string agent = "ground";  // whose camera: the first ground robot's or the first UAV's
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
    const std::string& v = args[++i];
    if (a == "--world") world_file = v;
    else if (a == "--blur") blur = toDouble(a, v);
    else if (a == "--depth-noise") noise = toDouble(a, v);
    else if (a == "--features") features = static_cast<int>(toDouble(a, v));
    else if (a == "--poses") poses = static_cast<int>(toDouble(a, v));
    else if (a == "--agent") {
      if (v != "ground" && v != "uav") throw UsageError("--agent '" + v + "' must be ground or uav");
      agent = v;
    }
    else if (a == "--seed") {
      const double x = toDouble(a, v);
      if (x < 0 || x != std::floor(x)) throw UsageError("--seed '" + v + "' must be a non-negative integer");
      seed = static_cast<uint64_t>(x);
    }
    else throw UsageError("unknown option '" + a + "' (--world --agent --blur --depth-noise --features --poses --seed)");
  }
  if (world_file.empty()) throw UsageError("--world WORLD.yaml is required");
  if (!(blur >= 0 && blur <= 5)) throw UsageError("--blur must be in [0, 5]");
  if (!(noise >= 0 && noise <= 0.1)) throw UsageError("--depth-noise must be in [0, 0.1]");
  if (features < 10 || features > 5000) throw UsageError("--features must be in [10, 5000]");
  if (poses < 1 || poses > 10000) throw UsageError("--poses must be in [1, 10000]");
  auto world = acslam::sim::openWorld(world_file);
  const AgentType type = agent == "uav" ? AgentType::Uav : AgentType::Ground;
  const acslam::sim::RobotSpec* robot = nullptr;
  for (const auto& r : world->spec.robots)
    if (r.type == type && !robot) robot = &r;
  if (!robot) throw UsageError(world_file + ": no " + agent + " agent, whose camera is measured");
  acslam::sim::CameraSpec spec = robot->camera;
  spec.blur_sigma = blur;
  spec.depth_noise = noise;
  if (type == AgentType::Uav) spec.max_range = 8.0;  // as bench slam and the experiment: the floor is 5 m below
  const double camera_z = type == AgentType::Uav ? robot->altitude : spec.mount_height;
  const double camera_pitch = spec.pitch_deg * M_PI / 180.0;
  const Eigen::Matrix3d base_R_camera = acslam::sim::baseToCamera(*robot).linear();
  const acslam::PinholeCamera cam = acslam::sim::pinholeCamera(spec);
  acslam::OrbParams op;
  op.features = features;
  const acslam::OrbExtractor orb(op);
  acslam::sim::Renderer renderer(*world->geometry);
  std::mt19937_64 rng(seed);
  std::vector<acslam::Point2D> free;
  const acslam::GridMap& gt = world->ground_truth;
  for (int y = 0; y < gt.height(); ++y)
    for (int x = 0; x < gt.width(); ++x)
      if (gt.at(x, y) == 0) free.push_back(gt.cellCenter(x, y));
  if (free.empty()) throw UsageError(world_file + ": no reachable free floor");
  auto frame = [&](const acslam::sim::CameraPose& p) {
    acslam::sim::CameraFrame f;
    renderer.render(spec, p, &f);
    acslam::sim::applyBlur(spec, &f);
    acslam::sim::applyDepthNoise(spec, rng, &f);
    return orb.extract(f.intensity, f.depth, cam, 0.0);
  };
  struct Motion { double forward, yaw_deg; };
  const Motion motions[] = {{0.1, 0}, {0.2, 0}, {0.0, 5}, {0.0, 10}, {0.0, 15}, {0.0, 20}, {0.0, 30}};
  std::uniform_int_distribution<std::size_t> pick(0, free.size() - 1);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  std::vector<acslam::sim::CameraPose> starts;
  for (int tries = 0; static_cast<int>(starts.size()) < poses && tries < 100 * poses; ++tries) {
    const acslam::Point2D c = free[pick(rng)];
    const acslam::sim::CameraPose p{c.x, c.y, camera_z, heading(rng), camera_pitch};
    if (frame(p).validPoints() >= 50) starts.push_back(p);  // not facing a bare wall up close
  }
  std::cout << std::fixed << std::setprecision(1) << "world " << world->spec.name << ", " << robot->name << "'s camera, "
            << starts.size() << " poses, blur " << blur << " px, " << features << " ORB features, depth noise " << std::setprecision(4)
            << noise << " z^2\n" << std::setprecision(1);
  // extraction time per frame on the start frames: acslam's OrbFeatures (the default) and cv::ORB,
  // alternating 3 times (the fastest of each), and whether their features are the same
  std::vector<acslam::sim::CameraFrame> shots(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    renderer.render(spec, starts[i], &shots[i]);
    acslam::sim::applyBlur(spec, &shots[i]);
  }
  acslam::OrbParams cv_params = op;
  cv_params.opencv = true;
  const acslam::OrbExtractor cv_orb(cv_params);
  bool identical = true;
  for (const auto& f : shots) {
    const acslam::RgbdFrame a = orb.extract(f.intensity, f.depth, cam, 0.0), b = cv_orb.extract(f.intensity, f.depth, cam, 0.0);
    identical = identical && a.keypoints.size() == b.keypoints.size() && a.points == b.points &&
                (a.descriptors.empty() ? b.descriptors.empty() : cv::norm(a.descriptors, b.descriptors, cv::NORM_HAMMING) == 0);
    for (std::size_t k = 0; identical && k < a.keypoints.size(); ++k) {
      const cv::KeyPoint &p = a.keypoints[k], &q = b.keypoints[k];
      identical = p.pt == q.pt && p.size == q.size && p.angle == q.angle && p.response == q.response && p.octave == q.octave;
    }
  }
  const int reps = std::max(1, 4000 / static_cast<int>(std::max<std::size_t>(1, shots.size())));
  auto perFrame = [&](const acslam::OrbExtractor& e) {
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r)
      for (const auto& f : shots) (void)e.extract(f.intensity, f.depth, cam, 0.0);
    return 1e6 * std::chrono::duration<double>(Clock::now() - t0).count() / (reps * std::max<std::size_t>(1, shots.size()));
  };
  double us_acslam = 1e300, us_opencv = 1e300;
  for (int round = 0; round < 3; ++round) {
    us_acslam = std::min(us_acslam, perFrame(orb));
    us_opencv = std::min(us_opencv, perFrame(cv_orb));
  }
  std::cout << "  extraction: " << std::setprecision(0) << us_acslam << " us per frame (OrbFeatures), " << us_opencv
            << " us (cv::ORB), " << spec.width << "x" << spec.height << ", features " << (identical ? "identical" : "DIFFERENT")
            << std::setprecision(1) << "\n";
  std::ostringstream js;
  js << std::fixed << std::setprecision(2) << "{\"bench\": \"orb\", \"world\": \"" << world->spec.name
     << "\", \"agent\": \"" << agent << "\", \"blur\": " << blur << ", \"features\": " << features << ", \"poses\": " << starts.size()
     << ", \"extract_us\": " << us_acslam << ", \"extract_opencv_us\": " << us_opencv
     << ", \"identical\": " << (identical ? "true" : "false") << ", \"motions\": [";
  bool first = true;
  for (const Motion& m : motions) {
    double valid = 0, matches = 0, correct = 0, inliers = 0;
    // matches guided by the true motion (as the tracker's guided matching with a perfect
    // prediction): the tracker's parameters (TrackerParams: window, ratio, distance cap) and the
    // ones before d138ccc (12 px, 0.8, 64); matches with depth, and the correct ones (15 cm)
    const acslam::TrackerParams tracker_defaults;
    struct Guided { double radius, ratio; int max_distance; double matches = 0, correct = 0; };
    Guided guided[2] = {{tracker_defaults.guided_radius, tracker_defaults.guided_ratio, tracker_defaults.guided_max_distance},
                        {12.0, 0.8, 64}};
    // the estimates' errors against the truth: the 6-dof RANSAC and the level one (RansacParams::
    // level, the tracker's level_motion), over the poses where each succeeded
    double err_t[2] = {0, 0}, err_r[2] = {0, 0};
    int solved[2] = {0, 0};
    for (const auto& p1 : starts) {
      const double yaw2 = p1.yaw + m.yaw_deg * M_PI / 180.0;
      const acslam::sim::CameraPose p2{p1.x + m.forward * std::cos(p1.yaw), p1.y + m.forward * std::sin(p1.yaw),
                                       p1.z, yaw2, p1.pitch};
      const acslam::RgbdFrame a = frame(p1), b = frame(p2);
      const Eigen::Isometry3d truth = p1.toIsometry().inverse() * p2.toIsometry();
      std::vector<Eigen::Vector3d> src, dst;
      for (const auto& [ia, ib] : acslam::matchOrb(a.descriptors, b.descriptors, 0.8, 64)) {
        if (!a.hasDepth(static_cast<std::size_t>(ia)) || !b.hasDepth(static_cast<std::size_t>(ib))) continue;
        src.push_back(b.points[static_cast<std::size_t>(ib)]);
        dst.push_back(a.points[static_cast<std::size_t>(ia)]);
        correct += (truth * src.back() - dst.back()).norm() < 0.15;
      }
      for (Guided& g : guided) {
        // as the tracker predicts them (its margin is its window), from the true motion
        const std::vector<cv::Point2f> proj = acslam::predictPixels(a, truth.inverse(), cam, g.radius);
        for (const auto& [ia, ib] : acslam::matchOrbGuided(a.descriptors, proj, b.descriptors, b.keypoints, g.radius,
                                                           g.ratio, g.max_distance)) {
          if (!a.hasDepth(static_cast<std::size_t>(ia)) || !b.hasDepth(static_cast<std::size_t>(ib))) continue;
          ++g.matches;
          g.correct += (truth * b.points[static_cast<std::size_t>(ib)] - a.points[static_cast<std::size_t>(ia)]).norm() < 0.15;
        }
      }
      acslam::RansacParams rp;
      rp.min_inliers = 20;
      const acslam::RigidEstimate six = acslam::estimateRigidRansac(src, dst, rp);
      inliers += six.inliers.size();
      rp.level = true;
      // dst is in camera 1's frame: its level frame is camera 1's base, so the level fit runs on
      // points carried into the base frames (src by the mounting too) and is carried back
      std::vector<Eigen::Vector3d> dst_base;
      for (const auto& q : dst) dst_base.push_back(base_R_camera * q);
      rp.level_R_src = base_R_camera;
      acslam::RigidEstimate level = acslam::estimateRigidRansac(src, dst_base, rp);
      level.T = Eigen::Isometry3d(base_R_camera.transpose()) * level.T;
      const acslam::RigidEstimate* est[2] = {&six, &level};
      for (int k = 0; k < 2; ++k) {
        if (!est[k]->ok) continue;
        const Eigen::Isometry3d e = truth.inverse() * est[k]->T;
        err_t[k] += e.translation().norm();
        err_r[k] += Eigen::AngleAxisd(e.linear()).angle();
        ++solved[k];
      }
      valid += a.validPoints();
      matches += src.size();
    }
    const double n = std::max<std::size_t>(1, starts.size());
    std::cout << "  forward " << std::setprecision(2) << m.forward << " m, turn " << std::setprecision(0) << m.yaw_deg
              << " deg: " << std::setprecision(1) << valid / n << " keypoints with depth, " << matches / n
              << " matches, " << correct / n << " correct (15 cm), " << inliers / n << " RANSAC inliers; pose error 6-dof "
              << 1000 * err_t[0] / std::max(1, solved[0]) << " mm " << 1000 * err_r[0] / std::max(1, solved[0])
              << " mrad (" << solved[0] << " solved), level " << 1000 * err_t[1] / std::max(1, solved[1]) << " mm "
              << 1000 * err_r[1] / std::max(1, solved[1]) << " mrad (" << solved[1] << ")\n"
              << "    guided by the true motion: " << std::setprecision(0) << guided[0].radius << " px, ratio "
              << std::setprecision(1) << guided[0].ratio << ", <= " << guided[0].max_distance << ": " << guided[0].matches / n
              << " matches, " << guided[0].correct / n << " correct; before d138ccc (12 px, 0.8, <= 64): "
              << guided[1].matches / n << ", " << guided[1].correct / n << "\n";
    js << (first ? "" : ", ") << "{\"forward_m\": " << m.forward << ", \"turn_deg\": " << m.yaw_deg
       << ", \"matches\": " << matches / n << ", \"correct\": " << correct / n << ", \"inliers\": " << inliers / n
       << ", \"error_mm\": " << 1000 * err_t[0] / std::max(1, solved[0]) << ", \"error_mrad\": "
       << 1000 * err_r[0] / std::max(1, solved[0]) << ", \"level_error_mm\": " << 1000 * err_t[1] / std::max(1, solved[1])
       << ", \"level_error_mrad\": " << 1000 * err_r[1] / std::max(1, solved[1]) << ", \"guided_matches\": "
       << guided[0].matches / n << ", \"guided_correct\": " << guided[0].correct / n << ", \"guided_before_matches\": "
       << guided[1].matches / n << ", \"guided_before_correct\": " << guided[1].correct / n << "}";
    first = false;
  }
  js << "]}";
  std::cout << "BENCH " << js.str() << "\n";
  return 0;
}

int cmdBenchSlam(const std::vector<std::string>& args) {
  std::string route_file;
  bool fusion = true;
  bool level = true;  // --no-level-motion: 6-dof tracking (TrackerParams::level_motion off)
  bool fixed_height = false;  // --ground-fixed-height: the ground robots' cameras keep their height (3-dof)
  int min_inliers = 0, reloc_min_inliers = 0;  // 0: the experiment's defaults (Settings)
  double gate = std::numeric_limits<double>::infinity();
  double uav_inlier_threshold = 0, inlier_threshold = 0;  // 0: the tracker's default (RansacParams::inlier_threshold)
  double loop_info = 0, uav_loop_info = 0;                // 0: the experiment's (Settings::loop_information_scale)
  // the depth alignment of LOST frames and loop closures (Settings::depth_icp, uav_depth_icp,
  // loop_icp_information_scale; 0: the experiment's)
  bool depth_icp = acslam::experiment::Settings{}.depth_icp, uav_depth_icp = acslam::experiment::Settings{}.uav_depth_icp;
  double loop_icp_info = 0;
  bool loop_icp_verify = acslam::experiment::Settings{}.loop_icp_verify;
  double inlier_sigma_px = 0;  // > 0: depth-scaled inlier thresholds (RansacParams::depth_noise, pixel_sigma)
  // < 0: the experiment's defaults (Settings::guided_radius, guided_ratio, guided_max_distance)
  double guided_radius = -1, guided_ratio = -1, guided_max_distance = -1;
  std::vector<std::string> rest;
  // the value after option args[i] as a number that passes ok(), or a usage error naming both
  auto number = [&](std::size_t& i, const char* unit, const char* must, auto ok) {
    const std::string name = args[i];
    if (i + 1 >= args.size()) throw UsageError(name + " needs a value (" + unit + ")");
    const std::string v = args[++i];
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !ok(x)) throw UsageError(name + " '" + v + "': must be " + must);
    return x;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--route" && i + 1 < args.size()) route_file = args[++i];
    else if (args[i] == "--no-odom-fusion") fusion = false;
    else if (args[i] == "--no-level-motion") level = false;
    else if (args[i] == "--ground-fixed-height") fixed_height = true;
    else if (args[i] == "--min-inliers")
      min_inliers = static_cast<int>(number(i, "inliers", "a whole number in [3, 1000]", [](double x) { return x >= 3 && x <= 1000 && x == std::floor(x); }));
    else if (args[i] == "--reloc-min-inliers")
      reloc_min_inliers = static_cast<int>(number(i, "inliers", "a whole number in [3, 1000]", [](double x) { return x >= 3 && x <= 1000 && x == std::floor(x); }));
    else if (args[i] == "--odom-fusion-gate")
      gate = number(i, "squared Mahalanobis distance", "a number >= 0 (e.g. 22.46, chi-square 0.999 for 6 dof)",
                    [](double x) { return x >= 0; });
    else if (args[i] == "--inlier-sigma-px")
      inlier_sigma_px = number(i, "px", "a keypoint sigma in (0, 20] px", [](double x) { return x > 0 && x <= 20; });
    else if (args[i] == "--inlier-threshold")
      inlier_threshold = number(i, "m", "a distance in (0, 1] m (the tracker's default is 0.04)", [](double x) { return x > 0 && x <= 1; });
    else if (args[i] == "--uav-inlier-threshold")
      uav_inlier_threshold = number(i, "m", "a distance in (0, 1] m (the tracker's default is 0.04)", [](double x) { return x > 0 && x <= 1; });
    else if (args[i] == "--loop-information-scale")
      loop_info = number(i, "scale", "a scale in [0.001, 1000] (the default is 1; calibrated: 0.18)", [](double x) { return x >= 0.001 && x <= 1000; });
    else if (args[i] == "--uav-loop-information-scale")
      uav_loop_info = number(i, "scale", "a scale in [0.001, 1000] (the default is 1; calibrated: 0.72)", [](double x) { return x >= 0.001 && x <= 1000; });
    else if (args[i] == "--no-depth-icp") depth_icp = false;
    else if (args[i] == "--uav-depth-icp") uav_depth_icp = true;
    else if (args[i] == "--no-loop-icp-verify") loop_icp_verify = false;
    else if (args[i] == "--loop-icp-information-scale")
      loop_icp_info = number(i, "scale", "a scale in [0.001, 1000] (the default is 1)", [](double x) { return x >= 0.001 && x <= 1000; });
    else if (args[i] == "--guided-radius")
      guided_radius = number(i, "px", "a radius in [1, 100] px (the default is 6)", [](double x) { return x >= 1 && x <= 100; });
    else if (args[i] == "--guided-ratio")
      guided_ratio = number(i, "ratio", "a ratio in [0.05, 1] (1: no ratio test; the default is 0.9)", [](double x) { return x >= 0.05 && x <= 1; });
    else if (args[i] == "--guided-max-distance")
      guided_max_distance = number(i, "bits", "a whole number of bits in [1, 256] (the default is 100)",
                                   [](double x) { return x >= 1 && x <= 256 && x == std::floor(x); });
    else rest.push_back(args[i]);
  }
  RunOptions o = parseRun(rest, true);
  acslam::makeDirectories(o.out, "--out");  // before the run: an unwritable folder fails now
  auto world = acslam::sim::openWorld(o.world);
  // the experiment's cameras: noise, blur, the UAV's range, and rendered at the SLAM's rate
  // (5 Hz), so no frame is rendered that the SLAM does not use
  const acslam::experiment::Settings camera_settings;
  acslam::experiment::configureCameras(world->spec.robots, camera_settings);
  std::map<std::string, std::vector<acslam::Point2D>> route;
  if (!route_file.empty()) route = loadRoute(route_file);
  // a robot on the route ignores the wanderer, the only reader of its laser: no scans for it
  for (auto& r : world->spec.robots)
    if (r.type == AgentType::Ground && route.count(r.name)) r.laser.enabled = false;
  acslam::sim::Simulator sim(*world, {0.01, o.seed});
  ScriptedDriver driver(sim, o);
  std::vector<std::size_t> route_next(sim.agents(), 0);
  struct Agent {
    std::unique_ptr<acslam::AgentSlam> lc, nolc;
    std::vector<acslam::Point2D> est_lc, est_nolc, truth_xy;  // per frame: the estimates and the truth (start frame)
    std::map<double, std::pair<double, double>> truth_at;  // frame stamp -> true (x, y) in the start frame
    std::map<double, double> yaw_at;                        // frame stamp -> true yaw in the start frame
    Eigen::Matrix3d base_R_cam = Eigen::Matrix3d::Identity();
    std::vector<std::string> rows;                          // trajectories.csv
    double nolc_s = 0;
  };
  std::vector<Agent> agents(sim.agents());
  for (std::size_t i = 0; i < sim.agents(); ++i) {
    const auto& r = sim.robot(i);
    // the experiment's SLAM parameters (5 Hz, 300 ORB features, the UAV's band and map)
    acslam::experiment::Settings settings;
    settings.odom_fusion = fusion;
    settings.level_motion = level;
    settings.ground_fixed_height = fixed_height;
    if (min_inliers > 0) settings.min_inliers = min_inliers;
    if (reloc_min_inliers > 0) settings.reloc_min_inliers = reloc_min_inliers;
    if (guided_radius > 0) settings.guided_radius = guided_radius;
    if (guided_ratio > 0) settings.guided_ratio = guided_ratio;
    if (guided_max_distance > 0) settings.guided_max_distance = static_cast<int>(guided_max_distance);
    if (inlier_threshold > 0) settings.inlier_threshold = inlier_threshold;
    if (uav_inlier_threshold > 0) settings.uav_inlier_threshold = uav_inlier_threshold;
    if (loop_info > 0) settings.loop_information_scale = loop_info;
    if (uav_loop_info > 0) settings.uav_loop_information_scale = uav_loop_info;
    settings.depth_icp = depth_icp;
    settings.uav_depth_icp = uav_depth_icp;
    settings.loop_icp_verify = loop_icp_verify;
    if (loop_icp_info > 0) settings.loop_icp_information_scale = loop_icp_info;
    settings.inlier_sigma_px = inlier_sigma_px;
    acslam::AgentSlamParams p = acslam::experiment::slamParams(r, settings, world->spec.odometry_noise);
    p.tracker.odom_fusion_gate = gate;
    const Eigen::Isometry3d base_T_cam = acslam::sim::baseToCamera(r);
    agents[i].base_R_cam = base_T_cam.linear();
    agents[i].lc = std::make_unique<acslam::AgentSlam>(acslam::sim::pinholeCamera(r.camera), base_T_cam, p);
    p.tracker.loop_closure = false;
    agents[i].nolc = std::make_unique<acslam::AgentSlam>(acslam::sim::pinholeCamera(r.camera), base_T_cam, p);
  }
  sim.onCamera([&](std::size_t i, const acslam::sim::CameraFrame& f) {
    Agent& a = agents[i];
    const auto& r = sim.robot(i);
    acslam::Pose2D odom = sim.odometry(i);
    const acslam::Pose2D* prior = &odom;
    a.lc->process(f.intensity, f.depth, f.stamp, prior);
    const auto t = Clock::now();
    a.nolc->process(f.intensity, f.depth, f.stamp, prior);
    a.nolc_s += std::chrono::duration<double>(Clock::now() - t).count();
    // truth in the agent's start frame (metrics only)
    const auto s = sim.truth(i);
    const Eigen::Isometry3d truth = acslam::sim::planarIsometry(r.pose.x, r.pose.y, r.pose.yaw).inverse() * acslam::sim::planarIsometry(s.x, s.y, s.yaw);
    const auto e_lc = a.lc->basePose(), e_no = a.nolc->basePose();
    a.truth_at[f.stamp] = {truth.translation().x(), truth.translation().y()};
    a.est_lc.push_back({e_lc.x, e_lc.y});
    a.est_nolc.push_back({e_no.x, e_no.y});
    a.truth_xy.push_back({truth.translation().x(), truth.translation().y()});
    a.yaw_at[f.stamp] = std::atan2(truth.linear()(1, 0), truth.linear()(0, 0));
    char row[400];
    std::snprintf(row, sizeof row, "%s,%.2f,%s,%.4f,%.4f,%.4f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", r.name.c_str(),
                  f.stamp, acslam::csvName(a.lc->tracker().state()), e_lc.x, e_lc.y, e_lc.yaw, acslam::csvName(a.nolc->tracker().state()),
                  e_no.x, e_no.y, e_no.yaw, truth.translation().x(), truth.translation().y(),
                  std::atan2(truth.linear()(1, 0), truth.linear()(0, 0)), odom.x, odom.y, odom.yaw);
    a.rows.push_back(row);
  });
  std::cerr << "bench slam: " << world->spec.name << ", " << sim.agents() << " agents, " << o.duration << " s" << std::endl;
  const auto t0 = Clock::now();
  const long steps = std::lround(o.duration / sim.stepSize());
  for (long k = 1; k <= steps; ++k) {
    driver.update(o.uav_speed);
    for (std::size_t i = 0; i < sim.agents(); ++i) {  // tour robots override the wandering
      const auto it = route.find(sim.robot(i).name);
      if (it == route.end() || sim.robot(i).type != AgentType::Ground) continue;
      const auto& wp = it->second;
      const auto s = sim.truth(i);
      while (route_next[i] < wp.size() && std::hypot(wp[route_next[i]].x - s.x, wp[route_next[i]].y - s.y) < 0.15)
        ++route_next[i];
      if (route_next[i] >= wp.size()) {
        sim.setCommand(i, 0.0, 0.0);
        continue;
      }
      const double err = std::remainder(std::atan2(wp[route_next[i]].y - s.y, wp[route_next[i]].x - s.x) - s.yaw, 2 * M_PI);
      sim.setCommand(i, std::fabs(err) < 0.3 ? 0.4 : 0.0, std::clamp(2.0 * err, -1.0, 1.0));
    }
    sim.step();
    if (k % 100 == 0)
      for (auto& a : agents) a.lc->updateGrid();
    if (k % std::max(1L, steps / 20) == 0)
      std::cerr << "  t = " << std::fixed << std::setprecision(0) << sim.time() << " s (" << std::setprecision(1)
                << std::chrono::duration<double>(Clock::now() - t0).count() << " s wall)" << std::endl;
  }
  double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  double twin = 0;
  for (auto& a : agents) twin += a.nolc_s;
  wall -= twin;  // the no-loop-closure twins are for the comparison only
  // merged map in robot_0's frame from the known initial relative poses
  std::vector<acslam::GridInFrame> grids;
  const auto& r0 = sim.robot(0).pose;
  for (std::size_t i = 0; i < sim.agents(); ++i) {
    agents[i].lc->updateGrid();
    const auto& ri = sim.robot(i).pose;
    const Eigen::Isometry3d rel = acslam::sim::planarIsometry(r0.x, r0.y, r0.yaw).inverse() * acslam::sim::planarIsometry(ri.x, ri.y, ri.yaw);
    grids.push_back({&agents[i].lc->grid(), {rel.translation().x(), rel.translation().y(),
                                             std::atan2(rel.linear()(1, 0), rel.linear()(0, 0))}});
  }
  const acslam::GridMap merged = acslam::mergeGrids(grids);
  // agreement with the ground truth (known cells only), and coverage of the reachable floor
  long agree = 0, known = 0, free_seen = 0;
  const auto& gt = world->ground_truth;
  for (int y = 0; y < merged.height(); ++y)
    for (int x = 0; x < merged.width(); ++x) {
      const int8_t v = merged.at(x, y);
      if (v < 0) continue;
      const acslam::Point2D p = merged.cellCenter(x, y);
      const double c = std::cos(r0.yaw), s = std::sin(r0.yaw);
      acslam::Cell g;
      if (!gt.worldToCell({r0.x + c * p.x - s * p.y, r0.y + s * p.x + c * p.y}, &g)) continue;
      const int8_t t = gt.at(g);
      if (t < 0) continue;
      ++known;
      agree += (v >= 65) == (t >= 65);
      free_seen += v == 0 && t == 0;
    }
  const double coverage = 100.0 * free_seen * merged.cellArea() / world->free_area_m2;
  // the paper's map-quality figures (acslam/metrics/map_quality.h) of the merged map against the
  // truth, through robot_0's known start pose, and an empty map's in the same frame: SSIM
  // rewards uniform regions, so the empty map's score is the floor to compare with
  const acslam::MapQuality quality = acslam::compareMaps(merged, gt, r0);
  const acslam::MapQuality empty_quality =
      acslam::compareMaps(acslam::GridMap(merged.width(), merged.height(), merged.resolution(), merged.origin()), gt, r0);
  std::ostringstream js;
  js << std::fixed << std::setprecision(4);
  std::cout << std::fixed << std::setprecision(3);
  for (std::size_t i = 0; i < sim.agents(); ++i) {
    const auto it = route.find(sim.robot(i).name);
    if (it != route.end())
      std::cout << "  " << sim.robot(i).name << " tour: " << route_next[i] << " of " << it->second.size() << " waypoints\n";
  }
  std::cout << "world " << world->spec.name << ", " << o.duration << " s, SLAM at " << camera_settings.slam_rate
            << " Hz, 300 ORB features, depth noise 0.0012 z^2\n";
  std::string ate = "[", ate_no = "[", ate_kf = "[", ate_kf_no = "[", lcs = "[", lost = "[";
  std::string ate_al = "[", ate_al_no = "[", ate_kf_al = "[", ate_kf_al_no = "[";
  // per frame: the estimate with and without loop closure, the truth and the odometry, all in
  // the agent's start frame; per keyframe: its final estimate (after every loop closure) and the truth
  std::ofstream traj(o.out + "/trajectories.csv"), kfcsv(o.out + "/keyframes.csv");
  if (!traj || !kfcsv) throw std::runtime_error("bench slam: cannot write " + o.out + "/trajectories.csv and keyframes.csv");
  traj << "agent,t,state,x,y,yaw,no_lc_state,no_lc_x,no_lc_y,no_lc_yaw,true_x,true_y,true_yaw,odom_x,odom_y,odom_yaw\n";
  kfcsv << "agent,t,x,y,yaw,true_x,true_y\n" << std::fixed;
  for (std::size_t i = 0; i < sim.agents(); ++i) {
    const auto& a = agents[i];
    const auto& tm = a.lc->timing();
    // the keyframes' final positions and the truth at their stamps
    struct Pairs {
      std::vector<acslam::Point2D> est, truth;
    };
    auto kf_pairs = [&](const acslam::AgentSlam& slam) {
      Pairs p;
      for (const auto& [stamp, pose] : slam.keyframeBasePoses()) {
        const auto it = a.truth_at.find(stamp);
        if (it == a.truth_at.end()) continue;
        p.est.push_back({pose.x, pose.y});
        p.truth.push_back({it->second.first, it->second.second});
      }
      return p;
    };
    const Pairs kf_lc = kf_pairs(*a.lc), kf_no = kf_pairs(*a.nolc);
    // in the start frame, and aligned as the TUM RGB-D benchmark does (the best rigid motion
    // removed first; acslam/metrics/trajectory_error.h)
    const double r_lc = acslam::rmse2D(a.est_lc, a.truth_xy), r_no = acslam::rmse2D(a.est_nolc, a.truth_xy);
    const double k_lc = acslam::rmse2D(kf_lc.est, kf_lc.truth), k_no = acslam::rmse2D(kf_no.est, kf_no.truth);
    const acslam::AlignedAte al_lc = acslam::alignedAte2D(a.est_lc, a.truth_xy), al_no = acslam::alignedAte2D(a.est_nolc, a.truth_xy);
    const acslam::AlignedAte alk_lc = acslam::alignedAte2D(kf_lc.est, kf_lc.truth), alk_no = acslam::alignedAte2D(kf_no.est, kf_no.truth);
    for (const std::string& row : a.rows) traj << row << "\n";
    for (const auto& [stamp, pose] : a.lc->keyframeBasePoses()) {
      const auto it = a.truth_at.find(stamp);
      if (it == a.truth_at.end()) continue;
      kfcsv << sim.robot(i).name << "," << std::setprecision(2) << stamp << std::setprecision(4) << "," << pose.x << ","
            << pose.y << "," << pose.yaw << "," << it->second.first << "," << it->second.second << "\n";
    }
    std::cout << "  " << sim.robot(i).name << ": ATE RMSE " << r_lc << " m (no loop closure " << r_no
              << " m), keyframe trajectory " << k_lc << " m (" << k_no << " m), odometry fused in "
              << a.lc->tracker().fusedFrames() << " frames (gated " << a.lc->tracker().gatedFrames() << "), depth-aligned "
              << a.lc->tracker().icpFrames() << " LOST frames and " << a.lc->tracker().icpLoops() << " loop closures (" << a.lc->tracker().loopsRejected() << " refused), "
              << a.lc->tracker().loopClosures() << " loop closures, " << a.lc->tracker().lostEvents() << " LOST events, "
              << a.lc->tracker().keyframes().size() << " keyframes, D-opt " << std::setprecision(6) << a.lc->dOptimality()
              << std::setprecision(3) << "; per frame: tracking " << 1000 * tm.tracking_s / std::max(1L, tm.frames)
              << " ms, mapping " << 1000 * tm.mapping_s / std::max(1L, tm.frames) << " ms (" << tm.rebuilds
              << " rebuilds, " << tm.rebuild_s << " s), projection " << 1000 * tm.projection_s / std::max(1L, tm.projections) << " ms per update\n";
    std::cout << "    aligned ATE (TUM benchmark: the best rigid motion removed first): online " << al_lc.rmse
              << " m (no loop closure " << al_no.rmse << " m), keyframe trajectory " << alk_lc.rmse << " m (" << alk_no.rmse
              << " m); the keyframe trajectory's alignment turns it by " << std::setprecision(2) << alk_lc.yaw * 180 / M_PI
              << " deg and moves it by " << std::setprecision(3) << std::hypot(alk_lc.translation.x, alk_lc.translation.y) << " m\n";
    // Edge calibration: per edge type, each edge's yaw error against the true relative pose of
    // its keyframes, and the yaw standard deviation its information claims (the marginal of the
    // rotation about the world's vertical, in the camera frame); calibrated informations give a
    // mean squared normalised error of 1.
    {
      const auto& kfs = a.lc->tracker().keyframes();
      const Eigen::Vector3d up = a.base_R_cam.transpose() * Eigen::Vector3d::UnitZ();
      struct Acc {
        long n = 0;
        double e2 = 0, s2 = 0, z2 = 0;
      } acc[3];
      for (const acslam::PoseGraphEdge& e : a.lc->tracker().edges()) {
        const auto ia = a.yaw_at.find(kfs[static_cast<std::size_t>(e.from)].stamp);
        const auto ib = a.yaw_at.find(kfs[static_cast<std::size_t>(e.to)].stamp);
        if (ia == a.yaw_at.end() || ib == a.yaw_at.end()) continue;
        const Eigen::Matrix3d R_true =
            a.base_R_cam.transpose() * Eigen::AngleAxisd(ib->second - ia->second, Eigen::Vector3d::UnitZ()).toRotationMatrix() * a.base_R_cam;
        const Eigen::Matrix3d M = a.base_R_cam * (R_true.transpose() * e.from_T_to.linear()) * a.base_R_cam.transpose();
        const double err = std::atan2(M(1, 0), M(0, 0));
        const Eigen::Matrix3d cov = e.information.inverse().bottomRightCorner<3, 3>();
        const double var = up.dot(cov * up);
        if (!(var > 0) || !std::isfinite(var)) continue;
        Acc& c = acc[e.type == acslam::PoseGraphEdge::Type::LoopClosure ? 1 : e.type == acslam::PoseGraphEdge::Type::Odometry ? 2 : 0];
        ++c.n;
        c.e2 += err * err;
        c.s2 += var;
        c.z2 += err * err / var;
      }
      std::cout << "    edge yaw vs truth (RMS error, RMS claimed sigma, mean squared normalised error):";
      const char* names[3] = {"tracking", "loop closure", "odometry"};
      const char* sep = " ";
      for (int k = 0; k < 3; ++k) {
        if (!acc[k].n) continue;
        std::cout << sep << names[k] << " " << acc[k].n << " edges " << std::setprecision(3)
                  << std::sqrt(acc[k].e2 / acc[k].n) * 180 / M_PI << " deg, " << std::sqrt(acc[k].s2 / acc[k].n) * 180 / M_PI
                  << " deg, " << acc[k].z2 / acc[k].n;
        sep = "; ";
      }
      std::cout << "\n";
    }
    const std::string sep = i ? ", " : "";
    ate += sep + std::to_string(r_lc);
    ate_no += sep + std::to_string(r_no);
    ate_kf += sep + std::to_string(k_lc);
    ate_kf_no += sep + std::to_string(k_no);
    ate_al += sep + std::to_string(al_lc.rmse);
    ate_al_no += sep + std::to_string(al_no.rmse);
    ate_kf_al += sep + std::to_string(alk_lc.rmse);
    ate_kf_al_no += sep + std::to_string(alk_no.rmse);
    lcs += sep + std::to_string(a.lc->tracker().loopClosures());
    lost += sep + std::to_string(a.lc->tracker().lostEvents());
  }
  std::cout << "merged map: " << std::setprecision(1) << coverage << " % of the free floor seen, "
            << (known ? 100.0 * agree / known : 0.0) << " % of known cells agree with the ground truth; against the truth SSIM "
            << std::setprecision(3) << quality.ssim << ", MSE " << quality.mse << ", NCC " << quality.ncc << " (an empty map: SSIM "
            << empty_quality.ssim << ", MSE " << empty_quality.mse << ")\n";
  std::cout << "wall " << std::setprecision(2) << wall << " s (sim + SLAM + mapping), real-time factor " << o.duration / wall
            << "; peak RSS " << peakRssMb() << " MB\n";
  cv::imwrite(o.out + "/merged_map.png", acslam::renderMap(merged, 2));
  {
    // the merged map resampled on the ground truth's cells (world frame, through robot_0's known
    // start pose; no registration), next to the ground truth, at the same scale
    acslam::GridMap in_world(gt.width(), gt.height(), gt.resolution(), gt.origin());
    const double c = std::cos(r0.yaw), s = std::sin(r0.yaw);
    for (int y = 0; y < gt.height(); ++y)
      for (int x = 0; x < gt.width(); ++x) {
        const acslam::Point2D w = gt.cellCenter(x, y);
        const double dx = w.x - r0.x, dy = w.y - r0.y;
        acslam::Cell m;
        if (merged.worldToCell({c * dx + s * dy, -s * dx + c * dy}, &m)) in_world.set(x, y, merged.at(m));
      }
    const cv::Mat left = acslam::renderMap(in_world, 2), right = acslam::renderMap(gt, 2);
    cv::Mat both(left.rows + 24, left.cols + right.cols + 8, left.type(), cv::Scalar::all(255));
    left.copyTo(both(cv::Rect(0, 24, left.cols, left.rows)));
    right.copyTo(both(cv::Rect(left.cols + 8, 24, right.cols, right.rows)));
    cv::putText(both, "merged SLAM map", {4, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(0), 1, cv::LINE_AA);
    cv::putText(both, "ground truth", {left.cols + 12, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar::all(0), 1, cv::LINE_AA);
    cv::imwrite(o.out + "/merged_vs_truth.png", both);
  }
  std::cout << "BENCH {\"bench\": \"slam\", \"world\": \"" << jsonEscape(world->spec.name) << "\", \"sim_s\": "
            << o.duration << ", \"wall_s\": " << wall << ", \"rtf\": " << o.duration / wall << ", \"ate_rmse_m\": " << ate
            << "], \"ate_rmse_no_lc_m\": " << ate_no << "], \"ate_kf_rmse_m\": " << ate_kf << "], \"ate_kf_rmse_no_lc_m\": " << ate_kf_no
            << "], \"ate_aligned_rmse_m\": " << ate_al << "], \"ate_aligned_rmse_no_lc_m\": " << ate_al_no
            << "], \"ate_kf_aligned_rmse_m\": " << ate_kf_al << "], \"ate_kf_aligned_rmse_no_lc_m\": " << ate_kf_al_no
            << "], \"loop_closures\": " << lcs << "], \"lost_events\": " << lost
            << "], \"coverage_pct\": " << coverage << ", \"agreement_pct\": " << (known ? 100.0 * agree / known : 0.0)
            << std::setprecision(4) << ", \"merged_ssim\": " << quality.ssim << ", \"merged_mse\": " << quality.mse
            << ", \"merged_ncc\": " << quality.ncc << ", \"empty_map_ssim\": " << empty_quality.ssim
            << ", \"empty_map_mse\": " << empty_quality.mse << std::setprecision(2)
            << ", \"peak_rss_mb\": " << peakRssMb() << "}" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  acslam::keepFreedMemory();  // the SLAM and simulator benchmarks measure what the experiments run
  // One thread: the benchmarks measure one core, and OpenCV's worker pool only adds overhead
  // on 160 x 120 images.
  cv::setNumThreads(0);
  std::vector<std::string> args(argv + 1, argv + argc);
  const std::string cmd = args.empty() ? "" : args[0];
  if (!args.empty()) args.erase(args.begin());
  try {
    if (cmd == "world-info") return cmdWorldInfo(args);
    if (cmd == "gen-world") return cmdGenWorld(args);
    if (cmd == "oracle") return cmdOracle(args);
    if (cmd == "run") return cmdRun(args);
    if (cmd == "bench") return cmdBench(args);
    if (cmd == "bench-orb") return cmdBenchOrb(args);
    if (cmd == "bench-slam") {
      std::vector<std::string> a = args;
      bool has_out = false;
      for (const auto& x : a) has_out |= x == "--out";
      if (!has_out) a.insert(a.end(), {"--out", "results/bench_slam"});
      return cmdBenchSlam(a);
    }
    std::cerr << "usage: acslam_sim world-info WORLD.yaml | gen-world --seed N [--out FILE] | "
                 "oracle WORLD.yaml [--spacing M] [--headings N] [--out DIR] | "
                 "run --world W [--duration S] [--seed N] [--out DIR] | bench --world W [--duration S] [--seed N]\n";
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "acslam sim: error: " << e.what() << "\n";
    return 2;
  } catch (const acslam::WorldError& e) {
    std::cerr << "acslam sim: world error: " << e.what() << "\n";
    return 2;
  } catch (const acslam::MapError& e) {
    std::cerr << "acslam sim: map error: " << e.what() << "\n";
    return 2;
  } catch (const acslam::OracleError& e) {
    std::cerr << "acslam sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "acslam sim: error: " << e.what() << "\n";
    return 1;
  }
}

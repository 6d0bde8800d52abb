#include "acslam/experiment/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "acslam/errors.h"
#include "acslam/experiment/uav_survey.h"
#include "acslam/report.h"
#include "acslam/fs_utils.h"
#include "acslam/map_io.h"
#include "acslam/map_tools.h"
#include "acslam/metrics/coverage.h"
#include "acslam/metrics/map_quality.h"
#include "acslam/sim/geometry.h"
#include "acslam/sim/simulator.h"
#include "acslam/sim/slam_adapters.h"
#include "acslam/slam/agent_slam.h"

namespace acslam {
namespace experiment {
namespace {

using Clock = std::chrono::steady_clock;
using sim::AgentType;

Pose2D relative(const Pose2D& base, const Pose2D& p) {
  const double c = std::cos(base.yaw), s = std::sin(base.yaw);
  const double dx = p.x - base.x, dy = p.y - base.y;
  return {c * dx + s * dy, -s * dx + c * dy, std::remainder(p.yaw - base.yaw, 2 * M_PI)};
}


std::string jsonTime(double t) {
  if (t < 0) return "null";
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << t;
  return o.str();
}

std::string coverageTimesJson(const CoverageTimes& c) {
  return "{\"50\": " + jsonTime(c.t50) + ", \"90\": " + jsonTime(c.t90) + ", \"99\": " + jsonTime(c.t99) + "}";
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void CoverageTimes::update(double t, double pct) {
  if (t50 < 0 && pct >= 50.0) t50 = t;
  if (t90 < 0 && pct >= 90.0) t90 = t;
  if (t99 < 0 && pct >= 99.0) t99 = t;
}

static std::string stagesJson(const CycleTiming& t) {
  std::ostringstream o;
  o << std::setprecision(4) << "{\"maps\": " << t.maps << ", \"relocalization\": " << t.relocalization
    << ", \"detect_filter\": " << t.detect_filter << ", \"server_filters\": " << t.server_filters
    << ", \"planning_utility\": " << t.planning_utility << ", \"allocation\": " << t.allocation
    << ", \"total\": " << t.total << ", \"total_when_assigning\": " << t.total_when_assigning << "}";
  return o.str();
}

static std::string wallJson(const Summary& s) {
  std::ostringstream o;
  o << std::setprecision(5) << "{\"slam\": " << s.wall_slam_s << ", \"decisions\": " << s.wall_decisions_s
    << ", \"cameras\": " << s.wall_cameras_s << ", \"control\": " << s.wall_control_s << ", \"other\": " << s.wall_other_s
    << ", \"slam_map_rebuilds\": " << s.wall_map_rebuilds_s << ", \"uav_survey\": " << s.uav_survey_wall_s << "}";
  return o.str();
}

std::string Summary::benchJson() const {
  std::ostringstream o;
  o << std::setprecision(6) << "{\"world\": \"" << jsonEscape(world) << "\", \"method\": \"" << jsonEscape(method)
    << "\", \"seed\": " << seed << ", \"duration_s\": " << duration_s << ", \"wall_s\": " << wall_s
    << ", \"rtf\": " << rtf << ", \"uav_survey_s\": " << uav_survey_s << ", \"coverage_pct\": " << coverage_pct
    << ", \"coverage_ground_pct\": " << coverage_ground_pct << ", \"decision_cycle_ms\": " << stagesJson(decision_cycle_ms) << ", \"wall_breakdown_s\": " << wallJson(*this)
    << ", \"peak_rss_mb\": " << peak_rss_mb << "}";
  return o.str();
}

CycleTiming medianTiming(const std::vector<CycleTiming>& timings) {
  CycleTiming m;
  auto med = [&](double CycleTiming::*field, bool requests_only) {
    std::vector<double> v;
    for (const auto& t : timings)
      if (!requests_only || t.requests > 0) v.push_back(t.*field);
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  m.maps = med(&CycleTiming::maps, false);
  m.detect_filter = med(&CycleTiming::detect_filter, false);
  m.relocalization = med(&CycleTiming::relocalization, false);
  // the server stages run only in cycles where a robot asks for a goal: their median is over those
  m.server_filters = med(&CycleTiming::server_filters, true);
  m.planning_utility = med(&CycleTiming::planning_utility, true);
  m.allocation = med(&CycleTiming::allocation, true);
  m.total = med(&CycleTiming::total, false);
  return m;
}

double medianRequestCycle(const std::vector<CycleTiming>& timings) {
  std::vector<double> v;
  for (const auto& t : timings)
    if (t.requests > 0) v.push_back(t.total);
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::string Summary::toJson() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(4);
  o << "{\n  \"world\": \"" << jsonEscape(world) << "\",\n  \"method\": \"" << jsonEscape(method) << "\",\n  \"seed\": " << seed
    << ",\n  \"duration_s\": " << duration_s << ",\n  \"wall_s\": " << wall_s << ",\n  \"rtf\": " << rtf
    << ",\n  \"uav_survey_s\": " << uav_survey_s << ",\n  \"uav_survey_reused\": " << (uav_survey_reused ? "true" : "false")
    << ",\n  \"coverage_pct\": " << coverage_pct << ",\n  \"coverage_ground_pct\": " << coverage_ground_pct
    << ",\n  \"coverage_free_pct\": " << coverage_free_pct
    << ",\n  \"free_area_m2\": " << free_area_m2 << ",\n  \"iou_area_m2\": " << iou_area_m2
    << ",\n  \"iou_intersection_m2\": " << iou_intersection_m2 << ",\n  \"iou_union_m2\": " << iou_union_m2
    << ",\n  \"frontiers_detected_total\": " << frontiers_detected_total
    << ",\n  \"frontiers_after_filter_total\": " << frontiers_after_filter_total
    << ",\n  \"frontiers_after_server_total\": " << frontiers_after_server_total
    << ",\n  \"decision_cycles\": " << decision_cycles << ",\n  \"decision_cycle_ms_median\": " << decision_cycle_ms_median
    << ",\n  \"decision_cycle_ms\": " << stagesJson(decision_cycle_ms) << ",\n  \"wall_breakdown_s\": " << wallJson(*this);
  auto perAgent = [&](const char* key, auto get) {
    o << ",\n  \"" << key << "\": {";
    bool first = true;
    for (const auto& a : agents) {
      o << (first ? "" : ", ") << "\"" << jsonEscape(a.name) << "\": " << get(a);
      first = false;
    }
    o << "}";
  };
  perAgent("relocalizations", [](const AgentSummary& a) { return a.relocalizations; });
  perAgent("lost_events", [](const AgentSummary& a) { return a.lost_events; });
  o << std::setprecision(8);
  perAgent("dopt_final", [](const AgentSummary& a) { return a.dopt_final; });
  o << std::setprecision(4);
  perAgent("ate_rmse_m", [](const AgentSummary& a) { return a.ate_rmse_m; });
  perAgent("loop_closures", [](const AgentSummary& a) { return a.loop_closures; });
  perAgent("distance_m", [](const AgentSummary& a) { return a.distance_m; });
  perAgent("goals_issued", [](const AgentSummary& a) { return a.goals_issued; });
  perAgent("goals_reached", [](const AgentSummary& a) { return a.goals_reached; });
  perAgent("goals_failed", [](const AgentSummary& a) { return a.goals_failed; });
  perAgent("frontiers_detected", [](const AgentSummary& a) { return a.frontiers_detected; });
  perAgent("frontiers_after_filter", [](const AgentSummary& a) { return a.frontiers_after_filter; });
  o << ",\n  \"time_to_coverage_s\": " << coverageTimesJson(time_to_coverage)
    << ",\n  \"time_to_coverage_ground_s\": " << coverageTimesJson(time_to_coverage_ground);
  o << ",\n  \"goals\": {";
  bool first_agent = true;
  for (const auto& a : agents) {
    if (a.is_uav) continue;
    o << (first_agent ? "" : ",") << "\n    \"" << jsonEscape(a.name) << "\": [";
    first_agent = false;
    for (std::size_t k = 0; k < a.goals.size(); ++k) {
      const GoalEvent& g = a.goals[k];
      o << (k ? ", " : "") << std::setprecision(2) << "{\"t\": " << g.t_issued << ", \"x\": " << g.goal.x
        << ", \"y\": " << g.goal.y << ", \"mode\": \"" << toString(g.mode) << "\", \"t_end\": " << jsonTime(g.t_end)
        << ", \"outcome\": \"" << (g.outcome.empty() ? "active" : g.outcome) << "\"}";
    }
    o << "]";
  }
  o << "\n  }" << std::setprecision(4);
  o << ",\n  \"faults\": [";
  for (std::size_t k = 0; k < faults.size(); ++k) {
    const sim::Fault& f = faults[k];
    o << (k ? ", " : "") << "{\"type\": \"" << toString(f.type) << "\", \"agent\": \"" << jsonEscape(f.agent)
      << "\", \"start\": " << f.start << ", \"duration\": " << f.duration;
    if (f.type == sim::Fault::Type::WheelSlip) o << ", \"slip\": " << f.slip;
    o << "}";
  }
  o << "]";
  o << ",\n  \"map_quality\": {\"mse\": " << mse << ", \"ssim\": " << ssim << ", \"ncc\": " << ncc << ", \"cs\": " << cs
    << "},\n  \"peak_rss_mb\": " << peak_rss_mb << "\n}\n";
  return o.str();
}

void configureCameras(std::vector<sim::RobotSpec>& robots, const Settings& st) {
  for (auto& r : robots) {
    r.camera.depth_noise = 0.0012;
    r.camera.blur_sigma = 0.9;  // lens and pixel area (CameraSpec::blur_sigma)
    r.camera.rate_hz = st.slam_rate;  // render only the frames the SLAM uses
    if (r.type == AgentType::Uav) r.camera.max_range = 8.0;  // from 5 m the floor is beyond 5 m
  }
}

AgentSlamParams slamParams(const sim::RobotSpec& r, const Settings& st, const sim::OdometryNoise& odometry) {
  AgentSlamParams p;
  p.odometry.per_m = odometry.per_m;
  p.odometry.per_rad = odometry.per_rad;
  p.orb.features = st.orb_features;
  p.orb.levels = st.orb_levels;
  p.orb.fast_threshold = st.orb_fast_threshold;
  p.rebuild_min_interval = st.map_rebuild_interval;
  p.tracker.kf_rotation_deg = st.keyframe_rotation_deg;
  p.tracker.kf_translation = st.keyframe_translation;  // (a UAV's is set below)
  p.tracker.odom_fusion = st.odom_fusion;
  p.tracker.level_motion = st.level_motion;
  p.tracker.fixed_height = st.ground_fixed_height && r.type == AgentType::Ground;  // a UAV's altitude is estimated
  p.tracker.min_inliers = st.min_inliers;
  p.tracker.reloc_min_inliers = st.reloc_min_inliers;
  p.tracker.guided_radius = st.guided_radius;
  p.tracker.guided_ratio = st.guided_ratio;
  p.tracker.guided_max_distance = st.guided_max_distance;
  p.tracker.ransac.inlier_threshold = r.type == AgentType::Uav ? st.uav_inlier_threshold : st.inlier_threshold;
  p.tracker.loop_information_scale = r.type == AgentType::Uav ? st.uav_loop_information_scale : st.loop_information_scale;
  p.tracker.depth_icp = p.tracker.loop_icp = r.type == AgentType::Uav ? st.uav_depth_icp : st.depth_icp;
  p.tracker.icp.depth_noise = p.tracker.loop_icp_params.depth_noise = r.camera.depth_noise;
  p.tracker.loop_icp_params.information_scale = st.loop_icp_information_scale;
  p.tracker.loop_icp_verify = st.loop_icp_verify;
  if (st.inlier_sigma_px > 0) {
    p.tracker.ransac.depth_noise = r.camera.depth_noise;
    p.tracker.ransac.pixel_sigma = st.inlier_sigma_px / sim::pinholeCamera(r.camera).fx;
  }
  p.tracker.reanchor_after_frames = static_cast<int>(std::lround(5.0 * st.slam_rate));  // 5 s of LOST
  if (r.type == AgentType::Uav) {
    // the SLAM frame is the UAV's start pose, at its altitude: world heights minus altitude
    p.mapper.z_min = 1.0 - r.altitude;  // the paper: the UAV ignores features below 1 m
    p.mapper.z_max = 100.0 - r.altitude;
    p.mapper.max_range = 8.0;
    p.mapper.resolution = 0.10;
    p.tracker.kf_translation = sim::uavKeyframeTranslation(r);
  }
  return p;
}

Pose2D commonFrameOf(const std::vector<sim::RobotSpec>& robots) {
  for (const auto& r : robots)
    if (r.type == AgentType::Ground) return r.pose;
  return {};
}

std::vector<AgentSpec> teamOf(const std::vector<sim::RobotSpec>& robots, const std::string& world_file) {
  bool ground = false;
  for (const auto& r : robots) ground = ground || r.type == AgentType::Ground;
  if (!ground) throw ConfigError(world_file, "the world has no ground robot to explore with");
  const Pose2D r0 = commonFrameOf(robots);
  std::vector<AgentSpec> team;
  for (const auto& r : robots) team.push_back({r.name, r.type == AgentType::Uav, relative(r0, r.pose)});
  return team;
}

Summary run(const Options& opt, const Settings& st, const ExecutorPlugins& plugins, std::ostream& progress) {
  // the world's files as they are before the world is loaded: a survey is shared only if they
  // are the same when its key is taken (else the key might name files this run did not load)
  const std::string world_files = opt.uav_survey_dir.empty() ? std::string() : surveyFilesKey(opt.world);
  auto world = sim::openWorld(opt.world);
  configureCameras(world->spec.robots, st);
  sim::Simulator simulator(*world, {0.01, opt.seed});
  if (!opt.faults.empty()) simulator.setFaults(sim::loadFaults(opt.faults, world->spec.robots));
  const std::size_t n = simulator.agents();
  std::size_t first_ground = n;
  for (std::size_t i = 0; i < n; ++i)
    if (simulator.robot(i).type == AgentType::Ground) {
      first_ground = i;
      break;
    }
  if (first_ground == n) throw ConfigError(opt.world, "the world has no ground robot to explore with");
  const Pose2D r0 = simulator.robot(first_ground).pose;  // the common frame: its start

  std::vector<AgentSpec> team;
  std::vector<std::unique_ptr<AgentSlam>> slam;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& r = simulator.robot(i);
    slam.push_back(std::make_unique<AgentSlam>(sim::pinholeCamera(r.camera), sim::baseToCamera(r), slamParams(r, st, world->spec.odometry_noise)));
    team.push_back({r.name, r.type == AgentType::Uav, relative(r0, r.pose)});
  }
  Executor executor(team, plugins, st.executor);
  std::vector<AgentSlamView> slam_views(n);
  for (std::size_t i = 0; i < n; ++i)
    slam_views[i] = {slam[i].get(), simulator.robot(i).type == AgentType::Uav ? simulator.robot(i).altitude : 0.0};
  // coverage of the team's and the ground robots' maps (common frame), as the authors count
  // explored area (known cells: 0 or 100), over the true free cells only so that it cannot pass
  // 100 %; free_only: cells known as free (the map's agreement with the floor)
  const Pose2D world_in_common = relative(r0, {0, 0, 0});
  CoverageMeter team_coverage(world->ground_truth, world_in_common, world->free_area_m2);
  CoverageMeter ground_coverage(world->ground_truth, world_in_common, world->free_area_m2);

  std::vector<RangeScan> scans(n);
  std::vector<std::vector<double>> ate_err(n);
  std::vector<long> frames(n, 0);
  std::vector<std::vector<Point2D>> est_track(n);
  double wall_slam = 0, wall_decisions = 0, wall_control = 0;
  // one camera frame of agent i from `source` (the experiment's simulator, or the UAV survey's)
  auto processFrame = [&](const sim::Simulator& source, std::size_t i, const sim::CameraFrame& f) {
    ++frames[i];
    const auto& r = source.robot(i);
    const Pose2D odom = source.odometry(i);
    const auto ts = Clock::now();
    slam[i]->process(f.intensity, f.depth, f.stamp, &odom);
    wall_slam += std::chrono::duration<double>(Clock::now() - ts).count();
    const auto s = source.truth(i);  // metrics only
    const Pose2D truth = relative(r.pose, {s.x, s.y, s.yaw});
    const Pose2D e = slam[i]->basePose();
    ate_err[i].push_back(std::hypot(e.x - truth.x, e.y - truth.y));
  };
  simulator.onCamera([&](std::size_t i, const sim::CameraFrame& f) { processFrame(simulator, i, f); });
  simulator.onScan([&](std::size_t i, const sim::LaserScanData& d) {
    RangeScan& s = scans[i];
    s.angle_min = d.angle_min;
    s.angle_increment = d.angle_increment;
    s.range_max = d.range_max;
    s.ranges = d.ranges;
  });
  // UAV lawnmower patterns
  std::vector<std::vector<Point2D>> pattern(n);
  std::vector<std::size_t> next_wp(n, 0);
  bool any_uav = false;
  for (std::size_t i = 0; i < n; ++i)
    if (simulator.robot(i).type == AgentType::Uav) {
      pattern[i] = sim::lawnmower(world->geometry->contentBounds(), st.lawnmower_spacing, 0.5);
      any_uav = true;
    }
  // After the UAVs' offline survey, what the run reads of each surveyed UAV comes from its
  // SurveyedUav (flown here or read from Options::uav_survey_dir): the same either way.
  std::vector<const SurveyedUav*> surveyed(n, nullptr);
  // with_graph: the pose-graph views, which only the decision cycles read (for ground robots:
  // the UAV makes no decisions); a view is rebuilt after each loop closure, too costly per control step
  auto inputs = [&](bool with_graph) {
    std::vector<AgentInput> in(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (const SurveyedUav* u = surveyed[i]) {
        in[i].pose = u->pose;
        in[i].state = u->state;
        in[i].dopt = u->dopt;
        in[i].grid = &u->grid;
      } else {
        in[i].pose = slam[i]->basePose();
        in[i].state = slam[i]->tracker().state();
        in[i].dopt = slam[i]->dOptimality();
        in[i].grid = &slam[i]->grid();
        if (with_graph && !team[i].is_uav) in[i].graph = &slam[i]->graphView();
      }
      in[i].scan = scans[i];
    }
    return in;
  };

  if (!opt.out.empty()) {
    makeDirectories(opt.out);
    // a run writes a few MB; ACSLAM_MIN_FREE_MB overrides the 20 MB asked for
    unsigned long long min_free_mb = 20;
    if (const char* env = std::getenv("ACSLAM_MIN_FREE_MB")) {
      char* end = nullptr;
      min_free_mb = std::strtoull(env, &end, 10);
      if (!*env || *end || min_free_mb > (1ull << 40))
        throw Error(std::string("environment: ACSLAM_MIN_FREE_MB = '") + env + "': not a whole number of MB");
    }
    requireFreeSpace(opt.out, min_free_mb << 20);
  }
  std::ofstream csv;
  const std::string csv_path = opt.out + "/timeseries.csv", csv_part = csv_path + ".part";
  if (!opt.out.empty()) {
    csv.open(csv_part);
    if (!csv) throw Error("cannot write " + csv_part);
    csv << "t,wall_s,coverage_pct,coverage_ground_pct,iou_area_m2,frontiers_detected_total,frontiers_after_filter_total";
    for (const auto& a : team) {
      if (a.is_uav) continue;
      csv << "," << a.name << "_mode," << a.name << "_slam," << a.name << "_relocalizations," << a.name << "_lost_events,"
          << a.name << "_dopt," << a.name << "_true_x," << a.name << "_true_y";  // true position: metrics only
      // frontiers of its last decision cycle: detected, after each local filter, after the server's
      csv << "," << a.name << "_frontiers_detected";
      for (const FrontierFilter* f : plugins.filters) csv << "," << a.name << "_after_" << f->id();
      csv << "," << a.name << "_after_server";
    }
    csv << "\n";
  }
  const auto t_start = Clock::now();
  double survey_s = 0, survey_cameras_s = 0, survey_wall_s = 0;
  std::vector<double> survey_distance(n, 0.0);
  UavSurvey survey_result;
  bool survey_reused = false;
  if (st.uav_offline && any_uav) {
    for (const sim::Fault& f : simulator.faults())
      if (simulator.robot(f.agent_index).type == AgentType::Uav)
        throw ConfigError(opt.faults.empty() ? opt.world : opt.faults,
                          std::string("fault ") + toString(f.type) + " on " + f.agent +
                              ": the UAV's map is built before the experiment (experiment.uav_offline: true); "
                              "set uav_offline: false in the method preset to fault a UAV that flies during it");
    // the UAVs that fly a survey (a lawnmower pattern), in team order
    std::vector<std::size_t> flyers;
    for (std::size_t i = 0; i < n; ++i)
      if (!pattern[i].empty()) flyers.push_back(i);
    std::string survey_file;
    std::unique_ptr<SurveyLock> survey_lock;  // held until the survey file is written
    const bool files_unchanged = !opt.uav_survey_dir.empty() && surveyFilesKey(opt.world) == world_files;
    if (!opt.uav_survey_dir.empty() && !files_unchanged)
      progress << "UAV survey: " << opt.world << " or its map changed while the run started: the survey is flown, "
               << "neither read from nor kept in " << opt.uav_survey_dir << std::endl;
    if (files_unchanged) {
      makeDirectories(opt.uav_survey_dir, "--uav-survey-dir");
      survey_result.key = surveyKey(opt.world, opt.seed, simulator.stepSize(), st);
      survey_file = surveyPath(opt.uav_survey_dir, survey_result.key);
      survey_lock = std::make_unique<SurveyLock>(survey_file);  // a concurrent run flying it: wait for its file
      if (std::ifstream(survey_file).good()) {
        UavSurvey cached = loadSurvey(survey_file);
        bool match = cached.key == survey_result.key && cached.uavs.size() == flyers.size();
        for (std::size_t u = 0; match && u < flyers.size(); ++u) match = cached.uavs[u].name == team[flyers[u]].name;
        if (match) {
          survey_result = std::move(cached);
          survey_reused = true;
        } else {
          progress << "UAV survey: " << survey_file << " holds the survey of another key (a hash collision): flying it again"
                   << std::endl;
        }
      }
    }
    if (!survey_reused) {
      // The paper's offline drone map: the UAVs fly their patterns once, in a simulator of their
      // own, before the ground robots start (their cameras and lasers stay off meanwhile). The
      // experiment's simulator then keeps each UAV hovering at its start with its sensors off.
      sim::Simulator survey(*world, {simulator.stepSize(), opt.seed});
      for (std::size_t i = 0; i < n; ++i)
        if (simulator.robot(i).type != AgentType::Uav) survey.setSensorsEnabled(i, false);
      survey.onCamera([&](std::size_t i, const sim::CameraFrame& f) { processFrame(survey, i, f); });
      // bound: twice the pattern's length at the UAV's speed, plus a minute
      double longest = 0;
      for (std::size_t i = 0; i < n; ++i) {
        double len = 0;
        for (std::size_t k = 1; k < pattern[i].size(); ++k) len += distance(pattern[i][k - 1], pattern[i][k]);
        if (!pattern[i].empty()) len += distance(pattern[i][0], {simulator.robot(i).pose.x, simulator.robot(i).pose.y});
        longest = std::max(longest, len);
      }
      const double limit = 2.0 * longest / st.uav_speed + 60.0;
      const long report_every = std::max(1L, std::lround(60.0 / survey.stepSize()));
      progress << "UAV survey (the paper's offline drone map): " << std::fixed << std::setprecision(0) << longest
               << " m of lawnmower at " << std::setprecision(1) << st.uav_speed << " m/s before the ground robots start"
               << std::endl;
      for (long k = 0;; ++k) {
        bool done = true;
        for (std::size_t i = 0; i < n; ++i) {
          if (pattern[i].empty()) continue;
          if (!survey.waypointReached(i)) {
            done = false;
          } else if (next_wp[i] < pattern[i].size()) {
            survey.setWaypoint(i, pattern[i][next_wp[i]].x, pattern[i][next_wp[i]].y, st.uav_speed, !st.uav_hold_heading);
            ++next_wp[i];
            done = false;
          }
        }
        if (done) break;
        if (survey.time() > limit)
          throw Error(opt.world + ": the UAV survey did not finish its lawnmower within " + std::to_string(limit) +
                      " s of sim time");
        if (k > 0 && k % report_every == 0)
          progress << "  survey t = " << std::fixed << std::setprecision(0) << survey.time() << " s, wall " << std::setprecision(1)
                   << std::chrono::duration<double>(Clock::now() - t_start).count() << " s" << std::endl;
        survey.step();
      }
      survey_cameras_s = survey.cameraSeconds();
      survey_result.survey_s = survey.time();
      survey_result.uavs.clear();
      for (std::size_t i : flyers) {
        const auto tg = Clock::now();
        slam[i]->updateGrid();  // (what the first decision cycle would project)
        wall_slam += std::chrono::duration<double>(Clock::now() - tg).count();
        SurveyedUav u;
        u.name = team[i].name;
        u.grid = slam[i]->grid();
        u.pose = slam[i]->basePose();
        u.state = slam[i]->tracker().state();
        u.dopt = slam[i]->dOptimality();
        u.lost_events = slam[i]->tracker().lostEvents();
        u.loop_closures = slam[i]->tracker().loopClosures();
        u.keyframes = static_cast<int>(slam[i]->tracker().keyframes().size());
        u.ate_err = ate_err[i];
        u.distance_m = survey.odometryDistance(i);
        survey_result.uavs.push_back(std::move(u));
      }
      if (!survey_file.empty()) saveSurvey(survey_file, survey_result);
    }
    survey_lock.reset();
    survey_s = survey_result.survey_s;
    for (std::size_t u = 0; u < flyers.size(); ++u) {
      const std::size_t i = flyers[u];
      surveyed[i] = &survey_result.uavs[u];
      survey_distance[i] = surveyed[i]->distance_m;
      pattern[i].clear();  // it hovers from now on
      simulator.setSensorsEnabled(i, false);
    }
    for (std::size_t i : flyers) {
      slam_views[i].survey = surveyed[i];
      if (survey_reused) slam_views[i].slam = nullptr;  // (it saw no frame in this run)
    }
    survey_wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
    if (survey_reused)
      progress << "UAV survey (the paper's offline drone map): read from " << survey_file << " (" << std::fixed
               << std::setprecision(0) << survey_s << " s of sim time)" << std::endl;
    else
      progress << "UAV survey done: " << std::fixed << std::setprecision(0) << survey_s << " s of sim time, "
               << std::setprecision(1) << survey_wall_s << " s wall"
               << (survey_file.empty() ? std::string() : ", kept in " + survey_file) << std::endl;
  }

  const long steps = std::lround(opt.duration / simulator.stepSize());
  const long control_every = std::max(1L, std::lround(1.0 / (st.control_rate * simulator.stepSize())));
  const long decide_every = std::max(1L, std::lround(st.executor.decision_period / simulator.stepSize()));
  const long sample_every = std::max(1L, std::lround(st.sample_period / simulator.stepSize()));
  const long progress_every = std::max(1L, steps / std::max(1, opt.progress_steps));
  progress << "experiment: world " << world->spec.name << ", method " << opt.method << ", seed " << opt.seed << ", "
           << opt.duration << " s, " << n << " agents" << std::endl;
  const auto t0 = Clock::now();
  double last_cov = 0, last_cov_ground = 0;
  CoverageTimes cov_times, cov_times_ground;
  for (long k = 0; k <= steps; ++k) {
    const double t = simulator.time();
    if (k % decide_every == 0) {
      const auto td = Clock::now();
      for (std::size_t i = 0; i < n; ++i)
        if (!surveyed[i]) slam[i]->updateGrid();
      const bool decided = executor.maybeDecide(t, inputs(true));
      if (decided) {
        cov_times.update(t, team_coverage(executor.teamMap()));
        cov_times_ground.update(t, ground_coverage(executor.groundMap()));
      }
      wall_decisions += std::chrono::duration<double>(Clock::now() - td).count();
      if (decided && opt.on_cycle) opt.on_cycle(t, executor, slam_views);
    }
    if (k % control_every == 0) {
      const auto tc = Clock::now();
      const auto in = inputs(false);
      for (std::size_t i = 0; i < n; ++i) {
        if (team[i].is_uav) continue;
        const VelocityCommand c = executor.control(i, t, in[i]);
        simulator.setCommand(i, c.v, c.w);
        est_track[i].push_back(executor.commonPose(i, in[i].pose).position());
      }
      wall_control += std::chrono::duration<double>(Clock::now() - tc).count();
    }
    for (std::size_t i = 0; i < n; ++i)
      if (!pattern[i].empty() && simulator.waypointReached(i)) {
        const Point2D& p = pattern[i][next_wp[i] % pattern[i].size()];
        simulator.setWaypoint(i, p.x, p.y, st.uav_speed, !st.uav_hold_heading);
        ++next_wp[i];
      }
    if (k % sample_every == 0 || k == steps) {
      last_cov = team_coverage(executor.teamMap());
      last_cov_ground = ground_coverage(executor.groundMap());
      if (csv) {
        csv << std::fixed << std::setprecision(2) << t << "," << std::chrono::duration<double>(Clock::now() - t0).count()
            << "," << last_cov << "," << last_cov_ground << "," << executor.iou().overlap_m2 << ","
            << executor.frontiersDetected() << "," << executor.frontiersAfterFilters();
        for (std::size_t i = 0; i < n; ++i) {
          if (team[i].is_uav) continue;
          const auto& r = executor.record(i);
          const SlamState ss = slam[i]->tracker().state();
          csv << "," << toString(r.mode) << "," << csvName(ss) << ","
              << r.relocalizations << "," << slam[i]->tracker().lostEvents() << ","
              << std::setprecision(8) << slam[i]->dOptimality() << std::setprecision(2);
          const auto truth = simulator.truth(i);
          csv << "," << truth.x << "," << truth.y;
          csv << "," << r.detected.size();
          for (std::size_t k = 0; k < plugins.filters.size(); ++k)
            csv << "," << (k < r.stage_counts.size() ? static_cast<long>(r.stage_counts[k]) : 0L);
          csv << "," << std::max(0L, r.after_server);
        }
        csv << "\n";
      }
    }
    if (k > 0 && (k % progress_every == 0 || k == steps)) {
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      progress << "  t = " << std::fixed << std::setprecision(0) << t << " / " << opt.duration << " s, coverage "
               << std::setprecision(1) << last_cov << " % (ground robots " << last_cov_ground << " %), wall "
               << wall << " s" << std::endl;
      for (std::size_t i = 0; i < n; ++i) {
        const GridMap& g = surveyed[i] ? surveyed[i]->grid : slam[i]->grid();
        progress << "    " << team[i].name << ": map " << std::setprecision(1)
                 << (g.empty() ? 0.0 : (g.size() - g.countUnknown()) * g.cellArea()) << " m2";
        if (!team[i].is_uav) {
          const auto& r = executor.record(i);
          progress << ", " << toString(r.mode) << ", " << r.goals_issued.size() << " goals (" << r.goals_reached
                   << " reached, " << r.goals_failed << " failed), " << r.relocalizations << " re-localizations"
                   << (r.last_event.empty() ? "" : ", last: " + r.last_event);
        }
        progress << std::endl;
      }
    }
    if (k == steps) break;
    simulator.step();
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!surveyed[i]) slam[i]->updateGrid();
  executor.maybeDecide(simulator.time() + st.executor.decision_period, inputs(true));  // final maps
  Summary sm;
  sm.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  sm.uav_survey_s = survey_s;
  sm.uav_survey_wall_s = survey_wall_s;
  sm.uav_survey_reused = survey_reused;
  sm.world = world->spec.name;
  sm.method = opt.method;
  sm.seed = opt.seed;
  sm.duration_s = opt.duration;
  sm.rtf = opt.duration / std::max(1e-9, sm.wall_s);
  sm.free_area_m2 = world->free_area_m2;
  sm.coverage_pct = team_coverage(executor.teamMap());
  sm.coverage_ground_pct = ground_coverage(executor.groundMap());
  sm.coverage_free_pct = team_coverage(executor.teamMap(), /*free_only=*/true);
  cov_times.update(opt.duration, sm.coverage_pct);
  cov_times_ground.update(opt.duration, sm.coverage_ground_pct);
  sm.time_to_coverage = cov_times;
  sm.time_to_coverage_ground = cov_times_ground;
  sm.iou_area_m2 = executor.iou().overlap_m2;
  sm.iou_intersection_m2 = executor.iou().intersection_m2;
  sm.iou_union_m2 = executor.iou().union_m2;
  sm.frontiers_detected_total = executor.frontiersDetected();
  sm.frontiers_after_filter_total = executor.frontiersAfterFilters();
  sm.frontiers_after_server_total = executor.frontiersAfterServer();
  sm.decision_cycles = executor.cycles();
  sm.decision_cycle_ms = medianTiming(executor.timings());
  sm.decision_cycle_ms.total_when_assigning = medianRequestCycle(executor.timings());
  sm.decision_cycle_ms_median = sm.decision_cycle_ms.total;
  sm.wall_slam_s = wall_slam;
  for (const auto& a : slam) sm.wall_map_rebuilds_s += a->timing().rebuild_s;
  sm.wall_decisions_s = wall_decisions;
  sm.wall_cameras_s = simulator.cameraSeconds() + survey_cameras_s;
  sm.wall_control_s = wall_control;
  sm.wall_other_s = std::max(0.0, sm.wall_s - wall_slam - wall_decisions - sm.wall_cameras_s - wall_control);
  if (!executor.teamMap().empty()) {
    const MapQuality q = compareMaps(executor.teamMap(), world->ground_truth, r0);
    sm.mse = q.mse, sm.ssim = q.ssim, sm.ncc = q.ncc, sm.cs = q.cs;
  }
  for (std::size_t i = 0; i < n; ++i) {
    AgentSummary a;
    a.name = team[i].name;
    a.is_uav = team[i].is_uav;
    const std::vector<double>& err = surveyed[i] ? surveyed[i]->ate_err : ate_err[i];
    double s2 = 0;
    for (double e : err) s2 += e * e;
    a.ate_rmse_m = err.empty() ? 0.0 : std::sqrt(s2 / err.size());
    if (const SurveyedUav* u = surveyed[i]) {
      a.dopt_final = u->dopt;
      a.lost_events = u->lost_events;
      a.loop_closures = u->loop_closures;
      a.keyframes = u->keyframes;
    } else {
      a.dopt_final = slam[i]->dOptimality();
      a.lost_events = slam[i]->tracker().lostEvents();
      a.loop_closures = slam[i]->tracker().loopClosures();
      a.keyframes = static_cast<int>(slam[i]->tracker().keyframes().size());
    }
    a.distance_m = simulator.odometryDistance(i) + survey_distance[i];
    const auto& r = executor.record(i);
    a.relocalizations = r.relocalizations;
    a.goals_issued = static_cast<int>(r.goals_issued.size());
    a.goals_reached = r.goals_reached;
    a.goals_failed = r.goals_failed;
    a.frontiers_detected = r.detected_total;
    a.frontiers_after_filter = r.filtered_total;
    a.goals = r.goal_log;
    sm.agents.push_back(a);
  }
  sm.peak_rss_mb = peakRssMb();
  sm.faults = simulator.faults();

  if (!opt.out.empty()) {
    if (opt.images && !executor.teamMap().empty()) {
      const GridMap& m = executor.teamMap();
      const int scale = 3;
      cv::Mat img = renderMap(m, scale);
      if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
      const cv::Scalar colors[] = {{200, 60, 0}, {0, 140, 255}, {40, 170, 40}, {180, 0, 180}, {0, 0, 200}};
      auto pix = [&](const Point2D& p) {
        const Cell c = m.worldToCellUnchecked(p);
        return cv::Point(c.x * scale + scale / 2, (m.height() - 1 - c.y) * scale + scale / 2);
      };
      int ci = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (team[i].is_uav) continue;
        const cv::Scalar col = colors[ci++ % 5];
        for (std::size_t k = 1; k < est_track[i].size(); ++k)
          cv::line(img, pix(est_track[i][k - 1]), pix(est_track[i][k]), col, 1, cv::LINE_AA);
        for (const Point2D& g : executor.record(i).goals_issued) drawMarker(img, m, g, col, scale);
        if (!est_track[i].empty()) cv::circle(img, pix(est_track[i].front()), 2 * scale, col, -1);
      }
      cv::putText(img, world->spec.name + " / " + opt.method + " / seed " + std::to_string(opt.seed), {8, 20},
                  cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
      std::vector<uchar> png;
      if (!cv::imencode(".png", img, png)) throw Error("cannot encode " + opt.out + "/map.png");
      writeFileAtomic(opt.out + "/map.png", std::string(png.begin(), png.end()));
    }
    if (!executor.teamMap().empty()) saveMap(executor.teamMap(), opt.out + "/merged_map");  // map_server files, common frame
    std::ostringstream goals;
    goals << "robot,t_issued,x,y,mode,t_end,outcome,reason\n" << std::fixed << std::setprecision(2);
    for (const auto& a : sm.agents)
      for (const GoalEvent& g : a.goals)
        goals << csvField(a.name) << "," << g.t_issued << "," << g.goal.x << "," << g.goal.y << "," << toString(g.mode) << ","
              << (g.t_end < 0 ? std::string() : jsonTime(g.t_end)) << "," << (g.outcome.empty() ? "active" : g.outcome)
              << "," << csvField(g.reason) << "\n";
    writeFileAtomic(opt.out + "/goals.csv", goals.str());
    csv.close();
    if (!csv || std::rename(csv_part.c_str(), csv_path.c_str()) != 0) throw Error("cannot write " + csv_path);
    writeFileAtomic(opt.out + "/summary.json", sm.toJson());  // last: its presence marks a finished run
  }
  return sm;
}

}  // namespace experiment
}  // namespace acslam

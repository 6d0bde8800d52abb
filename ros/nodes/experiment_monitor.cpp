// experiment_monitor: the metrics of a distributed run (scripts/acslam run --distributed), the
// same summary.json as the lockstep runner. It is the only node besides sim_ode that reads
// ground truth (the world's free floor and <robot>/ground_truth), for metrics only.
//
// Parameters (private): ~world, ~method, ~seed (written to the summary), ~duration (s of sim
// time, 900), ~out (folder), ~sample_period (s, 5), ~progress_steps (10). Subscribes
// /acslam/team_map, /acslam/merged_map, /acslam/iou_area, /acslam/agent_status and every
// agent's ground_truth. Writes timeseries.csv during the run, then merged_map.{yaml,pgm},
// goals.csv, distributed.json (per agent: frames tracked, the largest frame lag, failed server
// calls) and, last, summary.json (schema of the lockstep run; the fields only the lockstep
// run measures, the decision-cycle and wall-time breakdowns, are 0); publishes ~summary
// (std_msgs/String, latched) and exits 0, which ends the launch (required="true").
// Goals come from every agent's <robot>/goal_events (each goal when issued and when it ends).
#include <cstdio>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "acslam/AgentStatus.h"
#include "acslam/GoalRecord.h"
#include "acslam/errors.h"
#include "acslam/experiment/runner.h"
#include "acslam/fs_utils.h"
#include "acslam/map_io.h"
#include "acslam/metrics/coverage.h"
#include "acslam/metrics/map_quality.h"
#include "acslam/report.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/distributed.h"
#include "acslam/sim/geometry.h"

namespace {

using namespace acslam;

Pose2D relative(const Pose2D& base, const Pose2D& p) {
  const double c = std::cos(base.yaw), s = std::sin(base.yaw), dx = p.x - base.x, dy = p.y - base.y;
  return {c * dx + s * dy, -s * dx + c * dy, std::remainder(p.yaw - base.yaw, 2 * M_PI)};
}

struct AgentTrack {
  AgentStatus::ConstPtr last;
  Pose2D truth;  // world frame, latest
  bool has_truth = false;
  std::deque<std::pair<double, Pose2D>> history;  // recent truth, for the instant of a status
  const Pose2D& truthAt(double t) const {
    const Pose2D* best = &truth;
    for (const auto& [s, p] : history) {
      if (s > t + 1e-6) break;
      best = &p;
    }
    return *best;
  }
  double se = 0;
  long samples = 0;
  std::vector<GoalEvent> goals;
  int lost_events = 0;
  double max_frame_lag = 0;  // s of ROS time, the largest any status reported
};

std::string csvQuote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "experiment_monitor");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a piped terminal as they happen
  ros::NodeHandle nh, pnh("~");
  std::string world_path, method, out;
  int seed = 1, progress_steps = 10;
  double duration = 900.0, sample_period = 5.0;
  pnh.param<std::string>("world", world_path, "");
  pnh.param<std::string>("method", method, "ours");
  pnh.param<std::string>("out", out, "results/distributed");
  pnh.param("seed", seed, 1);
  pnh.param("duration", duration, 900.0);
  pnh.param("sample_period", sample_period, 5.0);
  pnh.param("progress_steps", progress_steps, 10);
  ros::Publisher summary_pub = pnh.advertise<std_msgs::String>("summary", 1, true);
  std::unique_ptr<sim::World> world;
  try {
    if (world_path.empty()) throw ConfigError("~world", "is required (a world YAML)");
    if (!(duration > 0)) throw ConfigError("~duration", "'" + std::to_string(duration) + "' must be > 0");
    if (!(sample_period > 0)) throw ConfigError("~sample_period", "'" + std::to_string(sample_period) + "' must be > 0");
    if (out.empty()) throw ConfigError("~out", "is required (the output folder)");
    world = sim::openWorld(world_path);
    makeDirectories(out);
  } catch (const std::exception& e) {
    ROS_FATAL("experiment_monitor: %s", e.what());
    return 2;
  }
  const dist::Team team{world->spec.robots, experiment::teamOf(world->spec.robots, world_path), "", world->spec.odometry_noise};
  const Pose2D r0 = experiment::commonFrameOf(world->spec.robots);
  const Pose2D world_in_common = relative(r0, {0, 0, 0});
  CoverageMeter team_cov(world->ground_truth, world_in_common, world->free_area_m2);
  CoverageMeter ground_cov(world->ground_truth, world_in_common, world->free_area_m2);
  const std::size_t n = team.agents.size();
  std::vector<AgentTrack> tracks(n);
  GridMap team_map, merged_map;
  double iou_area = 0;
  std::vector<ros::Subscriber> subs;
  subs.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(dist::kTeamMapTopic, 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
    dist::readGrid(*m, &team_map, "experiment_monitor: team map");
  }));
  subs.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(dist::kMergedMapTopic, 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
    dist::readGrid(*m, &merged_map, "experiment_monitor: merged map");
  }));
  subs.push_back(nh.subscribe<std_msgs::Float64>("/acslam/iou_area", 1, [&](const std_msgs::Float64::ConstPtr& m) { iou_area = m->data; }));
  for (std::size_t i = 0; i < n; ++i)
    subs.push_back(nh.subscribe<nav_msgs::Odometry>(team.agents[i].name + "/ground_truth", 5, [&, i](const nav_msgs::Odometry::ConstPtr& m) {
      tracks[i].truth = dist::pose2DOf(m->pose.pose);
      tracks[i].has_truth = true;
      tracks[i].history.emplace_back(m->header.stamp.toSec(), tracks[i].truth);
      while (tracks[i].history.size() > 100) tracks[i].history.pop_front();
    }));
  for (std::size_t i = 0; i < n; ++i)
    subs.push_back(nh.subscribe<acslam::GoalRecord>(team.agents[i].name + "/goal_events", 50, [&, i](const acslam::GoalRecord::ConstPtr& m) {
      if (m->seq < 0 || m->seq > 100000) return;
      auto& goals = tracks[i].goals;
      if (goals.size() <= static_cast<std::size_t>(m->seq)) goals.resize(static_cast<std::size_t>(m->seq) + 1);
      GoalEvent& g = goals[static_cast<std::size_t>(m->seq)];
      g.t_issued = m->t_issued;
      g.goal = {m->goal.x, m->goal.y};
      g.mode = m->mode == "relocalizing" ? RobotMode::Relocalizing : RobotMode::Exploring;
      g.t_end = m->t_end;
      g.outcome = m->outcome == "active" ? "" : m->outcome;
      g.reason = m->reason;
    }));
  subs.push_back(nh.subscribe<AgentStatus>(dist::kStatusTopic, 50, [&](const AgentStatus::ConstPtr& m) {
    std::size_t i = 0;
    for (; i < n && team.agents[i].name != m->robot; ++i) {}
    if (i == n || !dist::finiteStatus(m->pose, m->goal, m->slam.dopt)) return;
    AgentTrack& a = tracks[i];
    const double t = m->header.stamp.toSec();
    if (a.has_truth && m->slam.state == SlamStatus::OK) {  // ATE: estimate vs truth, common frame
      const Pose2D truth = relative(r0, a.truthAt(t));
      a.se += std::pow(m->pose.x - truth.x, 2) + std::pow(m->pose.y - truth.y, 2);
      ++a.samples;
    }
    a.max_frame_lag = std::max(a.max_frame_lag, m->slam.frame_lag);
    a.last = m;
  }));

  const std::string csv_path = out + "/timeseries.csv", csv_part = csv_path + ".part";
  std::ofstream csv(csv_part);
  if (!csv) {
    ROS_FATAL("experiment_monitor: cannot write %s", csv_part.c_str());
    return 1;
  }
  csv << "t,wall_s,coverage_pct,coverage_ground_pct,iou_area_m2";
  for (const auto& a : team.agents)
    if (!a.is_uav) csv << "," << a.name << "_mode," << a.name << "_slam," << a.name << "_relocalizations," << a.name << "_dopt,"
                       << a.name << "_true_x," << a.name << "_true_y";
  csv << "\n";
  ROS_INFO("experiment_monitor: world %s, method %s, seed %d, %.0f s of sim time -> %s", world->spec.name.c_str(),
           method.c_str(), seed, duration, out.c_str());
  using Clock = std::chrono::steady_clock;
  Clock::time_point wall0;
  bool started = false;
  double next_sample = 0, next_progress = duration / std::max(1, progress_steps);
  experiment::CoverageTimes times, times_ground;
  double cov = 0, cov_ground = 0;
  while (ros::ok()) {
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
    const double t = ros::Time::now().toSec();
    if (t <= 0) continue;
    if (!started) wall0 = Clock::now(), started = true;
    if (t >= next_sample || t >= duration) {
      cov = team_map.empty() ? 0.0 : team_cov(team_map);
      cov_ground = merged_map.empty() ? 0.0 : ground_cov(merged_map);
      times.update(t, cov);
      times_ground.update(t, cov_ground);
      csv << std::fixed << std::setprecision(2) << t << "," << std::chrono::duration<double>(Clock::now() - wall0).count() << ","
          << cov << "," << cov_ground << "," << iou_area;
      for (std::size_t i = 0; i < n; ++i) {
        if (team.agents[i].is_uav) continue;
        const auto& s = tracks[i].last;
        const char* slam = !s ? "init" : s->slam.state == SlamStatus::OK ? "ok" : s->slam.state == SlamStatus::LOST ? "lost" : "init";
        csv << "," << (s ? s->mode : std::string("idle")) << "," << slam << "," << (s ? s->relocalizations : 0) << ","
            << std::setprecision(8) << (s ? s->slam.dopt : 0.0) << std::setprecision(2) << "," << tracks[i].truth.x << ","
            << tracks[i].truth.y;
      }
      csv << "\n";
      while (next_sample <= t) next_sample += sample_period;
    }
    if (t >= next_progress && t < duration) {
      std::ostringstream o;
      o << std::fixed << std::setprecision(1) << "t = " << t << " / " << duration << " s, coverage " << cov << " % (ground robots "
        << cov_ground << " %), wall " << std::chrono::duration<double>(Clock::now() - wall0).count() << " s";
      for (std::size_t i = 0; i < n; ++i)
        if (tracks[i].last && !team.agents[i].is_uav)
          o << "; " << team.agents[i].name << " " << tracks[i].last->mode << ", " << tracks[i].last->goals_issued << " goals";
      ROS_INFO("experiment_monitor: %s", o.str().c_str());
      while (next_progress <= t) next_progress += duration / std::max(1, progress_steps);
    }
    if (t >= duration) break;
  }
  if (!ros::ok()) {
    ROS_WARN("experiment_monitor: shut down before the end: no summary written (%s stays)", csv_part.c_str());
    return 1;
  }
  experiment::Summary sm;
  sm.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  sm.world = world->spec.name;
  sm.method = method;
  sm.seed = static_cast<uint64_t>(seed);
  sm.duration_s = duration;
  sm.rtf = duration / std::max(1e-9, sm.wall_s);
  sm.free_area_m2 = world->free_area_m2;
  sm.coverage_pct = cov;
  sm.coverage_ground_pct = cov_ground;
  sm.coverage_free_pct = team_map.empty() ? 0.0 : team_cov(team_map, /*free_only=*/true);
  sm.time_to_coverage = times;
  sm.time_to_coverage_ground = times_ground;
  sm.iou_area_m2 = iou_area;
  if (!team_map.empty()) {
    const MapQuality q = compareMaps(team_map, world->ground_truth, r0);
    sm.mse = q.mse, sm.ssim = q.ssim, sm.ncc = q.ncc, sm.cs = q.cs;
  }
  for (std::size_t i = 0; i < n; ++i) {
    experiment::AgentSummary a;
    a.name = team.agents[i].name;
    a.is_uav = team.agents[i].is_uav;
    const AgentTrack& tr = tracks[i];
    a.ate_rmse_m = tr.samples ? std::sqrt(tr.se / tr.samples) : 0.0;
    if (const auto& s = tr.last) {
      a.dopt_final = s->slam.dopt;
      a.lost_events = s->slam.lost_events;
      a.loop_closures = s->slam.loop_closures;
      a.keyframes = s->slam.keyframes;
      a.distance_m = s->distance_m;
      a.relocalizations = s->relocalizations;
      a.goals_issued = s->goals_issued;
      a.goals_reached = s->goals_reached;
      a.goals_failed = s->goals_failed;
      a.frontiers_detected = s->frontiers_detected;
      a.frontiers_after_filter = s->frontiers_after_filter;
      sm.frontiers_detected_total += s->frontiers_detected;
      sm.frontiers_after_filter_total += s->frontiers_after_filter;
    }
    a.goals = tr.goals;
    sm.agents.push_back(a);
  }
  sm.peak_rss_mb = peakRssMb();
  try {
    if (!team_map.empty()) saveMap(team_map, out + "/merged_map");
    std::ostringstream goals;
    goals << "robot,t_issued,x,y,mode,t_end,outcome,reason\n" << std::fixed << std::setprecision(2);
    for (const auto& a : sm.agents)
      for (const GoalEvent& g : a.goals)
        goals << a.name << "," << g.t_issued << "," << g.goal.x << "," << g.goal.y << "," << toString(g.mode) << ","
              << (g.t_end < 0 ? std::string() : std::to_string(g.t_end)) << "," << (g.outcome.empty() ? "active" : g.outcome)
              << "," << csvQuote(g.reason) << "\n";
    writeFileAtomic(out + "/goals.csv", goals.str());
    // what only a distributed run has: did every agent keep up with its frames and its server?
    std::ostringstream dj;
    dj << std::fixed << std::setprecision(4) << "{\"agents\": {";
    for (std::size_t i = 0; i < n; ++i) {
      const AgentStatus::ConstPtr& st = tracks[i].last;
      dj << (i ? ", " : "") << "\"" << jsonEscape(team.agents[i].name) << "\": {\"frames\": " << (st ? st->slam.frames : 0)
         << ", \"max_frame_lag_s\": " << tracks[i].max_frame_lag << ", \"server_failures\": " << (st ? st->server_failures : 0)
         << "}";
    }
    dj << "}}\n";
    writeFileAtomic(out + "/distributed.json", dj.str());
    csv.close();
    if (!csv || std::rename(csv_part.c_str(), csv_path.c_str()) != 0) throw Error("cannot write " + csv_path);
    writeFileAtomic(out + "/summary.json", sm.toJson());
  } catch (const std::exception& e) {
    ROS_FATAL("experiment_monitor: %s", e.what());
    return 1;
  }
  std_msgs::String m;
  m.data = sm.toJson();
  summary_pub.publish(m);
  ROS_INFO("experiment_monitor: coverage %.1f %% (ground robots %.1f %%) at %.0f s, rtf %.2f, summary: %s/summary.json",
           sm.coverage_pct, sm.coverage_ground_pct, duration, sm.rtf, out.c_str());
  double hold = 0.0;
  pnh.param("hold_s", hold, 0.0);
  // the latched ~summary stays up for a test to read; a shutdown ends the wait
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(std::max(0.0, hold));
  while (ros::ok() && ros::WallTime::now() < until) ros::WallDuration(0.05).sleep();
  return 0;
}

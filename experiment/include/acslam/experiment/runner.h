// The paper's experiment in one process: the sim_ode world, one AgentSlam per agent (SLAM on
// its own camera, wheel odometry as the motion prior), the Executor deciding for the ground
// robots on their SLAM estimates, the UAV flying a lawnmower pattern. Lockstep and
// deterministic for a given world, method and seed. Ground truth is read only for metrics.
// Writes into the output folder: timeseries.csv, goals.csv, map.png (merged map, trajectories,
// goals) and, last, summary.json. Every file is written under a temporary name and renamed when
// complete, so a folder with summary.json holds a finished run. Plain C++: the plugins are created by the caller (pluginlib or directly).
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "acslam/exploration/executor.h"
#include "acslam/experiment/settings.h"
#include "acslam/experiment/uav_survey.h"
#include "acslam/sim/world.h"
#include "acslam/slam/agent_slam.h"

namespace acslam {
namespace experiment {

// What on_cycle may read of one agent's SLAM (e.g. to visualise its pose and pose graph).
struct AgentSlamView {
  const AgentSlam* slam = nullptr;  // its estimate, in its SLAM frame (valid during the call)
  double frame_height = 0.0;        // m: height of its SLAM frame above the floor (a UAV's altitude)
  // A UAV after its offline survey: its final pose and map. A survey read from
  // Options::uav_survey_dir has no SLAM object (slam is null then: no pose graph to show).
  const SurveyedUav* survey = nullptr;
};
// Called after every decision cycle with the sim time, the executor and one view per agent (team
// order), e.g. to publish maps; must only read.
using CycleCallback = std::function<void(double, const Executor&, const std::vector<AgentSlamView>&)>;

struct Options {
  std::string world;        // world YAML
  std::string method;       // name written to the summary
  uint64_t seed = 1;
  double duration = 900.0;  // s of sim time
  std::string out;          // output folder (created)
  bool images = true;
  std::string faults;       // optional faults file injected into the simulator (see sim::Fault)
  int progress_steps = 10;  // progress lines over the run
  CycleCallback on_cycle;  // optional
  // Optional: the UAVs' offline survey is read from this folder when a run of the same world,
  // seed, survey settings and code flew it, else flown and kept there (see uav_survey.h).
  std::string uav_survey_dir;
};

struct AgentSummary {
  std::string name;
  bool is_uav = false;
  double ate_rmse_m = 0, dopt_final = 0, distance_m = 0;
  int relocalizations = 0, lost_events = 0, loop_closures = 0, keyframes = 0;
  int goals_issued = 0, goals_reached = 0, goals_failed = 0;
  long frontiers_detected = 0, frontiers_after_filter = 0;  // summed over decision cycles
  std::vector<GoalEvent> goals;  // every goal given (exploration and re-localization), common frame
};

// Sim time (s) at which a coverage first reached 50, 90 and 99 % (checked every decision
// cycle); negative when it never did.
struct CoverageTimes {
  double t50 = -1, t90 = -1, t99 = -1;
  void update(double t, double pct);
};

struct Summary {
  std::string world, method;
  uint64_t seed = 1;
  double duration_s = 0, wall_s = 0, rtf = 0;  // rtf: duration_s / wall_s (the survey's wall time included)
  // the UAVs' survey before the ground robots start (Settings::uav_offline): sim time, and wall
  // time (part of wall_s; its SLAM and cameras are in wall_slam_s and wall_cameras_s too); 0 when
  // the UAVs fly during the exploration
  double uav_survey_s = 0, uav_survey_wall_s = 0;
  bool uav_survey_reused = false;  // read from Options::uav_survey_dir instead of flown
  // explored (known) share of the true free floor: all agents, ground robots only; and the
  // share the all-agent map knows as free
  double coverage_pct = 0, coverage_ground_pct = 0, coverage_free_pct = 0, free_area_m2 = 0;
  double iou_area_m2 = 0, iou_intersection_m2 = 0, iou_union_m2 = 0;
  long frontiers_detected_total = 0, frontiers_after_filter_total = 0, frontiers_after_server_total = 0;
  long decision_cycles = 0;
  double decision_cycle_ms_median = 0;
  CycleTiming decision_cycle_ms;  // median per stage
  // where the wall time went (s): SLAM (tracking and mapping of every agent), the decision
  // cycles, rendering the cameras and lasers, the control steps (path following, re-planning,
  // the laser layer), and the rest (physics, metrics, progress)
  double wall_slam_s = 0, wall_decisions_s = 0, wall_cameras_s = 0, wall_control_s = 0, wall_other_s = 0;
  double wall_map_rebuilds_s = 0;  // the part of wall_slam_s spent rebuilding maps after loop closures
  CoverageTimes time_to_coverage, time_to_coverage_ground;  // all agents, ground robots
  double mse = 0, ssim = 0, ncc = 0, cs = 0;
  double peak_rss_mb = 0;
  std::vector<AgentSummary> agents;
  std::vector<sim::Fault> faults;  // injected (world file and faults file)
  std::string toJson() const;
  // The benchmark line's JSON: rtf, coverage, decision cycle per stage, peak RSS, wall split.
  std::string benchJson() const;
};

// Shared by the lockstep runner and the distributed nodes, so that both run the same setup:
// the experiment's camera settings (depth noise 0.0012, frames at the SLAM rate, the UAV's
// camera range 8 m) applied to a world's robots; ...
void configureCameras(std::vector<sim::RobotSpec>& robots, const Settings& settings);
// ... an agent's SLAM parameters (ORB features, re-anchoring after 5 s of LOST, the UAV's
// height band from 1 m up and its coarser map) ...
// odometry: the noise of the agent's odometry (the world's), for the tracker's odometry fusion
AgentSlamParams slamParams(const sim::RobotSpec& robot, const Settings& settings, const sim::OdometryNoise& odometry);
// ... and the team with each agent's SLAM frame in the common frame (the first ground robot's
// start pose), from the known initial poses. Throws ConfigError without a ground robot.
std::vector<AgentSpec> teamOf(const std::vector<sim::RobotSpec>& robots, const std::string& world_file);
// The common frame's pose in the world frame (metrics only: where ground truth is compared).
Pose2D commonFrameOf(const std::vector<sim::RobotSpec>& robots);

// Runs the experiment; progress lines go to `progress`. Throws acslam::Error subclasses.
Summary run(const Options& options, const Settings& settings, const ExecutorPlugins& plugins, std::ostream& progress);

// Median per stage over the cycles (ms); the server stages (server filters, planning and
// utilities, allocation) over the cycles in which a robot asked for a goal.
CycleTiming medianTiming(const std::vector<CycleTiming>& timings);
// Median total of the cycles in which a robot asked for a goal (ms).
double medianRequestCycle(const std::vector<CycleTiming>& timings);

}  // namespace experiment
}  // namespace acslam

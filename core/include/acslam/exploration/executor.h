// Executor: the exploration loop of the whole team, plain C++, lockstep with whatever feeds it
// (the simulator runner, or the ROS nodes). Per decision cycle (every decision_period of sim
// time) and ground robot: its map in the common frame -> frontier detectors (union) -> local
// filter chain -> [server] union of every robot's latest filtered list -> server filters
// (merge points) -> a path to each candidate (PathPlanner) -> utilities (weighted sum) ->
// GoalAllocator -> the path follower. The relocalization policy is consulted every cycle.
// Between cycles, control() turns the path into velocity commands and watches the goal:
// reached -> saved goal; no progress, timeout or no path -> blacklist, new goal. A robot that
// gets no goal turns in place once and asks again, so exploration never stops while a
// frontier may still appear. UAVs only contribute their maps.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "acslam/exploration/path_follower.h"
#include "acslam/exploration_context.h"
#include "acslam/frontier_detector.h"
#include "acslam/frontier_filter.h"
#include "acslam/goal_allocator.h"
#include "acslam/mapping/grid_merge.h"
#include "acslam/path_planner.h"
#include "acslam/relocalization_policy.h"
#include "acslam/utility_function.h"

namespace acslam {

struct ExecutorParams {
  double decision_period = 1.0;      // s of sim time between decision cycles
  double replan_period = 4.0;        // s between re-plans of the goal being followed
  double goal_timeout = 90.0;        // s to reach a goal before it is blacklisted
  double progress_window = 15.0;     // s in which the distance to the goal must fall ...
  double progress_min = 0.25;        // ... by this much (m), else the goal is blacklisted
  double blacklist_expiry = 180.0;   // s after which a blacklisted point may be chosen again
  double min_goal_distance = 0.25;   // m: candidates closer to the robot (or within the goal tolerance) are dropped
  double explored_radius = 0.3;      // m: a goal whose disc has no unknown cell left is done
  double turn_rate = 0.8;            // rad/s of the turn in place when no goal is found
  // The server stage sees every robot's frontiers (true: the paper, DCM) or only the asking
  // robot's own (false: MEXP, one explORB-SLAM per robot without coordination).
  bool share_frontiers = true;
  // Paths are planned on the robot's own map instead of the ground robots' merged map (MEXP).
  bool plan_on_local_map = false;
  // Laser layer (costmap-style): each robot's laser returns within this range (m) mark cells as
  // obstacles and the cells its beams pass through as free, last observation wins, in a
  // per-robot layer in the common frame that is overlaid on the merged map for path planning
  // only (frontiers, coverage and the maps the method sees are unchanged). The sparse ORB map
  // misses textureless walls (or clears them with rays to floor points) and has speckle in
  // open floor, so without it paths run through walls and not through free corridors. 0 = off.
  double laser_layer_range = 2.5;
  PathFollowerParams follower;
};

// An agent of the team and where its SLAM frame sits in the common frame (robot_0's start
// frame), from the known initial relative poses, as the paper's map merger uses them.
struct AgentSpec {
  std::string name;
  bool is_uav = false;
  Pose2D start;  // common <- agent's SLAM frame
};

// What the executor reads of an agent at a cycle or a control step. Everything is the agent's
// own estimate (SLAM, its map, its scan): never ground truth.
struct AgentInput {
  Pose2D pose;                           // SLAM base pose in the agent's SLAM frame
  SlamState state = SlamState::NotInitialized;
  double dopt = 0.0;
  const GridMap* grid = nullptr;         // the agent's projected grid, in its SLAM frame
  const PoseGraphView* graph = nullptr;  // may be null
  RangeScan scan;                        // for control(); may be empty
  // Distributed mode (setOwnAgent): another agent is known from its status messages only.
  // Then its goal comes from here, not from this executor's records.
  bool remote = false;
  bool remote_has_goal = false;
  Point2D remote_goal;                   // common frame
};

struct ExecutorPlugins {
  std::vector<FrontierDetector*> detectors;
  std::vector<FrontierFilter*> filters;         // per robot
  std::vector<FrontierFilter*> server_filters;  // on the union of all robots' lists
  std::vector<std::pair<UtilityFunction*, double>> utilities;  // with weights
  GoalAllocator* allocator = nullptr;
  RelocalizationPolicy* relocalization = nullptr;  // may be null (no re-localization)
  PathPlanner* planner = nullptr;
};

enum class RobotMode { Idle, Exploring, Relocalizing, TurningInPlace };
const char* toString(RobotMode m);

// One goal a robot was given: where, when, why and how it ended (for the run's goals.csv).
struct GoalEvent {
  double t_issued = 0;
  Point2D goal;
  RobotMode mode = RobotMode::Exploring;  // Exploring or Relocalizing
  double t_end = -1;                      // -1 while the goal is active
  std::string outcome;                    // reached, failed, abandoned (empty while active)
  std::string reason;                     // the event that ended it
};

struct RobotRecord {
  RobotMode mode = RobotMode::Idle;
  Point2D goal;
  bool has_goal = false;
  Path path;
  double goal_since = 0, last_plan = 0, progress_since = 0, best_distance = 0, best_remaining = 0;
  double turn_accumulated = 0, last_yaw = 0;
  Frontiers latest;                      // its latest locally filtered frontiers
  Frontiers detected;                    // its latest detected frontiers, before the filters
  long detected_total = 0, filtered_total = 0;  // summed over decision cycles
  std::vector<std::size_t> stage_counts;  // last cycle: frontiers out of each local filter, in chain order
  long after_server = -1;                 // frontiers after the server filters, the last time it asked (-1: never)
  std::vector<GoalEvent> goal_log;       // every goal it was given, in order
  std::vector<Point2D> saved_goals;
  std::vector<std::pair<Point2D, double>> blacklist;  // point, time
  std::vector<Point2D> goals_issued;
  int relocalizations = 0, goals_reached = 0, goals_failed = 0, no_goal_turns = 0, fallback_goals = 0;
  std::string last_event;
};

// Wall time of the last decision cycle, per stage (ms).
struct CycleTiming {
  double maps = 0, detect_filter = 0, server_filters = 0, planning_utility = 0, allocation = 0, relocalization = 0, total = 0;
  int requests = 0;  // robots that asked for a goal (the server stages run only then)
  double total_when_assigning = 0;  // for summaries: the total of cycles with requests
};

class Executor {
 public:
  Executor(std::vector<AgentSpec> team, ExecutorPlugins plugins, ExecutorParams params = {});

  // Distributed mode (agent_node): this executor decides and controls only agent `own`; the
  // others are inputs (poses, goals, states from their status messages). Its server stages are
  // then proxies of the server's (RemoteMergeFilter, RemoteAllocator), which see the team.
  void setOwnAgent(std::size_t own);
  // Distributed mode: the ground robots' merged map, the team's map and the IoU map come from
  // the map merger and the IoU mapper (common frame) instead of being merged here from the
  // inputs. Empty maps: not received yet (the agent's own map stands in for the merged one).
  void setSharedMaps(GridMap ground, GridMap team, IouMap iou);
  bool ownsAgent(std::size_t agent) const { return own_ < 0 || static_cast<std::size_t>(own_) == agent; }
  enum class GoalOutcome { Reached, Failed, Abandoned };
  // Ends the agent's goal from outside (an external move_base reports it reached or aborted),
  // with the bookkeeping of an internal end (saved goal, blacklist); no-op without a goal.
  void endGoal(std::size_t agent, double t, GoalOutcome outcome, const std::string& why);

  // Runs a decision cycle if one is due at time t (first at t = 0); returns whether it ran.
  // `inputs` has one entry per agent (UAVs: grid and pose only).
  bool maybeDecide(double t, const std::vector<AgentInput>& inputs);
  // Velocity command for ground robot `agent` at time t from its current input.
  VelocityCommand control(std::size_t agent, double t, const AgentInput& input);

  const std::vector<AgentSpec>& team() const { return team_; }
  const RobotRecord& record(std::size_t agent) const { return records_.at(agent); }
  // Maps of the last cycle, in the common frame.
  const GridMap& groundMap() const { return ground_map_; }  // merged map of the ground robots
  const GridMap& teamMap() const { return team_map_; }      // ground robots and UAVs
  const IouMap& iou() const { return iou_; }
  const GridMap& localMap(std::size_t agent) const { return local_.at(agent); }
  // The map robot `agent` plans on: baseMap(agent) with its laser layer overlaid.
  const GridMap& planningMap(std::size_t agent) const;
  Pose2D commonPose(std::size_t agent, const Pose2D& slam_pose) const;

  long cycles() const { return cycles_; }
  long frontiersDetected() const { return detected_total_; }      // summed over cycles and robots
  long frontiersAfterFilters() const { return filtered_total_; }  // after the local chain
  long frontiersAfterServer() const { return server_total_; }     // after the server filters
  const CycleTiming& lastTiming() const { return timing_; }
  const std::vector<CycleTiming>& timings() const { return timings_; }

 private:
  void updateMaps(const std::vector<AgentInput>& in);
  // the ground robots' merged map, or the robot's own with plan_on_local_map
  const GridMap& baseMap(std::size_t agent) const;
  ExplorationContext context(std::size_t agent, const std::vector<AgentInput>& in) const;
  void consultRelocalization(std::size_t i, double t, const std::vector<AgentInput>& in);
  void startGoal(std::size_t i, double t, const Point2D& goal, Path path, RobotMode mode);
  void finishGoal(std::size_t i, double t, GoalOutcome outcome, const std::string& why);
  void startTurn(std::size_t i, const Pose2D& pose, bool no_goal = true);
  void fitLaserLayer(std::size_t i);
  void integrateScan(std::size_t i, const Pose2D& pose, const RangeScan& scan);
  void updatePlanningMaps();

  std::vector<AgentSpec> team_;
  ExecutorPlugins plugins_;
  ExecutorParams params_;
  std::vector<RobotRecord> records_;
  std::vector<PathFollower> followers_;
  std::vector<GridMap> local_;
  GridMap ground_map_, team_map_;
  // per robot: the laser layer (-1 not seen, 0 free, 1 hit; last observation wins), a grid
  // with the base map's cells plus a margin of layer_margin_ cells on each side
  std::vector<GridMap> laser_layer_;
  std::vector<double> layer_samples_;  // integrateScan's scratch
  std::vector<int> layer_margin_;
  std::vector<GridMap> planning_;                          // per robot: ground map + its laser layer
  std::vector<Pose2D> last_scan_pose_;
  std::vector<bool> has_scan_pose_;
  IouMap iou_;
  std::vector<Point2D> assigned_;  // every goal issued, all robots, in order
  int own_ = -1;                // distributed mode: the one agent decided for (-1: all)
  bool shared_maps_ = false;     // distributed mode: maps from setSharedMaps()
  GridMap shared_ground_, shared_team_;
  IouMap shared_iou_;
  double next_cycle_ = 0.0;
  double now_ = 0.0;
  long cycles_ = 0, detected_total_ = 0, filtered_total_ = 0, server_total_ = 0;
  CycleTiming timing_;
  std::vector<CycleTiming> timings_;
};

}  // namespace acslam

#include "acslam/exploration/executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "acslam/errors.h"
#include "acslam/exploration/laser_layer.h"
#include "acslam/exploration/map_measures.h"
#include "acslam/frontier_pipeline.h"

namespace acslam {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, std::remainder(a.yaw + b.yaw, 2 * M_PI)};
}

}  // namespace

const char* toString(RobotMode m) {
  switch (m) {
    case RobotMode::Idle: return "idle";
    case RobotMode::Exploring: return "exploring";
    case RobotMode::Relocalizing: return "relocalizing";
    case RobotMode::TurningInPlace: return "turning";
  }
  return "?";
}

Executor::Executor(std::vector<AgentSpec> team, ExecutorPlugins plugins, ExecutorParams params)
    : team_(std::move(team)), plugins_(std::move(plugins)), params_(params) {
  if (team_.empty()) throw PluginError("executor: the team is empty");
  if (!plugins_.allocator) throw PluginError("executor: no goal allocator (slot goal_allocators)");
  if (!plugins_.planner) throw PluginError("executor: no path planner (slot path_planners)");
  if (plugins_.detectors.empty()) throw PluginError("executor: no frontier detector (slot frontier_detectors)");
  records_.resize(team_.size());
  followers_.assign(team_.size(), PathFollower(params_.follower));
  local_.resize(team_.size());
  laser_layer_.resize(team_.size());
  layer_margin_.assign(team_.size(), 0);
  planning_.resize(team_.size());
  last_scan_pose_.resize(team_.size());
  has_scan_pose_.assign(team_.size(), false);
}

const GridMap& Executor::planningMap(std::size_t agent) const {
  const GridMap& p = planning_.at(agent);
  return p.empty() ? baseMap(agent) : p;
}

namespace {
constexpr int8_t kLayerFree = 0, kLayerHit = 1;  // laser layer cells; -1 = not seen
bool sameGeometry(const GridMap& a, const GridMap& b) {
  return a.width() == b.width() && a.height() == b.height() && a.resolution() == b.resolution() &&
         a.origin().x == b.origin().x && a.origin().y == b.origin().y && a.origin().yaw == b.origin().yaw;
}
}  // namespace

void Executor::fitLaserLayer(std::size_t i) {
  // The layer is a grid with the base map's cells plus a margin of the laser range on each
  // side (walls the ORB map never saw may lie beyond its extent); it is re-fitted, keeping what
  // it holds, when the base map grows.
  const GridMap& base = baseMap(i);
  if (base.empty()) return;
  const int m = static_cast<int>(std::ceil(params_.laser_layer_range / base.resolution()));
  const Pose2D& o = base.origin();
  const double c = std::cos(o.yaw), s = std::sin(o.yaw), d = m * base.resolution();
  GridMap want(base.width() + 2 * m, base.height() + 2 * m, base.resolution(), {o.x - c * d + s * d, o.y - s * d - c * d, o.yaw});
  GridMap& layer = laser_layer_[i];
  if (sameGeometry(layer, want)) return;
  if (!layer.empty()) {
    for (int y = 0; y < layer.height(); ++y)
      for (int x = 0; x < layer.width(); ++x) {
        const int8_t v = layer.at(x, y);
        Cell cell;
        if (v >= 0 && want.worldToCell(layer.cellCenter(x, y), &cell)) want.set(cell, v);
      }
  }
  layer = std::move(want);
  layer_margin_[i] = m;
}

void Executor::integrateScan(std::size_t i, const Pose2D& pose, const RangeScan& scan) {
  GridMap& layer = laser_layer_[i];
  if (layer.empty()) return;  // before the first map: nothing to plan on yet
  // clear the cells each beam passed through, short of the cell it hit; last observation wins
  rasterizeScan(&layer, pose, scan, params_.laser_layer_range, 0.5 * layer.resolution(), kLayerFree, kLayerHit,
                &layer_samples_);
}

void Executor::updatePlanningMaps() {
  for (std::size_t i = 0; i < team_.size(); ++i) {
    planning_[i] = GridMap();
    if (team_[i].is_uav || !ownsAgent(i) || params_.laser_layer_range <= 0 || baseMap(i).empty()) continue;
    fitLaserLayer(i);
    planning_[i] = baseMap(i);
    GridMap& m = planning_[i];
    const GridMap& layer = laser_layer_[i];
    const int off = layer_margin_[i];
    const int occupied = OccupancyThresholds().occupied_from;
    // free first (clears ORB speckle the laser sees through), then the returns on top. (On
    // raw row pointers: through GridMap::at and set, every int8_t store made the compiler
    // reload the vectors' data pointers.)
    const int w = m.width(), h = m.height(), lw = layer.width();
    int8_t* const M = m.data().data();
    const int8_t* const L = layer.data().data();
    for (int y = 0; y < h; ++y) {
      const int8_t* __restrict lr = L + static_cast<std::size_t>(y + off) * lw + off;
      int8_t* __restrict mr = M + static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x)
        if (lr[x] == kLayerFree && mr[x] >= occupied) mr[x] = 0;
    }
    for (int y = 0; y < h; ++y) {
      const int8_t* lr = L + static_cast<std::size_t>(y + off) * lw + off;
      for (int x = 0; x < w; ++x) {
        if (lr[x] != kLayerHit) continue;
        // a 3x3 block, so that a single return is not dropped as speckle by the planner
        for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy)
          for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) M[static_cast<std::size_t>(yy) * w + xx] = 100;
      }
    }
  }
}

Pose2D Executor::commonPose(std::size_t agent, const Pose2D& slam_pose) const {
  return compose(team_.at(agent).start, slam_pose);
}

void Executor::setOwnAgent(std::size_t own) {
  if (own >= team_.size() || team_[own].is_uav)
    throw PluginError("executor: own agent " + std::to_string(own) + " is not a ground robot of the team");
  own_ = static_cast<int>(own);
}

void Executor::setSharedMaps(GridMap ground, GridMap team, IouMap iou) {
  shared_maps_ = true;
  shared_ground_ = std::move(ground);
  shared_team_ = std::move(team);
  shared_iou_ = std::move(iou);
}

void Executor::endGoal(std::size_t agent, double t, GoalOutcome outcome, const std::string& why) {
  RobotRecord& r = records_.at(agent);
  if (r.mode == RobotMode::Exploring || r.mode == RobotMode::Relocalizing) finishGoal(agent, t, outcome, why);
}

void Executor::updateMaps(const std::vector<AgentInput>& in) {
  std::vector<GridInFrame> ground, all;
  std::vector<const GridMap*> ground_maps;
  for (std::size_t i = 0; i < team_.size(); ++i) {
    if (!in[i].grid || in[i].grid->empty() || (shared_maps_ && !ownsAgent(i))) {
      local_[i] = GridMap();
      continue;
    }
    // The grid re-expressed in the common frame: same cells, origin composed with the start pose.
    local_[i] = inCommonFrame(*in[i].grid, team_[i].start);
    all.push_back({&local_[i], {}});
    if (!team_[i].is_uav) {
      ground.push_back({&local_[i], {}});
      ground_maps.push_back(&local_[i]);
    }
  }
  if (shared_maps_) {
    // distributed: the merger's maps; until they arrive the agent's own map stands in
    ground_map_ = !shared_ground_.empty() ? shared_ground_ : ground.empty() ? GridMap() : mergeGrids(ground);
    team_map_ = !shared_team_.empty() ? shared_team_ : ground_map_;
    iou_ = shared_iou_;
    return;
  }
  ground_map_ = ground.empty() ? GridMap() : mergeGrids(ground);
  team_map_ = all.empty() ? GridMap() : mergeGrids(all);
  iou_ = ground_maps.size() >= 2 ? computeIou(ground_maps) : IouMap();
}

const GridMap& Executor::baseMap(std::size_t agent) const {
  return params_.plan_on_local_map ? local_.at(agent) : ground_map_;
}

ExplorationContext Executor::context(std::size_t agent, const std::vector<AgentInput>& in) const {
  ExplorationContext c;
  c.robot = static_cast<int>(agent);
  c.time = now_;
  for (std::size_t i = 0; i < team_.size(); ++i) {
    RobotState r;
    r.name = team_[i].name;
    r.pose = commonPose(i, in[i].pose);
    r.is_uav = team_[i].is_uav;
    r.has_goal = in[i].remote ? in[i].remote_has_goal : records_[i].has_goal;
    r.goal = in[i].remote ? in[i].remote_goal : records_[i].goal;
    r.slam_state = in[i].state;
    r.dopt = in[i].dopt;
    r.local_map = local_[i].empty() ? nullptr : &local_[i];
    r.pose_graph = in[i].graph;
    r.slam_origin = team_[i].start;
    c.robots.push_back(r);
  }
  c.merged_map = ground_map_.empty() ? nullptr : &ground_map_;
  c.iou_map = iou_.map.empty() ? nullptr : &iou_.map;
  c.assigned_goals = assigned_;
  const RobotRecord& rec = records_[agent];
  c.saved_goals = rec.saved_goals;
  for (const auto& [p, t] : rec.blacklist) c.blacklist.push_back(p);
  return c;
}

namespace {
// Ends the robot's open goal_log entry, if any (a goal can also be replaced by a
// re-localization goal or a turn in place: outcome "preempted").
void closeGoalLog(RobotRecord& r, double t, const char* outcome, const std::string& why) {
  if (r.goal_log.empty() || r.goal_log.back().t_end >= 0) return;
  GoalEvent& ev = r.goal_log.back();
  ev.t_end = t;
  ev.outcome = outcome;
  ev.reason = why;
}
}  // namespace

void Executor::startGoal(std::size_t i, double t, const Point2D& goal, Path path, RobotMode mode) {
  RobotRecord& r = records_[i];
  closeGoalLog(r, t, "preempted", toString(mode));
  r.mode = mode;
  r.goal = goal;
  r.has_goal = true;
  r.path = path;
  r.goal_since = r.last_plan = r.progress_since = t;
  r.best_distance = r.best_remaining = std::numeric_limits<double>::infinity();
  followers_[i].setPath(std::move(path));
  GoalEvent ev;
  ev.t_issued = t;
  ev.goal = goal;
  ev.mode = mode;
  r.goal_log.push_back(ev);
  if (mode == RobotMode::Exploring) {
    r.goals_issued.push_back(goal);
    assigned_.push_back(goal);
  }
}

void Executor::finishGoal(std::size_t i, double t, GoalOutcome outcome, const std::string& why) {
  RobotRecord& r = records_[i];
  if (outcome == GoalOutcome::Reached) {
    r.saved_goals.push_back(r.goal);  // algorithm 3 also appends the re-localization goal
    ++r.goals_reached;
    // not offered to this robot again until the entry expires: a frontier that persists where
    // the robot stood cannot be cleared from there
    if (r.mode == RobotMode::Exploring) r.blacklist.emplace_back(r.goal, t);
  } else if (outcome == GoalOutcome::Failed && r.mode == RobotMode::Exploring) {
    r.blacklist.emplace_back(r.goal, t);
    ++r.goals_failed;
  }
  r.last_event = why;
  closeGoalLog(r, t, outcome == GoalOutcome::Reached ? "reached" : outcome == GoalOutcome::Failed ? "failed" : "abandoned", why);
  r.mode = RobotMode::Idle;
  r.has_goal = false;
  r.path.clear();
  followers_[i].clear();
}

void Executor::startTurn(std::size_t i, const Pose2D& pose, bool no_goal) {
  RobotRecord& r = records_[i];
  r.mode = RobotMode::TurningInPlace;
  r.turn_accumulated = 0;
  r.last_yaw = pose.yaw;
  r.has_goal = false;
  if (no_goal) ++r.no_goal_turns;
}

void Executor::consultRelocalization(std::size_t i, double t, const std::vector<AgentInput>& in) {
  if (!plugins_.relocalization) return;
  const ExplorationContext ctx = context(i, in);
  RelocalizationDecision d;
  try {
    d = plugins_.relocalization->decide(ctx);
  } catch (const std::exception& e) {
    throw PluginError("relocalization policy '" + plugins_.relocalization->id() + "': " + e.what());
  }
  RobotRecord& r = records_[i];
  if (d.action == RelocalizationDecision::Action::None) return;
  const Pose2D pose = ctx.self().pose;
  if (d.action == RelocalizationDecision::Action::TurnInPlace) {
    followers_[i].clear();
    closeGoalLog(r, t, "preempted", "relocalize: turn in place");
    startTurn(i, pose, /*no_goal=*/false);  // a re-localization, not a missing goal
    ++r.relocalizations;
    r.last_event = "relocalize: turn in place (" + d.reason + ")";
    return;
  }
  const PlanResult plan = plugins_.planner->plan(planningMap(i), pose, d.target);
  if (!plan.ok()) {
    r.last_event = "relocalization target unreachable (" + std::string(toString(plan.status)) + ")";
    return;
  }
  startGoal(i, t, d.target.position(), plan.path, RobotMode::Relocalizing);
  ++r.relocalizations;
  r.last_event = "relocalize (" + d.reason + ")";
}

bool Executor::maybeDecide(double t, const std::vector<AgentInput>& in) {
  if (in.size() != team_.size()) throw PluginError("executor: inputs for " + std::to_string(in.size()) +
                                                   " agents, the team has " + std::to_string(team_.size()));
  if (t + 1e-9 < next_cycle_) return false;
  // (a first call at a large time, e.g. wall-clock ROS time, jumps instead of looping)
  if (t - next_cycle_ > 1000 * params_.decision_period)
    next_cycle_ += params_.decision_period * std::floor((t - next_cycle_) / params_.decision_period);
  while (next_cycle_ <= t + 1e-9) next_cycle_ += params_.decision_period;
  now_ = t;
  ++cycles_;
  CycleTiming tm;
  const auto t_cycle = Clock::now();
  auto t0 = Clock::now();
  updateMaps(in);
  updatePlanningMaps();
  tm.maps = msSince(t0);

  std::vector<std::size_t> ground;  // the ground robots this executor decides for
  for (std::size_t i = 0; i < team_.size(); ++i)
    if (!team_[i].is_uav && ownsAgent(i)) ground.push_back(i);

  for (std::size_t i : ground) {
    RobotRecord& r = records_[i];
    auto& bl = r.blacklist;
    bl.erase(std::remove_if(bl.begin(), bl.end(), [&](const auto& e) { return t - e.second > params_.blacklist_expiry; }),
             bl.end());
    // a goal whose surroundings someone has mapped meanwhile is done (not saved: not visited)
    if (r.mode == RobotMode::Exploring && !baseMap(i).empty() &&
        unknownFractionDisc(baseMap(i), r.goal, params_.explored_radius) == 0.0) {
      finishGoal(i, t, GoalOutcome::Abandoned, "goal area explored");
    }
  }
  t0 = Clock::now();
  for (std::size_t i : ground)
    if (records_[i].mode == RobotMode::Idle || records_[i].mode == RobotMode::Exploring) consultRelocalization(i, t, in);
  tm.relocalization = msSince(t0);

  t0 = Clock::now();
  for (std::size_t i : ground) {
    const auto res = runFrontierPipeline(context(i, in), plugins_.detectors, plugins_.filters);
    detected_total_ += static_cast<long>(res.detected.size());
    filtered_total_ += static_cast<long>(res.filtered.size());
    records_[i].detected_total += static_cast<long>(res.detected.size());
    records_[i].filtered_total += static_cast<long>(res.filtered.size());
    records_[i].detected = res.detected;
    records_[i].stage_counts.clear();
    for (const StageReport& st : res.stages)
      if (st.kind == "filter") records_[i].stage_counts.push_back(st.frontiers_out);
    records_[i].latest = res.filtered;
  }
  tm.detect_filter = msSince(t0);

  std::vector<std::size_t> requesters;
  for (std::size_t i : ground)
    if (records_[i].mode == RobotMode::Idle) requesters.push_back(i);
  tm.requests = static_cast<int>(requesters.size());
  if (!requesters.empty()) {
    Frontiers all;
    if (params_.share_frontiers)
      for (std::size_t i : ground) all.insert(all.end(), records_[i].latest.begin(), records_[i].latest.end());
    std::vector<std::vector<GoalCandidate>> candidates(team_.size());
    for (std::size_t i : requesters) {
      const ExplorationContext ctx = context(i, in);
      t0 = Clock::now();
      Frontiers list = params_.share_frontiers ? all : records_[i].latest;
      for (FrontierFilter* f : plugins_.server_filters) {
        try {
          list = f->filter(ctx, std::move(list));
        } catch (const std::exception& e) {
          throw PluginError("server filter '" + f->id() + "': " + e.what());
        }
      }
      server_total_ += static_cast<long>(list.size());
      records_[i].after_server = static_cast<long>(list.size());
      tm.server_filters += msSince(t0);
      t0 = Clock::now();
      const Pose2D pose = ctx.self().pose;
      auto& cands = candidates[i];
      for (const Frontier& f : list) {
        // a candidate within the goal tolerance would count as reached the moment it is issued
        if (distance(f.point, pose.position()) < std::max(params_.min_goal_distance, params_.follower.goal_tolerance)) continue;
        GoalCandidate c;
        c.frontier = f;
        const PlanResult plan =
            plugins_.planner->plan(planningMap(i), pose, {f.point.x, f.point.y, std::atan2(f.point.y - pose.y, f.point.x - pose.x)});
        if (!plan.ok()) records_[i].blacklist.emplace_back(f.point, t);  // not offered again until it expires
        c.reachable = plan.ok();
        c.path = plan.path;
        c.utility = 0.0;
        cands.push_back(std::move(c));
      }
      std::vector<double> sum(cands.size(), 0.0);
      for (const auto& [u, w] : plugins_.utilities) {
        for (std::size_t k = 0; k < cands.size(); ++k) cands[k].prior_utility = sum[k];
        try {
          u->score(ctx, cands);
        } catch (const std::exception& e) {
          throw PluginError("utility '" + u->id() + "': " + e.what());
        }
        for (std::size_t k = 0; k < cands.size(); ++k) sum[k] += w * cands[k].utility;
      }
      for (std::size_t k = 0; k < cands.size(); ++k) {
        cands[k].utility = cands[k].reachable && !std::isnan(sum[k]) ? sum[k] : -std::numeric_limits<double>::infinity();
        cands[k].prior_utility = 0.0;
      }
      tm.planning_utility += msSince(t0);
    }
    t0 = Clock::now();
    std::vector<GoalAssignment> assignment;
    try {
      assignment = plugins_.allocator->allocate(context(requesters.front(), in), candidates);
    } catch (const std::exception& e) {
      throw PluginError("goal allocator '" + plugins_.allocator->id() + "': " + e.what());
    }
    if (assignment.size() != team_.size())
      throw PluginError("goal allocator '" + plugins_.allocator->id() + "' returned " + std::to_string(assignment.size()) +
                        " assignments for " + std::to_string(team_.size()) + " agents");
    tm.allocation = msSince(t0);
    for (std::size_t i : requesters) {
      const Pose2D pose = commonPose(i, in[i].pose);
      const auto& goal = assignment[i].goal;
      const GoalCandidate* chosen = nullptr;
      if (goal) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& c : candidates[i]) {
          const double d = distance(c.frontier.point, *goal);
          if (c.reachable && d < best) {
            best = d;
            chosen = &c;
          }
        }
        if (chosen && best > 1e-6) chosen = nullptr;  // the allocator chose a point that is not a candidate
      }
      if (chosen) {
        startGoal(i, t, chosen->frontier.point, chosen->path, RobotMode::Exploring);
        records_[i].last_event = "goal";
      } else if (goal) {
        const PlanResult plan = plugins_.planner->plan(planningMap(i), pose, {goal->x, goal->y, 0.0});
        if (plan.ok()) startGoal(i, t, *goal, plan.path, RobotMode::Exploring);
        else startTurn(i, pose);
      } else {
        // Liveness (acslam's addition): when the allocator refuses every candidate (e.g. all
        // within DIST_THRESH of issued goals), the robot takes its best reachable one rather
        // than stopping; with no reachable candidate it turns in place and asks again.
        const GoalCandidate* best = nullptr;
        for (const auto& c : candidates[i])
          if (c.reachable && (!best || c.utility > best->utility || !std::isfinite(best->utility))) best = &c;
        if (best) {
          startGoal(i, t, best->frontier.point, best->path, RobotMode::Exploring);
          records_[i].last_event = "goal (fallback: the allocator refused every candidate)";
          ++records_[i].fallback_goals;
        } else {
          startTurn(i, pose);
          records_[i].last_event = "no goal (" + std::to_string(candidates[i].size()) +
                                   " candidates, none reachable): turning in place";
        }
      }
    }
  }
  tm.total = msSince(t_cycle);
  timing_ = tm;
  timings_.push_back(tm);
  return true;
}

VelocityCommand Executor::control(std::size_t i, double t, const AgentInput& input) {
  if (team_.at(i).is_uav || !ownsAgent(i)) return {};
  RobotRecord& r = records_[i];
  const Pose2D pose = commonPose(i, input.pose);
  // the laser layer takes a scan when the SLAM pose has just been updated (the camera frame and
  // the scan are of the same instant), not with a pose that lags a turning robot
  if (params_.laser_layer_range > 0 && !input.scan.empty()) {
    const Pose2D& last = last_scan_pose_[i];
    if (!has_scan_pose_[i] || last.x != input.pose.x || last.y != input.pose.y || last.yaw != input.pose.yaw)
      integrateScan(i, pose, input.scan);
    last_scan_pose_[i] = input.pose;
    has_scan_pose_[i] = true;
  }
  switch (r.mode) {
    case RobotMode::Idle:
      return {};
    case RobotMode::TurningInPlace: {
      r.turn_accumulated += std::fabs(std::remainder(pose.yaw - r.last_yaw, 2 * M_PI));
      r.last_yaw = pose.yaw;
      if (r.turn_accumulated >= 2 * M_PI) {
        r.mode = RobotMode::Idle;
        return {};
      }
      return {0.0, params_.turn_rate};
    }
    case RobotMode::Exploring:
    case RobotMode::Relocalizing:
      break;
  }
  PathFollower& f = followers_[i];
  if (f.reached(pose)) {
    finishGoal(i, t, GoalOutcome::Reached, r.mode == RobotMode::Exploring ? "goal reached" : "re-localization goal reached");
    return {};
  }
  if (t - r.goal_since > params_.goal_timeout) {
    finishGoal(i, t, GoalOutcome::Failed, "goal timeout");
    return {};
  }
  // progress: the straight-line distance to the goal or the length of the path still to go
  // fell by progress_min (a path around a wall first leads away from the goal)
  const double d = distance(pose.position(), r.goal);
  const double rem = f.remainingLength(pose);
  const bool closer = d < r.best_distance - params_.progress_min || !std::isfinite(r.best_distance);
  const bool along = rem < r.best_remaining - params_.progress_min || !std::isfinite(r.best_remaining);
  if (closer || along) {
    r.best_distance = std::min(r.best_distance, d);
    r.best_remaining = std::min(r.best_remaining, rem);
    r.progress_since = t;
  } else if (t - r.progress_since > params_.progress_window) {
    finishGoal(i, t, GoalOutcome::Failed, "no progress");
    return {};
  }
  if (t - r.last_plan >= params_.replan_period && !planningMap(i).empty()) {
    r.last_plan = t;
    const PlanResult plan = plugins_.planner->plan(planningMap(i), pose, {r.goal.x, r.goal.y, 0.0});
    if (!plan.ok()) {
      finishGoal(i, t, GoalOutcome::Failed, std::string("no path (") + toString(plan.status) + ")");
      return {};
    }
    r.path = plan.path;
    f.setPath(plan.path);
    r.best_remaining = f.remainingLength(pose);  // the new path is the reference from here on
  }
  return f.update(pose, input.scan);
}

}  // namespace acslam

#include "acslam/exploration/goal_server.h"

#include <cmath>

#include "acslam/errors.h"

namespace acslam {

GoalServer::GoalServer(std::vector<AgentSpec> team, GoalServerPlugins plugins, GoalServerParams params)
    : team_(std::move(team)), plugins_(std::move(plugins)), params_(params), agents_(team_.size()) {
  if (team_.empty()) throw PluginError("goal server: the team is empty");
  if (!plugins_.allocator) throw PluginError("goal server: no goal allocator (slot goal_allocators)");
  if (!(params_.agent_timeout > 0))
    throw PluginError("goal server: agent_timeout = " + std::to_string(params_.agent_timeout) + " must be > 0");
}

std::size_t GoalServer::index(const std::string& name) const {
  std::string names;
  for (std::size_t i = 0; i < team_.size(); ++i) {
    if (team_[i].name == name) return i;
    names += (i ? ", " : "") + team_[i].name;
  }
  throw Error("goal server: unknown agent '" + name + "' (the team: " + names + ")");
}

void GoalServer::report(std::size_t i, const AgentReport& r, double t) {
  Agent& a = agents_.at(i);
  a.alive = true;
  a.last_heard = t;
  a.report = r;
  // a goal this server did not give (it restarted, or the agent re-sends after a timeout) is
  // learnt from the report, so that DIST_THRESH keeps the others away from it
  if (r.has_goal && (!a.goal || distance(*a.goal, r.goal) > 1e-6)) {
    bool known = false;
    for (const Point2D& g : assigned_) known = known || distance(g, r.goal) < 1e-6;
    if (!known) assigned_.push_back(r.goal);
    a.goal = r.goal;
  }
}

void GoalServer::setFrontiers(std::size_t i, Frontiers f, double t) {
  Agent& a = agents_.at(i);
  a.frontiers = std::move(f);
  a.alive = true;
  a.last_heard = std::max(a.last_heard, t);
}

void GoalServer::setMaps(GridMap merged, GridMap iou) {
  merged_ = std::move(merged);
  iou_ = std::move(iou);
}

ExplorationContext GoalServer::context(std::size_t i, const std::vector<Point2D>& blacklist, double t) const {
  ExplorationContext c;
  c.robot = static_cast<int>(i);
  c.time = t;
  for (std::size_t k = 0; k < team_.size(); ++k) {
    const Agent& a = agents_[k];
    RobotState r;
    r.name = team_[k].name;
    r.is_uav = team_[k].is_uav;
    r.slam_origin = team_[k].start;
    r.pose = a.report.pose;
    r.slam_state = a.report.state;
    r.dopt = a.report.dopt;
    // a dropped agent keeps its place in the team (candidates are indexed by it) but holds no goal
    r.has_goal = a.alive && a.report.has_goal;
    r.goal = a.report.goal;
    c.robots.push_back(r);
  }
  c.merged_map = merged_.empty() ? nullptr : &merged_;
  c.iou_map = iou_.empty() ? nullptr : &iou_;
  c.assigned_goals = assigned_;
  c.blacklist = blacklist;
  return c;
}

Frontiers GoalServer::mergePoints(std::size_t i, Frontiers own, const std::vector<Point2D>& blacklist, double t) {
  Agent& self = agents_.at(i);
  self.alive = true;
  self.last_heard = std::max(self.last_heard, t);
  self.frontiers = own;
  ++requests_;
  Frontiers list;
  if (params_.share_frontiers) {
    for (std::size_t k = 0; k < team_.size(); ++k)  // team order, as the lockstep executor unions them
      if (k == i || agents_[k].alive) list.insert(list.end(), agents_[k].frontiers.begin(), agents_[k].frontiers.end());
  } else {
    list = std::move(own);
  }
  const ExplorationContext ctx = context(i, blacklist, t);
  for (FrontierFilter* f : plugins_.server_filters) {
    try {
      list = f->filter(ctx, std::move(list));
    } catch (const std::exception& e) {
      throw PluginError("server filter '" + f->id() + "': " + e.what());
    }
  }
  return list;
}

GoalAssignment GoalServer::chooseGoal(std::size_t i, std::vector<GoalCandidate> cands, double t) {
  Agent& self = agents_.at(i);
  self.alive = true;
  self.last_heard = std::max(self.last_heard, t);
  std::vector<std::vector<GoalCandidate>> all(team_.size());
  all[i] = std::move(cands);
  std::vector<GoalAssignment> out;
  try {
    out = plugins_.allocator->allocate(context(i, {}, t), all);
  } catch (const std::exception& e) {
    throw PluginError("goal allocator '" + plugins_.allocator->id() + "': " + e.what());
  }
  if (out.size() != team_.size())
    throw PluginError("goal allocator '" + plugins_.allocator->id() + "' returned " + std::to_string(out.size()) +
                      " assignments for " + std::to_string(team_.size()) + " agents");
  const GoalAssignment a = out[i];
  if (a.goal) {
    assigned_.push_back(*a.goal);
    self.goal = *a.goal;
    self.report.has_goal = true;  // until its next report says otherwise
    self.report.goal = *a.goal;
    ++chosen_;
  }
  return a;
}

std::vector<std::size_t> GoalServer::expire(double t) {
  std::vector<std::size_t> dropped;
  for (std::size_t k = 0; k < team_.size(); ++k) {
    Agent& a = agents_[k];
    if (!a.alive || t - a.last_heard <= params_.agent_timeout) continue;
    a.alive = false;
    a.frontiers.clear();
    a.report.has_goal = false;
    if (a.goal) {  // freed: no longer counts against DIST_THRESH for the others
      for (auto it = assigned_.begin(); it != assigned_.end(); ++it)
        if (distance(*it, *a.goal) < 1e-9) {
          assigned_.erase(it);
          break;
        }
      a.goal.reset();
    }
    dropped.push_back(k);
  }
  return dropped;
}

Frontiers RemoteMergeFilter::filter(const ExplorationContext& context, Frontiers frontiers) {
  auto r = link_->mergePoints(frontiers, context.blacklist);
  if (!r) {
    ++failures_;
    return {};  // no server: nothing to choose from this cycle
  }
  return *r;
}

std::vector<GoalAssignment> RemoteAllocator::allocate(const ExplorationContext& context,
                                                      const std::vector<std::vector<GoalCandidate>>& candidates) {
  std::vector<GoalAssignment> out(candidates.size());
  const auto i = static_cast<std::size_t>(context.robot);
  if (i >= candidates.size() || candidates[i].empty()) return out;
  auto r = link_->chooseGoal(candidates[i]);
  if (!r) {
    ++failures_;
    return out;
  }
  out[i] = *r;
  return out;
}

}  // namespace acslam

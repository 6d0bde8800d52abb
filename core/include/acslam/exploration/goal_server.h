// The distributed architecture's server side (the paper's manager node), plain C++; server_node
// wraps it in the MergePoints and ChooseGoals action servers. It runs the same server stages
// as the lockstep Executor: the server filters on the union of the agents' latest filtered
// frontiers (merge points), then the goal allocator over the asking agent's scored candidates
// (choose goals), with a context built from what the agents report (status heartbeats), the
// map merger's map and the IoU mapper's map.
//
// The agent side (agent_node) runs an Executor in own-agent mode whose server stages are the
// proxies below: they hand the agent's frontiers and candidates to a ServerLink (actionlib in
// agent_node, LocalServerLink in tests) and return the server's answer. Differences from the
// lockstep run, by construction: agents that ask in the same cycle are allocated one after the
// other (each sees the goals of those before it), not jointly; the union uses each agent's
// latest published list, which may be one cycle old.
//
// Faults: an agent that has not reported for agent_timeout seconds is dropped: its goal is
// freed (removed from the assigned goals, so others may take it), its frontiers are forgotten,
// and it is no longer in the context of the others' decisions until it reports again.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "acslam/exploration/executor.h"
#include "acslam/frontier_filter.h"
#include "acslam/goal_allocator.h"
#include "acslam/mapping/grid_merge.h"
#include "acslam/utility_function.h"

namespace acslam {

// What an agent reports of itself (agent_node's AgentStatus message).
struct AgentReport {
  Pose2D pose;  // common frame
  SlamState state = SlamState::NotInitialized;
  double dopt = 0.0;
  bool has_goal = false;
  Point2D goal;  // common frame
};

struct GoalServerParams {
  bool share_frontiers = true;  // the union of every agent's frontiers (false: only the asker's own)
  double agent_timeout = 10.0;  // s without a report after which an agent is dropped
};

struct GoalServerPlugins {
  std::vector<FrontierFilter*> server_filters;
  GoalAllocator* allocator = nullptr;
};

class GoalServer {
 public:
  GoalServer(std::vector<AgentSpec> team, GoalServerPlugins plugins, GoalServerParams params = {});

  const std::vector<AgentSpec>& team() const { return team_; }
  // The index of an agent by name; throws acslam::Error naming the team for an unknown one.
  std::size_t index(const std::string& name) const;

  // A status heartbeat of agent `i` at time t.
  void report(std::size_t i, const AgentReport& r, double t);
  // The agent's latest locally filtered frontiers (its frontiers topic), common frame.
  void setFrontiers(std::size_t i, Frontiers f, double t);
  // The map merger's map of the ground robots and the IoU mapper's map (common frame).
  void setMaps(GridMap merged, GridMap iou);

  // MergePoints: the server filters over the union of every live agent's latest list, with
  // `own` as the asker's list, for agent i (its blacklist as the filters' context).
  Frontiers mergePoints(std::size_t i, Frontiers own, const std::vector<Point2D>& blacklist, double t);
  // ChooseGoals: the allocator over agent i's scored candidates; the chosen goal is recorded
  // as assigned (DIST_THRESH of the next decisions) and as the agent's goal.
  GoalAssignment chooseGoal(std::size_t i, std::vector<GoalCandidate> candidates, double t);

  // Drops the agents that have not reported for agent_timeout; returns their indices (newly
  // dropped only).
  std::vector<std::size_t> expire(double t);
  bool alive(std::size_t i) const { return agents_.at(i).alive; }
  const std::vector<Point2D>& assignedGoals() const { return assigned_; }
  long requests() const { return requests_; }
  long goalsChosen() const { return chosen_; }

 private:
  struct Agent {
    bool alive = false;  // has reported and not timed out
    double last_heard = 0.0;
    AgentReport report;
    Frontiers frontiers;
    std::optional<Point2D> goal;  // the goal this server gave it last (freed on timeout)
  };
  ExplorationContext context(std::size_t i, const std::vector<Point2D>& blacklist, double t) const;

  std::vector<AgentSpec> team_;
  GoalServerPlugins plugins_;
  GoalServerParams params_;
  std::vector<Agent> agents_;
  GridMap merged_, iou_;
  std::vector<Point2D> assigned_;
  long requests_ = 0, chosen_ = 0;
};

// How an agent reaches the server (actionlib in agent_node). Both calls may fail (server
// down, timeout): nullopt, and the agent carries on (no goal this cycle: it turns in place and
// asks again).
class ServerLink {
 public:
  virtual ~ServerLink() = default;
  virtual std::optional<Frontiers> mergePoints(const Frontiers& own, const std::vector<Point2D>& blacklist) = 0;
  virtual std::optional<GoalAssignment> chooseGoal(const std::vector<GoalCandidate>& candidates) = 0;
};

// The agent's server filter: the server's merge points on its list. Failures count in failures().
class RemoteMergeFilter : public FrontierFilter {
 public:
  explicit RemoteMergeFilter(ServerLink* link) : link_(link) {}
  Frontiers filter(const ExplorationContext& context, Frontiers frontiers) override;
  long failures() const { return failures_; }

 private:
  ServerLink* link_;
  long failures_ = 0;
};

// The agent's goal allocator: the server's choose goals for the agent deciding (context.robot).
class RemoteAllocator : public GoalAllocator {
 public:
  explicit RemoteAllocator(ServerLink* link) : link_(link) {}
  std::vector<GoalAssignment> allocate(const ExplorationContext& context,
                                       const std::vector<std::vector<GoalCandidate>>& candidates) override;
  long failures() const { return failures_; }

 private:
  ServerLink* link_;
  long failures_ = 0;
};

// In-process link to a GoalServer (tests, and a single-process distributed run).
class LocalServerLink : public ServerLink {
 public:
  LocalServerLink(GoalServer* server, std::size_t agent, const double* clock)
      : server_(server), agent_(agent), clock_(clock) {}
  std::optional<Frontiers> mergePoints(const Frontiers& own, const std::vector<Point2D>& blacklist) override {
    if (down) return std::nullopt;
    return server_->mergePoints(agent_, own, blacklist, *clock_);
  }
  std::optional<GoalAssignment> chooseGoal(const std::vector<GoalCandidate>& candidates) override {
    if (down) return std::nullopt;
    return server_->chooseGoal(agent_, candidates, *clock_);
  }
  bool down = false;  // simulate an unreachable server

 private:
  GoalServer* server_;
  std::size_t agent_;
  const double* clock_;
};

}  // namespace acslam

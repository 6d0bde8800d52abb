// The distributed architecture's algorithm side without ROS: one Executor per robot in
// own-agent mode (what agent_node runs), a GoalServer (what server_node runs) reached through
// LocalServerLink, and the maps merged as map_merger_node and iou_mapper_node merge them, on
// the kinematic stand-in of test_executor. Covered: the team explores two rooms; the server
// drops a silent agent and frees its goal; agents carry on while the server is down and after
// it restarts with no memory.
#include <cmath>

#include "acslam/errors.h"
#include "acslam/exploration/goal_server.h"
#include "acslam/mapping/grid_merge.h"
#include "executor_fixtures.h"

using namespace acslam;
using namespace acslam_test;

namespace {

// The distributed team: per robot its own executor and link; the server's plugins from `ours`.
struct DistributedTeam {
  Ours ours;  // the agents' plugins (one set shared: the stand-in runs them one at a time)
  double clock = 0;
  std::unique_ptr<GoalServer> server;
  std::vector<std::unique_ptr<LocalServerLink>> links;
  std::vector<std::unique_ptr<RemoteMergeFilter>> merge;
  std::vector<std::unique_ptr<RemoteAllocator>> alloc;
  std::vector<std::unique_ptr<Executor>> agents;
  std::vector<bool> silent;  // stops reporting (a killed agent_node)

  explicit DistributedTeam(std::size_t n, ExecutorParams params = {}) : silent(n, false) {
    startServer();
    for (std::size_t i = 0; i < n; ++i) {
      links.push_back(std::make_unique<LocalServerLink>(server.get(), i, &clock));
      merge.push_back(std::make_unique<RemoteMergeFilter>(links.back().get()));
      alloc.push_back(std::make_unique<RemoteAllocator>(links.back().get()));
      merge.back()->initialize("server", ParamSet{});
      alloc.back()->initialize("server", ParamSet{});
      ExecutorPlugins p = ours.plugins();
      p.server_filters = {merge.back().get()};
      p.allocator = alloc.back().get();
      agents.push_back(std::make_unique<Executor>(team(n), p, params));
      agents.back()->setOwnAgent(i);
    }
  }
  void startServer() {  // a fresh server_node: nothing of the previous one is kept
    GoalServerPlugins sp;
    sp.server_filters = {ours.blacklist.get(), ours.merge.get()};
    sp.allocator = ours.choose.get();
    GoalServerParams params;
    params.agent_timeout = 10.0;
    server = std::make_unique<GoalServer>(team(silent.size()), sp, params);
    for (std::size_t i = 0; i < links.size(); ++i) *links[i] = LocalServerLink(server.get(), i, &clock);
  }
  void setServerDown(bool down) {
    for (auto& l : links) l->down = down;
  }

  // One decision cycle for every live agent, after the merger's and the IoU mapper's maps.
  void cycle(FakeTeam& world, double t) {
    std::vector<GridMap> common;
    std::vector<GridInFrame> frames;
    std::vector<const GridMap*> ptrs;
    for (std::size_t i = 0; i < agents.size(); ++i) common.push_back(inCommonFrame(world.known[i], {}));
    for (const GridMap& g : common) frames.push_back({&g, {}}), ptrs.push_back(&g);
    const GridMap merged = mergeGrids(frames);
    const IouMap iou = computeIou(ptrs);
    if (!server_down()) server->setMaps(merged, iou.map);
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (silent[i]) continue;
      agents[i]->setSharedMaps(merged, merged, iou);
      agents[i]->maybeDecide(t, inputs(world, i));
      const RobotRecord& r = agents[i]->record(i);
      AgentReport rep;
      rep.pose = world.pose[i];
      rep.state = SlamState::Ok;
      rep.has_goal = r.has_goal;
      rep.goal = r.goal;
      if (!server_down()) {
        server->report(i, rep, t);
        server->setFrontiers(i, r.latest, t);
      }
    }
    if (!server_down()) server->expire(t);
  }
  bool server_down() const { return !links.empty() && links.front()->down; }
  // agent i's inputs: its own state, the others as remote (pose and goal from their status)
  std::vector<AgentInput> inputs(const FakeTeam& world, std::size_t i) const {
    std::vector<AgentInput> in = world.inputs();
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (k == i) continue;
      in[k].remote = true;
      in[k].grid = nullptr;
      in[k].remote_has_goal = agents[k]->record(k).has_goal;
      in[k].remote_goal = agents[k]->record(k).goal;
    }
    return in;
  }
  // Runs for `seconds` from `t0`; returns the time coverage reached `target` (or -1).
  // `at(t)` is called before every step (faults).
  template <class F>
  double run(FakeTeam& world, double t0, double seconds, double target, F at) {
    const double dt = 0.05;
    for (double t = t0; t < t0 + seconds; t += dt) {
      clock = t;
      at(t);
      if (std::fmod(t + 1e-9, 1.0) < dt) cycle(world, t);
      const auto in = world.inputs();
      for (std::size_t i = 0; i < agents.size(); ++i) {
        if (silent[i]) continue;
        const VelocityCommand c = agents[i]->control(i, t, in[i]);
        Pose2D& p = world.pose[i];
        p.yaw = std::remainder(p.yaw + c.w * dt, 2 * M_PI);
        p.x += c.v * dt * std::cos(p.yaw);
        p.y += c.v * dt * std::sin(p.yaw);
        if (std::fmod(t, 0.5) < dt) world.sense(i);
      }
      if (world.coverage() >= target) return t;
    }
    return -1;
  }
  double run(FakeTeam& world, double t0, double seconds, double target) {
    return run(world, t0, seconds, target, [](double) {});
  }
};

}  // namespace

TEST(Distributed, TwoAgentsAndTheServerExploreTwoRooms) {
  FakeTeam world(twoRooms(), {{1.0, 1.0, 0.0}, {1.5, 1.0, 0.0}});
  DistributedTeam d(2);
  const double t = d.run(world, 0.0, 600.0, 95.0);
  EXPECT_GT(t, 0.0) << "reached only " << world.coverage() << " %";
  EXPECT_GT(d.server->goalsChosen(), 2);
  EXPECT_GT(d.server->requests(), 0);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GE(d.agents[i]->record(i).goals_issued.size(), 1u) << "robot " << i;
    EXPECT_EQ(d.merge[i]->failures(), 0);
    // an agent's executor never decides for the other robot
    EXPECT_TRUE(d.agents[i]->record(1 - i).goals_issued.empty());
  }
}

TEST(Distributed, TheServerDropsASilentAgentFreesItsGoalAndTheOtherFinishes) {
  FakeTeam world(twoRooms(), {{1.0, 1.0, 0.0}, {1.5, 1.0, 0.0}});
  DistributedTeam d(2);
  d.run(world, 0.0, 5.0, 101.0);
  ASSERT_TRUE(d.server->alive(1));
  ASSERT_LT(world.coverage(), 90.0);
  d.silent[1] = true;  // robot_1's agent_node is killed at t = 5 s
  d.run(world, 5.0, 11.0, 101.0);
  EXPECT_FALSE(d.server->alive(1)) << "not dropped after its timeout";
  if (d.agents[1]->record(1).has_goal) {
    for (const Point2D& g : d.server->assignedGoals())
      EXPECT_GT(distance(g, d.agents[1]->record(1).goal), 1e-6) << "its goal is still assigned";
  }
  const double t = d.run(world, 16.0, 900.0, 90.0);
  EXPECT_GT(t, 0.0) << "robot_0 alone reached only " << world.coverage() << " %";
}

TEST(Distributed, AgentsCarryOnWhileTheServerIsDownAndAfterItRestarts) {
  FakeTeam world(twoRooms(), {{1.0, 1.0, 0.0}, {1.5, 1.0, 0.0}});
  DistributedTeam d(2);
  d.run(world, 0.0, 3.0, 101.0);
  const std::size_t goals_before = d.agents[0]->record(0).goals_issued.size() + d.agents[1]->record(1).goals_issued.size();
  d.setServerDown(true);  // server_node stops at t = 3 s ...
  d.run(world, 3.0, 10.0, 101.0);
  ASSERT_LT(world.coverage(), 90.0) << "explored before the restart: the test would prove nothing";
  EXPECT_GT(d.merge[0]->failures() + d.merge[1]->failures(), 0) << "nobody asked the server while it was down";
  d.startServer();  // ... and a new one (no memory) starts at t = 13 s
  d.setServerDown(false);
  const double t = d.run(world, 13.0, 900.0, 95.0);
  EXPECT_GT(t, 0.0) << "reached only " << world.coverage() << " % after the restart";
  const std::size_t goals_after = d.agents[0]->record(0).goals_issued.size() + d.agents[1]->record(1).goals_issued.size();
  EXPECT_GT(goals_after, goals_before);
  EXPECT_GT(d.server->goalsChosen(), 0) << "the new server chose no goal";
}

TEST(GoalServer, UnknownAgentsAndMissingAllocatorAreClearErrors) {
  Ours ours;
  GoalServerPlugins sp;
  EXPECT_THROW(GoalServer(team(2), sp), PluginError);
  sp.allocator = ours.choose.get();
  GoalServerParams bad;
  bad.agent_timeout = 0.0;
  EXPECT_THROW(GoalServer(team(2), sp, bad), PluginError);
  GoalServer s(team(2), sp);
  EXPECT_EQ(s.index("robot_1"), 1u);
  try {
    s.index("robot_7");
    FAIL() << "no error for an unknown agent";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot_0, robot_1"), std::string::npos) << e.what();
  }
}

TEST(GoalServer, MergePointsUnionsTheLiveAgentsListsInTeamOrder) {
  Ours ours;
  GoalServerPlugins sp;
  sp.allocator = ours.choose.get();  // no server filters: the union itself
  GoalServer s(team(3), sp);
  auto point = [](double x) {
    Frontier f;
    f.point = {x, 0};
    f.size = 1;
    return Frontiers{f};
  };
  s.setFrontiers(0, point(0), 0.0);
  s.setFrontiers(2, point(2), 0.0);
  Frontiers m = s.mergePoints(1, point(1), {}, 1.0);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0].point.x, 0);
  EXPECT_DOUBLE_EQ(m[1].point.x, 1);
  EXPECT_DOUBLE_EQ(m[2].point.x, 2);
  s.report(0, {}, 12.0);
  s.report(1, {}, 12.0);
  const auto dropped = s.expire(12.0);  // robot_2 last heard at 0 s, timeout 10 s
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0], 2u);
  m = s.mergePoints(1, point(1), {}, 12.0);
  EXPECT_EQ(m.size(), 2u) << "a dropped agent's frontiers are still offered";
  EXPECT_TRUE(s.expire(13.0).empty()) << "dropped twice";
}

// server_node: the paper's manager node. The MergePoints and ChooseGoals action servers over a
// GoalServer (the preset's server filters and goal allocator, the same plugins the lockstep run
// uses), fed by the agents' status heartbeats and frontiers, the map merger's map and the IoU
// mapper's map. An agent silent for ~agent_timeout s (sim time) is dropped and its goal freed;
// the others carry on. Restarting the node loses nothing the agents cannot re-send: they
// publish their status (with their goal) and frontiers every cycle.
//
// Parameters (private): ~world (world YAML: the team, required), ~method (preset or YAML,
// "ours"), ~agent_timeout (s, 10). Subscribes /acslam/agent_status, <robot>/frontiers,
// /acslam/merged_map, /acslam/iou_map. Serves /acslam/merge_points, /acslam/choose_goals.
// Publishes /acslam/server_status (std_msgs/String, JSON, latched: alive agents, requests,
// goals chosen, drops, the wall time it started) every second.
#include <cstdio>
#include <ros/ros.h>
#include <actionlib/server/simple_action_server.h>
#include <nav_msgs/OccupancyGrid.h>
#include <std_msgs/String.h>

#include <iomanip>
#include <mutex>
#include <sstream>

#include "acslam/AgentStatus.h"
#include "acslam/errors.h"
#include "acslam/report.h"
#include "acslam/ros/conversions.h"
#include "acslam/ros/distributed.h"
#include "acslam/ros/experiment_launcher.h"

namespace {

using namespace acslam;

SlamState fromMsgState(uint8_t s) {
  return s == SlamStatus::OK ? SlamState::Ok : s == SlamStatus::LOST ? SlamState::Lost : SlamState::NotInitialized;
}

class Server {
 public:
  Server(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : merge_as_(nh, dist::kMergePointsAction, [this](const MergePointsGoalConstPtr& g) { onMerge(g); }, false),
        choose_as_(nh, dist::kChooseGoalsAction, [this](const ChooseGoalsGoalConstPtr& g) { onChoose(g); }, false) {
    std::string world, method;
    double timeout = 10.0;
    pnh.param<std::string>("world", world, "");
    pnh.param<std::string>("method", method, "ours");
    pnh.param("agent_timeout", timeout, 10.0);
    if (world.empty()) throw ConfigError("~world", "is required (the world YAML with the team)");
    if (!(timeout > 0)) throw ConfigError("~agent_timeout", "'" + std::to_string(timeout) + "' must be > 0");
    team_ = dist::loadTeam(world);
    method_ = loadMethod(method, host_);
    GoalServerPlugins sp;
    sp.server_filters = method_.plugins.server_filters;
    sp.allocator = method_.plugins.allocator;
    GoalServerParams gp;
    gp.share_frontiers = method_.settings.executor.share_frontiers;
    gp.agent_timeout = timeout;
    server_ = std::make_unique<GoalServer>(team_.agents, sp, gp);
    status_pub_ = nh.advertise<std_msgs::String>(dist::kServerStatusTopic, 1, true);
    subs_.push_back(nh.subscribe<AgentStatus>(dist::kStatusTopic, 50, &Server::onStatus, this));
    for (const auto& a : team_.agents)
      subs_.push_back(nh.subscribe<FrontierArray>(a.name + "/frontiers", 5, &Server::onFrontiers, this));
    subs_.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(dist::kMergedMapTopic, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
      GridMap g;
      if (!dist::readGrid(*m, &g, std::string("server: ") + dist::kMergedMapTopic)) return;
      std::lock_guard<std::mutex> l(mu_);
      merged_ = std::move(g);
      server_->setMaps(merged_, iou_);
    }));
    subs_.push_back(nh.subscribe<nav_msgs::OccupancyGrid>(dist::kIouMapTopic, 1, [this](const nav_msgs::OccupancyGrid::ConstPtr& m) {
      GridMap g;
      if (!dist::readGrid(*m, &g, std::string("server: ") + dist::kIouMapTopic)) return;
      std::lock_guard<std::mutex> l(mu_);
      iou_ = std::move(g);
      server_->setMaps(merged_, iou_);
    }));
    timer_ = nh.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { tick(); });
    started_ = ros::WallTime::now().toSec();
    merge_as_.start();
    choose_as_.start();
    std::string loaded;
    for (const auto& s : method_.loaded.summary) loaded += (loaded.empty() ? "" : ", ") + s;
    ROS_INFO("server: %zu agents, method %s (%s), agent timeout %.1f s", team_.agents.size(), method.c_str(), loaded.c_str(), timeout);
    publishStatus();
  }

 private:
  // returns the agent's index, or logs and returns npos for a name outside the team
  std::size_t indexOf(const std::string& name) {
    for (std::size_t k = 0; k < team_.agents.size(); ++k)
      if (team_.agents[k].name == name) return k;
    ROS_WARN_THROTTLE(10.0, "server: message from '%s', who is not in the world's team: ignored", name.c_str());
    return std::string::npos;
  }
  void onStatus(const AgentStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    const std::size_t k = indexOf(m->robot);
    if (k == std::string::npos) return;
    if (!dist::finiteStatus(m->pose, m->goal, m->slam.dopt)) {
      ROS_WARN_THROTTLE(10.0, "server: status of %s with non-finite numbers: ignored", m->robot.c_str());
      return;
    }
    AgentReport r;
    r.pose = {m->pose.x, m->pose.y, m->pose.theta};
    r.state = fromMsgState(m->slam.state);
    r.dopt = m->slam.dopt;
    r.has_goal = m->has_goal && std::isfinite(m->goal.x) && std::isfinite(m->goal.y);
    r.goal = {m->goal.x, m->goal.y};
    const bool was_alive = server_->alive(k);
    server_->report(k, r, now());
    if (!was_alive) {
      ROS_INFO("server: %s reports (%s)", m->robot.c_str(), rejoined_[k] ? "again" : "first time");
      rejoined_[k] = true;
    }
  }
  void onFrontiers(const FrontierArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    const std::size_t k = indexOf(m->robot);
    if (k == std::string::npos) return;
    server_->setFrontiers(k, dist::fromMsg(m->frontiers), now());
  }
  void onMerge(const MergePointsGoalConstPtr& g) {
    MergePointsResult res;
    {
      std::lock_guard<std::mutex> l(mu_);
      const std::size_t k = indexOf(g->robot);
      if (k == std::string::npos) {
        merge_as_.setAborted(res, "unknown agent '" + g->robot + "'");
        return;
      }
      std::vector<Point2D> bl;
      for (const auto& p : g->blacklist) bl.push_back({p.x, p.y});
      try {
        res.frontiers = dist::toMsg(server_->mergePoints(k, dist::fromMsg(g->frontiers), bl, now()));
      } catch (const std::exception& e) {
        ROS_ERROR("server: merge points for %s: %s", g->robot.c_str(), e.what());
        merge_as_.setAborted(res, e.what());
        return;
      }
    }
    merge_as_.setSucceeded(res);
  }
  void onChoose(const ChooseGoalsGoalConstPtr& g) {
    ChooseGoalsResult res;
    {
      std::lock_guard<std::mutex> l(mu_);
      const std::size_t k = indexOf(g->robot);
      if (k == std::string::npos) {
        choose_as_.setAborted(res, "unknown agent '" + g->robot + "'");
        return;
      }
      std::vector<GoalCandidate> c;
      for (const auto& m : g->candidates) c.push_back(dist::fromMsg(m));
      try {
        const GoalAssignment a = server_->chooseGoal(k, c, now());
        res.has_goal = a.goal.has_value();
        if (a.goal) res.goal.x = a.goal->x, res.goal.y = a.goal->y;
        res.utility = a.utility;
      } catch (const std::exception& e) {
        ROS_ERROR("server: choose goals for %s: %s", g->robot.c_str(), e.what());
        choose_as_.setAborted(res, e.what());
        return;
      }
    }
    choose_as_.setSucceeded(res);
  }
  void tick() {
    {
      std::lock_guard<std::mutex> l(mu_);
      for (std::size_t k : server_->expire(now())) {
        ROS_WARN("server: %s silent for more than its timeout: dropped, its goal freed", team_.agents[k].name.c_str());
        ++drops_;
        }
    }
    publishStatus();
  }
  void publishStatus() {
    std::ostringstream o;
    {
      std::lock_guard<std::mutex> l(mu_);
      o << std::fixed << std::setprecision(3) << "{\"t\": " << now() << ", \"started\": " << started_ << ", \"alive\": [";
      bool first = true;
      for (std::size_t k = 0; k < team_.agents.size(); ++k)
        if (server_->alive(k)) o << (first ? "" : ", ") << "\"" << jsonEscape(team_.agents[k].name) << "\"", first = false;
      o << "], \"requests\": " << server_->requests() << ", \"goals_chosen\": " << server_->goalsChosen()
        << ", \"assigned\": " << server_->assignedGoals().size() << ", \"drops\": " << drops_ << "}";
    }
    std_msgs::String m;
    m.data = o.str();
    status_pub_.publish(m);
  }
  static double now() { return ros::Time::now().toSec(); }

  PluginHost host_;
  LoadedMethod method_;
  dist::Team team_;
  std::unique_ptr<GoalServer> server_;
  std::mutex mu_;
  GridMap merged_, iou_;
  std::map<std::size_t, bool> rejoined_;
  long drops_ = 0;
  double started_ = 0;  // wall time this instance started (a restart is a new value)
  actionlib::SimpleActionServer<MergePointsAction> merge_as_;
  actionlib::SimpleActionServer<ChooseGoalsAction> choose_as_;
  ros::Publisher status_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "server");
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // log lines reach a piped terminal as they happen
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<Server> server;
  try {
    server = std::make_unique<Server>(nh, pnh);
  } catch (const acslam::ConfigError& e) {
    ROS_FATAL("server: %s", e.what());
    return 2;
  } catch (const acslam::WorldError& e) {
    ROS_FATAL("server: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    ROS_FATAL("server: %s", e.what());
    return 1;
  }
  ros::AsyncSpinner spinner(2);  // the subscriptions and the timer; the action servers have their own threads
  spinner.start();
  ros::waitForShutdown();
  return 0;
}

#include "acslam/ros/distributed.h"

#include <cmath>
#include <cstring>

#include <ros/ros.h>

#include "acslam/errors.h"
#include "acslam/experiment/runner.h"
#include "acslam/ros/conversions.h"

namespace acslam {
namespace dist {

std::string slamFrame(const std::string& robot) { return robot + "/map"; }

Team loadTeam(const std::string& world_file) {
  Team t;
  const sim::WorldSpec w = sim::loadWorld(world_file);
  t.robots = w.robots;
  t.odometry_noise = w.odometry_noise;
  t.agents = experiment::teamOf(t.robots, world_file);
  for (const auto& r : t.robots)
    if (r.type == sim::AgentType::Ground) {
      t.common_frame = slamFrame(r.name);
      break;
    }
  return t;
}

std::size_t Team::index(const std::string& name, const std::string& param) const {
  std::string names;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (agents[i].name == name) return i;
    names += (i ? ", " : "") + agents[i].name;
  }
  throw ConfigError(param, "'" + name + "' is not an agent of the world (agents: " + names + ")");
}

FrontierPoint toMsg(const Frontier& f) {
  FrontierPoint m;
  m.point.x = f.point.x;
  m.point.y = f.point.y;
  m.centroid.x = f.centroid.x;
  m.centroid.y = f.centroid.y;
  m.size = f.size;
  m.source = f.source;
  return m;
}

Frontier fromMsg(const FrontierPoint& m) {
  Frontier f;
  f.point = {m.point.x, m.point.y};
  f.centroid = {m.centroid.x, m.centroid.y};
  f.size = m.size;
  f.source = m.source;
  return f;
}

std::vector<FrontierPoint> toMsg(const Frontiers& f) {
  std::vector<FrontierPoint> out;
  out.reserve(f.size());
  for (const auto& x : f) out.push_back(toMsg(x));
  return out;
}

Frontiers fromMsg(const std::vector<FrontierPoint>& f) {
  Frontiers out;
  out.reserve(f.size());
  for (const auto& x : f) {
    // a dropped or corrupt message must not put NaN points into the filters
    if (!std::isfinite(x.point.x) || !std::isfinite(x.point.y)) continue;
    out.push_back(fromMsg(x));
  }
  return out;
}

ScoredFrontier toMsg(const GoalCandidate& c) {
  ScoredFrontier m;
  m.frontier = toMsg(c.frontier);
  m.reachable = c.reachable;
  m.utility = std::isfinite(c.utility) ? c.utility : -1e300;
  double len = 0;
  for (std::size_t k = 1; k < c.path.size(); ++k) len += std::hypot(c.path[k].x - c.path[k - 1].x, c.path[k].y - c.path[k - 1].y);
  m.path_length = len;
  return m;
}

GoalCandidate fromMsg(const ScoredFrontier& m) {
  GoalCandidate c;
  c.frontier = fromMsg(m.frontier);
  c.reachable = m.reachable && std::isfinite(m.frontier.point.x) && std::isfinite(m.frontier.point.y);
  c.utility = m.utility <= -1e300 || std::isnan(m.utility) ? -std::numeric_limits<double>::infinity() : m.utility;
  return c;
}

cv::Mat toMat(const sensor_msgs::Image& m) {
  int type = 0;
  std::size_t px = 0;
  if (m.encoding == "mono8") type = CV_8UC1, px = 1;
  else if (m.encoding == "32FC1") type = CV_32FC1, px = 4;
  else throw Error("image encoding '" + m.encoding + "' is not mono8 or 32FC1");
  if (m.step < m.width * px || m.data.size() < static_cast<std::size_t>(m.step) * m.height)
    throw Error("image of " + std::to_string(m.width) + "x" + std::to_string(m.height) + " has " +
                std::to_string(m.data.size()) + " bytes (step " + std::to_string(m.step) + ")");
  cv::Mat out(static_cast<int>(m.height), static_cast<int>(m.width), type);
  for (uint32_t y = 0; y < m.height; ++y) std::memcpy(out.ptr(static_cast<int>(y)), &m.data[y * m.step], m.width * px);
  return out;
}

RangeScan fromMsg(const sensor_msgs::LaserScan& m) {
  RangeScan s;
  s.angle_min = m.angle_min;
  s.angle_increment = m.angle_increment;
  s.range_max = m.range_max;
  s.ranges = m.ranges;
  return s;
}

Pose2D pose2DOf(const geometry_msgs::Pose& p) {
  const auto& q = p.orientation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {p.position.x, p.position.y, yaw};
}

bool readGrid(const nav_msgs::OccupancyGrid& m, GridMap* out, const std::string& what) {
  try {
    *out = fromOccupancyGrid(m);
    return true;
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "%s dropped: %s", what.c_str(), e.what());
    return false;
  }
}

bool finiteStatus(const geometry_msgs::Pose2D& p, const geometry_msgs::Point& g, double dopt) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) && std::isfinite(g.x) && std::isfinite(g.y) &&
         std::isfinite(dopt);
}

ActionServerLink::ActionServerLink(std::string robot, double timeout)
    : robot_(std::move(robot)), timeout_(timeout) {}

void ActionServerLink::connect() {
  if (merge_) return;
  merge_ = std::make_unique<actionlib::SimpleActionClient<MergePointsAction>>(kMergePointsAction, true);
  choose_ = std::make_unique<actionlib::SimpleActionClient<ChooseGoalsAction>>(kChooseGoalsAction, true);
}

template <class Client, class Goal>
bool ActionServerLink::call(Client& c, const Goal& g) {
  // wall-clock bounds: under sim time at a high factor a sim-time timeout would be too short
  if (!c.isServerConnected()) {  // (waitForServer(0) would wait forever)
    // the first connection takes a few hundred ms; later, a server that is down costs 0.2 s
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(connected_once_ ? std::min(timeout_, 0.2) : timeout_);
    while (!c.isServerConnected() && ros::WallTime::now() < until && ros::ok()) ros::WallDuration(0.002).sleep();
    if (!c.isServerConnected()) return false;
  }
  connected_once_ = true;
  c.sendGoal(g);
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(timeout_);
  while (ros::ok() && ros::WallTime::now() < until) {
    if (c.getState().isDone()) return c.getState() == actionlib::SimpleClientGoalState::SUCCEEDED;
    ros::WallDuration(0.0005).sleep();
  }
  c.cancelGoal();
  return false;
}

std::optional<Frontiers> ActionServerLink::mergePoints(const Frontiers& own, const std::vector<Point2D>& blacklist) {
  MergePointsGoal g;
  g.robot = robot_;
  g.frontiers = toMsg(own);
  for (const Point2D& p : blacklist) {
    geometry_msgs::Point q;
    q.x = p.x;
    q.y = p.y;
    g.blacklist.push_back(q);
  }
  connect();
  if (!call(*merge_, g)) return std::nullopt;
  const auto r = merge_->getResult();
  if (!r) return std::nullopt;
  return fromMsg(r->frontiers);
}

std::optional<GoalAssignment> ActionServerLink::chooseGoal(const std::vector<GoalCandidate>& candidates) {
  ChooseGoalsGoal g;
  g.robot = robot_;
  for (const auto& c : candidates) g.candidates.push_back(toMsg(c));
  connect();
  if (!call(*choose_, g)) return std::nullopt;
  const auto r = choose_->getResult();
  if (!r) return std::nullopt;
  GoalAssignment a;
  if (r->has_goal && std::isfinite(r->goal.x) && std::isfinite(r->goal.y)) a.goal = Point2D{r->goal.x, r->goal.y};
  a.utility = r->utility;
  return a;
}

}  // namespace dist
}  // namespace acslam

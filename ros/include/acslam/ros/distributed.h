// ROS glue shared by the distributed nodes (agent_node, server_node, map_merger_node,
// iou_mapper_node, experiment_monitor): message conversions, the team from a world file, the
// actionlib ServerLink, and the topic/frame names in one place.
//
// Names: every agent's topics are under its name (<robot>/map, <robot>/frontiers, <robot>/cmd_vel,
// <robot>/camera/...); the team's under /acslam (agent_status, merged_map, team_map, iou_map,
// merge_points, choose_goals, server_status). Frames: <robot>/map is an agent's SLAM frame (its
// start pose); the common frame is the first ground robot's SLAM frame (robot_0/map).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/Pose2D.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>

#include <opencv2/core.hpp>

#include "acslam/ChooseGoalsAction.h"
#include "acslam/FrontierArray.h"
#include "acslam/ScoredFrontier.h"
#include "acslam/MergePointsAction.h"
#include "acslam/exploration/goal_server.h"
#include "acslam/sim/world.h"

namespace acslam {
namespace dist {

constexpr const char* kStatusTopic = "/acslam/agent_status";
constexpr const char* kMergedMapTopic = "/acslam/merged_map";
constexpr const char* kTeamMapTopic = "/acslam/team_map";
constexpr const char* kIouMapTopic = "/acslam/iou_map";
constexpr const char* kMergePointsAction = "/acslam/merge_points";
constexpr const char* kChooseGoalsAction = "/acslam/choose_goals";
constexpr const char* kServerStatusTopic = "/acslam/server_status";

// The team of a world file (its `robots:`; the spec only, nothing of the geometry), with each
// agent's SLAM frame in the common frame. Throws WorldError / ConfigError.
struct Team {
  std::vector<sim::RobotSpec> robots;
  std::vector<AgentSpec> agents;
  std::string common_frame;  // <first ground robot>/map
  sim::OdometryNoise odometry_noise;  // the world's, for the SLAM's odometry fusion
  std::size_t index(const std::string& name, const std::string& param) const;  // ConfigError naming param
};
Team loadTeam(const std::string& world_file);
std::string slamFrame(const std::string& robot);

FrontierPoint toMsg(const Frontier& f);
Frontier fromMsg(const FrontierPoint& f);
std::vector<FrontierPoint> toMsg(const Frontiers& f);
Frontiers fromMsg(const std::vector<FrontierPoint>& f);
ScoredFrontier toMsg(const GoalCandidate& c);
GoalCandidate fromMsg(const ScoredFrontier& c);

// mono8 or 32FC1 image -> cv::Mat (CV_8U / CV_32F), copied; throws acslam::Error for another encoding.
cv::Mat toMat(const sensor_msgs::Image& m);
RangeScan fromMsg(const sensor_msgs::LaserScan& m);
Pose2D pose2DOf(const geometry_msgs::Pose& p);
// A map message into `out`; a corrupt one (cells and size disagree, resolution <= 0, a
// non-finite origin) is logged with `what` and leaves `out` unchanged: returns false.
bool readGrid(const nav_msgs::OccupancyGrid& m, GridMap* out, const std::string& what);
// Whether every number of a status is finite (a corrupt one is ignored).
bool finiteStatus(const geometry_msgs::Pose2D& pose, const geometry_msgs::Point& goal, double dopt);

// The agent's way to the server: the two actions, each call bounded by `timeout` (wall
// seconds). A server that is down or slow gives nullopt. The action clients are created at the
// first call: actionlib waits for a valid ROS time, which use_sim_time has only once /clock
// runs (and sim_ode ~wait_for_agents starts it only once the agents are up).
class ActionServerLink : public ServerLink {
 public:
  ActionServerLink(std::string robot, double timeout);
  std::optional<Frontiers> mergePoints(const Frontiers& own, const std::vector<Point2D>& blacklist) override;
  std::optional<GoalAssignment> chooseGoal(const std::vector<GoalCandidate>& candidates) override;

 private:
  template <class Client, class Goal>
  bool call(Client& c, const Goal& g);
  std::string robot_;
  double timeout_;
  bool connected_once_ = false;
  void connect();
  std::unique_ptr<actionlib::SimpleActionClient<acslam::MergePointsAction>> merge_;
  std::unique_ptr<actionlib::SimpleActionClient<acslam::ChooseGoalsAction>> choose_;
};

}  // namespace dist
}  // namespace acslam

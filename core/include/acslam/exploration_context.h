// ExplorationContext: everything a stage may read during one decision cycle of one robot.
// It is a read-only view assembled by the executor; pointers are non-owning and may be null
// when that input does not exist (no merged map before the first merge, no IoU map with one
// robot). Nothing in it comes from the simulator's ground truth.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "acslam/grid_map.h"
#include "acslam/types.h"

namespace acslam {

// Tracking state in the ORB-SLAM2 sense.
enum class SlamState { NotInitialized, Ok, Lost };
// "init", "ok", "lost": the states' names in CSV files
inline const char* csvName(SlamState s) { return s == SlamState::Ok ? "ok" : s == SlamState::Lost ? "lost" : "init"; }

// A view of one robot's SLAM pose graph (keyframes, edges with 6x6 information, map points),
// which the spanning-tree utility (MEXP) and the recovery policies read.
struct PoseGraphView {
  struct Node {
    int id = 0;
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  // world <- camera
  };
  struct Edge {
    int from = 0;
    int to = 0;
    bool loop_closure = false;
    Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
  };
  struct MapPoint {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    std::vector<int> observed_by;  // keyframe ids
  };
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  std::vector<MapPoint> points;
};

struct CameraModel {
  double fx = 138.6, fy = 138.6, cx = 79.5, cy = 59.5;  // 160x120, 60 deg HFOV, OpenCV convention
  int width = 160, height = 120;
  double min_range = 0.3, max_range = 5.0;
};

struct RobotState {
  std::string name;
  Pose2D pose;                     // SLAM estimate in the common map frame
  bool is_uav = false;
  bool has_goal = false;
  Point2D goal;                    // currently assigned goal
  SlamState slam_state = SlamState::NotInitialized;
  double dopt = 0.0;               // edge D-optimality scalar (higher = more uncertain)
  const GridMap* local_map = nullptr;
  const PoseGraphView* pose_graph = nullptr;  // in the agent's SLAM frame (3D, z up)
  Pose2D slam_origin;              // common <- the agent's SLAM frame (pose_graph's frame)
};

struct ExplorationContext {
  int robot = 0;                          // index into robots of the robot being decided for
  std::vector<RobotState> robots;         // the whole team, this robot included
  const GridMap* merged_map = nullptr;    // the ground robots' maps merged, in robot_0's frame (the
                                          // team map with the UAVs feeds only the metrics)
  const GridMap* iou_map = nullptr;       // overlap of the ground robots' maps
  std::vector<Point2D> assigned_goals;    // every goal issued so far, all robots, in order
  std::vector<Point2D> saved_goals;       // goals this robot reached (re-localization targets)
  std::vector<Point2D> blacklist;         // goals this robot failed to reach (no progress, timeout, no path)
  CameraModel camera;
  double time = 0.0;                      // sim time, s

  const RobotState& self() const { return robots.at(static_cast<std::size_t>(robot)); }
  // The map a stage asked for by name: "local", "merged" or "iou"; null if absent.
  // Throws acslam::PluginError for any other name.
  const GridMap* map(const std::string& which) const;
};

}  // namespace acslam

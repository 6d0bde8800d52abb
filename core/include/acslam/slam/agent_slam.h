// AgentSlam: one agent's visual SLAM and mapping, the way the paper runs ORB-SLAM2 plus
// octomap_server per robot. Each RGB-D frame is tracked (Tracker); every new keyframe inserts
// its map points (the paper's mode) or a subsampled dense depth image (option) into the
// agent's OctoMap, from the keyframe's camera centre; the 2D grid is projected in the agent's
// height band. After a loop closure moves the keyframes, the OctoMap is rebuilt from all
// keyframes at their corrected poses (the map then follows the poses exactly) when some
// keyframe moved more than rebuild_min_shift from where it was inserted; rebuilds are spaced by
// rebuild_min_interval, keyframes in between are inserted at their current poses. Frames: the world is the agent's odometry
// frame at start; base_T_camera is the camera mounting.
#pragma once

#include <memory>

#include "acslam/exploration_context.h"
#include "acslam/mapping/octo_mapper.h"
#include "acslam/slam/tracker.h"

namespace acslam {

struct AgentSlamParams {
  OrbParams orb;
  TrackerParams tracker;
  OctoMapperParams mapper;
  bool dense = false;   // insert dense depth instead of ORB map points
  int dense_step = 8;   // pixel step of the dense subsampling
  // After a loop closure the map is rebuilt at the next keyframe at least this long (s of
  // frame stamps) after the previous rebuild (a rebuild re-inserts every keyframe: its cost
  // grows with the map): bursts of closures cost one rebuild.
  // (120 s: each rebuild re-inserts every keyframe, and at 60 s the rebuilds were most of the
  // mapping time of a 900 s run)
  double rebuild_min_interval = 120.0;
  // ... and only when some keyframe moved at least this far from where it was inserted (m):
  // smaller corrections leave the map within a voxel of the corrected poses.
  double rebuild_min_shift = 0.10;
  // The odometry's noise, for the tracker's odometry fusion (TrackerParams::odom_fusion): the
  // base's planar increment since the previous frame has standard deviations per_m * sqrt(|dx|)
  // and per_m * sqrt(|dy|) (m) and per_rad * sqrt(|dyaw|) (rad), at least min_m and min_rad;
  // height, roll and pitch (a ground robot on a flat floor, a UAV holding its altitude) change
  // by planar_m and planar_rad at most. The defaults are sim_ode's default odometry noise.
  struct OdometryNoiseModel {
    double per_m = 0.02, per_rad = 0.01;
    double min_m = 0.002, min_rad = 0.002;
    double planar_m = 0.005, planar_rad = 0.005;
  } odometry;
};

struct AgentSlamTiming {
  double tracking_s = 0, mapping_s = 0, projection_s = 0;
  double rebuild_s = 0;  // the part of mapping_s spent rebuilding the map after loop closures
  long frames = 0, keyframes = 0, projections = 0, rebuilds = 0;
};

class AgentSlam {
 public:
  AgentSlam(const PinholeCamera& camera, const Eigen::Isometry3d& base_T_camera, const AgentSlamParams& params = {});

  // odom_base: the base pose from wheel odometry (nullptr: none, e.g. a UAV without odometry).
  TrackResult process(const cv::Mat& gray, const cv::Mat& depth, double stamp, const Pose2D* odom_base);
  // Projects the changed columns to the grid (call at the rate the grid is needed).
  std::size_t updateGrid();
  const GridMap& grid() const { return mapper_.grid(); }

  const Tracker& tracker() const { return tracker_; }
  Pose2D basePose() const;  // SLAM estimate of the base in the world frame
  // (stamp, base pose) of every keyframe at its current estimate, after all loop closures so far
  std::vector<std::pair<double, Pose2D>> keyframeBasePoses() const;
  // Mean edge D-optimality of the pose graph (higher = more uncertain); 0 without edges.
  double dOptimality() const;
  // Marginal covariance of the newest keyframe.
  Matrix6d latestCovariance() const;
  const AgentSlamTiming& timing() const { return timing_; }
  // The pose graph as the exploration stages read it (PoseGraphView): keyframes with their
  // camera poses, the edges with their information, and each keyframe's map points (valid-depth
  // keypoints, in the world frame, observed by that keyframe). Rebuilt only when a keyframe was
  // added or a loop closure moved them.
  const PoseGraphView& graphView() const;

 private:
  void insertKeyframe(const Keyframe& k, bool lazy = false);
  Pose2D baseOf(const Eigen::Isometry3d& world_T_camera) const;  // planar base pose of a camera pose

  PinholeCamera camera_;
  Eigen::Isometry3d base_T_camera_;
  AgentSlamParams params_;
  OrbExtractor orb_;
  Tracker tracker_;
  OctoMapper mapper_;
  std::vector<cv::Mat> kf_depth_;  // dense mode: the keyframes' depth images
  cv::Mat previous_depth_;         // dense mode: the previous frame's (it may become a keyframe)
  std::size_t kf_depth_count_ = 0;  // keyframes handled so far
  AgentSlamTiming timing_;
  std::vector<Eigen::Vector3d> insert_points_;  // insertKeyframe's scratch
  std::vector<Eigen::Vector3d> inserted_at_;  // keyframe positions used in the current map
  bool rebuild_pending_ = false;
  double last_rebuild_ = -1e9;
  mutable PoseGraphView view_;
  mutable std::size_t view_keyframes_ = 0;
  mutable int view_loops_ = -1;
  mutable double dopt_ = 0.0;
  mutable std::vector<double> edge_dopt_;  // D-optimality of each tracker edge so far
  Pose2D last_odom_base_;
  bool have_last_odom_ = false;
};

// The information of the camera's motion between two odometry readings of the base (a right
// perturbation of the camera pose, [translation (m), rotation (rad)]), from the noise model.
Matrix6d odometryIncrementInformation(const Pose2D& from, const Pose2D& to, const Eigen::Isometry3d& base_T_camera,
                                      const AgentSlamParams::OdometryNoiseModel& noise);

}  // namespace acslam

// RGB-D tracking in the ORB-SLAM2 sense, compact: each frame is matched against the reference
// keyframe (ORB, Hamming, ratio test) and its pose estimated from 3D-3D correspondences
// (RANSAC, then refinement), with wheel odometry as the prior and as the fallback.
// States: NotInitialized until a frame has enough 3D features; Ok while the inliers stay at or
// above min_inliers; Lost below (e.g. facing a bare wall). While Lost, relocalization matches
// the frame against the keyframes nearest the odometry-predicted pose and returns to Ok on
// success. Keyframes are created when the camera has moved enough from the reference or the
// inliers drop; each new keyframe adds a tracking edge to the pose graph with the information
// of its estimate (the RANSAC information of the new pose, used for the relative edge), and
// loop closures add edges to older keyframes and re-optimise the graph. Map points are stored
// in their keyframe's camera frame, so they move with it. The world frame is the odometry
// frame of the first frame.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "acslam/exploration_context.h"
#include "acslam/slam/pose_estimation.h"
#include "acslam/slam/pose_graph.h"
#include "acslam/slam/rgbd_frame.h"

namespace acslam {

struct TrackerParams {
  RansacParams ransac;
  double match_ratio = 0.8;
  int match_max_distance = 64;
  int min_inliers = 20;            // fewer inliers -> Lost
  double kf_translation = 0.25;    // m from the reference keyframe
  double kf_rotation_deg = 15.0;
  int reloc_candidates = 8;        // keyframes tried, nearest to the predicted pose first
  int reloc_min_inliers = 25;
  int reloc_every = 3;             // while Lost, try relocalization on every n-th frame
  double max_jump = 0.5;           // m: an estimate this far from the odometry prediction is rejected
  double max_jump_deg = 30.0;
  // Tracking matches guided by the predicted pose (search radius in pixels); brute force is
  // used when that finds too few matches, and always for relocalization and loop closure.
  // As ORB-SLAM2's search by projection (TrackWithMotionModel: its matcher's ratio 0.9, Hamming
  // distance up to TH_HIGH = 100, a window of 15 px at 640 x 480): the prediction, more than the
  // descriptor's uniqueness, disambiguates. On the house's weakly textured floor and repeated
  // squares the brute-force matching's ratio (0.8) and cap (64), in a 12 px window, lost many
  // correct matches: guided by the true motion, `bench orb` finds 117 correct ones on a 10 deg
  // turn with these values, 91 with those; bench slam's LOST events fell by 40 % over 18 seeds
  // (README, "Guided matching, measured").
  bool guided_matching = true;
  double guided_radius = 6.0;
  double guided_ratio = 0.9;     // Lowe's ratio for guided matches (1 = none)
  int guided_max_distance = 100;
  // Lost frames with enough features after which tracking re-anchors on the odometry pose with
  // a new keyframe and an odometry edge (ORB-SLAM2 would stay lost); 0 = never.
  int reanchor_after_frames = 50;
  // Loop closure at each new keyframe: earlier keyframes (at least loop_min_gap keyframes
  // older) within loop_radius whose optical axes differ by at most loop_max_angle_deg are
  // matched; at least loop_min_inliers inliers add a loop-closure edge and the pose graph is
  // optimised (keyframe poses, and so the map points attached to them, move).
  bool loop_closure = true;
  int loop_min_gap = 10;
  // 3 m (1.5 m before): on the house the wider search found the closures that cut the ground
  // robots' ATE in exploration from 0.33 to 0.19 m (3 seeds; see the README)
  double loop_radius = 3.0;
  double loop_max_angle_deg = 60.0;
  int loop_min_inliers = 20;
  int loop_candidates = 3;
  // A loop-closure edge's information is its RANSAC information times this. Against the truth
  // (`bench slam` prints each edge type's mean squared normalised yaw error), loop closures
  // between keyframes up to 3 m and 60 deg apart err more than their inliers' residuals say,
  // and more so relative to the tracking edges (whose information comes the same way) on the
  // ground robots than on the UAV (experiment.loop_information_scale, uav_loop_information_scale;
  // see the README's Edge calibration).
  double loop_information_scale = 1.0;
  // Keyframes between two loop-closure attempts after a closure: on a revisit every new
  // keyframe would close a loop with the same place; one closure per pass is enough and each
  // costs a graph optimisation.
  int loop_min_spacing = 10;
  // When a frame fails against the reference keyframe, the previous frame (tracked OK against
  // it, so its pose and information are known) becomes a keyframe and the frame is tracked
  // against that: a turn of 14 deg per frame (the path follower's 1.2 rad/s at 5 Hz) can leave
  // the reference 29 deg behind, too far for the ORB matches, while the previous frame is one
  // frame's motion away. ORB-SLAM2 gets the same from its local map. After a relocalization the
  // relocalized frame is that candidate (the matched keyframe may barely overlap what follows).
  bool previous_frame_fallback = true;
  // Odometry fusion: a frame tracked OK is the information-weighted mean of its visual estimate
  // (the RANSAC information times visual_information_scale) and the odometry prediction (the
  // previous pose moved by the odometry increment, with the increment's information that the
  // caller passes to track()). Without that information the visual estimate stands alone; so
  // it does when the two differ by more than odom_fusion_gate in squared Mahalanobis distance
  // (over their summed covariances). The gate is off by default: gross disagreements already
  // fail the plausibility test (max_jump), and a chi-square gate needs calibrated informations.
  // With the RANSAC's, chi-square's 0.999 quantile for 6 degrees of freedom (22.46) dropped 2 %
  // of the ground robots' frames and 22 % of the UAV's on bench slam's tour and raised robot_1's
  // ATE from 0.11 to 0.37 m (the frames where the visual estimate is worst are the ones gated;
  // `bench slam --odom-fusion-gate 22.46`).
  bool odom_fusion = true;
  double visual_information_scale = 1.0;
  double odom_fusion_gate = std::numeric_limits<double>::infinity();
  // Level motion: the camera moves on a level base (a ground robot on a flat floor, a UAV whose
  // flight controller holds it level), so every camera pose is [Rz(yaw) base_R_camera, t] in
  // the z-up world: 4 degrees of freedom (x, y, z, yaw). Pose estimation is RANSAC's level fit
  // (RansacParams::level), fused poses are levelled again (the fusion's step is 6-dof), and a
  // first frame without odometry starts the world level at the camera (identity otherwise).
  // base_R_camera: the camera's rotation on the base (AgentSlam sets it from its mounting).
  // fixed_height (with level_motion): the camera also keeps its height, camera_height in the
  // world (a ground robot's mounting height above the floor, as AgentSlam sets it): 3 degrees of
  // freedom (x, y, yaw) in the fit, the fused pose and the pose graph.
  bool level_motion = false;
  Eigen::Matrix3d base_R_camera = Eigen::Matrix3d::Identity();
  bool fixed_height = false;
  double camera_height = 0.0;
  // Depth alignment of the frames ORB cannot track (acslam/slam/depth_icp.h): while Lost (and
  // on the frame that turns Lost), with odometry and its increment information, the frame's
  // depth cloud (RgbdFrame::cloud) is aligned to the previous frame's by point-to-plane ICP
  // with the odometry increment as the prior, instead of taking the odometry's pose as it is;
  // the re-anchor keyframe after reanchor_after_frames lost frames is placed there too.
  bool depth_icp = false;
  DepthIcpParams icp;
  // Loop closures refined by the depth (with depth_icp): each keyframe keeps its cloud
  // subsampled by loop_icp_subsample (every 8th pixel: 300 points, 7 KB), and a loop closure's
  // RANSAC estimate is the prior (its information) of a point-to-plane alignment of the two
  // keyframes' clouds; the edge is the fused estimate with the sum of the two informations.
  bool loop_icp = false;
  // ... and a closure whose clouds (each with at least min_correspondences valid points) the
  // alignment cannot bring within 10 cm and 2 deg of the RANSAC's estimate (too few
  // correspondences, or moved further) is refused as inconsistent with the depth: the next
  // candidate is tried
  bool loop_icp_verify = true;
  int loop_icp_subsample = 2;
  DepthIcpParams loop_icp_params = [] {
    DepthIcpParams p;
    p.max_distance = 0.10;
    p.min_correspondences = 50;
    return p;
  }();
};

struct Keyframe {
  int id = 0;
  double stamp = 0;
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
  RgbdFrame frame;
};

struct PoseGraphEdge {
  enum class Type { Tracking, Odometry, LoopClosure };
  int from = 0, to = 0;
  Type type = Type::Tracking;
  Eigen::Isometry3d from_T_to = Eigen::Isometry3d::Identity();
  Matrix6d information = Matrix6d::Identity();
};

struct TrackResult {
  SlamState state = SlamState::NotInitialized;
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
  int matches = 0;
  int inliers = 0;
  bool new_keyframe = false;  // at least one keyframe was added (two with the previous-frame fallback)
  bool relocalized = false;
  bool became_lost = false;
  bool loop_closed = false;
};

class Tracker {
 public:
  Tracker(const PinholeCamera& camera, const TrackerParams& params = {});

  // odom_T_camera: the camera pose from wheel odometry at this frame (nullptr: none, constant
  // position prior and no fallback). odom_increment_information: the information of the camera
  // motion since the previous frame's odometry, in the tangent of a right perturbation
  // [translation (m), rotation (rad)] (nullptr: no fusion).
  TrackResult track(const RgbdFrame& frame, const Eigen::Isometry3d* odom_T_camera,
                    const Matrix6d* odom_increment_information = nullptr);

  SlamState state() const { return state_; }
  const TrackerParams& params() const { return params_; }
  const Eigen::Isometry3d& pose() const { return world_T_camera_; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  int lostEvents() const { return lost_events_; }
  int relocalizations() const { return relocalizations_; }
  int loopClosures() const { return loop_closures_; }
  // frames fused with the odometry, and frames where the gate kept the visual estimate alone
  long fusedFrames() const { return fused_frames_; }
  long gatedFrames() const { return gated_frames_; }
  // Lost frames placed by the depth alignment (TrackerParams::depth_icp)
  long icpFrames() const { return icp_frames_; }
  // loop closures whose edge the depth refined (TrackerParams::loop_icp)
  int icpLoops() const { return icp_loops_; }
  // loop closures the depth refused (TrackerParams::loop_icp_verify)
  int loopsRejected() const { return loops_rejected_; }
  const PoseGraph& graph() const { return graph_; }

 private:
  TrackResult trackFrame(const RgbdFrame& frame, const Eigen::Isometry3d* odom_T_camera,
                         const Matrix6d* odom_increment_information);
  // Matches `frame` to keyframe k and estimates world_T_camera; ok with enough inliers.
  RigidEstimate estimateAgainst(const Keyframe& k, const RgbdFrame& frame, int* matches,
                                const Eigen::Isometry3d* predicted = nullptr) const;
  bool plausible(const Eigen::Isometry3d& est, const Eigen::Isometry3d& predicted) const;
  // The level pose of the same yaw and position (level_motion): [Rz(yaw) base_R_camera, t].
  Eigen::Isometry3d levelled(const Eigen::Isometry3d& T) const;
  void addKeyframe(const RgbdFrame& frame, const Eigen::Isometry3d& pose, PoseGraphEdge::Type type, const Matrix6d& info);
  // Tries to close a loop from the newest keyframe; true if the graph was optimised.
  bool closeLoop();

  PinholeCamera camera_;
  TrackerParams params_;
  SlamState state_ = SlamState::NotInitialized;
  Eigen::Isometry3d world_T_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_odom_ = Eigen::Isometry3d::Identity();
  bool have_odom_ = false;
  Eigen::Isometry3d pose_at_odom_ = Eigen::Isometry3d::Identity();  // world_T_camera_ of the last frame with odometry
  long fused_frames_ = 0, gated_frames_ = 0, icp_frames_ = 0;
  int icp_loops_ = 0, loops_rejected_ = 0;
  // the previous frame's depth cloud and pose (depth_icp)
  DepthCloud last_cloud_;
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
  std::vector<Keyframe> keyframes_;
  std::vector<PoseGraphEdge> edges_;
  int ref_ = -1;
  int lost_events_ = 0, relocalizations_ = 0, lost_frames_ = 0, loop_closures_ = 0;
  int last_loop_kf_ = -1000000;
  // the previous frame when it was tracked OK against the reference and did not become a keyframe
  bool have_previous_ = false;
  RgbdFrame previous_;
  Eigen::Isometry3d previous_pose_ = Eigen::Isometry3d::Identity();
  Matrix6d previous_info_ = Matrix6d::Identity();
  PoseGraph graph_;
};

}  // namespace acslam

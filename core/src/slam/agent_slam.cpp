#include "acslam/slam/agent_slam.h"

#include <chrono>
#include <algorithm>
#include <cmath>

namespace acslam {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Eigen::Isometry3d baseIsometry(const Pose2D& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.x, p.y, 0);
  T.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// the tracker's parameters with the camera's mounting on the base (TrackerParams::level_motion,
// fixed_height)
TrackerParams withMounting(TrackerParams p, const Eigen::Isometry3d& base_T_camera) {
  p.base_R_camera = base_T_camera.linear();
  p.camera_height = base_T_camera.translation().z();  // the world is the odometry frame, on the floor
  return p;
}
}  // namespace

AgentSlam::AgentSlam(const PinholeCamera& camera, const Eigen::Isometry3d& base_T_camera, const AgentSlamParams& params)
    : camera_(camera), base_T_camera_(base_T_camera), params_(params), orb_(params.orb),
      tracker_(camera, withMounting(params.tracker, base_T_camera)),
      mapper_(params.mapper) {}

void AgentSlam::insertKeyframe(const Keyframe& k, bool lazy) {
  std::vector<Eigen::Vector3d>& pts = insert_points_;  // reused: a rebuild inserts every keyframe
  pts.clear();
  if (params_.dense && static_cast<std::size_t>(k.id) < kf_depth_.size()) {
    const cv::Mat& d = kf_depth_[static_cast<std::size_t>(k.id)];
    for (int v = params_.dense_step / 2; v < d.rows; v += params_.dense_step)
      for (int u = params_.dense_step / 2; u < d.cols; u += params_.dense_step) {
        const float z = d.at<float>(v, u);
        if (z >= camera_.min_depth && z <= camera_.max_depth) pts.push_back(k.world_T_camera * camera_.backProject(u, v, z));
      }
  } else {
    for (const auto& p : k.frame.points)
      if (p.z() > 0.0) pts.push_back(k.world_T_camera * p);
  }
  mapper_.insert(pts, k.world_T_camera.translation(), lazy);
  if (inserted_at_.size() <= static_cast<std::size_t>(k.id)) inserted_at_.resize(static_cast<std::size_t>(k.id) + 1);
  inserted_at_[static_cast<std::size_t>(k.id)] = k.world_T_camera.translation();
}

Matrix6d odometryIncrementInformation(const Pose2D& from, const Pose2D& to, const Eigen::Isometry3d& base_T_camera,
                                      const AgentSlamParams::OdometryNoiseModel& n) {
  // the increment in the earlier base frame
  const double c = std::cos(from.yaw), s = std::sin(from.yaw);
  const double dx = c * (to.x - from.x) + s * (to.y - from.y), dy = -s * (to.x - from.x) + c * (to.y - from.y);
  const double dyaw = std::remainder(to.yaw - from.yaw, 2 * M_PI);
  Eigen::Matrix<double, 6, 1> sd;
  sd << std::max(n.min_m, n.per_m * std::sqrt(std::fabs(dx))), std::max(n.min_m, n.per_m * std::sqrt(std::fabs(dy))),
      n.planar_m, n.planar_rad, n.planar_rad, std::max(n.min_rad, n.per_rad * std::sqrt(std::fabs(dyaw)));
  Matrix6d cov_base = sd.cwiseProduct(sd).asDiagonal();
  // the sigmas are along the earlier base's axes; a right perturbation of the increment is in
  // the later base's: rotate the planar translation block by -dyaw
  const Eigen::Matrix2d Rz = Eigen::Rotation2Dd(dyaw).toRotationMatrix();
  cov_base.topLeftCorner<2, 2>() = Rz.transpose() * cov_base.topLeftCorner<2, 2>() * Rz;
  // base perturbation e -> camera perturbation Ad(base_T_camera^-1) e
  const Eigen::Isometry3d X = base_T_camera.inverse();
  const Eigen::Matrix3d R = X.linear();
  const Eigen::Vector3d t = X.translation();
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = tx * R;
  A.bottomRightCorner<3, 3>() = R;
  const Matrix6d cov_cam = A * cov_base * A.transpose();
  return cov_cam.inverse();
}

TrackResult AgentSlam::process(const cv::Mat& gray, const cv::Mat& depth, double stamp, const Pose2D* odom_base) {
  auto t0 = Clock::now();
  RgbdFrame f = orb_.extract(gray, depth, camera_, stamp);
  const DepthIcpParams& icp = params_.tracker.icp;
  if (params_.tracker.depth_icp) f.cloud = buildDepthCloud(depth, camera_, icp.cloud_step, icp.depth_noise);
  Eigen::Isometry3d odom_T_cam;
  Matrix6d odom_info;
  const bool have_info = odom_base && have_last_odom_;
  if (odom_base) {
    odom_T_cam = baseIsometry(*odom_base) * base_T_camera_;
    if (have_info) odom_info = odometryIncrementInformation(last_odom_base_, *odom_base, base_T_camera_, params_.odometry);
    last_odom_base_ = *odom_base;
    have_last_odom_ = true;
  }  // (a frame without odometry keeps the last reading: the next increment spans both frames, as the tracker's)
  const TrackResult r = tracker_.track(f, odom_base ? &odom_T_cam : nullptr, have_info ? &odom_info : nullptr);
  timing_.tracking_s += since(t0);
  ++timing_.frames;
  const auto& kfs = tracker_.keyframes();
  if (r.new_keyframe) {
    t0 = Clock::now();
    // one new keyframe, or two when the tracker's previous-frame fallback made the previous
    // frame a keyframe before this one
    const std::size_t first_new = kf_depth_count_;
    if (params_.dense)
      for (std::size_t i = first_new; i < kfs.size(); ++i)
        kf_depth_.push_back(kfs[i].stamp == stamp ? depth.clone() : previous_depth_.clone());
    timing_.keyframes += static_cast<long>(kfs.size() - first_new);
    kf_depth_count_ = kfs.size();
    if (r.loop_closed) {
      double shift = 0.0;
      for (std::size_t i = 0; i < inserted_at_.size() && i < kfs.size(); ++i)
        shift = std::max(shift, (kfs[i].world_T_camera.translation() - inserted_at_[i]).norm());
      rebuild_pending_ |= shift >= params_.rebuild_min_shift;
    }
    if (rebuild_pending_ && stamp - last_rebuild_ >= params_.rebuild_min_interval) {
      const auto t_rebuild = Clock::now();
      mapper_.clear();
      for (const Keyframe& k : tracker_.keyframes()) insertKeyframe(k, true);
      mapper_.finishBatch();
      timing_.rebuild_s += since(t_rebuild);
      ++timing_.rebuilds;
      rebuild_pending_ = false;
      last_rebuild_ = stamp;
    } else {
      for (std::size_t i = first_new; i < kfs.size(); ++i) insertKeyframe(kfs[i]);
    }
    timing_.mapping_s += since(t0);
  }
  if (params_.dense) previous_depth_ = depth.clone();
  return r;
}

std::size_t AgentSlam::updateGrid() {
  const auto t0 = Clock::now();
  const std::size_t n = mapper_.updateGrid();
  timing_.projection_s += since(t0);
  ++timing_.projections;
  return n;
}

Pose2D AgentSlam::baseOf(const Eigen::Isometry3d& world_T_camera) const {
  const Eigen::Isometry3d b = world_T_camera * base_T_camera_.inverse();
  const Eigen::Vector3d x = b.linear().col(0);
  return {b.translation().x(), b.translation().y(), std::atan2(x.y(), x.x())};
}

Pose2D AgentSlam::basePose() const { return baseOf(tracker_.pose()); }

std::vector<std::pair<double, Pose2D>> AgentSlam::keyframeBasePoses() const {
  std::vector<std::pair<double, Pose2D>> out;
  out.reserve(tracker_.keyframes().size());
  for (const Keyframe& k : tracker_.keyframes()) out.push_back({k.stamp, baseOf(k.world_T_camera)});
  return out;
}

double AgentSlam::dOptimality() const {
  // An eigen decomposition per edge: the tracker only appends edges and never changes an
  // edge's information, so each edge's value is computed once (callers ask at every control
  // step, and every keyframe adds an edge). The mean sums them in edge order, as
  // meanEdgeDOptimality does.
  const auto& edges = tracker_.edges();
  if (edges.size() == edge_dopt_.size()) return dopt_;
  for (std::size_t i = edge_dopt_.size(); i < edges.size(); ++i)
    edge_dopt_.push_back(edgeDOptimalityFromInformation(edges[i].information));
  double s = 0.0;
  for (double d : edge_dopt_) s += d;
  dopt_ = s / static_cast<double>(edge_dopt_.size());
  return dopt_;
}

Matrix6d AgentSlam::latestCovariance() const {
  const int n = static_cast<int>(tracker_.graph().nodeCount());
  return n > 1 ? tracker_.graph().marginalCovariance(n - 1) : Matrix6d::Zero();
}

const PoseGraphView& AgentSlam::graphView() const {
  const auto& kfs = tracker_.keyframes();
  if (kfs.size() == view_keyframes_ && tracker_.loopClosures() == view_loops_) return view_;
  // The tracker only appends keyframes, and a keyframe's points never change in its camera
  // frame; only a loop closure moves keyframes already in the view. Their nodes and points are
  // then rewritten in place, in the order they were added, and the new keyframes appended: the
  // view a full rebuild would give, without freeing and allocating every point again.
  if (kfs.size() < view_keyframes_) {
    view_.nodes.clear();
    view_.points.clear();
    view_keyframes_ = 0;
  }
  if (tracker_.loopClosures() != view_loops_) {
    std::size_t p = 0;
    for (std::size_t i = 0; i < view_keyframes_; ++i) {
      const Keyframe& k = kfs[i];
      view_.nodes[i].pose = k.world_T_camera.matrix();
      for (std::size_t j = 0; j < k.frame.points.size(); ++j)
        if (k.frame.hasDepth(j)) view_.points[p++].position = k.world_T_camera * k.frame.points[j];
    }
  }
  for (std::size_t i = view_keyframes_; i < kfs.size(); ++i) {
    const Keyframe& k = kfs[i];
    view_.nodes.push_back({k.id, k.world_T_camera.matrix()});
    for (std::size_t j = 0; j < k.frame.points.size(); ++j) {
      if (!k.frame.hasDepth(j)) continue;
      PoseGraphView::MapPoint p;
      p.position = k.world_T_camera * k.frame.points[j];
      p.observed_by = {k.id};
      view_.points.push_back(std::move(p));
    }
  }
  view_keyframes_ = kfs.size();
  view_loops_ = tracker_.loopClosures();
  view_.edges.clear();
  for (const auto& e : tracker_.edges())
    view_.edges.push_back({e.from, e.to, e.type == PoseGraphEdge::Type::LoopClosure, e.information});
  return view_;
}

}  // namespace acslam

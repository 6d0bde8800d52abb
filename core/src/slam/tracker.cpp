#include "acslam/slam/tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace acslam {
namespace {

double angleOf(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

}  // namespace

Tracker::Tracker(const PinholeCamera& camera, const TrackerParams& params) : camera_(camera), params_(params) {
  if (params_.level_motion) {
    world_T_camera_.linear() = params_.base_R_camera;
    if (params_.fixed_height) world_T_camera_.translation().z() = params_.camera_height;
    // the world's z in the camera frame
    graph_.setLevelAxis(params_.base_R_camera.row(2).transpose(), params_.fixed_height);
  }
}

Eigen::Isometry3d Tracker::levelled(const Eigen::Isometry3d& T) const {
  const Eigen::Matrix3d R = T.linear() * params_.base_R_camera.transpose();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(std::atan2(R(1, 0), R(0, 0)), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                 params_.base_R_camera;
  out.translation() = T.translation();
  if (params_.fixed_height) out.translation().z() = params_.camera_height;
  return out;
}

RigidEstimate Tracker::estimateAgainst(const Keyframe& k, const RgbdFrame& frame, int* matches,
                                       const Eigen::Isometry3d* predicted) const {
  std::vector<std::pair<int, int>> pairs;
  if (predicted && params_.guided_matching) {
    // where the keyframe's points should appear in the current image
    const std::vector<cv::Point2f> proj =
        predictPixels(k.frame, predicted->inverse() * k.world_T_camera, camera_, params_.guided_radius);
    pairs = matchOrbGuided(k.frame.descriptors, proj, frame.descriptors, frame.keypoints, params_.guided_radius,
                           params_.guided_ratio, params_.guided_max_distance);
    if (static_cast<int>(pairs.size()) < 2 * params_.min_inliers) pairs.clear();
  }
  if (pairs.empty()) pairs = matchOrb(k.frame.descriptors, frame.descriptors, params_.match_ratio, params_.match_max_distance);
  RansacParams rp = params_.ransac;
  rp.min_inliers = params_.min_inliers;
  rp.level = params_.level_motion;
  rp.level_R_src = params_.base_R_camera;
  if (params_.level_motion && params_.fixed_height) rp.level_z = params_.camera_height;
  // depth-scaled thresholds (RansacParams::depth_noise > 0): one per pair, from both depths
  const bool scaled = rp.depth_noise > 0.0;
  auto s2 = [&](double z) { return std::pow(rp.depth_noise * z * z, 2) + 2.0 * std::pow(rp.pixel_sigma * z, 2); };
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<double> thr2;
  for (const auto& [ik, ic] : pairs) {
    if (!k.frame.hasDepth(static_cast<std::size_t>(ik)) || !frame.hasDepth(static_cast<std::size_t>(ic))) continue;
    const Eigen::Vector3d& pc = frame.points[static_cast<std::size_t>(ic)];
    const Eigen::Vector3d& pk = k.frame.points[static_cast<std::size_t>(ik)];
    src.push_back(pc);
    dst.push_back(k.world_T_camera * pk);
    if (scaled) {
      const double t = std::max(rp.inlier_threshold, rp.sigma_multiple * std::sqrt(s2(pc.z()) + s2(pk.z())));
      thr2.push_back(t * t);
    }
  }
  if (matches) *matches = static_cast<int>(src.size());
  return scaled ? estimateRigidRansac(src, dst, rp, thr2) : estimateRigidRansac(src, dst, rp);
}

bool Tracker::plausible(const Eigen::Isometry3d& est, const Eigen::Isometry3d& predicted) const {
  const Eigen::Isometry3d d = predicted.inverse() * est;
  return d.translation().norm() <= params_.max_jump && angleOf(d.linear()) * 180.0 / M_PI <= params_.max_jump_deg;
}

void Tracker::addKeyframe(const RgbdFrame& frame, const Eigen::Isometry3d& pose, PoseGraphEdge::Type type,
                          const Matrix6d& info) {
  Keyframe k;
  k.id = static_cast<int>(keyframes_.size());
  k.stamp = frame.stamp;
  k.world_T_camera = pose;
  k.frame = frame;
  // the latest frame's cloud is kept apart; a keyframe keeps a subsampled one for loop closures
  k.frame.cloud = params_.loop_icp ? subsampleCloud(frame.cloud, params_.loop_icp_subsample) : DepthCloud{};
  if (ref_ >= 0) {
    PoseGraphEdge e;
    e.from = keyframes_[static_cast<std::size_t>(ref_)].id;
    e.to = k.id;
    e.type = type;
    e.from_T_to = keyframes_[static_cast<std::size_t>(ref_)].world_T_camera.inverse() * pose;
    e.information = info;
    edges_.push_back(e);
  }
  graph_.addNode(pose);
  if (!edges_.empty() && edges_.back().to == k.id) {
    const PoseGraphEdge& e = edges_.back();
    graph_.addEdge({e.from, e.to, e.from_T_to, e.information, false});
  }
  keyframes_.push_back(std::move(k));
  ref_ = static_cast<int>(keyframes_.size()) - 1;
}

bool Tracker::closeLoop() {
  if (!params_.loop_closure || keyframes_.size() < 2) return false;
  const Keyframe& cur = keyframes_.back();
  if (cur.id - last_loop_kf_ < params_.loop_min_spacing) return false;
  const Eigen::Vector3d axis = cur.world_T_camera.linear().col(2);
  std::vector<std::pair<double, int>> cand;
  for (const Keyframe& k : keyframes_) {
    if (k.id > cur.id - params_.loop_min_gap) break;
    const double d = (k.world_T_camera.translation() - cur.world_T_camera.translation()).norm();
    const double ang = std::acos(std::clamp(axis.dot(k.world_T_camera.linear().col(2)), -1.0, 1.0)) * 180.0 / M_PI;
    if (d <= params_.loop_radius && ang <= params_.loop_max_angle_deg) cand.emplace_back(d, k.id);
  }
  std::sort(cand.begin(), cand.end());
  if (static_cast<int>(cand.size()) > params_.loop_candidates) cand.resize(static_cast<std::size_t>(params_.loop_candidates));
  for (const auto& [d, id] : cand) {
    const Keyframe& old = keyframes_[static_cast<std::size_t>(id)];
    int m = 0;
    const RigidEstimate e = estimateAgainst(old, cur.frame, &m);
    if (!e.ok || static_cast<int>(e.inliers.size()) < params_.loop_min_inliers) continue;
    // e.T: the current keyframe's pose as the old keyframe's map sees it
    PoseGraphEdge edge;
    edge.from = old.id;
    edge.to = cur.id;
    edge.type = PoseGraphEdge::Type::LoopClosure;
    edge.from_T_to = old.world_T_camera.inverse() * e.T;
    edge.information = params_.loop_information_scale * e.information;
    if (params_.loop_icp && !old.frame.cloud.empty() && !cur.frame.cloud.empty()) {
      const DepthIcpResult ir =
          alignDepthIcp(cur.frame.cloud, old.frame.cloud, camera_, edge.from_T_to, edge.information, params_.loop_icp_params);
      bool agrees = false;
      if (ir.ok) {
        const Eigen::Isometry3d d = edge.from_T_to.inverse() * ir.dst_T_src;
        if (d.translation().norm() <= 0.10 && angleOf(d.linear()) <= 2.0 * M_PI / 180) {
          agrees = true;
          edge.from_T_to = ir.dst_T_src;
          if (params_.level_motion) edge.from_T_to = old.world_T_camera.inverse() * levelled(old.world_T_camera * ir.dst_T_src);
          edge.information += ir.information;
          ++icp_loops_;
        }
      }
      // (only where both clouds could have matched: a keyframe without depth is not evidence)
      const int enough_points = params_.loop_icp_params.min_correspondences;
      if (!agrees && params_.loop_icp_verify && old.frame.cloud.validCount() >= enough_points &&
          cur.frame.cloud.validCount() >= enough_points) {
        ++loops_rejected_;
        continue;
      }
    }
    edges_.push_back(edge);
    graph_.addEdge({edge.from, edge.to, edge.from_T_to, edge.information, true});
    graph_.optimize(20);
    for (std::size_t i = 0; i < keyframes_.size(); ++i) keyframes_[i].world_T_camera = graph_.nodes()[i];
    ++loop_closures_;
    last_loop_kf_ = cur.id;
    return true;
  }
  return false;
}

TrackResult Tracker::track(const RgbdFrame& frame, const Eigen::Isometry3d* odom, const Matrix6d* odom_info) {
  TrackResult r = trackFrame(frame, odom, odom_info);
  if (params_.depth_icp) {
    last_cloud_ = frame.cloud;
    last_pose_ = world_T_camera_;
  }
  return r;
}

TrackResult Tracker::trackFrame(const RgbdFrame& frame, const Eigen::Isometry3d* odom, const Matrix6d* odom_info) {
  TrackResult r;
  // Prediction from odometry (or constant position).
  Eigen::Isometry3d predicted = world_T_camera_;
  // The odometry increment runs from the last frame that had odometry: the prediction starts
  // from that frame's pose (after a frame without odometry, not from the newer pose, whose
  // motion the increment already holds), and the caller's increment information spans the same.
  const bool fuse = params_.odom_fusion && odom && odom_info && have_odom_;
  if (odom) {
    if (have_odom_) predicted = pose_at_odom_ * (last_odom_.inverse() * *odom);
    else predicted = *odom;  // the world frame is the odometry frame
    last_odom_ = *odom;
    have_odom_ = true;
  }
  const int enough = 2 * params_.min_inliers;

  if (state_ == SlamState::NotInitialized) {
    world_T_camera_ = predicted;
    if (frame.validPoints() >= enough) {
      addKeyframe(frame, predicted, PoseGraphEdge::Type::Tracking, Matrix6d::Identity());
      state_ = SlamState::Ok;
      r.new_keyframe = true;
    }
    r.state = state_;
    r.world_T_camera = world_T_camera_;
    if (odom) pose_at_odom_ = world_T_camera_;
    return r;
  }

  if (state_ == SlamState::Ok) {
    RigidEstimate est = estimateAgainst(keyframes_[static_cast<std::size_t>(ref_)], frame, &r.matches, &predicted);
    bool good = est.ok && (!odom || plausible(est.T, predicted));
    if (!good && params_.previous_frame_fallback && have_previous_) {
      // the previous frame becomes the reference (its edge from the old reference is its own
      // estimate) and the frame is tracked against it
      addKeyframe(previous_, previous_pose_, PoseGraphEdge::Type::Tracking, previous_info_);
      r.new_keyframe = true;
      have_previous_ = false;
      int m = 0;
      RigidEstimate e2 = estimateAgainst(keyframes_.back(), frame, &m, &predicted);
      if (e2.ok && (!odom || plausible(e2.T, predicted))) {
        est = std::move(e2);
        r.matches = m;
        good = true;
      }
    }
    r.inliers = static_cast<int>(est.inliers.size());
    if (good && fuse) {
      // information-weighted mean on the tangent at the visual estimate, unless the two
      // disagree beyond their uncertainties (squared Mahalanobis distance of the difference
      // above odom_fusion_gate: wheel slip, a bump, a wrong match), when the visual estimate
      // stands alone
      const Matrix6d Lv = params_.visual_information_scale * est.information;
      const Eigen::Matrix<double, 6, 1> toward = PoseGraph::edgeError(est.T, predicted, Eigen::Isometry3d::Identity());
      const Eigen::LDLT<Matrix6d> L(Lv + *odom_info);
      const Eigen::Matrix<double, 6, 1> step = L.solve(*odom_info * toward);
      // (Sv + So)^-1 = Lo (Lv + Lo)^-1 Lv
      const double d2 = toward.dot(*odom_info * L.solve(Lv * toward));
      if (step.allFinite() && std::isfinite(d2) && d2 <= params_.odom_fusion_gate) {
        est.T = PoseGraph::retract(est.T, step);
        if (params_.level_motion) est.T = levelled(est.T);
        ++fused_frames_;
      } else {
        ++gated_frames_;
      }
    }
    if (good) {
      const Keyframe& ref = keyframes_[static_cast<std::size_t>(ref_)];
      world_T_camera_ = est.T;
      const Eigen::Isometry3d d = ref.world_T_camera.inverse() * est.T;
      const bool moved = d.translation().norm() > params_.kf_translation ||
                         angleOf(d.linear()) * 180.0 / M_PI > params_.kf_rotation_deg;
      if ((moved || r.inliers < enough) && frame.validPoints() >= enough) {
        addKeyframe(frame, est.T, PoseGraphEdge::Type::Tracking, est.information);
        r.new_keyframe = true;
        have_previous_ = false;
        if (closeLoop()) {
          world_T_camera_ = keyframes_.back().world_T_camera;
          r.loop_closed = true;
        }
      } else if (params_.previous_frame_fallback && frame.validPoints() >= enough) {
        previous_ = frame;
        previous_pose_ = est.T;
        previous_info_ = est.information;
        have_previous_ = true;
      } else {
        have_previous_ = false;
      }
      r.state = state_;
      r.world_T_camera = world_T_camera_;
      if (odom) pose_at_odom_ = world_T_camera_;
      return r;
    }
    have_previous_ = false;
    state_ = SlamState::Lost;
    ++lost_events_;
    lost_frames_ = 0;
    r.became_lost = true;
  }

  // Lost: relocalize against the keyframes nearest the predicted pose (every reloc_every-th
  // frame: brute-force matching against several keyframes is the costliest step).
  const bool try_reloc = r.became_lost || params_.reloc_every <= 1 || lost_frames_ % params_.reloc_every == 0;
  std::vector<int> order(try_reloc ? keyframes_.size() : 0);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return (keyframes_[static_cast<std::size_t>(a)].world_T_camera.translation() - predicted.translation()).norm() <
           (keyframes_[static_cast<std::size_t>(b)].world_T_camera.translation() - predicted.translation()).norm();
  });
  if (static_cast<int>(order.size()) > params_.reloc_candidates) order.resize(static_cast<std::size_t>(params_.reloc_candidates));
  RigidEstimate best;
  int best_k = -1;
  for (int k : order) {
    int m = 0;
    RigidEstimate e = estimateAgainst(keyframes_[static_cast<std::size_t>(k)], frame, &m);
    if (e.ok && static_cast<int>(e.inliers.size()) >= params_.reloc_min_inliers &&
        e.inliers.size() > best.inliers.size()) {
      best = e;
      best_k = k;
      r.matches = m;
    }
  }
  if (best_k >= 0) {
    state_ = SlamState::Ok;
    ref_ = best_k;
    world_T_camera_ = best.T;
    // the matched keyframe may be a metre away and barely overlap the next frames: this frame
    // is the previous-frame fallback's candidate
    if (params_.previous_frame_fallback && frame.validPoints() >= enough) {
      previous_ = frame;
      previous_pose_ = best.T;
      previous_info_ = best.information;
      have_previous_ = true;
    }
    ++relocalizations_;
    r.relocalized = true;
    r.inliers = static_cast<int>(best.inliers.size());
  } else {
    // odometry fallback, aligned by the depth if it can
    Eigen::Isometry3d fallback = predicted;
    if (params_.depth_icp && fuse && !last_cloud_.empty() && !frame.cloud.empty()) {
      const DepthIcpResult ir =
          alignDepthIcp(frame.cloud, last_cloud_, camera_, last_pose_.inverse() * predicted, *odom_info, params_.icp);
      if (ir.ok) {
        Eigen::Isometry3d T = last_pose_ * ir.dst_T_src;
        if (params_.level_motion) T = levelled(T);
        if (plausible(T, predicted)) {
          fallback = T;
          ++icp_frames_;
        }
      }
    }
    world_T_camera_ = fallback;
    ++lost_frames_;
    if (params_.reanchor_after_frames > 0 && odom && lost_frames_ >= params_.reanchor_after_frames &&
        frame.validPoints() >= enough) {
      // Odometry edge: about 5 cm and 3 deg standard deviation.
      Matrix6d info = Matrix6d::Zero();
      info.diagonal() << 400, 400, 400, 365, 365, 365;
      addKeyframe(frame, fallback, PoseGraphEdge::Type::Odometry, info);
      state_ = SlamState::Ok;
      r.new_keyframe = true;
    }
  }
  r.state = state_;
  r.world_T_camera = world_T_camera_;
  if (odom) pose_at_odom_ = world_T_camera_;
  return r;
}

}  // namespace acslam

#include "acslam/slam/pose_estimation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/SVD>

namespace acslam {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// thr2: the squared threshold, or per_pair[i] for pair i when per_pair is given
std::vector<int> inliersOf(const Eigen::Isometry3d& T, const std::vector<Eigen::Vector3d>& src,
                           const std::vector<Eigen::Vector3d>& dst, double thr2, const double* per_pair) {
  std::vector<int> in;
  for (std::size_t i = 0; i < src.size(); ++i)
    if ((T * src[i] - dst[i]).squaredNorm() <= (per_pair ? per_pair[i] : thr2)) in.push_back(static_cast<int>(i));
  return in;
}

int countInliers(const Eigen::Isometry3d& T, const std::vector<Eigen::Vector3d>& src,
                 const std::vector<Eigen::Vector3d>& dst, double thr2, const double* per_pair) {
  int n = 0;
  for (std::size_t i = 0; i < src.size(); ++i)
    if ((T * src[i] - dst[i]).squaredNorm() <= (per_pair ? per_pair[i] : thr2)) ++n;
  return n;
}

RigidEstimate ransac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                     const RansacParams& p, const double* per_pair);

// Kabsch over n pairs given by index (idx = nullptr: 0 .. n-1), so that RANSAC's minimal
// samples need no copies.
bool kabschOf(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, const int* idx,
              std::size_t n, Eigen::Isometry3d* T) {
  if (n < 3) return false;
  auto at = [idx](std::size_t i) { return idx ? static_cast<std::size_t>(idx[i]) : i; };
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    ms += src[at(i)];
    md += dst[at(i)];
  }
  ms /= static_cast<double>(n);
  md /= static_cast<double>(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) H += (src[at(i)] - ms) * (dst[at(i)] - md).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // degenerate (collinear or coincident) samples have two tiny singular values
  if (svd.singularValues()(1) < 1e-9 * std::max(1.0, svd.singularValues()(0))) return false;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  T->setIdentity();
  T->linear() = R;
  T->translation() = md - R * ms;
  return true;
}

}  // namespace

bool kabsch(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, Eigen::Isometry3d* T) {
  if (dst.size() != src.size()) return false;
  return kabschOf(src, dst, nullptr, src.size(), T);
}

RigidEstimate estimateRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                  const RansacParams& p) {
  return ransac(src, dst, p, nullptr);
}

RigidEstimate estimateRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                  const RansacParams& p, const std::vector<double>& thr2) {
  if (thr2.size() != src.size()) return {};
  return ransac(src, dst, p, thr2.data());
}

namespace {
RigidEstimate ransac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                     const RansacParams& p, const double* per_pair) {
  RigidEstimate best;
  const int n = static_cast<int>(src.size());
  if (n < 3 || static_cast<int>(dst.size()) != n) return best;
  const double thr2 = p.inlier_threshold * p.inlier_threshold;
  std::mt19937_64 rng(p.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int> best_in;
  Eigen::Isometry3d best_T = Eigen::Isometry3d::Identity();
  // Adaptive number of iterations: stop once a sample of 3 inliers has been drawn with 99 %
  // probability for the best inlier ratio so far (at most p.iterations).
  int needed = p.iterations;
  for (int it = 0; it < needed; ++it) {
    const int a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    Eigen::Isometry3d T;
    const int sample[3] = {a, b, c};
    if (!kabschOf(src, dst, sample, 3, &T)) continue;
    // the sample itself must be consistent (rigid distances); the inliers are listed only
    // for a new best
    if (countInliers(T, src, dst, thr2, per_pair) > static_cast<int>(best_in.size())) {
      best_in = inliersOf(T, src, dst, thr2, per_pair);
      best_T = T;
      const double w = static_cast<double>(best_in.size()) / n;
      const double miss = 1.0 - w * w * w;
      if (miss <= 1e-9) break;
      needed = std::min(p.iterations, static_cast<int>(std::ceil(std::log(0.01) / std::log(miss))) + 1);
    }
  }
  if (static_cast<int>(best_in.size()) < std::max(3, p.min_inliers)) {
    best.inliers = best_in;
    return best;
  }
  // Refinement: re-fit on the inliers and re-select, a few times.
  for (int r = 0; r < 3; ++r) {
    Eigen::Isometry3d T;
    if (!kabschOf(src, dst, best_in.data(), best_in.size(), &T)) break;
    std::vector<int> in = inliersOf(T, src, dst, thr2, per_pair);
    best_T = T;
    if (in.size() == best_in.size()) {
      best_in = std::move(in);
      break;
    }
    best_in = std::move(in);
  }
  if (static_cast<int>(best_in.size()) < std::max(3, p.min_inliers)) {
    best.inliers = best_in;
    return best;
  }
  best.ok = true;
  best.T = best_T;
  best.inliers = best_in;
  double ss = 0.0;
  for (int i : best_in) ss += (best_T * src[static_cast<std::size_t>(i)] - dst[static_cast<std::size_t>(i)]).squaredNorm();
  best.rmse = std::sqrt(ss / best_in.size());
  const double sigma2 = std::max(ss / (3.0 * best_in.size()), 0.005 * 0.005);
  Matrix6d H = Matrix6d::Zero();
  for (int i : best_in) {
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = Eigen::Matrix3d::Identity();
    J.rightCols<3>() = -skew(src[static_cast<std::size_t>(i)]);
    H += J.transpose() * J;
  }
  best.information = H / sigma2;
  return best;
}
}  // namespace

}  // namespace acslam

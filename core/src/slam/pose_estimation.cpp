#include "acslam/slam/pose_estimation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "acslam/slam/svd3.h"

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
                     const RansacParams& p, const double* per_pair, int batch);

// Kabsch over n pairs given by index (idx = nullptr: 0 .. n-1), so that RANSAC's minimal
// samples need no copies: the means and the correlation H, then from H's SVD the rotation.
struct KabschSetup {
  Eigen::Vector3d ms, md;
  Eigen::Matrix3d H;
};

void kabschSetup(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, const int* idx,
                 std::size_t n, KabschSetup* k) {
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
  k->ms = ms;
  k->md = md;
  k->H = H;
}

bool kabschFinish(const KabschSetup& k, const Svd3& svd, Eigen::Isometry3d* T) {
  // degenerate (collinear or coincident) samples have two tiny singular values
  if (svd.sv(1) < 1e-9 * std::max(1.0, svd.sv(0))) return false;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.V * svd.U.transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.V * D * svd.U.transpose();
  T->setIdentity();
  T->linear() = R;
  T->translation() = k.md - R * k.ms;
  return true;
}

bool kabschOf(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, const int* idx,
              std::size_t n, Eigen::Isometry3d* T) {
  if (n < 3) return false;
  KabschSetup k;
  kabschSetup(src, dst, idx, n, &k);
  Svd3 svd;
  jacobiSvd3Eigen(k.H, &svd);
  return kabschFinish(k, svd, T);
}

// The level fit over n pairs by index (idx = nullptr: 0 .. n-1): a = level_R_src src, then
// the yaw maximising sum (Rz a_i - ma) . (dst_i - md), atan2 of the horizontal cross terms, and
// t = md - Rz ma (its z replaced by level_z unless NaN). Degenerate when the horizontal spread
// of the pairs is nil.
bool levelOf(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, const int* idx,
             std::size_t n, const Eigen::Matrix3d& level_R_src, double level_z, Eigen::Isometry3d* T) {
  if (n < 2) return false;
  auto at = [idx](std::size_t i) { return idx ? static_cast<std::size_t>(idx[i]) : i; };
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    ma += level_R_src * src[at(i)];
    md += dst[at(i)];
  }
  ma /= static_cast<double>(n);
  md /= static_cast<double>(n);
  double c = 0.0, s = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = level_R_src * src[at(i)] - ma, b = dst[at(i)] - md;
    c += a.x() * b.x() + a.y() * b.y();
    s += a.x() * b.y() - a.y() * b.x();
    spread += a.x() * a.x() + a.y() * a.y();
  }
  if (spread < 1e-12 || std::hypot(c, s) < 1e-12) return false;
  const double yaw = std::atan2(s, c);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T->setIdentity();
  T->linear() = Rz * level_R_src;
  T->translation() = md - Rz * ma;
  if (!std::isnan(level_z)) T->translation().z() = level_z;
  return true;
}

// RANSAC's adaptive iteration count: enough for a minimal sample of `sample` inliers to have been
// drawn with 99 % probability at the best inlier ratio so far, at most max_iterations; 0 when
// every pair is an inlier (no further sample can do better).
int iterationsNeeded(int inliers, int n, int sample, int max_iterations) {
  const double w = static_cast<double>(inliers) / n;
  double all = 1.0;  // w^sample as w * w (* w): the products the loops computed before
  for (int k = 0; k < sample; ++k) all *= w;
  const double miss = 1.0 - all;
  if (miss <= 1e-9) return 0;
  return std::min(max_iterations, static_cast<int>(std::ceil(std::log(0.01) / std::log(miss))) + 1);
}

// The refinement (re-fit on the inliers and re-select, a few times), the RMSE and the
// information of a RANSAC's best hypothesis; refit(idx, n, &T) is the fit on n pairs by index.
template <class Refit>
RigidEstimate finishRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                           const RansacParams& p, const double* per_pair, std::vector<int> best_in,
                           Eigen::Isometry3d best_T, Refit refit);

}  // namespace

bool kabschLevel(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                 const Eigen::Matrix3d& level_R_src, Eigen::Isometry3d* T, double level_z) {
  if (dst.size() != src.size()) return false;
  return levelOf(src, dst, nullptr, src.size(), level_R_src, level_z, T);
}

bool kabsch(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst, Eigen::Isometry3d* T) {
  if (dst.size() != src.size()) return false;
  return kabschOf(src, dst, nullptr, src.size(), T);
}

RigidEstimate estimateRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                  const RansacParams& p) {
  return ransac(src, dst, p, nullptr, p.hypothesis_batch);
}

RigidEstimate estimateRigidRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                                  const RansacParams& p, const std::vector<double>& thr2) {
  if (thr2.size() != src.size()) return {};
  return ransac(src, dst, p, thr2.data(), p.hypothesis_batch);
}

namespace {
RigidEstimate ransac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                     const RansacParams& p, const double* per_pair, int batch) {
  batch = std::min(std::max(batch, 1), 4);
  RigidEstimate best;
  const int n = static_cast<int>(src.size());
  if (n < 3 || static_cast<int>(dst.size()) != n) return best;
  const double thr2 = p.inlier_threshold * p.inlier_threshold;
  std::mt19937_64 rng(p.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int> best_in;
  Eigen::Isometry3d best_T = Eigen::Isometry3d::Identity();
  if (p.level) {
    // RansacParams::level: minimal samples of 2 pairs, each fitted by levelOf, judged one at a
    // time; adaptive: stop once a sample of 2 inliers has been drawn with 99 % probability
    int needed = p.iterations;
    for (int it = 0; it < needed; ++it) {
      const int sample[2] = {pick(rng), pick(rng)};
      if (sample[0] == sample[1]) continue;
      Eigen::Isometry3d T;
      if (!levelOf(src, dst, sample, 2, p.level_R_src, p.level_z, &T)) continue;
      if (countInliers(T, src, dst, thr2, per_pair) > static_cast<int>(best_in.size())) {
        best_in = inliersOf(T, src, dst, thr2, per_pair);
        best_T = T;
        needed = iterationsNeeded(static_cast<int>(best_in.size()), n, 2, p.iterations);
        if (needed == 0) break;
      }
    }
    return finishRansac(src, dst, p, per_pair, std::move(best_in), best_T, [&](const int* idx, std::size_t m, Eigen::Isometry3d* T) {
      return levelOf(src, dst, idx, m, p.level_R_src, p.level_z, T);
    });
  }
  // Adaptive number of iterations: stop once a sample of 3 inliers has been drawn with 99 %
  // probability for the best inlier ratio so far (at most p.iterations). The hypotheses of up
  // to `batch` iterations are fitted together (their SVDs in one four-lane call) and then judged
  // in order, each as if alone: an iteration runs only while it < needed, and the samples drawn
  // for iterations that do not run are discarded (the generator is this call's own).
  int needed = p.iterations;
  int it = 0;
  bool done = false;
  while (!done && it < needed) {
    const int nb = std::min(batch, needed - it);
    int sample[4][3];
    bool skip[4];
    int lane[4];
    KabschSetup setup[4];
    Eigen::Matrix3d H[4];
    int lanes = 0;
    for (int j = 0; j < nb; ++j) {
      const int a = pick(rng), b = pick(rng), c = pick(rng);
      sample[j][0] = a;
      sample[j][1] = b;
      sample[j][2] = c;
      skip[j] = a == b || b == c || a == c;
      if (skip[j]) continue;
      kabschSetup(src, dst, sample[j], 3, &setup[j]);
      lane[j] = lanes;
      H[lanes++] = setup[j].H;
    }
    Svd3 svd[4];
    if (lanes > 0) jacobiSvd3(H, lanes, svd);
    for (int j = 0; j < nb; ++j) {
      if (it >= needed) {
        done = true;
        break;
      }
      ++it;
      if (skip[j]) continue;
      Eigen::Isometry3d T;
      if (!kabschFinish(setup[j], svd[lane[j]], &T)) continue;
      // the inliers are listed only for a new best
      if (countInliers(T, src, dst, thr2, per_pair) > static_cast<int>(best_in.size())) {
        best_in = inliersOf(T, src, dst, thr2, per_pair);
        best_T = T;
        needed = iterationsNeeded(static_cast<int>(best_in.size()), n, 3, p.iterations);
        if (needed == 0) {
          done = true;
          break;
        }
      }
    }
  }
  return finishRansac(src, dst, p, per_pair, std::move(best_in), best_T,
                      [&](const int* idx, std::size_t m, Eigen::Isometry3d* T) { return kabschOf(src, dst, idx, m, T); });
}

template <class Refit>
RigidEstimate finishRansac(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                           const RansacParams& p, const double* per_pair, std::vector<int> best_in,
                           Eigen::Isometry3d best_T, Refit refit) {
  RigidEstimate best;
  const double thr2 = p.inlier_threshold * p.inlier_threshold;
  if (static_cast<int>(best_in.size()) < std::max(3, p.min_inliers)) {
    best.inliers = best_in;
    return best;
  }
  // Refinement: re-fit on the inliers and re-select, a few times.
  for (int r = 0; r < 3; ++r) {
    Eigen::Isometry3d T;
    if (!refit(best_in.data(), best_in.size(), &T)) break;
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

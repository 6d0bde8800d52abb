#include "acslam/slam/depth_icp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "acslam/slam/pose_graph.h"
#include "acslam/slam/rgbd_frame.h"

namespace acslam {

int DepthCloud::validCount() const {
  int n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) n += valid(i);
  return n;
}

DepthCloud buildDepthCloud(const cv::Mat& depth, const PinholeCamera& camera, int step, double depth_noise) {
  if (step < 1) throw std::invalid_argument("buildDepthCloud: step must be >= 1, got " + std::to_string(step));
  if (depth.empty()) return {};
  if (depth.type() != CV_32FC1) throw std::invalid_argument("buildDepthCloud: depth must be CV_32FC1");
  DepthCloud c;
  c.step = step;
  c.cols = (depth.cols + step - 1) / step;
  c.rows = (depth.rows + step - 1) / step;
  const std::size_t n = static_cast<std::size_t>(c.cols) * static_cast<std::size_t>(c.rows);
  std::vector<Eigen::Vector3f> raw(n, Eigen::Vector3f::Zero());
  for (int r = 0; r < c.rows; ++r) {
    const float* row = depth.ptr<float>(r * step);
    for (int k = 0; k < c.cols; ++k) {
      const float z = row[k * step];
      if (!(z >= camera.min_depth && z <= camera.max_depth)) continue;
      raw[static_cast<std::size_t>(r * c.cols + k)] = camera.backProject(k * step, r * step, z).cast<float>();
    }
  }
  c.points.assign(n, Eigen::Vector3f::Zero());
  c.normals.assign(n, Eigen::Vector3f::Zero());
  auto at = [&](int r, int k) -> const Eigen::Vector3f& { return raw[static_cast<std::size_t>(r * c.cols + k)]; };
  for (int r = 1; r + 1 < c.rows; ++r) {
    for (int k = 1; k + 1 < c.cols; ++k) {
      const Eigen::Vector3f& p = at(r, k);
      if (p.z() <= 0) continue;
      // the 3 x 3 neighbourhood: all present and on this side of any depth edge (within 5 cm +
      // 10 % of the depth); the normal from its Sobel differences (each side's three points
      // summed: the depth noise averages)
      const float tol = 0.05f + 0.1f * p.z();
      bool ok = true;
      for (int dr = -1; dr <= 1 && ok; ++dr)
        for (int dk = -1; dk <= 1 && ok; ++dk) {
          const Eigen::Vector3f& q = at(r + dr, k + dk);
          ok = q.z() > 0 && std::fabs(q.z() - p.z()) <= tol;
        }
      if (!ok) continue;
      const Eigen::Vector3f gx = at(r - 1, k + 1) + 2 * at(r, k + 1) + at(r + 1, k + 1) - at(r - 1, k - 1) - 2 * at(r, k - 1) - at(r + 1, k - 1);
      const Eigen::Vector3f gy = at(r + 1, k - 1) + 2 * at(r + 1, k) + at(r + 1, k + 1) - at(r - 1, k - 1) - 2 * at(r - 1, k) - at(r - 1, k + 1);
      Eigen::Vector3f nrm = gx.cross(gy);
      const float len = nrm.norm();
      if (!(len > 0)) continue;
      nrm /= len;
      if (nrm.dot(p) > 0) nrm = -nrm;
      // across a crease (a wall meeting the floor) the neighbourhood spans two surfaces and
      // leaves the plane through the centre: no normal. The tolerance: 3 deg of the spacing,
      // plus three sigmas of two points' depth noise.
      const float noise = 3.0f * 1.4142f * static_cast<float>(depth_noise) * p.z() * p.z();
      for (int dr = -1; dr <= 1 && ok; ++dr)
        for (int dk = -1; dk <= 1 && ok; ++dk) {
          const Eigen::Vector3f v = at(r + dr, k + dk) - p;
          ok = std::fabs(nrm.dot(v)) <= 0.05f * v.norm() + noise;
        }
      if (!ok) continue;
      const std::size_t i = static_cast<std::size_t>(r * c.cols + k);
      c.points[i] = p;
      c.normals[i] = nrm;
    }
  }
  return c;
}

DepthCloud subsampleCloud(const DepthCloud& c, int factor) {
  if (factor < 1) throw std::invalid_argument("subsampleCloud: factor must be >= 1, got " + std::to_string(factor));
  if (c.empty()) return {};
  DepthCloud out;
  out.step = c.step * factor;
  out.cols = (c.cols + factor - 1) / factor;
  out.rows = (c.rows + factor - 1) / factor;
  out.points.reserve(static_cast<std::size_t>(out.cols) * static_cast<std::size_t>(out.rows));
  out.normals.reserve(out.points.capacity());
  for (int r = 0; r < c.rows; r += factor)
    for (int k = 0; k < c.cols; k += factor) {
      const std::size_t i = static_cast<std::size_t>(r * c.cols + k);
      out.points.push_back(c.points[i]);
      out.normals.push_back(c.normals[i]);
    }
  return out;
}

DepthIcpResult alignDepthIcp(const DepthCloud& src, const DepthCloud& dst, const PinholeCamera& camera,
                             const Eigen::Isometry3d& prior, const Matrix6d& prior_information,
                             const DepthIcpParams& params) {
  DepthIcpResult out;
  if (src.empty() || dst.empty() || dst.step < 1) return out;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Eigen::Isometry3d X = prior;
  const double max_d2 = params.max_distance * params.max_distance;
  Matrix6d H_geo = Matrix6d::Zero();
  int used = 0;
  double r2_sum = 0.0;
  for (int it = 0; it < params.iterations; ++it) {
    Matrix6d H = Matrix6d::Zero();
    Vec6 g = Vec6::Zero();
    Matrix6d Hn = Matrix6d::Zero();  // without the Huber weights: the information
    used = 0;
    r2_sum = 0.0;
    const Eigen::Matrix3d R = X.linear();
    for (std::size_t i = 0; i < src.points.size(); ++i) {
      if (!src.valid(i)) continue;
      const Eigen::Vector3d p = src.points[i].cast<double>();
      const Eigen::Vector3d x = X * p;
      if (x.z() <= 1e-6) continue;
      const int k = static_cast<int>(std::lround((camera.fx * x.x() / x.z() + camera.cx) / dst.step));
      const int r = static_cast<int>(std::lround((camera.fy * x.y() / x.z() + camera.cy) / dst.step));
      if (k < 0 || r < 0 || k >= dst.cols || r >= dst.rows) continue;
      const std::size_t j = static_cast<std::size_t>(r * dst.cols + k);
      if (!dst.valid(j)) continue;
      const Eigen::Vector3d q = dst.points[j].cast<double>();
      if ((x - q).squaredNorm() > max_d2) continue;
      const Eigen::Vector3d n = dst.normals[j].cast<double>();
      if (n.dot(R * src.normals[i].cast<double>()) < params.min_normal_cos) continue;  // another surface
      const double res = n.dot(x - q);
      const double s2 = params.sigma0 * params.sigma0 + std::pow(params.depth_noise * p.z() * p.z(), 2) +
                        std::pow(params.depth_noise * q.z() * q.z(), 2);
      const double s = std::sqrt(s2);
      Eigen::Matrix<double, 1, 6> J;
      const Eigen::RowVector3d nR = n.transpose() * R;
      J.head<3>() = nR;
      J.tail<3>() = p.cross(nR.transpose()).transpose();  // n^T R (-[p]x) = (p x R^T n)^T
      const double w_info = 1.0 / s2;
      const double a = std::fabs(res) / s;
      const double w = a <= params.huber ? w_info : w_info * params.huber / a;
      H.noalias() += w * J.transpose() * J;
      g.noalias() += w * J.transpose() * res;
      Hn.noalias() += w_info * J.transpose() * J;
      r2_sum += res * res;
      ++used;
    }
    if (used < params.min_correspondences) return out;
    H_geo = params.information_scale * Hn;
    const Vec6 rp = PoseGraph::edgeError(prior, X, Eigen::Isometry3d::Identity());
    const Matrix6d A = params.information_scale * H + prior_information;
    const Vec6 b = params.information_scale * g + prior_information * rp;
    const Vec6 delta = A.ldlt().solve(-b);
    if (!delta.allFinite()) return out;
    X = PoseGraph::retract(X, delta);
    if (delta.head<3>().norm() < 1e-5 && delta.tail<3>().norm() < 1e-6) break;
  }
  out.ok = true;
  out.dst_T_src = X;
  out.correspondences = used;
  out.rms = std::sqrt(r2_sum / std::max(1, used));
  out.information = H_geo;
  return out;
}

}  // namespace acslam

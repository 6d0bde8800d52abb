#include "acslam/slam/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "acslam/slam/block_cholesky.h"

namespace acslam {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat66 = Eigen::Matrix<double, 6, 6>;

// The increment retract() applies: T * increment(d).
Eigen::Isometry3d increment(const Vec6& d) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  const double a = d.tail<3>().norm();
  if (a > 1e-12) D.linear() = Eigen::AngleAxisd(a, d.tail<3>() / a).toRotationMatrix();
  D.translation() = d.head<3>();
  return D;
}

// edgeError of E = Z^-1 * Ti^-1 * Tj
Vec6 errorOf(const Eigen::Isometry3d& E) {
  const Eigen::AngleAxisd aa(E.linear());
  Vec6 e;
  e.head<3>() = E.translation();
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// The inverse right Jacobian of SO(3) at w: log(Exp(w) Exp(p)) = w + Jr^-1(w) p + O(p^2).
//   Jr^-1(w) = I + W / 2 + (1 / a^2 - sin(a) / (2 a (1 - cos(a)))) W^2,  W = [w]x, a = |w|,
// the coefficient written with sin / (1 - cos), finite up to a = pi, and by its series
// 1/12 + a^2/720 near 0.
Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& w) {
  const double a2 = w.squaredNorm();
  double c;
  if (a2 < 1e-8) {
    c = 1.0 / 12.0 + a2 / 720.0;
  } else {
    const double a = std::sqrt(a2);
    c = 1.0 / a2 - std::sin(a) / (2.0 * a * (1.0 - std::cos(a)));
  }
  const Eigen::Matrix3d W = skew(w);
  return Eigen::Matrix3d::Identity() + 0.5 * W + c * (W * W);
}

// The Gauss-Newton system over the free nodes (1..n-1) in 6x6 blocks, with its pattern (one
// block per node and per connected pair, the lower triangle) built once per optimisation: it
// depends only on the edges. Each linearisation adds the edges' blocks straight into it.
class System {
 public:
  System(std::size_t node_count, const std::vector<PoseGraph::Edge>& edges) {
    n_ = static_cast<int>(node_count) - 1;
    std::vector<std::pair<int, int>> blocks;
    blocks.reserve(static_cast<std::size_t>(n_) + edges.size());
    for (int k = 0; k < n_; ++k) blocks.emplace_back(k, k);
    for (const auto& e : edges) {
      const int a = e.from - 1, c = e.to - 1;
      if (a >= 0 && c >= 0 && a != c) blocks.emplace_back(std::max(a, c), std::min(a, c));
    }
    std::sort(blocks.begin() + n_, blocks.end());
    blocks.erase(std::unique(blocks.begin() + n_, blocks.end()), blocks.end());
    // per edge, its blocks: ii, jj, and the off-diagonal one
    edge_blocks_.reserve(edges.size());
    for (const auto& e : edges) {
      const int a = e.from - 1, c = e.to - 1;
      EdgeBlocks eb;
      eb.ii = a;
      eb.jj = c;
      // (an edge from a node to itself puts its cross terms on the node's own diagonal block)
      if (a >= 0 && c >= 0) {
        if (a == c) {
          eb.ij = a;
        } else {
          const auto key = std::make_pair(std::max(a, c), std::min(a, c));
          eb.ij = static_cast<int>(std::lower_bound(blocks.begin() + n_, blocks.end(), key) - blocks.begin());
        }
      }
      eb.from_is_row = a > c;
      eb.self = a == c;
      edge_blocks_.push_back(eb);
    }
    values_.assign(blocks.size(), Mat66::Zero());
    blocks_ = std::move(blocks);
  }

  // H and b at the current estimate; basis (level graphs): the increment coordinates are
  // basis * x, and x's tilt coordinates (3 and 4 of each node) are held at zero (their rows and
  // columns of H are the identity's, their entries of b zero)
  void linearize(const std::vector<Eigen::Isometry3d>& nodes, const std::vector<PoseGraph::Edge>& edges,
                 const Mat66* basis = nullptr, bool hold_height = false) {
    for (Mat66& v : values_) v.setZero();
    b_ = Eigen::VectorXd::Zero(6 * n_);
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const PoseGraph::Edge& e = edges[k];
      const Eigen::Isometry3d& Ti = nodes[static_cast<std::size_t>(e.from)];
      const Eigen::Isometry3d& Tj = nodes[static_cast<std::size_t>(e.to)];
      Mat66 Ji, Jj;
      PoseGraph::edgeJacobians(Ti, Tj, e.measurement, &Ji, &Jj);
      if (basis) {
        Ji = Ji * *basis;
        Jj = Jj * *basis;
        Ji.middleCols<2>(3).setZero();
        Jj.middleCols<2>(3).setZero();
        if (hold_height) {
          Ji.col(2).setZero();
          Jj.col(2).setZero();
        }
      }
      const Vec6 r = PoseGraph::edgeError(Ti, Tj, e.measurement);
      const Vec6 Or = e.information * r;
      const Eigen::Matrix<double, 6, 6> OJi = e.information * Ji, OJj = e.information * Jj;
      const EdgeBlocks& eb = edge_blocks_[k];
      if (eb.ii >= 0) {
        b_.segment<6>(6 * (e.from - 1)) += Ji.transpose() * Or;
        values_[static_cast<std::size_t>(eb.ii)].noalias() += Ji.transpose() * OJi;
      }
      if (eb.jj >= 0) {
        b_.segment<6>(6 * (e.to - 1)) += Jj.transpose() * Or;
        values_[static_cast<std::size_t>(eb.jj)].noalias() += Jj.transpose() * OJj;
      }
      if (eb.ij >= 0 && eb.self) values_[static_cast<std::size_t>(eb.ij)] += Ji.transpose() * OJj + Jj.transpose() * OJi;
      else if (eb.ij >= 0)
        values_[static_cast<std::size_t>(eb.ij)].noalias() += eb.from_is_row ? Mat66(Ji.transpose() * OJj) : Mat66(Jj.transpose() * OJi);
    }
    if (basis)
      for (int k = 0; k < n_; ++k) {
        Mat66& d = values_[static_cast<std::size_t>(k)];
        d(3, 3) = 1.0;
        d(4, 4) = 1.0;
        if (hold_height) d(2, 2) = 1.0;
      }
  }

  int size() const { return n_; }
  const std::vector<std::pair<int, int>>& blocks() const { return blocks_; }
  const BlockCholesky::Blocks& values() const { return values_; }
  const Eigen::VectorXd& b() const { return b_; }

 private:
  struct EdgeBlocks {
    int ii = -1, jj = -1, ij = -1;  // into blocks_ (a node's diagonal block is its index)
    bool from_is_row = false;       // the off-diagonal block is (from, to), else (to, from)
    bool self = false;              // from == to: ij is the diagonal block, with both cross terms
  };

  int n_ = 0;
  std::vector<std::pair<int, int>> blocks_;  // (row, column), row >= column; the diagonals first
  BlockCholesky::Blocks values_;
  Eigen::VectorXd b_;
  std::vector<EdgeBlocks> edge_blocks_;
};

}  // namespace

int PoseGraph::addNode(const Eigen::Isometry3d& pose) {
  nodes_.push_back(pose);
  return static_cast<int>(nodes_.size()) - 1;
}

void PoseGraph::addEdge(const Edge& e) { edges_.push_back(e); }

void PoseGraph::setLevelAxis(const Eigen::Vector3d& up, bool fixed_height) {
  level_ = up.norm() > 0.0;
  fixed_height_ = level_ && fixed_height;
  level_basis_.setIdentity();
  if (!level_) return;
  const Eigen::Vector3d z = up.normalized();
  // any unit vector not parallel to z, made orthogonal to it
  const Eigen::Vector3d seed = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = (seed - seed.dot(z) * z).normalized();
  Eigen::Matrix3d Q;
  Q.col(0) = x;
  Q.col(1) = z.cross(x);
  Q.col(2) = z;
  // (the translation coordinates turn only when the height is held: LM's damping of the
  // diagonal depends on the coordinates, and the 4-dof graph keeps the camera frame's)
  if (fixed_height_) level_basis_.topLeftCorner<3, 3>() = Q;
  level_basis_.bottomRightCorner<3, 3>() = Q;
}

Vec6 PoseGraph::edgeError(const Eigen::Isometry3d& Ti, const Eigen::Isometry3d& Tj, const Eigen::Isometry3d& Z) {
  return errorOf(Z.inverse() * Ti.inverse() * Tj);
}

void PoseGraph::edgeJacobians(const Eigen::Isometry3d& Ti, const Eigen::Isometry3d& Tj, const Eigen::Isometry3d& Z,
                              Matrix6d* Ji, Matrix6d* Jj) {
  // A = Ti^-1 Tj, E = Z^-1 A, e = [t(E); log R(E)].
  // Tj <- Tj D(p, w): E D = (R_E Exp(w), t_E + R_E p)             -> de_t/dp = R_E, de_r/dw = Jr^-1(e_r)
  // Ti <- Ti D(p, w): Z^-1 D^-1 A, D^-1 A = (Exp(-w) R_A, Exp(-w) (t_A - p))
  //   de_t/dp = -R_Z^T, de_t/dw = R_Z^T [t_A]x, R_E Exp(-R_A^T w)  -> de_r/dw = -Jr^-1(e_r) R_A^T
  const Eigen::Isometry3d A = Ti.inverse() * Tj;
  const Eigen::Isometry3d E = Z.inverse() * A;
  const Eigen::Matrix3d RzT = Z.linear().transpose();
  const Eigen::Matrix3d Jinv = rightJacobianInverse(errorOf(E).tail<3>());
  Ji->setZero();
  Jj->setZero();
  Jj->topLeftCorner<3, 3>() = E.linear();
  Jj->bottomRightCorner<3, 3>() = Jinv;
  Ji->topLeftCorner<3, 3>() = -RzT;
  Ji->topRightCorner<3, 3>() = RzT * skew(A.translation());
  Ji->bottomRightCorner<3, 3>() = -Jinv * A.linear().transpose();
}

Eigen::Isometry3d PoseGraph::retract(const Eigen::Isometry3d& T, const Vec6& d) { return T * increment(d); }

double PoseGraph::chi2() const {
  double c = 0;
  for (const Edge& e : edges_) {
    const Vec6 r = edgeError(nodes_[static_cast<std::size_t>(e.from)], nodes_[static_cast<std::size_t>(e.to)], e.measurement);
    c += r.dot(e.information * r);
  }
  return c;
}

double PoseGraph::optimize(int iterations) {
  if (nodes_.size() < 2 || edges_.empty()) return chi2();
  double lambda = 1e-4;
  double current = chi2();
  // The pattern depends only on the edges, so the system's layout, the fill-reducing ordering
  // and the factor's pattern are computed once per call, not once per LM step.
  System sys(nodes_.size(), edges_);
  BlockCholesky solver;
  solver.analyze(sys.size(), sys.blocks());
  std::vector<Eigen::Isometry3d> trial;
  const Mat66* basis = level_ ? &level_basis_ : nullptr;
  for (int it = 0; it < iterations; ++it) {
    sys.linearize(nodes_, edges_, basis, fixed_height_);
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      if (!solver.factorize(sys.values(), lambda)) {
        lambda *= 10;
        continue;
      }
      const Eigen::VectorXd dx = solver.solve(-sys.b());
      trial = nodes_;
      for (std::size_t i = 1; i < trial.size(); ++i) {
        const Vec6 d = dx.segment<6>(6 * static_cast<int>(i - 1));
        trial[i] = retract(trial[i], basis ? Vec6(*basis * d) : d);
      }
      std::swap(trial, nodes_);
      const double c = chi2();
      if (c < current) {
        improved = true;
        // converged when an iteration lowers chi2 by less than 1e-6 of it (the function
        // tolerance of Ceres's default options): further steps move keyframes by fractions of
        // a millimetre
        const bool converged = current - c < 1e-6 * std::max(1.0, current);
        current = c;
        lambda = std::max(lambda / 10, 1e-9);
        if (converged) return current;
      } else {
        std::swap(trial, nodes_);
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return current;
}

Matrix6d PoseGraph::marginalCovariance(int i) const {
  if (i <= 0 || static_cast<std::size_t>(i) >= nodes_.size()) return Matrix6d::Zero();
  System sys(nodes_.size(), edges_);
  sys.linearize(nodes_, edges_, level_ ? &level_basis_ : nullptr, fixed_height_);
  BlockCholesky solver;
  solver.analyze(sys.size(), sys.blocks());
  if (!solver.factorize(sys.values())) return Matrix6d::Constant(std::numeric_limits<double>::infinity());
  Matrix6d cov;
  for (int k = 0; k < 6; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(6 * sys.size());
    e(6 * (i - 1) + k) = 1.0;
    const Eigen::VectorXd x = solver.solve(e);
    cov.col(k) = x.segment<6>(6 * (i - 1));
  }
  if (level_) {
    // the tilt (and with fixed_height the height) coordinates are fixed: no variance, and back
    // to the [t, theta] coordinates
    cov.middleRows<2>(3).setZero();
    cov.middleCols<2>(3).setZero();
    if (fixed_height_) {
      cov.row(2).setZero();
      cov.col(2).setZero();
    }
    cov = level_basis_ * cov * level_basis_.transpose();
  }
  return cov;
}

}  // namespace acslam

#include "acslam/slam/pose_graph.h"

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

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

constexpr double kStep = 1e-6;  // central differences

// increment(+-kStep along axis k) at [2k] and [2k + 1]: the same for every edge and iteration
const std::array<Eigen::Isometry3d, 12>& stepIncrements() {
  static const std::array<Eigen::Isometry3d, 12> steps = [] {
    std::array<Eigen::Isometry3d, 12> s;
    for (int k = 0; k < 6; ++k) {
      Vec6 d = Vec6::Zero();
      d(k) = kStep;
      s[static_cast<std::size_t>(2 * k)] = increment(d);
      s[static_cast<std::size_t>(2 * k + 1)] = increment(-d);
    }
    return s;
  }();
  return steps;
}

// Central differences of edgeError over retract() of either pose. The products are grouped as
// edgeError groups them ((Z^-1 * Ti^-1) * Tj), so the values are the ones the plain calls give.
void numericJacobians(const Eigen::Isometry3d& Ti, const Eigen::Isometry3d& Tj, const Eigen::Isometry3d& Z, Mat66* Ji,
                      Mat66* Jj) {
  const auto& D = stepIncrements();
  const Eigen::Isometry3d Zinv = Z.inverse();
  const Eigen::Isometry3d ZinvTiinv = Zinv * Ti.inverse();
  for (int k = 0; k < 6; ++k) {
    const Eigen::Isometry3d& plus = D[static_cast<std::size_t>(2 * k)];
    const Eigen::Isometry3d& minus = D[static_cast<std::size_t>(2 * k + 1)];
    Ji->col(k) = (errorOf(Zinv * (Ti * plus).inverse() * Tj) - errorOf(Zinv * (Ti * minus).inverse() * Tj)) / (2 * kStep);
    Jj->col(k) = (errorOf(ZinvTiinv * (Tj * plus)) - errorOf(ZinvTiinv * (Tj * minus))) / (2 * kStep);
  }
}

}  // namespace

int PoseGraph::addNode(const Eigen::Isometry3d& pose) {
  nodes_.push_back(pose);
  return static_cast<int>(nodes_.size()) - 1;
}

void PoseGraph::addEdge(const Edge& e) { edges_.push_back(e); }

Vec6 PoseGraph::edgeError(const Eigen::Isometry3d& Ti, const Eigen::Isometry3d& Tj, const Eigen::Isometry3d& Z) {
  return errorOf(Z.inverse() * Ti.inverse() * Tj);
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

namespace {
// Builds H and b over the free nodes (1..n-1) at the current estimate.
void buildSystem(const std::vector<Eigen::Isometry3d>& nodes, const std::vector<PoseGraph::Edge>& edges,
                 Eigen::SparseMatrix<double>* H, Eigen::VectorXd* b) {
  const int n = static_cast<int>(nodes.size()) - 1;
  std::vector<Eigen::Triplet<double>> trip;
  *b = Eigen::VectorXd::Zero(6 * n);
  for (const auto& e : edges) {
    Mat66 Ji, Jj;
    numericJacobians(nodes[static_cast<std::size_t>(e.from)], nodes[static_cast<std::size_t>(e.to)], e.measurement, &Ji, &Jj);
    const Vec6 r = PoseGraph::edgeError(nodes[static_cast<std::size_t>(e.from)], nodes[static_cast<std::size_t>(e.to)], e.measurement);
    const int ids[2] = {e.from - 1, e.to - 1};
    const Mat66* J[2] = {&Ji, &Jj};
    for (int a = 0; a < 2; ++a) {
      if (ids[a] < 0) continue;
      b->segment<6>(6 * ids[a]) += J[a]->transpose() * e.information * r;
      for (int c = 0; c < 2; ++c) {
        if (ids[c] < 0) continue;
        const Mat66 blk = J[a]->transpose() * e.information * *J[c];
        for (int i = 0; i < 6; ++i)
          for (int j = 0; j < 6; ++j) trip.emplace_back(6 * ids[a] + i, 6 * ids[c] + j, blk(i, j));
      }
    }
  }
  H->resize(6 * n, 6 * n);
  H->setFromTriplets(trip.begin(), trip.end());
}
}  // namespace

double PoseGraph::optimize(int iterations) {
  if (nodes_.size() < 2 || edges_.empty()) return chi2();
  double lambda = 1e-4;
  double current = chi2();
  // The sparsity pattern depends only on the edges (and every free node has its diagonal
  // block), so the fill-reducing ordering and symbolic factorisation are computed once per
  // call instead of once per LM step: the same factors, a fraction of the cost on large graphs.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analyzed = false;
  for (int it = 0; it < iterations; ++it) {
    Eigen::SparseMatrix<double> H;
    Eigen::VectorXd b;
    buildSystem(nodes_, edges_, &H, &b);
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::SparseMatrix<double> A = H;
      for (int k = 0; k < A.rows(); ++k) A.coeffRef(k, k) += lambda * (1.0 + H.coeff(k, k));
      if (!analyzed) {
        solver.analyzePattern(A);
        analyzed = true;
      }
      solver.factorize(A);
      if (solver.info() != Eigen::Success) {
        lambda *= 10;
        continue;
      }
      const Eigen::VectorXd dx = solver.solve(-b);
      std::vector<Eigen::Isometry3d> trial = nodes_;
      for (std::size_t i = 1; i < trial.size(); ++i) trial[i] = retract(trial[i], dx.segment<6>(6 * static_cast<int>(i - 1)));
      std::swap(trial, nodes_);
      const double c = chi2();
      if (c < current) {
        improved = true;
        const bool converged = current - c < 1e-9 * std::max(1.0, current);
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
  Eigen::SparseMatrix<double> H;
  Eigen::VectorXd b;
  buildSystem(nodes_, edges_, &H, &b);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
  if (solver.info() != Eigen::Success) return Matrix6d::Constant(std::numeric_limits<double>::infinity());
  Matrix6d cov;
  for (int k = 0; k < 6; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(H.rows());
    e(6 * (i - 1) + k) = 1.0;
    const Eigen::VectorXd x = solver.solve(e);
    cov.col(k) = x.segment<6>(6 * (i - 1));
  }
  return cov;
}

}  // namespace acslam

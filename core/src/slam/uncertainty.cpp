#include "acslam/slam/uncertainty.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace acslam {
namespace {
bool finite(const Matrix6d& m) { return m.allFinite(); }
}  // namespace

double dOptimality(const Matrix6d& covariance) {
  if (!finite(covariance)) return 0.0;
  const Matrix6d sym = 0.5 * (covariance + covariance.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(sym, Eigen::EigenvaluesOnly);
  double sum = 0.0;
  int kept = 0;
  for (int i = 0; i < 6; ++i) {
    const double l = es.eigenvalues()(i);
    if (l > 1e-12) {
      sum += std::log(l);
      ++kept;
    }
  }
  if (kept == 0) return 0.0;
  return std::exp(sum / 6.0);
}

double edgeDOptimalityFromInformation(const Matrix6d& information) {
  if (!finite(information)) return 0.0;
  const Matrix6d sym = 0.5 * (information + information.transpose());
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(sym);
  // eigenvalues of the covariance are 1 / eigenvalues of the information
  double sum = 0.0;
  int kept = 0;
  for (int i = 0; i < 6; ++i) {
    const double l = es.eigenvalues()(i);
    if (l > 1e-12) {
      sum -= std::log(l);
      ++kept;
    }
  }
  if (kept == 0) return 0.0;
  return std::exp(sum / 6.0);
}

double meanEdgeDOptimality(const std::vector<Matrix6d>& edge_informations) {
  if (edge_informations.empty()) return 0.0;
  double s = 0.0;
  for (const auto& m : edge_informations) s += edgeDOptimalityFromInformation(m);
  return s / static_cast<double>(edge_informations.size());
}

}  // namespace acslam

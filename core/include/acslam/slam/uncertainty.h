// SLAM uncertainty as the paper quantifies it: edge D-optimality.
//
// The paper's equation 2 prints D-Opti = exp(log(det(prod_k lambda_k))) / n with n = 6, the
// lambda_k being the eigenvalues of the edge's 6x6 covariance Omega_i. Read literally that is
// det / 6; the definition it cites (Carrillo et al. 2012) and the authors' code put the 1/n
// inside the exponent: D-opt = exp((1/n) sum_k log lambda_k) = det(Omega)^(1/n), the geometric
// mean of the eigenvalues. acslam uses that reading, on the covariance (the inverse of the
// edge's information matrix), so that a higher value means more uncertain, as the paper's
// re-localization rule (D-Opti > D_MAX) needs. Units: the covariance is in the edge's tangent
// space (m^2 for translation, rad^2 for rotation), so D-opt is a mean variance; its scale is
// calibrated against D_MAX where the re-localization policy uses it.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace acslam {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// D-optimality of a covariance: exp(sum log lambda / n), n = 6. Eigenvalues <= 1e-12 (a
// singular direction) are skipped but n stays 6, as the authors' code does; a matrix with no
// positive eigenvalue or a non-finite entry gives 0.
double dOptimality(const Matrix6d& covariance);
// D-optimality of the covariance of an edge given its information matrix (inverted by
// pseudo-inverse on the positive eigenvalues).
double edgeDOptimalityFromInformation(const Matrix6d& information);
// The robot's scalar over its pose graph: the mean edge D-optimality (the authors' code adds
// each valid edge twice, a slip this does not reproduce); 0 for no edge.
double meanEdgeDOptimality(const std::vector<Matrix6d>& edge_informations);

}  // namespace acslam

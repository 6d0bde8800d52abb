// Eigen::JacobiSVD<Eigen::Matrix3d>(H, Eigen::ComputeFullU | Eigen::ComputeFullV), four
// matrices at a time: RANSAC's minimal-sample Kabsch fits (pose_estimation.cpp) spent 4 % of
// an experiment in Eigen's 3 x 3 SVD, whose six divisions and three square roots per Jacobi
// rotation run one after another. Where the CPU has AVX2 the four decompositions run in the
// four lanes of one Jacobi sweep loop, each lane with Eigen 3.4's arithmetic operation for
// operation (the same 2 x 2 SVDs, rotations, thresholds and sweeps; no fused multiply-add), so
// every U, V and singular value is Eigen's to the bit; elsewhere, and for a matrix that is not
// finite, Eigen itself computes it (a matrix with a NaN or infinity gives NaN results, where
// Eigen would leave them unset).
#pragma once

#include <Eigen/Core>

namespace acslam {

struct Svd3 {
  Eigen::Matrix3d U, V;  // Eigen's matrixU(), matrixV()
  Eigen::Vector3d sv;    // singularValues(), in decreasing order
};

// out[i] = the decomposition of in[i], i < n (1 <= n <= 4).
void jacobiSvd3(const Eigen::Matrix3d* in, int n, Svd3* out);
// The same with Eigen::JacobiSVD, one matrix at a time (the reference).
void jacobiSvd3Eigen(const Eigen::Matrix3d& in, Svd3* out);
// Whether jacobiSvd3 uses the four-lane path on this CPU.
bool jacobiSvd3Batched();

}  // namespace acslam

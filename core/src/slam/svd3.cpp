#include "acslam/slam/svd3.h"

#include <limits>

#include <Eigen/SVD>

#include "svd3_lanes.h"

namespace acslam {

// GCC cannot see that a finite matrix always gets Eigen's results set (the InvalidInput path,
// which leaves them unset, is excluded above the call) and warns that they may be read unset.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
void jacobiSvd3Eigen(const Eigen::Matrix3d& in, Svd3* out) {
  if (!in.allFinite()) {  // (Eigen returns InvalidInput and leaves its results unset)
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out->U.setConstant(nan);
    out->V.setConstant(nan);
    out->sv.setConstant(nan);
    return;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(in, Eigen::ComputeFullU | Eigen::ComputeFullV);
  out->U = svd.matrixU();
  out->V = svd.matrixV();
  out->sv = svd.singularValues();
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

bool jacobiSvd3Batched() {
#if ACSLAM_SVD3_LANES
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
#else
  return false;
#endif
}

void jacobiSvd3(const Eigen::Matrix3d* in, int n, Svd3* out) {
#if ACSLAM_SVD3_LANES
  if (n > 1 && jacobiSvd3Batched()) {
    bool finite[4] = {true, true, true, true};
    for (int i = 0; i < n; ++i) finite[i] = in[i].allFinite();
    svd3Lanes(in, n, finite, out);
    for (int i = 0; i < n; ++i)
      if (!finite[i]) jacobiSvd3Eigen(in[i], &out[i]);
    return;
  }
#endif
  for (int i = 0; i < n; ++i) jacobiSvd3Eigen(in[i], &out[i]);
}

}  // namespace acslam

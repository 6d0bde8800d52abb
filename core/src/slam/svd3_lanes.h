// svd3.cpp's four-lane path (svd3_avx2.cpp, built with -mavx2 on x86-64 only).
#pragma once

#include "acslam/slam/svd3.h"

#if defined(__GNUC__) && defined(__x86_64__) && defined(ACSLAM_HAVE_SVD3_AVX2)
#define ACSLAM_SVD3_LANES 1
namespace acslam {
// out[i] for the finite in[i], i < n; lanes not finite are left to the caller.
void svd3Lanes(const Eigen::Matrix3d* in, int n, const bool* finite, Svd3* out);
}  // namespace acslam
#else
#define ACSLAM_SVD3_LANES 0
#endif

#include "acslam/exploration/laser_layer.h"

#include <algorithm>
#include <cmath>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define ACSLAM_LAYER_AVX2 1
#endif

namespace acslam {
namespace {

inline void store(const GridMap::Locator& at, int8_t* cells, const Cell& c, int8_t v) {
  if (c.x < 0 || c.y < 0 || c.x >= at.width || c.y >= at.height) return;
  cells[static_cast<std::size_t>(c.y) * at.width + c.x] = v;
}

void clearBeamScalar(const GridMap::Locator& at, int8_t* cells, const double* d, std::size_t n, double px, double py,
                     double c, double s, int8_t v) {
  for (std::size_t j = 0; j < n; ++j) store(at, cells, at.cellUnchecked({px + d[j] * c, py + d[j] * s}), v);
}

#if ACSLAM_LAYER_AVX2
// Four points at a time: the products and sums of Locator::cellUnchecked in the same order
// (target avx2 without fma: nothing is contracted), floor by roundpd; a lane whose quotient is
// within 1e-6 of an integer (or huge, or NaN) takes the scalar path, as floorOfQuotient does.
__attribute__((target("avx2"))) void clearBeamAvx2(const GridMap::Locator& at, int8_t* cells, const double* d,
                                                   std::size_t n, double px, double py, double c, double s,
                                                   int8_t v) {
  const __m256d vpx = _mm256_set1_pd(px), vpy = _mm256_set1_pd(py), vc = _mm256_set1_pd(c), vs = _mm256_set1_pd(s);
  const __m256d vox = _mm256_set1_pd(at.ox), voy = _mm256_set1_pd(at.oy);
  const __m256d vcos = _mm256_set1_pd(at.cos_yaw), vsin = _mm256_set1_pd(at.sin_yaw), vnsin = _mm256_set1_pd(-at.sin_yaw);
  const __m256d vinv = _mm256_set1_pd(at.inv_resolution);
  const __m256d lo = _mm256_set1_pd(1e-6), hi = _mm256_set1_pd(1.0 - 1e-6), big = _mm256_set1_pd(1e8);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  alignas(16) int ix[4], iy[4];
  std::size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    const __m256d dd = _mm256_loadu_pd(d + j);
    const __m256d x = _mm256_add_pd(vpx, _mm256_mul_pd(dd, vc)), y = _mm256_add_pd(vpy, _mm256_mul_pd(dd, vs));
    const __m256d dx = _mm256_sub_pd(x, vox), dy = _mm256_sub_pd(y, voy);
    const __m256d lx = _mm256_add_pd(_mm256_mul_pd(vcos, dx), _mm256_mul_pd(vsin, dy));
    const __m256d ly = _mm256_add_pd(_mm256_mul_pd(vnsin, dx), _mm256_mul_pd(vcos, dy));
    const __m256d qx = _mm256_mul_pd(lx, vinv), qy = _mm256_mul_pd(ly, vinv);
    const __m256d fx = _mm256_floor_pd(qx), fy = _mm256_floor_pd(qy);
    const __m256d rx = _mm256_sub_pd(qx, fx), ry = _mm256_sub_pd(qy, fy);
    __m256d ok = _mm256_and_pd(_mm256_cmp_pd(rx, lo, _CMP_GT_OQ), _mm256_cmp_pd(rx, hi, _CMP_LT_OQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(_mm256_and_pd(qx, abs_mask), big, _CMP_LT_OQ));
    ok = _mm256_and_pd(ok, _mm256_and_pd(_mm256_cmp_pd(ry, lo, _CMP_GT_OQ), _mm256_cmp_pd(ry, hi, _CMP_LT_OQ)));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(_mm256_and_pd(qy, abs_mask), big, _CMP_LT_OQ));
    const int okm = _mm256_movemask_pd(ok);
    _mm_store_si128(reinterpret_cast<__m128i*>(ix), _mm256_cvttpd_epi32(fx));
    _mm_store_si128(reinterpret_cast<__m128i*>(iy), _mm256_cvttpd_epi32(fy));
    for (int l = 0; l < 4; ++l) {
      if (okm >> l & 1) store(at, cells, {ix[l], iy[l]}, v);
      else store(at, cells, at.cellUnchecked({px + d[j + l] * c, py + d[j + l] * s}), v);
    }
  }
  clearBeamScalar(at, cells, d + j, n - j, px, py, c, s, v);
}

bool haveAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif

}  // namespace

void rasterizeScan(GridMap* layer, const Pose2D& pose, const RangeScan& scan, double range, double step,
                   int8_t free_value, int8_t hit_value, std::vector<double>* samples) {
  const double longest = std::min(range, scan.range_max);
  // (the per-beam loop would never end on an infinite clear_to; the sample list neither)
  if (layer->empty() || !(step > 0) || !std::isfinite(longest)) return;
  const double res = layer->resolution();
  const GridMap::Locator at = layer->locator();  // (the stores below would reload the grid's geometry)
  int8_t* const cells = layer->data().data();
  const double px = pose.x, py = pose.y;
  // The distances of the samples, accumulated as the per-beam loop `for (d = 0; d < clear_to;
  // d += step)` does, once for every beam: up to the first at or past the longest clear_to.
  std::vector<double>& D = *samples;
  D.clear();
  for (double d = 0.0;; d += step) {
    D.push_back(d);
    if (!(d < longest)) break;
  }
#if ACSLAM_LAYER_AVX2
  const bool avx2 = haveAvx2();
#endif
  for (std::size_t k = 0; k < scan.ranges.size(); ++k) {
    const double r = scan.ranges[k];
    const bool hit = std::isfinite(r) && r <= scan.range_max && r <= range;
    const double clear_to = hit ? r - res : longest;
    const double a = pose.yaw + scan.angle_min + static_cast<double>(k) * scan.angle_increment;
    const double c = std::cos(a), sn = std::sin(a);
    // the samples below clear_to (which is at most `longest`: D ends at or past it)
    const std::size_t n = static_cast<std::size_t>(std::lower_bound(D.begin(), D.end(), clear_to) - D.begin());
#if ACSLAM_LAYER_AVX2
    if (avx2) clearBeamAvx2(at, cells, D.data(), n, px, py, c, sn, free_value);
    else clearBeamScalar(at, cells, D.data(), n, px, py, c, sn, free_value);
#else
    clearBeamScalar(at, cells, D.data(), n, px, py, c, sn, free_value);
#endif
    if (hit) store(at, cells, at.cellUnchecked({px + r * c, py + r * sn}), hit_value);
  }
}

}  // namespace acslam

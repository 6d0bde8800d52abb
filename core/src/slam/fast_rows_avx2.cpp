// detectFastCorners' rows and suppression with AVX2, 32 pixels at a time; CMakeLists.txt compiles this file alone
// with -mavx2 and orb_features.cpp calls it only where the CPU has AVX2.
#include <immintrin.h>

#include "fast_rows.h"

namespace acslam {

namespace {
struct Avx2 {
  using V = __m256i;
  static constexpr int N = 32;
  static constexpr uint32_t kAll = 0xFFFFFFFFu;
  static V load(const uint8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  static void store(uint8_t* p, V v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  static V set1(uint8_t x) { return _mm256_set1_epi8(static_cast<char>(x)); }
  static V subs(V a, V b) { return _mm256_subs_epu8(a, b); }
  static V min(V a, V b) { return _mm256_min_epu8(a, b); }
  static V max(V a, V b) { return _mm256_max_epu8(a, b); }
  static V and_(V a, V b) { return _mm256_and_si256(a, b); }
  static V xor_(V a, V b) { return _mm256_xor_si256(a, b); }
  static V cmpeq(V a, V b) { return _mm256_cmpeq_epi8(a, b); }
  static uint32_t movemask(V v) { return static_cast<uint32_t>(_mm256_movemask_epi8(v)); }
};
}  // namespace

void detectFastRowsAvx2(const cv::Mat& image, int threshold, const int* ofs, uint8_t* score,
                        std::vector<cv::KeyPoint>* keypoints) {
  fast_rows::detect<Avx2>(image, threshold, ofs, score);
  fast_rows::suppress<Avx2>(score, image.rows, image.cols, keypoints);
}

}  // namespace acslam

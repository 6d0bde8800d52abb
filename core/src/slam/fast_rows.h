// The SIMD rows of detectFastCorners, written once for any vector of N unsigned bytes: Ops wraps
// the instruction set (SSE2 in orb_features.cpp, AVX2 in fast_rows_avx2.cpp, which is compiled
// with -mavx2). Internal header of core/src/slam.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace acslam {
namespace fast_rows {
namespace {  // internal linkage: each file that includes this compiles it for its own instruction set

// Per lane, the largest over the 16 arcs of 9 of the smallest e[k] on the arc (e: the 16 circle
// pixels' excess over the centre on one side, saturated at 0): two, four, eight, nine
// consecutive by doubling.
template <class O>
inline typename O::V bestArcMin(const typename O::V* e) {
  typename O::V two[16], four[16], best = O::set1(0);
  for (int k = 0; k < 16; ++k) two[k] = O::min(e[k], e[(k + 1) & 15]);
  for (int k = 0; k < 16; ++k) four[k] = O::min(two[k], two[(k + 2) & 15]);
  for (int k = 0; k < 16; ++k) best = O::max(best, O::min(O::min(four[k], four[(k + 4) & 15]), e[(k + 8) & 15]));
  return best;
}

// Rows 3 .. rows - 4 of image, whose width is at least O::N + 6: the scores of the corners
// (cv::FAST's: the largest threshold at which the pixel stays a corner, minus 1) into score
// (rows x cols, zero elsewhere). ofs: the 16 circle offsets in the image's step, in order
// around the circle.
template <class O>
void detect(const cv::Mat& image, int threshold, const int* ofs, uint8_t* score) {
  using V = typename O::V;
  constexpr int N = O::N;
  const int rows = image.rows, cols = image.cols;
  const V t = O::set1(static_cast<uint8_t>(threshold)), zero = O::set1(0), ones = O::set1(255), one = O::set1(1);
  for (int y = 3; y < rows - 3; ++y) {
    const uint8_t* row = image.ptr<uint8_t>(y);
    uint8_t* srow = score + static_cast<std::size_t>(y) * cols;
    // N pixels at a time; the last N end at cols - 4 and may overlap pixels already done
    for (int done = 3, x = 3; done < cols - 3; done = x + N) {
      x = std::min(done, cols - 3 - N);
      const uint8_t* p = row + x;
      const V c = O::load(p);
      V up[16], down[16];  // how far each circle pixel lies above the centre, below it (0: not)
      auto load = [&](int k) {
        const V v = O::load(p + ofs[k]);
        up[k] = O::subs(v, c);
        down[k] = O::subs(c, v);
      };
      for (int k = 0; k < 16; k += 4) load(k);
      // an arc of 9 covers two neighbours among the pixels 0, 4, 8 and 12
      auto pairs = [](const V* m) {
        return O::max(O::max(O::min(m[0], m[4]), O::min(m[4], m[8])), O::max(O::min(m[8], m[12]), O::min(m[12], m[0])));
      };
      if (O::movemask(O::cmpeq(O::subs(O::max(pairs(up), pairs(down)), t), zero)) == O::kAll) continue;
      for (int k = 0; k < 16; ++k)
        if (k % 4) load(k);
      // a corner when its best arc lies beyond the threshold; its score is that distance minus 1
      const V best = O::max(bestArcMin<O>(up), bestArcMin<O>(down));
      const V corner = O::xor_(O::cmpeq(O::subs(best, t), zero), ones);
      O::store(srow + x, O::and_(O::subs(best, one), corner));  // lanes done before: the same values
    }
  }
}

// The non-maximum suppression over score (rows x cols, width at least O::N + 6): the pixels of
// rows 3 .. rows - 4 whose score exceeds all 8 neighbours' (so never one of score 0), as
// keypoints in row order (size 7, response = score).
template <class O>
void suppress(const uint8_t* score, int rows, int cols, std::vector<cv::KeyPoint>* keypoints) {
  using V = typename O::V;
  constexpr int N = O::N;
  const V zero = O::set1(0), ones = O::set1(255);
  for (int y = 3; y < rows - 3; ++y) {
    const uint8_t* b = score + static_cast<std::size_t>(y) * cols;
    const uint8_t *a = b - cols, *c = b + cols;
    for (int done = 3, x = 3; done < cols - 3; done = x + N) {
      x = std::min(done, cols - 3 - N);
      const V s = O::load(b + x);
      const V m = O::max(O::max(O::max(O::load(a + x - 1), O::load(a + x)), O::max(O::load(a + x + 1), O::load(b + x - 1))),
                         O::max(O::max(O::load(b + x + 1), O::load(c + x - 1)), O::max(O::load(c + x), O::load(c + x + 1))));
      uint32_t mask = O::movemask(O::xor_(O::cmpeq(O::subs(s, m), zero), ones)) & (O::kAll << (done - x));
      while (mask) {
        const int i = __builtin_ctz(mask);
        mask &= mask - 1;
        keypoints->emplace_back(static_cast<float>(x + i), static_cast<float>(y), 7.f, -1.f, static_cast<float>(b[x + i]));
      }
    }
  }
}

}  // namespace
}  // namespace fast_rows
}  // namespace acslam

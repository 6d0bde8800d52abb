// What OpenCV 4.x does for CV_8UC1, ksize = Size(0,0), BORDER_REPLICATE and a
// non-ROI Mat (smooth.dispatch.cpp: GaussianBlur -> GaussianBlurFixedPoint in
// smooth.simd.hpp, fixedSmoothInvoker<uint8_t, ufixedpoint16>):
//
//   1. ksize = cvRound(sigma*3*2 + 1) | 1                 (createGaussianKernels)
//      ksize == 1 (sigma < 1/12) -> plain copy.
//   2. The kernel of getGaussianKernelBitExact() (softdouble math; this is
//      what cv::getGaussianKernel(n, sigma, CV_64F) returns) is quantised to
//      8 fractional bits by getGaussianKernelFixedPoint_ED(): error-diffusion
//      rounding of the outer taps, the centre tap is 256 - sum(outer taps),
//      so the integer taps k[] sum to exactly 256.
//   3. Horizontal pass into ufixedpoint16 (8.8):  h = sum_i k[i]*x[i]
//      vertical pass into ufixedpoint32 (16.16):  s = sum_j k[j]*h[j]
//      dst = (s + 2^15) >> 16.  BORDER_REPLICATE = clamped coordinates.
//
// Every intermediate value is an exact integer: h <= 255*256 = 65280 fits in
// 16 bits (the saturating ufixedpoint16 arithmetic never saturates),
// s <= 65280*256 < 2^24, and the only rounding is the final one.  So
//
//   dst(x,y) = (sum_{i,j} k[i]*k[j]*src(clamp(x+i-r), clamp(y+j-r)) + 2^15) >> 16
//
// independently of the pass order, of which specialised OpenCV row/column
// function runs (3N121, 5N14641, "aba", generic symmetric, SIMD or scalar),
// and of how OpenCV splits the rows between threads.  That formula is what
// is implemented here, as:
//
//   - vertical pass first, per output row: v[x] = sum_j k[j]*src(x, y+j-r),
//     exact in uint16 (same bound as h); contiguous rows, no shuffles;
//   - horizontal pass in 16-bit lanes using v = 256*hi + lo
//     (hi = v >> 8, lo = v & 255):  with A = sum k*hi, B = sum k*lo
//     (both <= 65280) we have s = 256*A + B and
//         (s + 2^15) >> 16 == (A + (B >> 8) + 128) >> 8
//     (nested floor division; A + (B >> 8) <= s/256 <= 65280, no overflow),
//     which avoids 32-bit multiplies that SSE2 lacks;
//   - outer taps that quantised to 0 are dropped (e.g. sigma = 0.9 gives
//     ksize 7 with taps {0,10,61,114,61,10,0}: a 5-tap filter) -- exact.
//
// The integer kernel is cached per thread (OpenCV rebuilds it, in software
// floating point, twice per call), and no thread pool is involved.
//
// Plain C++ written for the auto-vectoriser (vectorises with GCC -O2 and -O3
// and with clang).  On x86-64 GCC/clang the core is additionally compiled for
// AVX2 (target_clones, picked at load time; define ACSLAM_GAUSS_NO_AVX2 to get
// only the baseline build).  The arithmetic is integer-only, so all variants
// produce the same bits.

#include "acslam/sim/gaussian_blur.h"

#include <opencv2/core/softfloat.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__) && !defined(__AVX2__) && \
    !defined(ACSLAM_GAUSS_NO_AVX2)
#define ACSLAM_GAUSS_TARGET_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ACSLAM_GAUSS_TARGET_CLONES
#endif

#if defined(__GNUC__)
#define ACSLAM_GAUSS_INLINE inline __attribute__((always_inline))
#else
#define ACSLAM_GAUSS_INLINE inline
#endif

namespace acslam {
namespace sim {
namespace {

constexpr int kMaxRadius = 15;  // kernel sizes up to 31 (sigma < ~5.08)
constexpr int kOne = 1 << 8;    // ufixedpoint16::fixedShift == 8

// Kernel size cv::GaussianBlur uses for ksize = Size(0,0) and CV_8U
// (createGaussianKernels: cvRound(sigma*(depth == CV_8U ? 3 : 4)*2 + 1) | 1).
int kernelSizeFromSigma(double sigma) { return cvRound(sigma * 3 * 2 + 1) | 1; }

// The ufixedpoint16 kernel exactly as OpenCV's getGaussianKernelFixedPoint_ED()
// builds it.  Returns false if a tap is not representable (cannot happen for
// sigma > 0; checked anyway so that we would fall back instead of diverging).
bool computeFixedKernel(int n, double sigma, uint16_t* taps) {
  // cv::getGaussianKernel returns the softdouble values of
  // getGaussianKernelBitExact() converted to double, i.e. losslessly.
  const cv::Mat kd = cv::getGaussianKernel(n, sigma, CV_64F);
  const double* kv = kd.ptr<double>();

  const cv::softdouble multiplier((int64_t)kOne);
  cv::softdouble err = cv::softdouble::zero();
  int64_t sum = 0;
  const int half = n / 2;
  for (int i = 0; i < half; i++) {
    const cv::softdouble adj = cv::softdouble(kv[i]) * multiplier + err;
    const int64_t v = cvRound(adj);  // round half to even, as OpenCV
    err = adj - cv::softdouble(v);
    if (v < 0 || v > kOne) return false;
    taps[i] = taps[n - 1 - i] = (uint16_t)v;
    sum += v;
  }
  const int64_t center = kOne - 2 * sum;
  if (center < 0 || center > kOne) return false;
  taps[half] = (uint16_t)center;
  return true;
}

// Symmetric integer kernel in "radius" form: w[0] = centre tap, w[d] = tap at
// distance d, for d <= radius; taps beyond `radius` are zero.
struct FixedKernel {
  bool ok = false;
  int radius = 0;
  uint16_t w[kMaxRadius + 1] = {};
};

FixedKernel makeKernel(int n, double sigma) {
  FixedKernel k;
  uint16_t taps[2 * kMaxRadius + 1];
  k.ok = computeFixedKernel(n, sigma, taps);
  if (!k.ok) return k;
  const int r = n / 2;
  for (int d = 0; d <= r; d++) k.w[d] = taps[r + d];
  k.radius = r;
  while (k.radius > 0 && k.w[k.radius] == 0)  // zero outer taps contribute nothing
    k.radius--;
  return k;
}

// Small per-thread cache (sigma, n) -> kernel.  A run typically uses one or
// two sigmas; a few entries with round-robin replacement are plenty.
class KernelCache {
 public:
  const FixedKernel& get(int n, double sigma) {
    for (const Entry& e : entries_)
      if (e.n == n && e.sigma == sigma) return e.kernel;
    Entry& e = entries_[next_];
    next_ = (next_ + 1) % kEntries;
    e.n = n;
    e.sigma = sigma;
    e.kernel = makeKernel(n, sigma);
    return e.kernel;
  }

 private:
  struct Entry {
    int n = 0;  // 0 = empty slot (n is always >= 1)
    double sigma = 0;
    FixedKernel kernel;
  };
  static constexpr int kEntries = 4;
  Entry entries_[kEntries];
  int next_ = 0;
};

// ---------------------------------------------------------------------------
// Filter core.  R = effective kernel radius, a compile-time constant so the
// tap loops unroll and the x loops vectorise; tap weights are runtime values.
// ---------------------------------------------------------------------------

// The x loops below are written over spans [x0, x0 + n).  Rows are processed
// in blocks of kBlock columns (a compile-time trip count, which GCC also
// vectorises at -O2 where its cost model rejects loops that need a runtime
// epilogue), followed by one span for the remaining columns.
constexpr int kBlock = 32;

// Vertical pass on a span, split into high and low bytes:
//   v = sum_{|d|<=R} w[|d|] * rows[R+d][x]   (exact in 16 bits, <= 65280)
//   hi[x] = v >> 8,  lo[x] = v & 255
template <int R>
ACSLAM_GAUSS_INLINE void verticalSpan(const uint8_t* const* rows, const uint16_t* w,
                                     uint16_t* __restrict hi, uint16_t* __restrict lo, int x0,
                                     int n) {
  const uint8_t* __restrict c = rows[R];
  for (int x = x0; x < x0 + n; x++) {
    uint16_t v = (uint16_t)(w[0] * c[x]);
#pragma GCC unroll 16
    for (int d = 1; d <= R; d++)
      v = (uint16_t)(v + w[d] * (uint16_t)(rows[R - d][x] + rows[R + d][x]));
    hi[x] = (uint16_t)(v >> 8);
    lo[x] = (uint16_t)(v & 255);
  }
}

// Horizontal pass on a span of hi/lo (valid on [-R, width-1+R]):
//   A = sum w*hi, B = sum w*lo  (each <= 65280)
//   out = (256*A + B + 2^15) >> 16 = (A + (B >> 8) + 128) >> 8
template <int R>
ACSLAM_GAUSS_INLINE void horizontalSpan(const uint16_t* __restrict hi, const uint16_t* __restrict lo,
                                       const uint16_t* w, uint8_t* __restrict out, int x0, int n) {
  for (int x = x0; x < x0 + n; x++) {
    uint16_t a = (uint16_t)(w[0] * hi[x]);
    uint16_t b = (uint16_t)(w[0] * lo[x]);
#pragma GCC unroll 16
    for (int d = 1; d <= R; d++) {
      a = (uint16_t)(a + w[d] * (uint16_t)(hi[x - d] + hi[x + d]));
      b = (uint16_t)(b + w[d] * (uint16_t)(lo[x - d] + lo[x + d]));
    }
    out[x] = (uint8_t)((uint16_t)(a + (b >> 8) + 128) >> 8);  // <= 255
  }
}

// Whole image.  buf must hold 2*(width + 2*R) uint16 values.
template <int R>
ACSLAM_GAUSS_INLINE void blurImage(const uint8_t* src, size_t srcStep, uint8_t* dst, size_t dstStep,
                                  int width, int height, const uint16_t* kernelW, uint16_t* buf) {
  uint16_t w[R + 1];
  for (int d = 0; d <= R; d++) w[d] = kernelW[d];

  const size_t stride = (size_t)width + 2 * R;
  uint16_t* hi = buf + R;
  uint16_t* lo = hi + stride;
  const int blockEnd = width - width % kBlock;

  const uint8_t* rows[2 * R + 1];
  for (int y = 0; y < height; y++) {
    // BORDER_REPLICATE in y: clamp the row index.
    for (int j = 0; j <= 2 * R; j++)
      rows[j] = src + (size_t)std::min(std::max(y + j - R, 0), height - 1) * srcStep;

    for (int x = 0; x < blockEnd; x += kBlock) verticalSpan<R>(rows, w, hi, lo, x, kBlock);
    verticalSpan<R>(rows, w, hi, lo, blockEnd, width - blockEnd);

    // BORDER_REPLICATE in x: clamping the column commutes with the
    // vertical pass, so replicate the end samples of the filtered row.
    for (int d = 1; d <= R; d++) {
      hi[-d] = hi[0];
      lo[-d] = lo[0];
      hi[width - 1 + d] = hi[width - 1];
      lo[width - 1 + d] = lo[width - 1];
    }

    uint8_t* out = dst + (size_t)y * dstStep;
    for (int x = 0; x < blockEnd; x += kBlock) horizontalSpan<R>(hi, lo, w, out, x, kBlock);
    horizontalSpan<R>(hi, lo, w, out, blockEnd, width - blockEnd);
  }
}

template <int... Rs>
ACSLAM_GAUSS_INLINE void blurDispatch(int radius, std::integer_sequence<int, Rs...>,
                                     const uint8_t* src, size_t srcStep, uint8_t* dst,
                                     size_t dstStep, int width, int height, const uint16_t* w,
                                     uint16_t* buf) {
  // Expands to: if (radius == 0) blurImage<0>(...); else if (radius == 1) ...
  // (radius 0, the identity, is handled by the caller and never gets here).
  (void)((radius == Rs ? (blurImage<Rs>(src, srcStep, dst, dstStep, width, height, w, buf), true)
                       : false) ||
         ...);
}

// Non-inline entry point; with target_clones this exists as an AVX2 and a
// baseline version, picked once at load time.
ACSLAM_GAUSS_TARGET_CLONES
void blurFixed(const uint8_t* src, size_t srcStep, uint8_t* dst, size_t dstStep, int width,
               int height, const FixedKernel& k, uint16_t* buf) {
  blurDispatch(k.radius, std::make_integer_sequence<int, kMaxRadius + 1>(), src, srcStep, dst,
               dstStep, width, height, k.w, buf);
}

}  // namespace

void gaussianBlurExact(const cv::Mat& src, cv::Mat& dst, double sigma) {
  const int n = (sigma > 0) ? kernelSizeFromSigma(sigma) : -1;

  // Everything outside the natively reproduced path goes to OpenCV itself:
  // other types, ROIs (OpenCV then reads pixels outside the ROI through a
  // different, non-fixed-point code path), 1-pixel-wide/high images (OpenCV
  // shrinks the kernel on that axis), empty images, sigma <= 0 or NaN, and
  // kernels larger than 31 taps (sigma >= ~5.08).
  if (src.type() != CV_8UC1 || src.dims != 2 || src.isSubmatrix() || src.cols < 2 || src.rows < 2 ||
      n < 1 || n > 2 * kMaxRadius + 1) {
    cv::GaussianBlur(src, dst, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
    return;
  }

  // Header copy first: keeps the source alive and valid even if &dst == &src.
  cv::Mat in = src;
  dst.create(in.size(), CV_8UC1);
  // In-place call (dst still shares memory with src): filter from a copy and
  // write into dst's buffer, exactly like cv::GaussianBlur does.
  if (dst.datastart < in.dataend && in.datastart < dst.dataend) in = in.clone();

  if (n == 1) {
    in.copyTo(dst);  // OpenCV: ksize 1x1 -> copy
    return;
  }

  thread_local KernelCache cache;
  const FixedKernel& k = cache.get(n, sigma);
  if (!k.ok) {
    cv::GaussianBlur(in, dst, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
    return;
  }
  if (k.radius == 0) {
    in.copyTo(dst);  // only the centre tap (== 256) is non-zero: identity
    return;
  }

  thread_local std::vector<uint16_t> buf;
  buf.resize(2 * ((size_t)in.cols + 2 * kMaxRadius));
  blurFixed(in.data, in.step[0], dst.data, dst.step[0], in.cols, in.rows, k, buf.data());
}

}  // namespace sim
}  // namespace acslam

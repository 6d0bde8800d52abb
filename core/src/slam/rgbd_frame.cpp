#include "acslam/slam/rgbd_frame.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace acslam {

int RgbdFrame::validPoints() const {
  int n = 0;
  for (const auto& p : points) n += p.z() > 0.0;
  return n;
}

OrbExtractor::OrbExtractor(const OrbParams& p) {
  if (p.opencv || p.patch_size == 31)
    orb_ = cv::ORB::create(p.features, p.scale_factor, p.levels, p.edge_threshold, 0, 2, cv::ORB::HARRIS_SCORE,
                           p.patch_size, p.fast_threshold);
  else
    features_.emplace(p.features, p.scale_factor, p.levels, p.edge_threshold, p.patch_size, p.fast_threshold);
}

RgbdFrame OrbExtractor::extract(const cv::Mat& gray, const cv::Mat& depth, const PinholeCamera& cam, double stamp) const {
  RgbdFrame f;
  f.stamp = stamp;
  if (features_)
    features_->detectAndCompute(gray, &f.keypoints, &f.descriptors);
  else
    orb_->detectAndCompute(gray, cv::noArray(), f.keypoints, f.descriptors);
  f.points.resize(f.keypoints.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    const int u = static_cast<int>(std::lround(f.keypoints[i].pt.x));  // OpenCV: pixel centres at integers
    const int v = static_cast<int>(std::lround(f.keypoints[i].pt.y));
    if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
    const float z = depth.at<float>(v, u);
    if (!(z >= cam.min_depth && z <= cam.max_depth)) continue;  // also rejects NaN
    f.points[i] = cam.backProject(f.keypoints[i].pt.x, f.keypoints[i].pt.y, z);
  }
  return f;
}

namespace {

// The nearest and second-nearest distance seen so far, as OpenCV's knnMatch(k = 2) keeps them:
// on equal distances the earlier candidate stays first.
struct BestTwo {
  static constexpr int kNone = 1 << 30;
  int best = kNone, second = kNone, index = -1;
  void add(int d, int j) {
    if (d < best) {
      second = best;
      best = d;
      index = j;
    } else if (d < second) {
      second = d;
    }
  }
  // distance cap, then Lowe's ratio test when there was a second candidate
  bool accepted(double ratio, int max_distance) const {
    return index >= 0 && best <= max_distance && !(second < kNone && best > ratio * second);
  }
};

// The matchers' loops, compiled a second time for CPUs with a popcount instruction (every
// x86-64 of the last 15 years; the default x86-64 target has none and counts bits in software):
// the Hamming distance is most of their time.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__POPCNT__)
#define ACSLAM_POPCOUNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define ACSLAM_POPCOUNT_CLONES
#endif

ACSLAM_POPCOUNT_CLONES
void guidedBest(const cv::Mat& a, const std::vector<cv::Point2f>& predicted, const cv::Mat& b,
                const std::vector<cv::KeyPoint>& bk, double radius, double ratio, int max_distance,
                std::vector<int>* best_for_b) {
  // bucket b's keypoints on a grid of radius-sized cells
  const float cell = static_cast<float>(radius);
  float maxx = 0, maxy = 0;
  for (const auto& k : bk) {
    maxx = std::max(maxx, k.pt.x);
    maxy = std::max(maxy, k.pt.y);
  }
  const int gw = static_cast<int>(maxx / cell) + 1, gh = static_cast<int>(maxy / cell) + 1;
  // the cells' keypoints in one array, each cell's in index order (a counting sort: a vector per
  // cell was a few hundred allocations per call)
  const int nb = static_cast<int>(bk.size());
  std::vector<int> cell_of(static_cast<std::size_t>(nb)), start(static_cast<std::size_t>(gw) * gh + 1, 0), members(cell_of.size());
  for (int j = 0; j < nb; ++j) {
    const int c = static_cast<int>(bk[j].pt.y / cell) * gw + static_cast<int>(bk[j].pt.x / cell);
    cell_of[static_cast<std::size_t>(j)] = c;
    ++start[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int j = 0; j < nb; ++j) members[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[static_cast<std::size_t>(j)])]++)] = j;
  }
  std::vector<int> best_dist_b(bk.size(), BestTwo::kNone);
  best_for_b->assign(bk.size(), -1);
  const float r2 = static_cast<float>(radius * radius);
  for (int i = 0; i < a.rows && i < static_cast<int>(predicted.size()); ++i) {
    const cv::Point2f p = predicted[static_cast<std::size_t>(i)];
    if (p.x < 0) continue;
    const int cx = static_cast<int>(p.x / cell), cy = static_cast<int>(p.y / cell);
    BestTwo m;
    for (int gy = std::max(0, cy - 1); gy <= std::min(gh - 1, cy + 1); ++gy)
      for (int gx = std::max(0, cx - 1); gx <= std::min(gw - 1, cx + 1); ++gx)
        for (int q = start[static_cast<std::size_t>(gy * gw + gx)]; q < start[static_cast<std::size_t>(gy * gw + gx) + 1]; ++q) {
          const int j = members[static_cast<std::size_t>(q)];
          const float dx = bk[static_cast<std::size_t>(j)].pt.x - p.x, dy = bk[static_cast<std::size_t>(j)].pt.y - p.y;
          if (dx * dx + dy * dy > r2) continue;
          m.add(hamming32(a.ptr<uint8_t>(i), b.ptr<uint8_t>(j)), j);
        }
    if (!m.accepted(ratio, max_distance)) continue;
    const auto bj = static_cast<std::size_t>(m.index);
    if (m.best < best_dist_b[bj]) {
      best_dist_b[bj] = m.best;
      (*best_for_b)[bj] = i;
    }
  }
}

ACSLAM_POPCOUNT_CLONES
void bruteForceScalar(const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance,
                      std::vector<std::pair<int, int>>* out) {
  for (int i = 0; i < a.rows; ++i) {
    const uint8_t* da = a.ptr<uint8_t>(i);
    BestTwo m;
    for (int j = 0; j < b.rows; ++j) m.add(hamming32(da, b.ptr<uint8_t>(j)), j);
    if (m.accepted(ratio, max_distance)) out->emplace_back(i, m.index);
  }
}

#if defined(__GNUC__) && defined(__x86_64__)
#define ACSLAM_HAVE_AVX512_POPCOUNT 1
bool haveAvx512Popcount() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vpopcntdq");
  }();
  return have;
}

// Eight train descriptors at a time in 64-bit lanes: the train set is transposed once (word k
// of descriptors j..j+7 in one register), so a query's distances to eight descriptors are four
// XORs, four VPOPCNTQs and three adds. Each lane keeps its nearest two as BestTwo would over the
// descriptors it sees (j = lane mod 8, in order); the lanes are then combined: the least
// distance, at the lowest index that has it, and as second the least of every other lane's
// best and the winning lane's second. Padding lanes have distance kNone.
// (GCC 12's AVX-512 min/max intrinsics pass an undefined vector that -Wmaybe-uninitialized
// flags: GCC bug 105593)
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
__attribute__((target("avx512f,avx512vpopcntdq")))
void bruteForceAvx512(const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance,
                      std::vector<std::pair<int, int>>* out) {
  const int n = b.rows, blocks = (n + 7) / 8;
  std::vector<uint64_t> words(static_cast<std::size_t>(blocks) * 32, 0);  // [block][word][lane]
  for (int j = 0; j < n; ++j) {
    const uint8_t* d = b.ptr<uint8_t>(j);
    for (int k = 0; k < 4; ++k) std::memcpy(&words[static_cast<std::size_t>((j / 8) * 32 + k * 8 + j % 8)], d + 8 * k, 8);
  }
  const __m512i none = _mm512_set1_epi64(BestTwo::kNone);
  const __m512i lanes = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const int tail = n % 8;
  const __mmask8 last_valid = tail == 0 ? static_cast<__mmask8>(0xff) : static_cast<__mmask8>((1u << tail) - 1);
  alignas(64) int64_t best_l[8], second_l[8], index_l[8];
  for (int i = 0; i < a.rows; ++i) {
    uint64_t q[4];
    std::memcpy(q, a.ptr<uint8_t>(i), 32);
    const __m512i q0 = _mm512_set1_epi64(static_cast<long long>(q[0])), q1 = _mm512_set1_epi64(static_cast<long long>(q[1]));
    const __m512i q2 = _mm512_set1_epi64(static_cast<long long>(q[2])), q3 = _mm512_set1_epi64(static_cast<long long>(q[3]));
    __m512i best = none, second = none, index = _mm512_set1_epi64(-1);
    for (int blk = 0; blk < blocks; ++blk) {
      const uint64_t* w = &words[static_cast<std::size_t>(blk) * 32];
      __m512i d = _mm512_popcnt_epi64(_mm512_xor_si512(_mm512_loadu_si512(w), q0));
      d = _mm512_add_epi64(d, _mm512_popcnt_epi64(_mm512_xor_si512(_mm512_loadu_si512(w + 8), q1)));
      d = _mm512_add_epi64(d, _mm512_popcnt_epi64(_mm512_xor_si512(_mm512_loadu_si512(w + 16), q2)));
      d = _mm512_add_epi64(d, _mm512_popcnt_epi64(_mm512_xor_si512(_mm512_loadu_si512(w + 24), q3)));
      if (blk == blocks - 1) d = _mm512_mask_blend_epi64(last_valid, none, d);
      // BestTwo::add per lane: d < best -> (second, best, index) = (best, d, j); else second = min(second, d)
      const __mmask8 lt = _mm512_cmplt_epi64_mask(d, best);
      second = _mm512_min_epi64(second, _mm512_max_epi64(best, d));
      index = _mm512_mask_blend_epi64(lt, index, _mm512_add_epi64(lanes, _mm512_set1_epi64(8LL * blk)));
      best = _mm512_min_epi64(best, d);
    }
    _mm512_store_si512(best_l, best);
    _mm512_store_si512(second_l, second);
    _mm512_store_si512(index_l, index);
    int win = -1;
    for (int l = 0; l < 8; ++l) {
      if (index_l[l] < 0) continue;
      if (win < 0 || best_l[l] < best_l[win] || (best_l[l] == best_l[win] && index_l[l] < index_l[win])) win = l;
    }
    if (win < 0) continue;
    BestTwo m;
    m.best = static_cast<int>(best_l[win]);
    m.index = static_cast<int>(index_l[win]);
    int64_t sec = second_l[win];
    for (int l = 0; l < 8; ++l)
      if (l != win) sec = std::min(sec, best_l[l]);
    m.second = static_cast<int>(sec);
    if (m.accepted(ratio, max_distance)) out->emplace_back(i, m.index);
  }
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

std::atomic<bool> simd_matching{true};

void bruteForce(const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance, std::vector<std::pair<int, int>>* out) {
#ifdef ACSLAM_HAVE_AVX512_POPCOUNT
  if (simd_matching.load(std::memory_order_relaxed) && haveAvx512Popcount()) return bruteForceAvx512(a, b, ratio, max_distance, out);
#endif
  bruteForceScalar(a, b, ratio, max_distance, out);
}

bool orbDescriptors(const cv::Mat& d) { return d.empty() || (d.type() == CV_8UC1 && d.cols == 32); }

}  // namespace

bool setSimdMatching(bool enabled) { return simd_matching.exchange(enabled); }

std::vector<std::pair<int, int>> matchOrbGuided(const cv::Mat& a, const std::vector<cv::Point2f>& predicted,
                                                const cv::Mat& b, const std::vector<cv::KeyPoint>& bk, double radius,
                                                double ratio, int max_distance) {
  CV_Assert(orbDescriptors(a) && orbDescriptors(b));
  std::vector<std::pair<int, int>> out;
  if (a.empty() || b.empty()) return out;
  std::vector<int> best_for_b;
  guidedBest(a, predicted, b, bk, radius, ratio, max_distance, &best_for_b);
  for (std::size_t j = 0; j < bk.size(); ++j)
    if (best_for_b[j] >= 0) out.emplace_back(best_for_b[j], static_cast<int>(j));
  return out;
}

std::vector<cv::Point2f> predictPixels(const RgbdFrame& a, const Eigen::Isometry3d& b_T_a, const PinholeCamera& camera,
                                       double margin) {
  std::vector<cv::Point2f> proj(a.points.size(), cv::Point2f(-1, -1));
  for (std::size_t i = 0; i < proj.size(); ++i) {
    if (!a.hasDepth(i)) continue;
    const Eigen::Vector3d p = b_T_a * a.points[i];
    if (p.z() < 0.05) continue;
    const double u = camera.fx * p.x() / p.z() + camera.cx, v = camera.fy * p.y() / p.z() + camera.cy;
    if (u < -margin || v < -margin || u > camera.width + margin || v > camera.height + margin) continue;
    proj[i] = cv::Point2f(static_cast<float>(std::max(0.0, u)), static_cast<float>(std::max(0.0, v)));
  }
  return proj;
}

std::vector<std::pair<int, int>> matchOrb(const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance) {
  CV_Assert(orbDescriptors(a) && orbDescriptors(b));
  std::vector<std::pair<int, int>> out;
  if (a.empty() || b.empty()) return out;
  bruteForce(a, b, ratio, max_distance, &out);
  return out;
}

}  // namespace acslam

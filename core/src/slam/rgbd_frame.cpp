#include "acslam/slam/rgbd_frame.h"

#include <algorithm>
#include <cmath>

namespace acslam {

int RgbdFrame::validPoints() const {
  int n = 0;
  for (const auto& p : points) n += p.z() > 0.0;
  return n;
}

OrbExtractor::OrbExtractor(const OrbParams& p)
    : orb_(cv::ORB::create(p.features, p.scale_factor, p.levels, p.edge_threshold, 0, 2, cv::ORB::HARRIS_SCORE,
                           p.patch_size, p.fast_threshold)) {}

RgbdFrame OrbExtractor::extract(const cv::Mat& gray, const cv::Mat& depth, const PinholeCamera& cam, double stamp) const {
  RgbdFrame f;
  f.stamp = stamp;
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
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(gw) * gh);
  for (int j = 0; j < static_cast<int>(bk.size()); ++j)
    grid[static_cast<std::size_t>(static_cast<int>(bk[j].pt.y / cell) * gw + static_cast<int>(bk[j].pt.x / cell))].push_back(j);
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
        for (int j : grid[static_cast<std::size_t>(gy * gw + gx)]) {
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
void bruteForce(const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance, std::vector<std::pair<int, int>>* out) {
  for (int i = 0; i < a.rows; ++i) {
    const uint8_t* da = a.ptr<uint8_t>(i);
    BestTwo m;
    for (int j = 0; j < b.rows; ++j) m.add(hamming32(da, b.ptr<uint8_t>(j)), j);
    if (m.accepted(ratio, max_distance)) out->emplace_back(i, m.index);
  }
}

bool orbDescriptors(const cv::Mat& d) { return d.empty() || (d.type() == CV_8UC1 && d.cols == 32); }

}  // namespace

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

std::vector<std::pair<int, int>> matchOrb(const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance) {
  CV_Assert(orbDescriptors(a) && orbDescriptors(b));
  std::vector<std::pair<int, int>> out;
  if (a.empty() || b.empty()) return out;
  bruteForce(a, b, ratio, max_distance, &out);
  return out;
}

}  // namespace acslam

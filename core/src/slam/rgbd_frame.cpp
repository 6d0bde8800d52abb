#include "acslam/slam/rgbd_frame.h"

#include <algorithm>
#include <cmath>
#include <cstring>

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

int hamming32(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int k = 0; k < 4; ++k) {
    uint64_t x, y;
    std::memcpy(&x, a + 8 * k, 8);
    std::memcpy(&y, b + 8 * k, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

std::vector<std::pair<int, int>> matchOrbGuided(const cv::Mat& a, const std::vector<cv::Point2f>& predicted,
                                                const cv::Mat& b, const std::vector<cv::KeyPoint>& bk, double radius,
                                                double ratio, int max_distance) {
  std::vector<std::pair<int, int>> out;
  if (a.empty() || b.empty()) return out;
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
  std::vector<int> best_for_b(bk.size(), -1), best_dist_b(bk.size(), 1 << 30);
  const float r2 = static_cast<float>(radius * radius);
  for (int i = 0; i < a.rows && i < static_cast<int>(predicted.size()); ++i) {
    const cv::Point2f p = predicted[static_cast<std::size_t>(i)];
    if (p.x < 0) continue;
    const int cx = static_cast<int>(p.x / cell), cy = static_cast<int>(p.y / cell);
    int best = 1 << 30, second = 1 << 30, bj = -1;
    for (int gy = std::max(0, cy - 1); gy <= std::min(gh - 1, cy + 1); ++gy)
      for (int gx = std::max(0, cx - 1); gx <= std::min(gw - 1, cx + 1); ++gx)
        for (int j : grid[static_cast<std::size_t>(gy * gw + gx)]) {
          const float dx = bk[static_cast<std::size_t>(j)].pt.x - p.x, dy = bk[static_cast<std::size_t>(j)].pt.y - p.y;
          if (dx * dx + dy * dy > r2) continue;
          const int d = hamming32(a.ptr<uint8_t>(i), b.ptr<uint8_t>(j));
          if (d < best) {
            second = best;
            best = d;
            bj = j;
          } else if (d < second) {
            second = d;
          }
        }
    if (bj < 0 || best > max_distance || (second < (1 << 30) && best > ratio * second)) continue;
    if (best < best_dist_b[static_cast<std::size_t>(bj)]) {
      best_dist_b[static_cast<std::size_t>(bj)] = best;
      best_for_b[static_cast<std::size_t>(bj)] = i;
    }
  }
  for (std::size_t j = 0; j < bk.size(); ++j)
    if (best_for_b[j] >= 0) out.emplace_back(best_for_b[j], static_cast<int>(j));
  return out;
}

std::vector<std::pair<int, int>> matchOrb(const cv::Mat& a, const cv::Mat& b, double ratio, int max_distance) {
  std::vector<std::pair<int, int>> out;
  if (a.empty() || b.empty()) return out;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;  // knnMatch appends: a fresh vector per call
  matcher.knnMatch(a, b, knn, 2);
  for (const auto& m : knn) {
    if (m.empty() || m[0].distance > max_distance) continue;
    if (m.size() > 1 && m[0].distance > ratio * m[1].distance) continue;
    out.emplace_back(m[0].queryIdx, m[0].trainIdx);
  }
  return out;
}

}  // namespace acslam

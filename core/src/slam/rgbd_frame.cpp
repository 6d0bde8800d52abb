#include "acslam/slam/rgbd_frame.h"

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

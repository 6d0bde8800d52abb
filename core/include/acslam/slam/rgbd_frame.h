// ORB features of one RGB-D frame with their 3D points in the camera (optical) frame.
// Works on any RGB-D frames (gray image + metric depth); nothing here knows the simulator.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "acslam/slam/depth_icp.h"
#include "acslam/slam/orb_features.h"

namespace acslam {

struct PinholeCamera {
  double fx = 138.56, fy = 138.56, cx = 79.5, cy = 59.5;  // OpenCV convention: pixel centres at integers
  int width = 160, height = 120;
  double min_depth = 0.3, max_depth = 5.0;
  Eigen::Vector3d backProject(double u, double v, double z) const { return {(u - cx) * z / fx, (v - cy) * z / fy, z}; }
};

struct OrbParams {
  int features = 400;
  float scale_factor = 1.2f;
  int levels = 4;
  int edge_threshold = 15;  // small images: 15 px patches instead of ORB's 31
  int patch_size = 15;
  int fast_threshold = 12;
  // cv::ORB itself instead of OrbFeatures (the same features, bit for bit, at about twice the
  // time on 160x120 images); patch_size 31 always uses cv::ORB (its learned test pattern)
  bool opencv = false;
};

struct RgbdFrame {
  double stamp = 0;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;                  // CV_8UC1, 32 bytes per keypoint
  std::vector<Eigen::Vector3d> points;  // camera frame; z = 0 when the depth is invalid
  DepthCloud cloud;                     // the subsampled depth (TrackerParams::depth_icp), or empty
  int validPoints() const;
  bool hasDepth(std::size_t i) const { return points[i].z() > 0.0; }
};

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbParams& params = {});
  // gray: CV_8UC1; depth: CV_32FC1 metres, 0 or NaN = invalid. Keypoints without valid depth
  // are kept (for matching) with z = 0.
  RgbdFrame extract(const cv::Mat& gray, const cv::Mat& depth, const PinholeCamera& camera, double stamp) const;

 private:
  cv::Ptr<cv::ORB> orb_;               // when params.opencv or patch_size 31
  std::optional<OrbFeatures> features_;  // otherwise
};

// Hamming distance of two 32-byte ORB descriptors (inline: the matchers' inner loop).
inline int hamming32(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int k = 0; k < 4; ++k) {
    uint64_t x, y;
    std::memcpy(&x, a + 8 * k, 8);
    std::memcpy(&y, b + 8 * k, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

// Guided matching: each keypoint of `a` with a predicted pixel position (predicted[i].x >= 0)
// is compared only with the keypoints of `b` within `radius` pixels of it; ratio test and
// distance cap as matchOrb. Returns pairs (index in a, index in b), one per b keypoint at most.
std::vector<std::pair<int, int>> matchOrbGuided(const cv::Mat& a, const std::vector<cv::Point2f>& predicted,
                                                const cv::Mat& b, const std::vector<cv::KeyPoint>& b_keypoints,
                                                double radius = 20.0, double ratio = 0.8, int max_distance = 64);

// The predicted pixels for matchOrbGuided: where frame a's points with depth land in a camera
// at b_T_a (a's frame seen from b's); (-1, -1) for points without depth, behind the camera or
// more than `margin` px outside the image (clamped to it otherwise).
std::vector<cv::Point2f> predictPixels(const RgbdFrame& a, const Eigen::Isometry3d& b_T_a, const PinholeCamera& camera,
                                       double margin);

// Brute-force Hamming matching with Lowe's ratio test and a distance cap: returns pairs
// (index in a, index in b). On CPUs with AVX-512 VPOPCNTQ eight train descriptors are compared
// at once (the same result).
std::vector<std::pair<int, int>> matchOrb(const cv::Mat& a, const cv::Mat& b, double ratio = 0.8, int max_distance = 64);

// false: matchOrb uses its portable loop even where AVX-512 is available (for the tests that
// compare the two); returns the previous setting.
bool setSimdMatching(bool enabled);

}  // namespace acslam

#include "acslam/metrics/map_quality.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "acslam/errors.h"

namespace acslam {
namespace {

inline float imageValue(int8_t v) {
  if (v < 0) return 0.5f;
  return v >= 65 ? 0.0f : 1.0f;
}

double ssimOf(const cv::Mat& a, const cv::Mat& b) {
  const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
  cv::Mat mu_a, mu_b, aa, bb, ab;
  const cv::Size k(11, 11);
  cv::GaussianBlur(a, mu_a, k, 1.5);
  cv::GaussianBlur(b, mu_b, k, 1.5);
  cv::GaussianBlur(a.mul(a), aa, k, 1.5);
  cv::GaussianBlur(b.mul(b), bb, k, 1.5);
  cv::GaussianBlur(a.mul(b), ab, k, 1.5);
  const cv::Mat mu_a2 = mu_a.mul(mu_a), mu_b2 = mu_b.mul(mu_b), mu_ab = mu_a.mul(mu_b);
  const cv::Mat s_a = aa - mu_a2, s_b = bb - mu_b2, s_ab = ab - mu_ab;
  cv::Mat num = (2 * mu_ab + C1).mul(2 * s_ab + C2);
  cv::Mat den = (mu_a2 + mu_b2 + C1).mul(s_a + s_b + C2);
  cv::Mat map;
  cv::divide(num, den, map);
  return cv::mean(map)[0];
}

}  // namespace

MapQuality compareMaps(const GridMap& map, const GridMap& truth, const Pose2D& T, double margin) {
  MapQuality q;
  if (truth.empty()) throw MapError("compareMaps: the ground-truth grid is empty");
  int x0 = truth.width(), y0 = truth.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < truth.height(); ++y)
    for (int x = 0; x < truth.width(); ++x)
      if (truth.at(x, y) == 0) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  if (x1 < 0) throw MapError("compareMaps: the ground truth has no free cell");
  const int m = static_cast<int>(std::ceil(margin / truth.resolution()));
  x0 = std::max(0, x0 - m);
  y0 = std::max(0, y0 - m);
  x1 = std::min(truth.width() - 1, x1 + m);
  y1 = std::min(truth.height() - 1, y1 + m);
  q.width = x1 - x0 + 1;
  q.height = y1 - y0 + 1;
  cv::Mat a(q.height, q.width, CV_32F), b(q.height, q.width, CV_32F);
  const double c = std::cos(T.yaw), s = std::sin(T.yaw);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Point2D p = truth.cellCenter(x, y);
      // truth frame -> map frame
      const double dx = p.x - T.x, dy = p.y - T.y;
      Cell cm;
      const int8_t v = map.worldToCell({c * dx + s * dy, -s * dx + c * dy}, &cm) ? map.at(cm) : GridMap::kUnknown;
      a.at<float>(y - y0, x - x0) = imageValue(v);
      b.at<float>(y - y0, x - x0) = imageValue(truth.at(x, y));
    }
  cv::Mat d = a - b;
  q.mse = cv::mean(d.mul(d))[0];
  q.ssim = ssimOf(a, b);
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(a, ma, sa);
  cv::meanStdDev(b, mb, sb);
  const double cov = cv::mean((a - ma[0]).mul(b - mb[0]))[0];
  q.ncc = (sa[0] > 0 && sb[0] > 0) ? cov / (sa[0] * sb[0]) : (cv::norm(a, b, cv::NORM_L1) == 0 ? 1.0 : 0.0);
  const double na = cv::norm(a), nb = cv::norm(b);
  q.cs = (na > 0 && nb > 0) ? a.dot(b) / (na * nb) : 0.0;
  return q;
}

}  // namespace acslam

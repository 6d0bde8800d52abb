#include "acslam/metrics/trajectory_error.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace acslam {

namespace {
void checkSizes(const std::vector<Point2D>& est, const std::vector<Point2D>& truth, const char* what) {
  if (est.size() != truth.size())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(est.size()) + " estimated positions against " +
                                std::to_string(truth.size()) + " true ones");
}
}  // namespace

double rmse2D(const std::vector<Point2D>& est, const std::vector<Point2D>& truth) {
  checkSizes(est, truth, "rmse2D");
  if (est.empty()) return 0.0;
  double s = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double dx = est[i].x - truth[i].x, dy = est[i].y - truth[i].y;
    s += dx * dx + dy * dy;
  }
  return std::sqrt(s / static_cast<double>(est.size()));
}

AlignedAte alignedAte2D(const std::vector<Point2D>& est, const std::vector<Point2D>& truth) {
  checkSizes(est, truth, "alignedAte2D");
  AlignedAte a;
  a.n = est.size();
  if (a.n < 2) {
    a.rmse = rmse2D(est, truth);
    return a;
  }
  // centroids, then the rotation maximising sum (R e_i) . t_i over the centred positions: in the
  // plane its angle is atan2(sum e x t, sum e . t) (Horn's closed form reduces to this)
  Point2D me, mt;
  for (std::size_t i = 0; i < a.n; ++i) {
    me.x += est[i].x, me.y += est[i].y;
    mt.x += truth[i].x, mt.y += truth[i].y;
  }
  const double inv = 1.0 / static_cast<double>(a.n);
  me.x *= inv, me.y *= inv, mt.x *= inv, mt.y *= inv;
  double dot = 0.0, cross = 0.0;
  for (std::size_t i = 0; i < a.n; ++i) {
    const double ex = est[i].x - me.x, ey = est[i].y - me.y, tx = truth[i].x - mt.x, ty = truth[i].y - mt.y;
    dot += ex * tx + ey * ty;
    cross += ex * ty - ey * tx;
  }
  a.yaw = (dot == 0.0 && cross == 0.0) ? 0.0 : std::atan2(cross, dot);
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  a.translation = {mt.x - (c * me.x - s * me.y), mt.y - (s * me.x + c * me.y)};
  double sum = 0.0;
  for (std::size_t i = 0; i < a.n; ++i) {
    const double x = c * est[i].x - s * est[i].y + a.translation.x, y = s * est[i].x + c * est[i].y + a.translation.y;
    sum += (x - truth[i].x) * (x - truth[i].x) + (y - truth[i].y) * (y - truth[i].y);
  }
  a.rmse = std::sqrt(sum * inv);
  return a;
}

}  // namespace acslam

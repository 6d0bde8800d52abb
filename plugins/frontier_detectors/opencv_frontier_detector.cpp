#include "acslam/plugins/opencv_frontier_detector.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "acslam/errors.h"
#include "acslam/frontier_utils.h"

namespace acslam {

void OpenCvFrontierDetector::onInitialize() {
  {
    std::lock_guard<std::mutex> lock(memo_mutex_);
    memo_.valid = false;  // new parameters, new results
  }
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  thr_ = thresholdsFrom(p, id());
  canny_low_ = p.getDouble("canny_low");
  canny_high_ = p.getDouble("canny_high");
  if (canny_low_ > canny_high_)
    throw PluginError(id() + ": canny_low " + std::to_string(canny_low_) + " > canny_high " + std::to_string(canny_high_));
  obstacle_margin_ = static_cast<int>(p.getInt("obstacle_margin"));
  min_radius_ = p.getDouble("min_radius");
  split_length_ = p.getDouble("split_length");
}

Frontiers OpenCvFrontierDetector::detect(const ExplorationContext& context) {
  requireInitialized("OpenCvFrontierDetector::detect");
  const GridMap* m = context.map(map_);
  if (!m || m->empty()) return {};
  return detectOnMap(*m);
}

Frontiers OpenCvFrontierDetector::detectOnMap(const GridMap& map) const {
  std::lock_guard<std::mutex> lock(memo_mutex_);
  Memo& m = memo_;
  if (m.valid && m.w == map.width() && m.h == map.height() && m.res == map.resolution() &&
      m.origin.x == map.origin().x && m.origin.y == map.origin().y && m.origin.yaw == map.origin().yaw &&
      m.data == map.data())
    return m.out;
  m.valid = false;  // (stays invalid if compute throws)
  ++runs_;
  m.out = compute(map);
  m.w = map.width();
  m.h = map.height();
  m.res = map.resolution();
  m.origin = map.origin();
  m.data = map.data();
  m.valid = true;
  return m.out;
}

std::size_t OpenCvFrontierDetector::runs() const {
  std::lock_guard<std::mutex> lock(memo_mutex_);
  return runs_;
}

// Whether the minimum enclosing circle of `pts` has a radius above r_min, as
// cv::minEnclosingCircle says. Its radius r lies between half the bounding box's longer side
// and half its diagonal: when both bounds fall on one side of r_min by more than kMargin cells
// (far beyond OpenCV's float rounding and its 1e-4 slack), that side is the answer, and the
// circle is only computed in between. minEnclosingCircle is exact but quadratic on long
// contours; it was 3 % of a MEXP run.
bool OpenCvFrontierDetector::enclosingRadiusAbove(const std::vector<cv::Point>& pts, double r_min) {
  constexpr double kMargin = 0.05;
  if (pts.empty()) return 0.0 > r_min;
  const cv::Rect box = cv::boundingRect(pts);
  const double wx = box.width - 1, wy = box.height - 1;  // extents between the extreme points
  if (0.5 * std::max(wx, wy) > r_min + kMargin) return true;
  if (0.5 * std::sqrt(wx * wx + wy * wy) < r_min - kMargin) return false;
  cv::Point2f c;
  float r = 0;
  cv::minEnclosingCircle(pts, c, r);
  return r > r_min;
}

Frontiers OpenCvFrontierDetector::compute(const GridMap& map) const { return computeIn(map, true); }

Frontiers OpenCvFrontierDetector::detectWholeGrid(const GridMap& map) const { return computeIn(map, false); }

// The image of a grid is 205 wherever a cell is neither free nor occupied, and every step below
// is local (Canny's 3 x 3 Sobel and suppression, dilations, contours of the frontier cells,
// which are free) and translation invariant on integer cells. So the steps run on the bounding
// box of the free and occupied cells grown by kCropMargin cells (clipped to the grid): outside
// it the whole grid's image is uniform 205, with no gradient, edge or frontier within two cells
// of the box's border, and Canny's replicated border and findContours' zeroed border fall on
// the same uniform values. Contours and cells go back to grid coordinates before anything
// reads their position (the min_radius test's float circle among them). The grids of a run
// keep a border of about 40 unknown cells on each side: a third of the cells.
Frontiers OpenCvFrontierDetector::computeIn(const GridMap& map, bool crop) const {
  constexpr int kCropMargin = 4;
  const int W = map.width(), H = map.height();
  if (W < 3 || H < 3) return {};
  int x0 = 0, y0 = 0, x1 = W - 1, y1 = H - 1;
  if (crop) {
    x0 = W;
    y0 = H;
    x1 = -1;
    y1 = -1;
    for (int y = 0; y < H; ++y) {
      const int8_t* row = map.data().data() + static_cast<std::size_t>(y) * W;
      int first = -1, last = -1;
      for (int x = 0; x < W; ++x)
        if (thr_.isFree(row[x]) || thr_.isOccupied(row[x])) {
          first = x;
          break;
        }
      if (first < 0) continue;
      for (int x = W - 1; x >= first; --x)
        if (thr_.isFree(row[x]) || thr_.isOccupied(row[x])) {
          last = x;
          break;
        }
      x0 = std::min(x0, first);
      x1 = std::max(x1, last);
      y0 = std::min(y0, y);
      y1 = y;
    }
    if (x1 < 0) return {};  // no free cell: no frontier cell
    x0 = std::max(0, x0 - kCropMargin);
    y0 = std::max(0, y0 - kCropMargin);
    x1 = std::min(W - 1, x1 + kCropMargin);
    y1 = std::min(H - 1, y1 + kCropMargin);
  }
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;  // at least min(W, 5) and min(H, 5): >= 3
  // Image row y is grid row y0 + y (no flip needed: the result goes back to grid cells).
  cv::Mat img(h, w, CV_8UC1), obstacles(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    unsigned char* ir = img.ptr<unsigned char>(y);
    unsigned char* orow = obstacles.ptr<unsigned char>(y);
    for (int x = 0; x < w; ++x) {
      const int8_t v = map.at(x0 + x, y0 + y);
      const bool occ = thr_.isOccupied(v);
      ir[x] = occ ? 0 : (thr_.isFree(v) ? 255 : 205);
      orow[x] = occ ? 255 : 0;
    }
  }
  cv::Mat edges;
  cv::Canny(img, edges, canny_low_, canny_high_);
  // Edges within obstacle_margin of an obstacle are walls, not frontiers.
  if (obstacle_margin_ > 0) {
    cv::Mat grown;
    const int k = 2 * obstacle_margin_ + 1;
    cv::dilate(obstacles, grown, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
    edges.setTo(0, grown);
  }
  // Frontier cells: free cells touching unknown, on (or next to) a Canny edge.
  cv::Mat near_edge;
  cv::dilate(edges, near_edge, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::Mat mask = cv::Mat::zeros(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const unsigned char* er = near_edge.ptr<unsigned char>(y);
    unsigned char* mr = mask.ptr<unsigned char>(y);
    for (int x = 0; x < w; ++x)
      if (er[x] && isFrontierCell(map, x0 + x, y0 + y, thr_)) mr[x] = 255;
  }
  // Group with external contours of the (slightly thickened) frontier mask.
  cv::Mat thick;
  cv::dilate(mask, thick, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(thick, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::Mat labels = cv::Mat::zeros(h, w, CV_32SC1);
  for (std::size_t i = 0; i < contours.size(); ++i)
    cv::drawContours(labels, contours, static_cast<int>(i), cv::Scalar(static_cast<int>(i) + 1), cv::FILLED);
  std::vector<std::vector<Cell>> groups(contours.size());
  for (int y = 0; y < h; ++y) {
    const unsigned char* mr = mask.ptr<unsigned char>(y);
    const int* lr = labels.ptr<int>(y);
    for (int x = 0; x < w; ++x)
      if (mr[x] && lr[x] > 0) groups[static_cast<std::size_t>(lr[x] - 1)].push_back({x0 + x, y0 + y});
  }
  Frontiers out;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i].empty()) continue;
    if (min_radius_ > 0) {
      for (cv::Point& p : contours[i]) p += cv::Point(x0, y0);
      if (!enclosingRadiusAbove(contours[i], min_radius_)) continue;
    }
    if (split_length_ > 0) {
      const int steps = static_cast<int>(std::lround(0.5 * split_length_ / map.resolution()));
      for (auto& piece : splitFrontierCells(groups[i], steps)) out.push_back(makeFrontier(map, std::move(piece), id()));
    } else {
      out.push_back(makeFrontier(map, std::move(groups[i]), id()));
    }
  }
  return out;
}

}  // namespace acslam

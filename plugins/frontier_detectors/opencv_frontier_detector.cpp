#include "acslam/plugins/opencv_frontier_detector.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/imgproc.hpp>

#include "acslam/errors.h"
#include "acslam/frontier_utils.h"

namespace acslam {
namespace {

// 16 cells at a time (SSE2, every x86-64; elsewhere cell by cell): the image and obstacle rows
// of a grid row, as the per-cell rule (occupied 0 / 255, free 255 / 0, anything else 205 / 0).
#if defined(__SSE2__)
struct ClassMasks {
  // v >= occupied_from and 0 <= v < free_below as signed byte compares (thresholds outside
  // the byte range make the mask all or nothing)
  int occ_mode, free_mode;  // -1: none, 1: all, 0: compare
  __m128i occ_gt, free_lt;
  explicit ClassMasks(const OccupancyThresholds& t) {
    occ_mode = t.occupied_from > 127 ? -1 : t.occupied_from <= -128 ? 1 : 0;
    free_mode = t.free_below > 127 ? 1 : t.free_below <= -128 ? -1 : 0;
    occ_gt = _mm_set1_epi8(static_cast<char>(occ_mode == 0 ? t.occupied_from - 1 : 0));
    free_lt = _mm_set1_epi8(static_cast<char>(free_mode == 0 ? t.free_below : 0));
  }
  __m128i occupied(__m128i v) const {
    return occ_mode == 0 ? _mm_cmpgt_epi8(v, occ_gt) : _mm_set1_epi8(occ_mode > 0 ? -1 : 0);
  }
  __m128i free(__m128i v) const {
    const __m128i nonneg = _mm_cmpgt_epi8(v, _mm_set1_epi8(-1));
    const __m128i below = free_mode == 0 ? _mm_cmplt_epi8(v, free_lt) : _mm_set1_epi8(free_mode > 0 ? -1 : 0);
    return _mm_and_si128(nonneg, below);
  }
};

#else
struct ClassMasks {
  explicit ClassMasks(const OccupancyThresholds&) {}
};
#endif

void classifyRow(const int8_t* src, int n, const OccupancyThresholds& thr, const ClassMasks& cm, unsigned char* img,
                 unsigned char* obstacles) {
  int x = 0;
#if defined(__SSE2__)
  const __m128i v205 = _mm_set1_epi8(static_cast<char>(205));
  for (; x + 16 <= n; x += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + x));
    const __m128i occ = cm.occupied(v), fr = _mm_andnot_si128(occ, cm.free(v));
    // occupied 0, free 255, else 205
    const __m128i im = _mm_or_si128(fr, _mm_andnot_si128(_mm_or_si128(occ, fr), v205));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(img + x), im);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(obstacles + x), occ);
  }
#else
  (void)cm;
#endif
  for (; x < n; ++x) {
    const bool occ = thr.isOccupied(src[x]);
    img[x] = occ ? 0 : (thr.isFree(src[x]) ? 255 : 205);
    obstacles[x] = occ ? 255 : 0;
  }
}

// whether the 16 bytes at p are all zero (false without SSE2: the caller then tests each)
inline bool zero16(const unsigned char* p) {
#if defined(__SSE2__)
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  return _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_setzero_si128())) == 0xffff;
#else
  (void)p;
  return false;
#endif
}

}  // namespace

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
  m.out = compute(map, /*crop=*/true);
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

void OpenCvFrontierDetector::imageRow(const int8_t* cells, int n, const OccupancyThresholds& thr, unsigned char* image,
                                      unsigned char* obstacles) {
  classifyRow(cells, n, thr, ClassMasks(thr), image, obstacles);
}

Frontiers OpenCvFrontierDetector::detectWholeGrid(const GridMap& map) const { return compute(map, /*crop=*/false); }

// The image of a grid is 205 wherever a cell is neither free nor occupied, and every step below
// is local (Canny's 3 x 3 Sobel and suppression, dilations, contours of the frontier cells,
// which are free) and translation invariant on integer cells. So the steps run on the bounding
// box of the free and occupied cells grown by kCropMargin cells (clipped to the grid): outside
// it the whole grid's image is uniform 205, with no gradient, edge or frontier within two cells
// of the box's border, and Canny's replicated border and findContours' zeroed border fall on
// the same uniform values. Contours and cells go back to grid coordinates before anything
// reads their position (the min_radius test's float circle among them). The grids of a run
// keep a border of about 40 unknown cells on each side: a third of the cells.
Frontiers OpenCvFrontierDetector::compute(const GridMap& map, bool crop) const {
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
    if (x1 < 0) return {};  // no free or occupied cell: no frontier cell
    x0 = std::max(0, x0 - kCropMargin);
    y0 = std::max(0, y0 - kCropMargin);
    x1 = std::min(W - 1, x1 + kCropMargin);
    y1 = std::min(H - 1, y1 + kCropMargin);
  }
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;  // at least min(W, 5) and min(H, 5): >= 3
  // Image row y is grid row y0 + y (no flip needed: the result goes back to grid cells).
  cv::Mat img(h, w, CV_8UC1), obstacles(h, w, CV_8UC1);
  const ClassMasks cm(thr_);
  for (int y = 0; y < h; ++y)
    classifyRow(map.data().data() + map.index(x0, y0 + y), w, thr_, cm, img.ptr<unsigned char>(y),
                obstacles.ptr<unsigned char>(y));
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
    for (int x = 0; x < w; ++x) {
      if (x + 16 <= w && zero16(er + x)) {  // most of a row is far from any edge
        x += 15;
        continue;
      }
      if (er[x] && isFrontierCell(map, x0 + x, y0 + y, thr_)) mr[x] = 255;
    }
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
    for (int x = 0; x < w; ++x) {
      if (x + 16 <= w && zero16(mr + x)) {
        x += 15;
        continue;
      }
      if (mr[x] && lr[x] > 0) groups[static_cast<std::size_t>(lr[x] - 1)].push_back({x0 + x, y0 + y});
    }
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

#include "acslam/sim/geometry.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "acslam/map_io.h"

namespace acslam {
namespace sim {
namespace {

// Separating-axis test between an axis-aligned square cell and a box footprint.
bool boxOverlapsCell(const Box& b, double x0, double y0, double x1, double y1) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double hx = 0.5 * b.size[0], hy = 0.5 * b.size[1];
  // box extents on the world axes
  const double ex = std::fabs(c) * hx + std::fabs(s) * hy;
  const double ey = std::fabs(s) * hx + std::fabs(c) * hy;
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), h = 0.5 * (x1 - x0);
  if (std::fabs(b.center[0] - cx) > ex + h || std::fabs(b.center[1] - cy) > ey + h) return false;
  // cell extents on the box axes
  const double dx = cx - b.center[0], dy = cy - b.center[1];
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double r = h * (std::fabs(c) + std::fabs(s));
  return std::fabs(lx) <= hx + r && std::fabs(ly) <= hy + r;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

RasterExtent rasterExtent(const WorldSpec& spec) {
  const double res = spec.resolution;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Box& b : spec.boxes) {
    // exact extents of the rotated footprint
    const double c = std::fabs(std::cos(b.yaw)), s = std::fabs(std::sin(b.yaw));
    const double ex = 0.5 * (c * b.size[0] + s * b.size[1]), ey = 0.5 * (s * b.size[0] + c * b.size[1]);
    x0 = std::min(x0, b.center[0] - ex);
    x1 = std::max(x1, b.center[0] + ex);
    y0 = std::min(y0, b.center[1] - ey);
    y1 = std::max(y1, b.center[1] + ey);
  }
  for (const RobotSpec& r : spec.robots) {
    x0 = std::min(x0, r.pose.x);
    x1 = std::max(x1, r.pose.x);
    y0 = std::min(y0, r.pose.y);
    y1 = std::max(y1, r.pose.y);
  }
  const double margin = 0.5;
  RasterExtent e;
  e.origin_x = std::floor((x0 - margin) / res) * res;
  e.origin_y = std::floor((y0 - margin) / res) * res;
  e.width = std::ceil((x1 + margin - e.origin_x) / res);
  e.height = std::ceil((y1 + margin - e.origin_y) / res);
  return e;
}

WorldGeometry::WorldGeometry(const WorldSpec& spec)
    : wall_height_(spec.wall_height), wall_texture_(spec.texture), floor_texture_(spec.floor_texture),
      boxes_(spec.boxes) {
  GridMap map;
  if (!spec.map_path.empty()) {
    try {
      map = loadMap(spec.map_path);
    } catch (const MapError& e) {
      throw WorldError("world " + spec.file + ": key 'map' = '" + spec.map_path + "': " + e.what());
    }
    if (std::fabs(map.origin().yaw) > 1e-9)
      throw WorldError("world " + spec.file + ": key 'map': rotated map origins (yaw " + fmt(map.origin().yaw) +
                       ") are not supported");
    res_ = map.resolution();
    ox_ = map.origin().x;
    oy_ = map.origin().y;
    w_ = map.width();
    h_ = map.height();
    if (!(static_cast<double>(w_) * h_ <= kMaxRasterCells))
      throw WorldError("world " + spec.file + ": key 'map' = '" + spec.map_path + "' is " + std::to_string(w_) + " x " +
                       std::to_string(h_) + " cells, more than the limit of " + fmt(kMaxRasterCells) + " cells");
  } else {
    const RasterExtent e = rasterExtent(spec);
    res_ = spec.resolution;
    ox_ = e.origin_x;
    oy_ = e.origin_y;
    if (!(e.width * e.height <= kMaxRasterCells))
      throw WorldError("world " + spec.file + ": the boxes and robots span " + fmt(e.width * res_) + " x " +
                       fmt(e.height * res_) + " m from (" + fmt(ox_) + ", " + fmt(oy_) + "): at key 'resolution' = " +
                       fmt(res_) + " that is a raster of " + fmt(e.width) + " x " + fmt(e.height) +
                       " cells, more than the limit of " + fmt(kMaxRasterCells) + " cells");
    w_ = static_cast<int>(e.width);
    h_ = static_cast<int>(e.height);
  }
  const std::size_t n = static_cast<std::size_t>(w_) * h_;
  wall_.assign(n, 0);
  if (!map.empty()) {
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) wall_[idx(x, y)] = map.at(x, y) != 0 ? 1 : 0;  // not free -> solid
    max_height_ = wall_height_;
  }
  // Box references per cell (CSR).
  std::vector<std::vector<uint32_t>> refs(n);
  for (uint32_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    max_height_ = std::max(max_height_, b.zmax());
    const double r = 0.5 * std::hypot(b.size[0], b.size[1]);
    const int cx0 = std::max(0, static_cast<int>(std::floor((b.center[0] - r - ox_) / res_)));
    const int cx1 = std::min(w_ - 1, static_cast<int>(std::floor((b.center[0] + r - ox_) / res_)));
    const int cy0 = std::max(0, static_cast<int>(std::floor((b.center[1] - r - oy_) / res_)));
    const int cy1 = std::min(h_ - 1, static_cast<int>(std::floor((b.center[1] + r - oy_) / res_)));
    for (int y = cy0; y <= cy1; ++y)
      for (int x = cx0; x <= cx1; ++x) {
        const double X0 = ox_ + x * res_, Y0 = oy_ + y * res_;
        if (boxOverlapsCell(b, X0, Y0, X0 + res_, Y0 + res_)) refs[idx(x, y)].push_back(i);
      }
  }
  box_begin_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) box_begin_[i + 1] = box_begin_[i] + static_cast<uint32_t>(refs[i].size());
  box_ids_.reserve(box_begin_[n] + 1);
  for (const auto& r : refs) box_ids_.insert(box_ids_.end(), r.begin(), r.end());
  box_ids_.push_back(0);  // keeps &box_ids_[end] valid
  for (const Box& b : boxes_) {
    box_cs_.push_back(std::cos(b.yaw));
    box_cs_.push_back(std::sin(b.yaw));
  }
  // Bounding box of the solids.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      if (!wall_[idx(x, y)] && box_begin_[idx(x, y) + 1] == box_begin_[idx(x, y)]) continue;
      x0 = std::min(x0, ox_ + x * res_);
      y0 = std::min(y0, oy_ + y * res_);
      x1 = std::max(x1, ox_ + (x + 1) * res_);
      y1 = std::max(y1, oy_ + (y + 1) * res_);
    }
  content_ = x1 >= x0 ? Bounds{x0, y0, x1, y1} : bounds();
  // Euclidean distance transform of the free cells (solid cells are the zeros).
  cv::Mat free_mask(h_, w_, CV_8UC1);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x)
      free_mask.at<uint8_t>(y, x) = (wall_[idx(x, y)] || box_begin_[idx(x, y) + 1] != box_begin_[idx(x, y)]) ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  free_dist_.assign(dist.begin<float>(), dist.end<float>());
}

Bounds WorldGeometry::bounds() const { return {ox_, oy_, ox_ + w_ * res_, oy_ + h_ * res_}; }

bool WorldGeometry::solidNear(double x, double y, double radius, double zlo, double zhi, std::string* what) const {
  if (zlo <= wall_height_) {
    const int r = static_cast<int>(std::ceil(radius / res_)) + 1;
    const int cx = static_cast<int>(std::floor((x - ox_) / res_)), cy = static_cast<int>(std::floor((y - oy_) / res_));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int gx = cx + dx, gy = cy + dy;
        if (!inRaster(gx, gy) || !wallCell(gx, gy)) continue;
        // distance from (x, y) to the cell square
        const double X0 = ox_ + gx * res_, Y0 = oy_ + gy * res_;
        const double qx = std::clamp(x, X0, X0 + res_), qy = std::clamp(y, Y0, Y0 + res_);
        if (std::hypot(qx - x, qy - y) < radius) {
          if (what) *what = "a solid map cell at (" + fmt(X0 + 0.5 * res_) + ", " + fmt(Y0 + 0.5 * res_) + ")";
          return true;
        }
      }
  }
  for (const Box& b : boxes_) {
    if (b.zmax() < zlo || b.zmin() > zhi) continue;
    if (b.containsXY(x, y, radius)) {
      if (what) *what = "box '" + b.name + "'";
      return true;
    }
  }
  return false;
}

GridMap WorldGeometry::obstacleGrid(double zlo, double zhi) const {
  GridMap g(w_, h_, res_, {ox_, oy_, 0.0}, 0);
  for (int y = 0; y < h_; ++y)
    for (int x = 0; x < w_; ++x) {
      if (zlo <= wall_height_ && wallCell(x, y)) {
        g.set(x, y, 100);
        continue;
      }
      const double px = ox_ + (x + 0.5) * res_, py = oy_ + (y + 0.5) * res_;
      for (const uint32_t* b = cellBoxesBegin(x, y); b != cellBoxesEnd(x, y); ++b) {
        const Box& box = boxes_[*b];
        if (box.zmax() >= zlo && box.zmin() <= zhi && box.containsXY(px, py)) {
          g.set(x, y, 100);
          break;
        }
      }
    }
  return g;
}

GridMap WorldGeometry::reachableFree(const std::vector<Point2D>& seeds) const {
  GridMap obst = obstacleGrid(0.0, kGroundRobotHeight);
  GridMap out(w_, h_, res_, {ox_, oy_, 0.0}, -1);
  std::deque<Cell> q;
  for (const Point2D& s : seeds) {
    Cell c;
    if (obst.worldToCell(s, &c) && obst.at(c) == 0 && out.at(c) != 0) {
      out.set(c, 0);
      q.push_back(c);
    }
  }
  static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop_front();
    for (int k = 0; k < 4; ++k) {
      const int nx = c.x + dx[k], ny = c.y + dy[k];
      if (!out.inBounds(nx, ny) || out.at(nx, ny) == 0 || obst.at(nx, ny) != 0) continue;
      out.set(nx, ny, 0);
      q.push_back({nx, ny});
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    if (obst.data()[i] == 100) out.data()[i] = 100;
  return out;
}

std::unique_ptr<World> openWorld(const std::string& path) { return openWorld(loadWorld(path)); }

std::unique_ptr<World> openWorld(WorldSpec spec) {
  auto w = std::make_unique<World>();
  w->geometry = std::make_unique<WorldGeometry>(spec);
  const WorldGeometry& g = *w->geometry;
  const Bounds b = g.bounds();
  std::vector<Point2D> seeds;
  for (std::size_t i = 0; i < spec.robots.size(); ++i) {
    const RobotSpec& r = spec.robots[i];
    const std::string key = "robots[" + std::to_string(i) + "]";
    const std::string pose = "[" + fmt(r.pose.x) + ", " + fmt(r.pose.y) + ", " + fmt(r.pose.yaw) + "]";
    if (r.pose.x < b.min_x || r.pose.x > b.max_x || r.pose.y < b.min_y || r.pose.y > b.max_y)
      throw WorldError("world " + spec.file + ": key '" + key + ".pose' = '" + pose + "' of '" + r.name +
                       "' is outside the world bounds [" + fmt(b.min_x) + ", " + fmt(b.max_x) + "] x [" +
                       fmt(b.min_y) + ", " + fmt(b.max_y) + "]");
    std::string what;
    if (r.type == AgentType::Ground) {
      if (g.solidNear(r.pose.x, r.pose.y, 0.5 * kGroundRobotSize * std::sqrt(2.0), 0.0, kGroundRobotHeight, &what))
        throw WorldError("world " + spec.file + ": key '" + key + ".pose' = '" + pose + "': robot '" + r.name +
                         "' is spawned inside a solid (" + what + ")");
      seeds.push_back({r.pose.x, r.pose.y});
    } else {
      if (g.solidNear(r.pose.x, r.pose.y, 0.25, r.altitude - 0.1, r.altitude + 0.1, &what))
        throw WorldError("world " + spec.file + ": key '" + key + ".altitude' = '" + fmt(r.altitude) + "': UAV '" +
                         r.name + "' is inside geometry (" + what + ")");
    }
  }
  w->ground_truth = g.reachableFree(seeds);
  w->free_area_m2 = static_cast<double>(w->ground_truth.countFree()) * w->ground_truth.cellArea();
  w->spec = std::move(spec);
  return w;
}

}  // namespace sim
}  // namespace acslam

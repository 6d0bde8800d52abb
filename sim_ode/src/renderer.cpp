#include "acslam/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <climits>
#include <limits>

namespace acslam {
namespace sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTexel = 0.06;  // m, side of a texture square
constexpr double kInvTexel = 1.0 / kTexel;

inline int fastFloor(double x) {
#ifdef __SSE4_1__
  return static_cast<int>(std::floor(x));  // roundsd
#else
  const int i = static_cast<int>(x);
  return i - (x < i);
#endif
}

inline uint32_t hash3(int32_t a, int32_t b, uint32_t c) {
  uint32_t h = static_cast<uint32_t>(a) * 0x8da6b343u ^ static_cast<uint32_t>(b) * 0xd8163841u ^ c * 0xcb1ab31fu;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return h;
}

// Clips the 2D ray p + s d (s in [s0, s1]) to a rectangle; false if it misses. `face` (if
// given) is the axis whose side raised s0 (0 = x, 1 = y), or -1 when s0 was not raised.
bool clipToRect(double px, double py, double dx, double dy, const Bounds& b, double* s0, double* s1,
                int* face = nullptr) {
  const double p[2] = {px, py}, d[2] = {dx, dy}, lo[2] = {b.min_x, b.min_y}, hi[2] = {b.max_x, b.max_y};
  if (face) *face = -1;
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (p[k] < lo[k] || p[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p[k]) / d[k], tb = (hi[k] - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    if (ta > *s0) {
      *s0 = ta;
      if (face) *face = k;
    }
    *s1 = std::min(*s1, tb);
  }
  return *s0 <= *s1;
}

// Walks the raster cells crossed by p + s d (s in [s0, s1], d unit) in order, jumping over
// free space with the distance field: from a cell whose centre is D cells from the nearest
// solid cell, the ray can advance (D - 1.5) cells without touching a solid cell (the point is
// within 0.71 cells of the centre, the solid within D - 0.71). visit(cx, cy, s_enter, s_exit,
// face) returns false to stop; face is the axis crossed to enter (0 = x, 1 = y, -1 unknown).
// skipped(s_a, s_b) hears of every free span jumped over (and returns false to stop).
struct NoSkip {
  bool operator()(double, double) const { return true; }
};

template <class Visit, class Skipped = NoSkip>
void walkCells(const WorldGeometry& g, double px, double py, double dx, double dy, double s0, double s1, Visit&& visit,
               Skipped&& skipped = NoSkip()) {
  const double res = g.resolution(), ox = g.originX(), oy = g.originY();
  const int nw = g.width(), nh = g.height();
  if (!clipToRect(px, py, dx, dy, {ox, oy, ox + nw * res, oy + nh * res}, &s0, &s1)) return;
  const int stx = dx > 0 ? 1 : -1, sty = dy > 0 ? 1 : -1;
  const double adx = std::fabs(dx), ady = std::fabs(dy);
  const double tdx = adx > 1e-12 ? res / adx : kInf;
  const double tdy = ady > 1e-12 ? res / ady : kInf;
  const double inv_res = 1.0 / res;
  double s = s0;
  int cx = 0, cy = 0, face = -1;
  double tmx = kInf, tmy = kInf;
  auto init = [&](double at) {
    const double gx = (px + at * dx - ox) * inv_res, gy = (py + at * dy - oy) * inv_res;
    cx = std::min(std::max(fastFloor(gx), 0), nw - 1);
    cy = std::min(std::max(fastFloor(gy), 0), nh - 1);
    tmx = adx > 1e-12 ? at + (dx > 0 ? (cx + 1) - gx : gx - cx) * tdx : kInf;
    tmy = ady > 1e-12 ? at + (dy > 0 ? (cy + 1) - gy : gy - cy) * tdy : kInf;
  };
  init(s);
  while (s <= s1) {
    const float D = g.freeDistance(cx, cy);
    if (D > 2.0f) {
      const double s_next = s + (D - 1.5f) * res;
      if (!skipped(s, std::min(s_next, s1))) return;
      s = s_next;
      if (s > s1) return;
      init(s);
      face = -1;
      continue;
    }
    const double next = std::min(tmx, tmy);
    if (!visit(cx, cy, s, std::min(next, s1), face)) return;
    if (tmx < tmy) {
      cx += stx;
      s = tmx;
      tmx += tdx;
      face = 0;
    } else {
      cy += sty;
      s = tmy;
      tmy += tdy;
      face = 1;
    }
    if (cx < 0 || cy < 0 || cx >= nw || cy >= nh) return;
  }
}

}  // namespace

Eigen::Isometry3d CameraPose::toIsometry() const {
  const double cy_ = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  const Eigen::Vector3d zc(cp * cy_, cp * sy, sp);
  const Eigen::Vector3d xc(sy, -cy_, 0.0);
  const Eigen::Vector3d yc = zc.cross(xc);
  Eigen::Matrix3d R;
  R.col(0) = xc;
  R.col(1) = yc;
  R.col(2) = zc;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}


namespace {

inline uint8_t textureAt(double u, double v, double density, uint32_t surface, uint8_t base) {
  if (density <= 0.0) return base;
  const int32_t i = fastFloor(u * kInvTexel), j = fastFloor(v * kInvTexel);
  const uint32_t h = hash3(i, j, surface);
  return (h & 0xffffu) >= static_cast<uint32_t>(density * 65536.0)
             ? base
             : static_cast<uint8_t>(20 + (((h >> 16) * 215u) >> 16));  // 20..234, no division
}

// Tables larger than this are not built (a huge world): their surfaces are hashed per pixel.
constexpr double kMaxTableTexels = 16e6;

}  // namespace

uint8_t Renderer::texture(double u, double v, double density, uint32_t surface, uint8_t base) {
  return textureAt(u, v, density, surface, base);
}

inline uint8_t Renderer::TexTable::at(double u, double v) const {
  const int i = fastFloor(u * kInvTexel) - i0, j = fastFloor(v * kInvTexel) - j0;
  if (static_cast<unsigned>(i) < static_cast<unsigned>(nx) && static_cast<unsigned>(j) < static_cast<unsigned>(ny))
    return texels[static_cast<std::size_t>(j) * nx + i];
  return textureAt(u, v, density, surface, base);
}

Renderer::TexTable Renderer::makeTable(double u0, double u1, double v0, double v1, double density, uint32_t surface,
                                       uint8_t base) {
  TexTable t;
  t.density = density;
  t.surface = surface;
  t.base = base;
  const double nx = std::floor(u1 * kInvTexel) - std::floor(u0 * kInvTexel) + 1;
  const double ny = std::floor(v1 * kInvTexel) - std::floor(v0 * kInvTexel) + 1;
  if (!(nx > 0 && ny > 0 && nx * ny <= kMaxTableTexels)) return t;  // empty: every lookup hashes
  t.i0 = fastFloor(u0 * kInvTexel);
  t.j0 = fastFloor(v0 * kInvTexel);
  t.nx = static_cast<int>(nx);
  t.ny = static_cast<int>(ny);
  t.texels.resize(static_cast<std::size_t>(t.nx) * t.ny);
  // the centre of texel (i, j) floors back to (i, j): the table holds exactly textureAt's values
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i)
      t.texels[static_cast<std::size_t>(j) * t.nx + i] =
          textureAt((t.i0 + i + 0.5) * kTexel, (t.j0 + j + 0.5) * kTexel, density, surface, base);
  return t;
}

Renderer::Renderer(const WorldGeometry& geometry) : g_(geometry), box_stamp_(geometry.boxes().size(), 0) {
  const Bounds b = g_.bounds();
  const double H = g_.wallHeight();
  floor_tex_ = makeTable(b.min_x, b.max_x, b.min_y, b.max_y, g_.floorTexture(), 5u, 105);
  wall_top_tex_ = makeTable(b.min_x, b.max_x, b.min_y, b.max_y, g_.wallTexture(), 3u, 175);
  wall_side_tex_[0] = makeTable(b.min_y, b.max_y, 0.0, H, g_.wallTexture(), 1u, 150);
  wall_side_tex_[1] = makeTable(b.min_x, b.max_x, 0.0, H, g_.wallTexture(), 2u, 125);
  box_tex_.reserve(4 * g_.boxes().size());
  for (std::size_t k = 0; k < g_.boxes().size(); ++k) {
    const Box& bx = g_.boxes()[k];
    const double hx = 0.5 * bx.size[0], hy = 0.5 * bx.size[1];
    const uint32_t sid = 16u + static_cast<uint32_t>(k) * 4u;
    box_tex_.push_back(makeTable(-hy, hy, bx.zmin(), bx.zmax(), bx.texture, sid + 0u, 145));  // x-normal sides
    box_tex_.push_back(makeTable(-hx, hx, bx.zmin(), bx.zmax(), bx.texture, sid + 1u, 120));  // y-normal sides
    box_tex_.push_back(makeTable(-hx, hx, -hy, hy, bx.texture, sid + 2u, 170));               // top
    box_tex_.push_back(makeTable(-hx, hx, -hy, hy, bx.texture, sid + 3u, 90));                // bottom
  }
  buildSolids();
}

void Renderer::buildSolids() {
  solids_.clear();
  // The map columns as rectangles: a run of wall cells along a row, extended over the next rows
  // while the whole run is wall (and not yet taken).
  const int W = g_.width(), H = g_.height();
  const double res = g_.resolution(), ox = g_.originX(), oy = g_.originY();
  std::vector<uint8_t> taken(static_cast<std::size_t>(W) * H, 0);
  auto free_wall = [&](int x, int y) { return g_.wallCell(x, y) && !taken[static_cast<std::size_t>(y) * W + x]; };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!free_wall(x, y)) continue;
      int x1 = x;
      while (x1 + 1 < W && free_wall(x1 + 1, y)) ++x1;
      int y1 = y;
      for (;;) {
        if (y1 + 1 >= H) break;
        bool run = true;
        for (int xx = x; xx <= x1 && run; ++xx) run = free_wall(xx, y1 + 1);
        if (!run) break;
        ++y1;
      }
      for (int yy = y; yy <= y1; ++yy)
        std::fill(taken.begin() + static_cast<std::ptrdiff_t>(yy) * W + x, taken.begin() + static_cast<std::ptrdiff_t>(yy) * W + x1 + 1, 1);
      solids_.push_back({ox + 0.5 * (x + x1 + 1) * res, oy + 0.5 * (y + y1 + 1) * res, 0.5 * (x1 + 1 - x) * res,
                              0.5 * (y1 + 1 - y) * res, 1.0, 0.0, 0.0, g_.wallHeight(), -1});
    }
  first_box_solid_ = solids_.size();
  for (std::size_t k = 0; k < g_.boxes().size(); ++k) {
    const Box& b = g_.boxes()[k];
    const uint32_t id = static_cast<uint32_t>(k);
    solids_.push_back({b.center[0], b.center[1], 0.5 * b.size[0], 0.5 * b.size[1], g_.boxCos(id), g_.boxSin(id),
                            b.zmin(), b.zmax(), static_cast<int32_t>(k)});
  }
  // buckets of bucket_size_ over the raster's bounds
  const Bounds bb = g_.bounds();
  bucket_w_ = std::max(1, static_cast<int>(std::ceil((bb.max_x - bb.min_x) / bucket_size_)));
  bucket_h_ = std::max(1, static_cast<int>(std::ceil((bb.max_y - bb.min_y) / bucket_size_)));
  auto range = [&](const Solid& d, int* x0, int* x1, int* y0, int* y1) {
    const double ex = std::fabs(d.c) * d.hx + std::fabs(d.s) * d.hy, ey = std::fabs(d.s) * d.hx + std::fabs(d.c) * d.hy;
    *x0 = std::clamp(static_cast<int>(std::floor((d.cx - ex - bb.min_x) / bucket_size_)), 0, bucket_w_ - 1);
    *x1 = std::clamp(static_cast<int>(std::floor((d.cx + ex - bb.min_x) / bucket_size_)), 0, bucket_w_ - 1);
    *y0 = std::clamp(static_cast<int>(std::floor((d.cy - ey - bb.min_y) / bucket_size_)), 0, bucket_h_ - 1);
    *y1 = std::clamp(static_cast<int>(std::floor((d.cy + ey - bb.min_y) / bucket_size_)), 0, bucket_h_ - 1);
  };
  bucket_begin_.assign(static_cast<std::size_t>(bucket_w_) * bucket_h_ + 1, 0);
  for (const Solid& d : solids_) {
    int x0, x1, y0, y1;
    range(d, &x0, &x1, &y0, &y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++bucket_begin_[static_cast<std::size_t>(y) * bucket_w_ + x + 1];
  }
  for (std::size_t k = 1; k < bucket_begin_.size(); ++k) bucket_begin_[k] += bucket_begin_[k - 1];
  bucket_ids_.assign(bucket_begin_.back(), 0);
  std::vector<uint32_t> fill(bucket_begin_.begin(), bucket_begin_.end() - 1);
  for (std::size_t k = 0; k < solids_.size(); ++k) {
    int x0, x1, y0, y1;
    range(solids_[k], &x0, &x1, &y0, &y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) bucket_ids_[fill[static_cast<std::size_t>(y) * bucket_w_ + x]++] = static_cast<uint32_t>(k);
  }
  solid_stamp_.assign(solids_.size(), 0);
  solid_stamp_now_ = 0;
}

inline uint8_t Renderer::floorShade(double x, double y) const { return floor_tex_.at(x, y); }

bool Renderer::boxSlab2D(uint32_t id, double px, double py, double dx, double dy, double* t0, double* t1,
                         int* face) const {
  return solidSlab2D(solids_[first_box_solid_ + id], px, py, dx, dy, t0, t1, face);
}

bool Renderer::solidSlab2D(const Solid& d, double px, double py, double dx, double dy, double* t0, double* t1,
                           int* face) {
  const double rx = px - d.cx, ry = py - d.cy;
  const double p[2] = {d.c * rx + d.s * ry, -d.s * rx + d.c * ry};
  const double q[2] = {d.c * dx + d.s * dy, -d.s * dx + d.c * dy};
  const double h[2] = {d.hx, d.hy};
  double lo = -kInf, hi = kInf;
  int f = 0;
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(q[k]) < 1e-12) {
      if (std::fabs(p[k]) > h[k]) return false;
      continue;
    }
    double ta = (-h[k] - p[k]) / q[k], tb = (h[k] - p[k]) / q[k];
    if (ta > tb) std::swap(ta, tb);
    if (ta > lo) {
      lo = ta;
      f = k;
    }
    hi = std::min(hi, tb);
  }
  if (lo > hi || hi < 0) return false;
  *t0 = lo;
  *t1 = hi;
  *face = f;
  return true;
}

void Renderer::gatherColumnSolids(const CameraPose& pose, const CameraSpec& spec, const LevelScratch& L) {
  const int W = spec.width;
  const double fwd_x = std::cos(pose.yaw), fwd_y = std::sin(pose.yaw), right_x = fwd_y, right_y = -fwd_x;
  const double fx = spec.fx(), ccx = spec.cx();
  // The frustum's footprint is the triangle of the camera and the two outer columns' rays at
  // the range (a column's range ends on the line camera + max_range (fwd + xu right)).
  double x0 = pose.x, x1 = pose.x, y0 = pose.y, y1 = pose.y, reach = 0.0;
  for (const int u : {0, W - 1}) {
    const double r = spec.max_range * L.hn[static_cast<std::size_t>(u)];
    const double x = pose.x + r * L.ex[static_cast<std::size_t>(u)], y = pose.y + r * L.ey[static_cast<std::size_t>(u)];
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
    reach = std::max(reach, r);
  }
  // each candidate's columns: the image span of its footprint's corners (every column when a
  // corner is behind the camera's plane), a column of margin each side
  col_spans_.clear();
  forSolidsMeeting(x0, y0, x1, y1, [&](uint32_t id, const Solid& d) {
    if (std::hypot(d.cx - pose.x, d.cy - pose.y) - std::hypot(d.hx, d.hy) > reach) return;
    double umin = kInf, umax = -kInf;
    int behind = 0;
    const double lc[4][2] = {{d.hx, d.hy}, {-d.hx, d.hy}, {-d.hx, -d.hy}, {d.hx, -d.hy}};
    for (const auto& c : lc) {
      const double qx = d.cx + d.c * c[0] - d.s * c[1] - pose.x, qy = d.cy + d.s * c[0] + d.c * c[1] - pose.y;
      const double f = fwd_x * qx + fwd_y * qy, l = right_x * qx + right_y * qy;
      if (f <= 1e-9) {
        ++behind;
        continue;
      }
      const double u = ccx + fx * l / f;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
    }
    if (behind == 4) return;
    int c0 = 0, c1 = W - 1;
    if (behind == 0) {
      if (umax < -1.0 || umin > W) return;
      c0 = static_cast<int>(std::floor(std::max(umin, 0.0))) - 1;
      c1 = static_cast<int>(std::ceil(std::min(umax, W - 1.0))) + 1;
      c0 = std::max(c0, 0);
      c1 = std::min(c1, W - 1);
    }
    col_spans_.push_back({id, c0, c1});
  });
  listSpans(W);
}

void Renderer::listSpans(int slots) {
  // counting sort of col_spans_ into per-slot lists
  col_begin_.assign(static_cast<std::size_t>(slots) + 1, 0);
  for (const ColumnSpan& c : col_spans_)
    for (int u = c.c0; u <= c.c1; ++u) ++col_begin_[static_cast<std::size_t>(u) + 1];
  for (int u = 0; u < slots; ++u) col_begin_[static_cast<std::size_t>(u) + 1] += col_begin_[static_cast<std::size_t>(u)];
  col_ids_.resize(col_begin_.back());
  col_fill_.assign(col_begin_.begin(), col_begin_.end() - 1);
  for (const ColumnSpan& c : col_spans_)
    for (int u = c.c0; u <= c.c1; ++u) col_ids_[col_fill_[static_cast<std::size_t>(u)]++] = c.id;
}

void Renderer::collectIntervals(int column, double px, double py, double dx, double dy, double s_max, double cz,
                                double m_top, double m_bottom) {
  intervals_.clear();
  double block = kInf;  // s of an interval that hides every ray of the column
  auto blocksAll = [&](double s, double zlo, double zhi) {
    const double bottom = std::max(0.0, cz + m_bottom * s);
    return zlo <= bottom && zhi >= cz + m_top * s;
  };
  for (uint32_t i = col_begin_[static_cast<std::size_t>(column)]; i < col_begin_[static_cast<std::size_t>(column) + 1]; ++i) {
    const Solid& d = solids_[col_ids_[i]];
    double t0, t1;
    int f;
    if (!solidSlab2D(d, px, py, dx, dy, &t0, &t1, &f) || t0 > s_max) continue;
    t0 = std::max(t0, 0.0);
    const bool map = d.box < 0;
    intervals_.push_back({t0, t1, d.zlo, d.zhi, map ? 0 : 1, f, map ? 0u : static_cast<uint32_t>(d.box), col_ids_[i]});
    if (blocksAll(t0, d.zlo, d.zhi)) block = std::min(block, t0);
  }
  // nearest first (ties by solid: the same order whatever the lists' order); nothing behind an
  // interval that hides the whole column matters
  std::sort(intervals_.begin(), intervals_.end(), [](const Interval& a, const Interval& b) {
    return a.s_in != b.s_in ? a.s_in < b.s_in : a.solid < b.solid;
  });
  while (!intervals_.empty() && intervals_.back().s_in > block) intervals_.pop_back();
  // The entry point of an interval is the same for every row: its face's texture coordinate too.
  for (Interval& iv : intervals_) {
    const double x = px + dx * iv.s_in, y = py + dy * iv.s_in;
    if (iv.kind == 0) {
      iv.tex_u = iv.face == 0 ? y : x;
      iv.tex = &wall_side_tex_[iv.face];
    } else {
      const Box& b = g_.boxes()[iv.box];
      const double c = g_.boxCos(iv.box), s = g_.boxSin(iv.box);
      const double rx = x - b.center[0], ry = y - b.center[1];
      iv.tex_u = iv.face == 0 ? -s * rx + c * ry : c * rx + s * ry;
      iv.tex = &boxTable(iv.box, iv.face);
    }
  }
}

inline uint8_t Renderer::shadeSide(const Interval& iv, double x, double y, double z) const {
  if (iv.kind == 0) return wall_side_tex_[iv.face].at(iv.face == 0 ? y : x, z);
  const Box& b = g_.boxes()[iv.box];
  const double c = g_.boxCos(iv.box), s = g_.boxSin(iv.box);
  const double rx = x - b.center[0], ry = y - b.center[1];
  const double lx = c * rx + s * ry, ly = -s * rx + c * ry;
  return boxTable(iv.box, iv.face).at(iv.face == 0 ? ly : lx, z);
}

inline uint8_t Renderer::shadeHorizontal(int kind, uint32_t box, double x, double y, bool top) const {
  if (kind == 0) return wall_top_tex_.at(x, y);
  if (kind == 2) return floorShade(x, y);
  const Box& b = g_.boxes()[box];
  const double c = g_.boxCos(box), s = g_.boxSin(box);
  const double rx = x - b.center[0], ry = y - b.center[1];
  return boxTable(box, top ? 2 : 3).at(c * rx + s * ry, -s * rx + c * ry);
}

template <class F>
void Renderer::forSolidsMeeting(double x0, double y0, double x1, double y1, F&& f) {
  const Bounds bb = g_.bounds();
  auto bucket = [&](double v, double lo, int n) {
    return static_cast<int>(std::clamp(std::floor((v - lo) / bucket_size_), 0.0, n - 1.0));
  };
  const int bx0 = bucket(x0, bb.min_x, bucket_w_), bx1 = bucket(x1, bb.min_x, bucket_w_);
  const int by0 = bucket(y0, bb.min_y, bucket_h_), by1 = bucket(y1, bb.min_y, bucket_h_);
  if (++solid_stamp_now_ == 0) {
    std::fill(solid_stamp_.begin(), solid_stamp_.end(), 0);
    solid_stamp_now_ = 1;
  }
  for (int y = by0; y <= by1; ++y)
    for (int x = bx0; x <= bx1; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * bucket_w_ + x;
      for (uint32_t i = bucket_begin_[k]; i < bucket_begin_[k + 1]; ++i) {
        const uint32_t id = bucket_ids_[i];
        if (solid_stamp_[id] == solid_stamp_now_) continue;
        solid_stamp_[id] = solid_stamp_now_;
        const Solid& d = solids_[id];
        const double ex = std::fabs(d.c) * d.hx + std::fabs(d.s) * d.hy, ey = std::fabs(d.s) * d.hx + std::fabs(d.c) * d.hy;
        if (d.cx + ex < x0 || d.cx - ex > x1 || d.cy + ey < y0 || d.cy - ey > y1) continue;
        f(id, d);
      }
    }
}

void Renderer::render(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out) {
  if (std::fabs(pose.pitch) < 1e-9) renderLevel(spec, pose, out);
  else if (!renderAbove(spec, pose, out)) renderGeneric(spec, pose, out);
}

namespace {

struct ImagePoint {
  double u, v;
};

// Calls span(v, u0, u1) for every image row v whose pixel centres (u, v), u0 <= u <= u1, lie in
// the convex polygon p[0..n): a centre on an edge belongs to the polygon on its right (below,
// for a horizontal edge), so polygons that share an edge neither overlap nor leave a gap.
template <class Span>
void rasterizeConvex(const ImagePoint* p, int n, int width, int height, Span&& span) {
  double vmin = p[0].v, vmax = p[0].v;
  for (int k = 1; k < n; ++k) {
    vmin = std::min(vmin, p[k].v);
    vmax = std::max(vmax, p[k].v);
  }
  if (!(vmax > -1.0) || !(vmin < height)) return;  // also rejects NaN
  // clamped before the conversion: a vertex near the camera's plane projects far away
  const int v0 = static_cast<int>(std::ceil(std::max(vmin, 0.0)));
  const int v1 = static_cast<int>(std::ceil(std::min(vmax, static_cast<double>(height)))) - 1;
  // each edge with its endpoints ordered by v (and then u): a shared edge gives both polygons
  // the same crossing for every row
  struct Edge {
    double v_top, v_bottom, u_top, slope;
  };
  Edge edges[8];
  int ne = 0;
  for (int k = 0; k < n; ++k) {
    ImagePoint a = p[k], b = p[(k + 1) % n];
    if (a.v == b.v) continue;
    if (a.v > b.v || (a.v == b.v && a.u > b.u)) std::swap(a, b);
    edges[ne++] = {a.v, b.v, a.u, (b.u - a.u) / (b.v - a.v)};
  }
  for (int v = v0; v <= v1; ++v) {
    double ul = kInf, ur = -kInf;
    for (int k = 0; k < ne; ++k) {
      const Edge& e = edges[k];
      if (v < e.v_top || v >= e.v_bottom) continue;
      const double u = e.u_top + (v - e.v_top) * e.slope;
      ul = std::min(ul, u);
      ur = std::max(ur, u);
    }
    if (!(ul < ur)) continue;
    const int u0 = static_cast<int>(std::ceil(std::max(ul, 0.0)));
    const int u1 = static_cast<int>(std::ceil(std::min(ur, static_cast<double>(width)))) - 1;
    if (u0 <= u1) span(v, u0, u1);
  }
}

}  // namespace

bool Renderer::renderAbove(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out) {
  const double cz = pose.z;
  if (cz <= g_.maxHeight() + 1e-6) return false;
  const int W = spec.width, H = spec.height;
  out->depth.create(H, W, CV_32FC1);
  out->intensity.create(H, W, CV_8UC1);
  float* depth = out->depth.ptr<float>(0);
  uint8_t* shade = out->intensity.ptr<uint8_t>(0);
  const double fx = spec.fx(), fy = spec.fy(), ccx = spec.cx(), ccy = spec.cy();
  const Eigen::Matrix3d R = pose.toIsometry().linear();  // columns: the optical x, y, z axes
  const Eigen::Vector3d C(pose.x, pose.y, cz);
  // The ray of pixel (u, v) per metre of depth is D = R (a, b, 1), a = (u - cx) / fx,
  // b = (v - cy) / fy. The optical x axis is horizontal (no roll), so D's height rate dz
  // depends on the row alone, and within a row D's horizontal part is affine in a.
  above_a_.resize(static_cast<std::size_t>(W));
  for (int u = 0; u < W; ++u) above_a_[static_cast<std::size_t>(u)] = (u - ccx) / fx;
  const double* A = above_a_.data();
  const double xx = R(0, 0), xy = R(1, 0);  // D's horizontal part = (xx, xy) a + row_x, row_y
  using Row = AboveRow;
  std::vector<Row>& rows = above_rows_;
  rows.resize(static_cast<std::size_t>(H));
  for (int v = 0; v < H; ++v) {
    const double b = (v - ccy) / fy;
    rows[static_cast<std::size_t>(v)] = {b, R(0, 1) * b + R(0, 2), R(1, 1) * b + R(1, 2), R(2, 1) * b + R(2, 2)};
  }
  // The floor first, where the row's rays descend (depth cz / -dz); the rest of the image sees
  // nothing (infinite depth, the background below). The depth image is the depth buffer until
  // the end.
  const float inf = std::numeric_limits<float>::infinity();
  for (int v = 0; v < H; ++v) {
    const Row& r = rows[static_cast<std::size_t>(v)];
    float* drow = depth + static_cast<std::ptrdiff_t>(v) * W;
    uint8_t* srow = shade + static_cast<std::ptrdiff_t>(v) * W;
    if (!(r.dz < 0.0)) {
      std::fill(drow, drow + W, inf);
      continue;
    }
    const double t = cz / -r.dz;
    const float tf = static_cast<float>(t);
    for (int u = 0; u < W; ++u) {
      drow[u] = tf;
      srow[u] = floorShade(pose.x + t * (xx * A[u] + r.rx), pose.y + t * (xy * A[u] + r.ry));
    }
  }
  // The solids that may be seen: the frustum (cut at the range) holds every visible point, and
  // so does the part above the floor when every corner ray meets the floor; candidates are the
  // solids whose footprint's bounding box meets that region's.
  double fx0 = pose.x, fx1 = pose.x, fy0 = pose.y, fy1 = pose.y;
  bool corners_descend = true;
  for (const double b : {(0 - ccy) / fy, (H - 1 - ccy) / fy})
    corners_descend = corners_descend && R(2, 1) * b + R(2, 2) < 0.0;
  for (const double a : {A[0], A[W - 1]})
    for (const double b : {(0 - ccy) / fy, (H - 1 - ccy) / fy}) {
      const Eigen::Vector3d d = R * Eigen::Vector3d(a, b, 1.0);
      const double t = corners_descend ? cz / -d.z() : spec.max_range;
      fx0 = std::min(fx0, pose.x + t * d.x());
      fx1 = std::max(fx1, pose.x + t * d.x());
      fy0 = std::min(fy0, pose.y + t * d.y());
      fy1 = std::max(fy1, pose.y + t * d.y());
    }
  above_candidates_.clear();
  forSolidsMeeting(fx0, fy0, fx1, fy1, [&](uint32_t id, const Solid&) { above_candidates_.push_back(id); });
  // Faces in camera coordinates, clipped to depth >= kNear and projected.
  constexpr double kNear = 1e-4;
  auto draw = [&](const Eigen::Vector3d* world, int n, auto&& span) {
    Eigen::Vector3d cam[4], clipped[8];
    bool all_in = true;
    for (int k = 0; k < n; ++k) {
      cam[k] = R.transpose() * (world[k] - C);
      all_in = all_in && cam[k].z() >= kNear;
    }
    int m = 0;
    if (all_in) {
      for (int k = 0; k < n; ++k) clipped[m++] = cam[k];
    } else {  // Sutherland-Hodgman against the near plane
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d& p = cam[k];
        const Eigen::Vector3d& q = cam[(k + 1) % n];
        const bool pin = p.z() >= kNear, qin = q.z() >= kNear;
        if (pin) clipped[m++] = p;
        if (pin != qin) clipped[m++] = p + (q - p) * ((kNear - p.z()) / (q.z() - p.z()));
      }
      if (m < 3) return;
    }
    ImagePoint img[8];
    for (int k = 0; k < m; ++k)
      img[k] = {ccx + fx * clipped[k].x() / clipped[k].z(), ccy + fy * clipped[k].y() / clipped[k].z()};
    rasterizeConvex(img, m, W, H, span);
  };
  for (const uint32_t id : above_candidates_) {
    const Solid& d = solids_[id];
    const double lc[4][2] = {{d.hx, d.hy}, {-d.hx, d.hy}, {-d.hx, -d.hy}, {d.hx, -d.hy}};
    Eigen::Vector3d top[4], bottom[4];
    for (int k = 0; k < 4; ++k) {
      const double x = d.cx + d.c * lc[k][0] - d.s * lc[k][1], y = d.cy + d.s * lc[k][0] + d.c * lc[k][1];
      top[k] = Eigen::Vector3d(x, y, d.zhi);
      bottom[k] = Eigen::Vector3d(x, y, std::max(d.zlo, 0.0));
    }
    const bool map = d.box < 0;
    const uint32_t box = map ? 0u : static_cast<uint32_t>(d.box);
    // top, at depth (cz - zhi) / -dz
    {
      const TexTable& tex = map ? wall_top_tex_ : boxTable(box, 2);
      const double drop = cz - d.zhi;
      draw(top, 4, [&](int v, int u0, int u1) {
        const Row& r = rows[static_cast<std::size_t>(v)];
        if (!(r.dz < 0.0)) return;
        const double t = drop / -r.dz;
        const float tf = static_cast<float>(t);
        float* drow = depth + static_cast<std::ptrdiff_t>(v) * W;
        uint8_t* srow = shade + static_cast<std::ptrdiff_t>(v) * W;
        for (int u = u0; u <= u1; ++u) {
          if (!(tf < drow[u])) continue;
          drow[u] = tf;
          const double x = pose.x + t * (xx * A[u] + r.rx), y = pose.y + t * (xy * A[u] + r.ry);
          if (map) {
            srow[u] = tex.at(x, y);
          } else {
            const double rx = x - d.cx, ry = y - d.cy;
            srow[u] = tex.at(d.c * rx + d.s * ry, -d.s * rx + d.c * ry);
          }
        }
      });
    }
    // sides: local axis k (0: x, 1: y) and outward sign, seen when the camera is outside the
    // side's plane n . (X - centre) = half[k]; depth (half[k] - n . (C - centre)) / (n . D)
    const double rcx = pose.x - d.cx, rcy = pose.y - d.cy;
    const double lcam[2] = {d.c * rcx + d.s * rcy, -d.s * rcx + d.c * rcy};
    const double half[2] = {d.hx, d.hy};
    static constexpr int kSideCorners[2][2][2] = {{{0, 3}, {1, 2}}, {{0, 1}, {2, 3}}};
    for (int k = 0; k < 2; ++k)
      for (int sgn = 0; sgn < 2; ++sgn) {
        const double sigma = sgn == 0 ? 1.0 : -1.0;
        if (!(sigma * lcam[k] > half[k])) continue;
        const double nx = k == 0 ? sigma * d.c : -sigma * d.s, ny = k == 0 ? sigma * d.s : sigma * d.c;
        const double num = half[k] - (nx * rcx + ny * rcy);  // < 0
        const double beta = nx * xx + ny * xy;                // n . D = beta a + n . (row_x, row_y)
        const int i0 = kSideCorners[k][sgn][0], i1 = kSideCorners[k][sgn][1];
        const Eigen::Vector3d quad[4] = {top[i0], top[i1], bottom[i1], bottom[i0]};
        const TexTable& tex = map ? wall_side_tex_[k] : boxTable(box, k);
        draw(quad, 4, [&](int v, int u0, int u1) {
          const Row& r = rows[static_cast<std::size_t>(v)];
          const double alpha = nx * r.rx + ny * r.ry;
          float* drow = depth + static_cast<std::ptrdiff_t>(v) * W;
          uint8_t* srow = shade + static_cast<std::ptrdiff_t>(v) * W;
          for (int u = u0; u <= u1; ++u) {
            const double t = num / (alpha + beta * A[u]);
            const float tf = static_cast<float>(t);
            if (!(tf > 0.0f && tf < drow[u])) continue;
            drow[u] = tf;
            const double x = pose.x + t * (xx * A[u] + r.rx), y = pose.y + t * (xy * A[u] + r.ry), z = cz + t * r.dz;
            if (map) {
              srow[u] = tex.at(k == 0 ? y : x, z);
            } else {
              const double rx = x - d.cx, ry = y - d.cy;
              srow[u] = tex.at(k == 0 ? -d.s * rx + d.c * ry : d.c * rx + d.s * ry, z);
            }
          }
        });
      }
  }
  // beyond the range (or nothing at all): no depth and the plain background, as the other
  // paths draw it; nearer than the range: no depth, the surface's shade
  const float min_r = static_cast<float>(spec.min_range), max_r = static_cast<float>(spec.max_range);
  for (int i = 0; i < W * H; ++i) {
    if (depth[i] > max_r) {
      depth[i] = 0.0f;
      shade[i] = 200;
    } else if (depth[i] < min_r) {
      depth[i] = 0.0f;
    }
  }
  return true;
}

void Renderer::renderLevel(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out) {
  const int W = spec.width, H = spec.height;
  out->depth.create(H, W, CV_32FC1);
  out->intensity.create(H, W, CV_8UC1);
  const double fx = spec.fx(), fy = spec.fy(), ccx = spec.cx(), ccy = spec.cy();
  const double fxw = std::cos(pose.yaw), fyw = std::sin(pose.yaw);  // forward
  const double rxw = std::sin(pose.yaw), ryw = -std::cos(pose.yaw);  // right
  const double cz = pose.z;
  auto toDepth = [&](double depth) {
    return (depth >= spec.min_range && depth <= spec.max_range) ? static_cast<float>(depth) : 0.0f;
  };
  LevelScratch& L = level_;
  L.yv.resize(static_cast<std::size_t>(H));
  L.cz_over_yv.resize(static_cast<std::size_t>(H));
  L.claim.assign(static_cast<std::size_t>(H), 0u);
  for (int v = 0; v < H; ++v) {
    L.yv[static_cast<std::size_t>(v)] = (v - ccy) / fy;
    L.cz_over_yv[static_cast<std::size_t>(v)] = L.yv[static_cast<std::size_t>(v)] > 0 ? cz / L.yv[static_cast<std::size_t>(v)] : kInf;
  }
  L.ex.resize(static_cast<std::size_t>(W));
  L.ey.resize(static_cast<std::size_t>(W));
  L.hn.resize(static_cast<std::size_t>(W));
  L.inv_hn.resize(static_cast<std::size_t>(W));
  for (int u = 0; u < W; ++u) {
    const double xu = (u - ccx) / fx;
    const double hx = fxw + xu * rxw, hy = fyw + xu * ryw;
    const double hn = std::sqrt(hx * hx + hy * hy), inv_hn = 1.0 / hn;
    L.ex[static_cast<std::size_t>(u)] = hx * inv_hn;
    L.ey[static_cast<std::size_t>(u)] = hy * inv_hn;
    L.hn[static_cast<std::size_t>(u)] = hn;
    L.inv_hn[static_cast<std::size_t>(u)] = inv_hn;
  }
  float* depth0 = out->depth.ptr<float>(0);
  uint8_t* shade0 = out->intensity.ptr<uint8_t>(0);
  // Pass 1, row by row: the floor where a row's ray meets it within range, else a bright,
  // plain background with no depth. Pass 2 paints the solids over it.
  for (int v = 0; v < H; ++v) {
    float* drow = depth0 + static_cast<std::ptrdiff_t>(v) * W;
    uint8_t* srow = shade0 + static_cast<std::ptrdiff_t>(v) * W;
    const double czy = L.cz_over_yv[static_cast<std::size_t>(v)];
    if (!(czy < kInf)) {
      std::fill(drow, drow + W, 0.0f);
      std::fill(srow, srow + W, uint8_t{200});
      continue;
    }
    for (int u = 0; u < W; ++u) {
      const double hn = L.hn[static_cast<std::size_t>(u)];
      const double s_floor = czy * hn;
      if (s_floor <= spec.max_range * hn) {
        drow[u] = toDepth(s_floor * L.inv_hn[static_cast<std::size_t>(u)]);
        srow[u] = floorShade(pose.x + L.ex[static_cast<std::size_t>(u)] * s_floor,
                             pose.y + L.ey[static_cast<std::size_t>(u)] * s_floor);
      } else {
        drow[u] = 0.0f;
        srow[u] = 200;
      }
    }
  }
  // Pass 2, column by column: the solids in the column's vertical plane, nearest first; each
  // row takes the first one its ray hits before the floor (a row already taken is skipped).
  gatherColumnSolids(pose, spec, L);
  for (int u = 0; u < W; ++u) {
    const double ex = L.ex[static_cast<std::size_t>(u)], ey = L.ey[static_cast<std::size_t>(u)];
    const double hn = L.hn[static_cast<std::size_t>(u)], inv_hn = L.inv_hn[static_cast<std::size_t>(u)];
    const double s_max = spec.max_range * hn;
    collectIntervals(u, pose.x, pose.y, ex, ey, s_max, cz, -L.yv.front() / hn, -L.yv.back() / hn);
    const uint32_t stamp = static_cast<uint32_t>(u) + 1u;
    int taken = 0;
    for (const Interval& iv : intervals_) {
      // Rows whose ray can be inside [zlo, zhi] somewhere in [s_in, s_out] (one row of margin
      // each way; the exact test below decides).
      int v0 = 0, v1 = H - 1;
      if (iv.s_in > 1e-9) {
        const double s_out = std::max(iv.s_out, iv.s_in);
        const double m_lo = std::min((iv.zlo - cz) / iv.s_in, (iv.zlo - cz) / s_out);
        const double m_hi = std::max((iv.zhi - cz) / iv.s_in, (iv.zhi - cz) / s_out);
        const double va = ccy - fy * m_hi * hn, vb = ccy - fy * m_lo * hn;
        if (!(vb >= -1.0) || !(va <= H)) continue;
        // clamped before the conversion: a solid met at a tiny s_in gives huge row bounds
        v0 = static_cast<int>(std::floor(std::max(va, 1.0))) - 1;
        v1 = static_cast<int>(std::ceil(std::min(vb, H - 2.0))) + 1;
      }
      for (int v = v0; v <= v1; ++v) {
        if (L.claim[static_cast<std::size_t>(v)] == stamp) continue;
        const double m = -L.yv[static_cast<std::size_t>(v)] * inv_hn;
        const double s_floor = L.cz_over_yv[static_cast<std::size_t>(v)] * hn;  // where the ray meets the floor
        if (s_floor <= iv.s_in) continue;
        const double z_in = cz + m * iv.s_in;
        double s_hit;
        uint8_t shade;
        if (z_in >= iv.zlo && z_in <= iv.zhi) {
          s_hit = iv.s_in;
          shade = iv.tex->at(iv.tex_u, z_in);
        } else if (z_in > iv.zhi && m < 0) {
          const double st = (iv.zhi - cz) / m;  // rare: only rays that cross a box top
          if (st > iv.s_out) continue;
          s_hit = st;
          shade = shadeHorizontal(iv.kind, iv.box, pose.x + ex * st, pose.y + ey * st, true);
        } else if (z_in < iv.zlo && m > 0) {
          const double sb = (iv.zlo - cz) / m;
          if (sb > iv.s_out) continue;
          s_hit = sb;
          shade = shadeHorizontal(iv.kind, iv.box, pose.x + ex * sb, pose.y + ey * sb, false);
        } else {
          continue;
        }
        L.claim[static_cast<std::size_t>(v)] = stamp;
        ++taken;
        depth0[v * W + u] = toDepth(s_hit * inv_hn);
        shade0[v * W + u] = shade;
      }
      if (taken == H) break;
    }
  }
}

void Renderer::renderGeneric(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out) {
  const int W = spec.width, H = spec.height;
  out->depth.create(H, W, CV_32FC1);
  out->intensity.create(H, W, CV_8UC1);
  const Eigen::Matrix3d R = pose.toIsometry().linear();
  const double fx = spec.fx(), fy = spec.fy(), ccx = spec.cx(), ccy = spec.cy();
  const double cz = pose.z, Hw = g_.wallHeight(), top = g_.maxHeight();
  for (int v = 0; v < H; ++v) {
    const double yv = (v - ccy) / fy;
    const Eigen::Vector3d row = R.col(1) * yv + R.col(2);
    float* depth_row = out->depth.ptr<float>(v);
    uint8_t* shade_row = out->intensity.ptr<uint8_t>(v);
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d d = row + R.col(0) * ((u - ccx) / fx);
      const double hn = std::sqrt(d.x() * d.x() + d.y() * d.y());
      double t_hit = kInf;  // depth (d has unit z in the optical frame)
      uint8_t shade = 200;
      if (hn < 1e-9) {
        // straight up or down: the column under (above) the camera
        if (d.z() < 0) {
          const double gxf = (pose.x - g_.originX()) / g_.resolution(), gyf = (pose.y - g_.originY()) / g_.resolution();
          const int gx = static_cast<int>(std::floor(gxf)), gy = static_cast<int>(std::floor(gyf));
          double ztop = 0.0;
          int kind = 2;
          uint32_t bid = 0;
          if (g_.inRaster(gx, gy)) {
            if (g_.wallCell(gx, gy) && Hw < cz) { ztop = Hw; kind = 0; }
            for (const uint32_t* it = g_.cellBoxesBegin(gx, gy); it != g_.cellBoxesEnd(gx, gy); ++it) {
              const Box& b = g_.boxes()[*it];
              if (b.zmax() < cz && b.zmax() > ztop && b.containsXY(pose.x, pose.y)) { ztop = b.zmax(); kind = 1; bid = *it; }
            }
          }
          t_hit = (ztop - cz) / d.z();
          shade = shadeHorizontal(kind, bid, pose.x, pose.y, true);
        }
      } else {
        const double ex = d.x() / hn, ey = d.y() / hn, m = d.z() / hn;
        double s0 = 0.0;
        bool skip = false;
        if (cz > top) {
          if (m >= 0) skip = true;
          else s0 = (cz - top) / -m;
        }
        const double s_floor = m < 0 ? -cz / m : kInf;
        const double s_end = std::min(spec.max_range * hn, s_floor);
        double best = kInf;
        if (!skip) {
          newRay();
          walkCells(g_, pose.x, pose.y, ex, ey, s0, s_end, [&](int cx, int cy, double sa, double sb, int face) {
            if (best <= sa) return false;
            if (g_.wallCell(cx, cy)) {
              const double za = cz + m * sa;
              // a walk that starts in this cell (at the height of the tallest solid, s0 > 0)
              // entered it from above: its top, even when za rounds to just below Hw
              const bool from_above = face < 0 && s0 > 0 && sa <= s0 && m < 0;
              if (za >= 0 && za <= Hw && !from_above) {
                best = sa;
                Interval iv{sa, sb, 0, Hw, 0, face < 0 ? 0 : face, 0};
                shade = shadeSide(iv, pose.x + ex * sa, pose.y + ey * sa, za);
              } else if ((za > Hw || from_above) && m < 0) {
                const double st = std::max(sa, (Hw - cz) / m);
                if (st <= sb && st < best) {
                  best = st;
                  shade = shadeHorizontal(0, 0, pose.x + ex * st, pose.y + ey * st, true);
                }
              }
            }
            for (const uint32_t* it = g_.cellBoxesBegin(cx, cy); it != g_.cellBoxesEnd(cx, cy); ++it) {
              if (!firstVisit(*it)) continue;
              const Box& b = g_.boxes()[*it];
              double t0, t1;
              int f;
              if (!boxSlab2D(*it, pose.x, pose.y, ex, ey, &t0, &t1, &f)) continue;
              t0 = std::max(t0, 0.0);
              const double z0 = cz + m * t0;
              double sh = kInf;
              bool side = false, is_top = true;
              if (z0 >= b.zmin() && z0 <= b.zmax()) { sh = t0; side = true; }
              else if (z0 > b.zmax() && m < 0) { const double st = (b.zmax() - cz) / m; if (st <= t1) sh = st; }
              else if (z0 < b.zmin() && m > 0) { const double st = (b.zmin() - cz) / m; if (st <= t1) { sh = st; is_top = false; } }
              if (sh < best) {
                best = sh;
                if (side) {
                  Interval iv{t0, t1, b.zmin(), b.zmax(), 1, f, *it};
                  shade = shadeSide(iv, pose.x + ex * sh, pose.y + ey * sh, z0);
                } else {
                  shade = shadeHorizontal(1, *it, pose.x + ex * sh, pose.y + ey * sh, is_top);
                }
              }
            }
            return best > sb;
          });
        }
        if (best == kInf && s_floor <= spec.max_range * hn) {
          best = s_floor;
          shade = shadeHorizontal(2, 0, pose.x + ex * s_floor, pose.y + ey * s_floor, true);
        }
        t_hit = best / hn;
        if (t_hit > spec.max_range) shade = 200;  // beyond the range: the background, as the fast paths draw it
      }
      depth_row[u] = (t_hit >= spec.min_range && t_hit <= spec.max_range) ? static_cast<float>(t_hit) : 0.0f;
      shade_row[u] = shade;
    }
  }
}

void Renderer::scanImpl(const LaserSpec& spec, double x, double y, double z, double yaw, bool cull, LaserScanData* out) {
  const double fov = spec.fov_deg * M_PI / 180.0;
  const bool full = spec.fov_deg >= 359.999;
  out->angle_min = full ? -M_PI : -0.5 * fov;
  out->angle_increment = full ? fov / spec.beams : (spec.beams > 1 ? fov / (spec.beams - 1) : 0.0);
  out->range_min = spec.min_range;
  out->range_max = spec.max_range;
  out->ranges.assign(static_cast<std::size_t>(spec.beams), std::numeric_limits<float>::infinity());
  const int n = spec.beams;
  const double inc = out->angle_increment, a0 = yaw + out->angle_min, R = spec.max_range;
  // The solids at the scan's height within the range (1 m buckets), each listed for the beams
  // its corners' angular span covers (a beam of margin each side; every beam when the scanner
  // is inside its footprint).
  col_spans_.clear();
  auto add = [&](uint32_t id, long lo, long hi) {  // beams lo..hi, wrapping for a full circle
    if (hi - lo + 1 >= n) {
      col_spans_.push_back({id, 0, n - 1});
    } else if (full) {
      const long l = ((lo % n) + n) % n, h = l + (hi - lo);
      if (h < n) {
        col_spans_.push_back({id, static_cast<int>(l), static_cast<int>(h)});
      } else {
        col_spans_.push_back({id, static_cast<int>(l), n - 1});
        col_spans_.push_back({id, 0, static_cast<int>(h - n)});
      }
    } else {
      // a partial field: the span (from a start in [-pi, pi] relative to beam 0), and the same
      // directions a turn later (the margins cover the rounding of a turn to whole beams)
      const long turn = std::lround(2 * M_PI / inc);
      for (const long shift : {0L, turn}) {
        const long l = std::max(0L, lo + shift), h = std::min<long>(n - 1, hi + shift);
        if (l <= h) col_spans_.push_back({id, static_cast<int>(l), static_cast<int>(h)});
      }
    }
  };
  // (the reference: every solid at the height for every beam)
  const double reach = cull ? R : kInf;
  forSolidsMeeting(x - reach, y - reach, x + reach, y + reach, [&](uint32_t id, const Solid& d) {
    if (d.box < 0 ? z > d.zhi : (z < d.zlo || z > d.zhi)) return;  // map columns: any height up to the top
    const double rx = x - d.cx, ry = y - d.cy;
    if (!cull) {
      add(id, 0, n - 1);
      return;
    }
    if (std::hypot(rx, ry) - std::hypot(d.hx, d.hy) > R) return;
    const double lx = d.c * rx + d.s * ry, ly = -d.s * rx + d.c * ry;
    if (n == 1 || !(inc > 0) || (std::fabs(lx) <= d.hx + 1e-9 && std::fabs(ly) <= d.hy + 1e-9)) {
      add(id, 0, n - 1);
      return;
    }
    const double phi = std::atan2(-ry, -rx);  // towards the centre
    double dmin = kInf, dmax = -kInf;
    const double lc[4][2] = {{d.hx, d.hy}, {-d.hx, d.hy}, {-d.hx, -d.hy}, {d.hx, -d.hy}};
    for (const auto& c : lc) {
      const double qx = d.cx + d.c * c[0] - d.s * c[1] - x, qy = d.cy + d.s * c[0] + d.c * c[1] - y;
      const double delta = std::remainder(std::atan2(qy, qx) - phi, 2 * M_PI);
      dmin = std::min(dmin, delta);
      dmax = std::max(dmax, delta);
    }
    const double start = std::remainder(phi + dmin - a0, 2 * M_PI);  // relative to beam 0
    const double lo = std::floor(start / inc) - 1;
    const double hi = lo + std::ceil((dmax - dmin) / inc) + 3;
    add(id, static_cast<long>(lo), static_cast<long>(hi));
  });
  listSpans(n);
  for (int i = 0; i < n; ++i) {
    const double a = a0 + i * inc;
    const double ex = std::cos(a), ey = std::sin(a);
    double best = kInf;
    for (uint32_t k = col_begin_[static_cast<std::size_t>(i)]; k < col_begin_[static_cast<std::size_t>(i) + 1]; ++k) {
      double t0, t1;
      int f;
      if (solidSlab2D(solids_[col_ids_[k]], x, y, ex, ey, &t0, &t1, &f)) best = std::min(best, std::max(t0, 0.0));
    }
    if (best >= spec.min_range && best <= spec.max_range) out->ranges[static_cast<std::size_t>(i)] = static_cast<float>(best);
  }
}

}  // namespace sim
}  // namespace acslam

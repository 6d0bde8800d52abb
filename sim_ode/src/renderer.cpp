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
}

inline uint8_t Renderer::floorShade(double x, double y) const { return floor_tex_.at(x, y); }

bool Renderer::boxSlab2D(uint32_t id, double px, double py, double dx, double dy, double* t0, double* t1,
                         int* face) const {
  const Box& b = g_.boxes()[id];
  const double c = g_.boxCos(id), s = g_.boxSin(id);
  const double rx = px - b.center[0], ry = py - b.center[1];
  const double p[2] = {c * rx + s * ry, -s * rx + c * ry};
  const double d[2] = {c * dx + s * dy, -s * dx + c * dy};
  const double h[2] = {0.5 * b.size[0], 0.5 * b.size[1]};
  double lo = -kInf, hi = kInf;
  int f = 0;
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (std::fabs(p[k]) > h[k]) return false;
      continue;
    }
    double ta = (-h[k] - p[k]) / d[k], tb = (h[k] - p[k]) / d[k];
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

void Renderer::collectIntervals(double px, double py, double dx, double dy, double s_max, double cz, double m_top,
                                double m_bottom) {
  intervals_.clear();
  newRay();
  double block = kInf;  // s of an interval that hides every ray of the column
  const double H = g_.wallHeight();
  auto blocksAll = [&](double s, double zlo, double zhi) {
    const double bottom = std::max(0.0, cz + m_bottom * s);
    return zlo <= bottom && zhi >= cz + m_top * s;
  };
  walkCells(g_, px, py, dx, dy, 0.0, s_max, [&](int cx, int cy, double sa, double sb, int face) {
    if (sa > block) return false;
    if (g_.wallCell(cx, cy)) {
      intervals_.push_back({sa, sb, 0.0, H, 0, face < 0 ? 0 : face, 0});
      if (blocksAll(sa, 0.0, H)) block = std::min(block, sa);
    }
    for (const uint32_t* it = g_.cellBoxesBegin(cx, cy); it != g_.cellBoxesEnd(cx, cy); ++it) {
      if (!firstVisit(*it)) continue;
      const Box& b = g_.boxes()[*it];
      double t0, t1;
      int f;
      if (!boxSlab2D(*it, px, py, dx, dy, &t0, &t1, &f) || t0 > s_max) continue;
      t0 = std::max(t0, 0.0);
      intervals_.push_back({t0, t1, b.zmin(), b.zmax(), 1, f, *it});
      if (blocksAll(t0, b.zmin(), b.zmax())) block = std::min(block, t0);
    }
    return true;
  });
  std::sort(intervals_.begin(), intervals_.end(), [](const Interval& a, const Interval& b) { return a.s_in < b.s_in; });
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

void Renderer::render(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out) {
  if (std::fabs(pose.pitch) < 1e-9) renderLevel(spec, pose, out);
  else if (!renderOverhead(spec, pose, out)) renderGeneric(spec, pose, out);
}

namespace {
constexpr int kOverheadBins = 240;  // 1.5 degree azimuth bins: occlusion edges within 5 cm at 3.6 m
}  // namespace

const Renderer::OverheadLayout& Renderer::overheadLayout(const CameraSpec& spec, double pitch) {
  if (overhead_.width == spec.width && overhead_.height == spec.height && overhead_.fx == spec.fx() &&
      overhead_.pitch == pitch)
    return overhead_;
  OverheadLayout L;
  L.width = spec.width;
  L.height = spec.height;
  L.fx = spec.fx();
  L.pitch = pitch;
  L.valid = true;
  CameraPose p0;
  p0.pitch = pitch;
  const Eigen::Matrix3d R = p0.toIsometry().linear();
  std::vector<std::pair<int, OverheadPixel>> tmp;
  tmp.reserve(static_cast<std::size_t>(spec.width) * spec.height);
  for (int v = 0; v < spec.height; ++v)
    for (int u = 0; u < spec.width; ++u) {
      const Eigen::Vector3d d = R * Eigen::Vector3d((u - spec.cx()) / spec.fx(), (v - spec.cy()) / spec.fy(), 1.0);
      if (d.z() > -1e-6) L.valid = false;  // a ray that does not descend: not an overhead camera
      const double h = std::hypot(d.x(), d.y());
      OverheadPixel px;
      px.inv_dz = static_cast<float>(1.0 / -d.z());
      px.rho = static_cast<float>(h / -d.z());
      px.k = h > 1e-12 ? static_cast<float>(1.0 / h) : 0.0f;
      px.cos_a = h > 1e-12 ? static_cast<float>(d.x() / h) : 1.0f;
      px.sin_a = h > 1e-12 ? static_cast<float>(d.y() / h) : 0.0f;
      px.index = v * spec.width + u;
      int bin = static_cast<int>(std::floor((std::atan2(d.y(), d.x()) + M_PI) / (2 * M_PI) * kOverheadBins));
      bin = std::min(std::max(bin, 0), kOverheadBins - 1);
      tmp.emplace_back(bin, px);
    }
  std::sort(tmp.begin(), tmp.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second.rho < b.second.rho;
  });
  L.bin_begin.assign(kOverheadBins + 1, 0);
  for (const auto& t : tmp) ++L.bin_begin[static_cast<std::size_t>(t.first) + 1];
  for (int b = 0; b < kOverheadBins; ++b) L.bin_begin[b + 1] += L.bin_begin[b];
  for (const auto& t : tmp) L.pixels.push_back(t.second);
  L.raster.resize(L.pixels.size());
  for (const OverheadPixel& p : L.pixels) L.raster[static_cast<std::size_t>(p.index)] = p;
  L.bin_angle.resize(kOverheadBins);
  for (int b = 0; b < kOverheadBins; ++b) L.bin_angle[b] = static_cast<float>(-M_PI + (b + 0.5) * 2 * M_PI / kOverheadBins);
  overhead_ = std::move(L);
  return overhead_;
}

bool Renderer::renderOverhead(const CameraSpec& spec, const CameraPose& pose, CameraFrame* out) {
  const double cz = pose.z;
  if (cz <= g_.maxHeight() + 1e-6) return false;
  const OverheadLayout& L = overheadLayout(spec, pose.pitch);
  if (!L.valid) return false;
  out->depth.create(spec.height, spec.width, CV_32FC1);
  out->intensity.create(spec.height, spec.width, CV_8UC1);
  float* depth = out->depth.ptr<float>(0);
  uint8_t* shade = out->intensity.ptr<uint8_t>(0);
  const double res = g_.resolution();
  const double cyaw = std::cos(pose.yaw), syaw = std::sin(pose.yaw);
  const float min_r = static_cast<float>(spec.min_range), max_r = static_cast<float>(spec.max_range);
  // Pass 1, in raster order: every pixel sees the floor. Pass 2 (the bins) only overwrites
  // the pixels whose rays meet a solid first.
  for (const OverheadPixel& p : L.raster) {
    const double t = cz * p.inv_dz, rh = cz * p.rho;
    const double dx = cyaw * p.cos_a - syaw * p.sin_a, dy = syaw * p.cos_a + cyaw * p.sin_a;
    const float tf = static_cast<float>(t);
    depth[p.index] = (tf >= min_r && tf <= max_r) ? tf : 0.0f;
    shade[p.index] = floorShade(pose.x + rh * dx, pose.y + rh * dy);
  }
  for (int b = 0; b < kOverheadBins; ++b) {
    uint32_t i = L.bin_begin[static_cast<std::size_t>(b)];
    const uint32_t end = L.bin_begin[static_cast<std::size_t>(b) + 1];
    if (i == end) continue;
    const double a = pose.yaw + L.bin_angle[static_cast<std::size_t>(b)];
    const double ex = std::cos(a), ey = std::sin(a);
    // Assigns the pixels whose rays enter the surface of height H between r_b and r_e: the
    // ray of a pixel with rho (horizontal per unit descent) is below height H at r_e when
    // rho <= r_e / (cz - H); it entered through the side at r_b or through the top.
    auto assign = [&](double r_b, double r_e, double H, int32_t src, int face, int cx, int cy) {
      const double drop = cz - H;
      const double g = r_e / drop;
      if (src == WorldGeometry::kTopFloor) {  // pass 1 drew these
        while (i < end && L.pixels[i].rho <= g) ++i;
        return;
      }
      while (i < end && L.pixels[i].rho <= g) {
        const OverheadPixel& p = L.pixels[i];
        // the pixel's own horizontal direction: exact texture position and side distance
        const double dx = cyaw * p.cos_a - syaw * p.sin_a, dy = syaw * p.cos_a + cyaw * p.sin_a;
        // Where the pixel's own ray enters the solid that the bin's ray entered at r_b (the
        // map cell, or the box); the bin's r_b when the pixel's ray misses it.
        double r_in = r_b;
        int f = face < 0 ? 0 : face;
        if (src == WorldGeometry::kTopWall) {
          const double bx0 = g_.originX() + cx * res, by0 = g_.originY() + cy * res;
          double s_a = 0.0, s_b = kInf;
          int fa;
          // entered from outside (a camera above the cell keeps the bin's distance)
          if (clipToRect(pose.x, pose.y, dx, dy, {bx0, by0, bx0 + res, by0 + res}, &s_a, &s_b, &fa) && fa >= 0) {
            r_in = s_a;
            f = fa;
          }
        } else {
          double t0, t1;
          int fb;
          if (boxSlab2D(static_cast<uint32_t>(src), pose.x, pose.y, dx, dy, &t0, &t1, &fb) && t0 >= 0.0) {
            r_in = t0;
            f = fb;
          } else {
            f = -1;  // face from the hit point below
          }
        }
        const double t_top = drop * p.inv_dz, t_side = r_in * p.k;
        const bool side = t_side > t_top;
        const double t = side ? t_side : t_top;
        const double rh = side ? r_in : drop * p.rho;
        const double x = pose.x + rh * dx, y = pose.y + rh * dy;
        uint8_t s;
        if (!side) {
          s = shadeHorizontal(src == WorldGeometry::kTopWall ? 0 : 1, static_cast<uint32_t>(std::max(src, 0)), x, y, true);
        } else if (src == WorldGeometry::kTopWall) {
          s = shadeSide(Interval{r_in, r_e, 0, H, 0, f, 0}, x, y, cz - t / p.inv_dz);
        } else {
          const uint32_t id = static_cast<uint32_t>(src);
          const Box& bx = g_.boxes()[id];
          if (f < 0) {
            const double c = g_.boxCos(id), sn = g_.boxSin(id);
            const double lx = c * (x - bx.center[0]) + sn * (y - bx.center[1]);
            const double ly = -sn * (x - bx.center[0]) + c * (y - bx.center[1]);
            f = std::fabs(lx) / bx.size[0] > std::fabs(ly) / bx.size[1] ? 0 : 1;
          }
          s = shadeSide(Interval{r_in, r_e, bx.zmin(), bx.zmax(), 1, f, id}, x, y, cz - t / p.inv_dz);
        }
        const float tf = static_cast<float>(t);
        depth[p.index] = (tf >= min_r && tf <= max_r) ? tf : 0.0f;
        shade[p.index] = s;
        ++i;
      }
    };
    // March outward through the height map, jumping over free floor with the distance field.
    const double r_end = cz * L.pixels[end - 1].rho + res;
    double s0 = 0.0, s1 = r_end;
    if (clipToRect(pose.x, pose.y, ex, ey, g_.bounds(), &s0, &s1) && s0 > 0)
      assign(0.0, s0, 0.0, WorldGeometry::kTopFloor, -1, 0, 0);  // before the raster: floor
    walkCells(
        g_, pose.x, pose.y, ex, ey, 0.0, r_end,
        [&](int cx, int cy, double sa, double sb, int face) {
          assign(sa, sb, g_.topHeight(cx, cy), g_.topSource(cx, cy), face, cx, cy);
          return i < end;
        },
        [&](double sa, double sb) {
          assign(sa, sb, 0.0, WorldGeometry::kTopFloor, -1, 0, 0);
          return i < end;
        });
    assign(0.0, kInf, 0.0, WorldGeometry::kTopFloor, -1, 0, 0);  // the rest: floor beyond the raster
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
  for (int u = 0; u < W; ++u) {
    const double ex = L.ex[static_cast<std::size_t>(u)], ey = L.ey[static_cast<std::size_t>(u)];
    const double hn = L.hn[static_cast<std::size_t>(u)], inv_hn = L.inv_hn[static_cast<std::size_t>(u)];
    const double s_max = spec.max_range * hn;
    collectIntervals(pose.x, pose.y, ex, ey, s_max, cz, -L.yv.front() / hn, -L.yv.back() / hn);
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
              if (za >= 0 && za <= Hw) {
                best = sa;
                Interval iv{sa, sb, 0, Hw, 0, face < 0 ? 0 : face, 0};
                shade = shadeSide(iv, pose.x + ex * sa, pose.y + ey * sa, za);
              } else if (za > Hw && m < 0) {
                const double st = (Hw - cz) / m;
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
      }
      depth_row[u] = (t_hit >= spec.min_range && t_hit <= spec.max_range) ? static_cast<float>(t_hit) : 0.0f;
      shade_row[u] = shade;
    }
  }
}

void Renderer::scan(const LaserSpec& spec, double x, double y, double z, double yaw, LaserScanData* out) {
  const double fov = spec.fov_deg * M_PI / 180.0;
  const bool full = spec.fov_deg >= 359.999;
  out->angle_min = full ? -M_PI : -0.5 * fov;
  out->angle_increment = full ? fov / spec.beams : (spec.beams > 1 ? fov / (spec.beams - 1) : 0.0);
  out->range_min = spec.min_range;
  out->range_max = spec.max_range;
  out->ranges.assign(static_cast<std::size_t>(spec.beams), std::numeric_limits<float>::infinity());
  const double Hw = g_.wallHeight();
  for (int i = 0; i < spec.beams; ++i) {
    const double a = yaw + out->angle_min + i * out->angle_increment;
    const double ex = std::cos(a), ey = std::sin(a);
    double best = kInf;
    newRay();
    walkCells(g_, x, y, ex, ey, 0.0, spec.max_range, [&](int cx, int cy, double sa, double sb, int) {
      if (best <= sa) return false;
      if (z <= Hw && g_.wallCell(cx, cy)) best = std::min(best, sa);
      for (const uint32_t* it = g_.cellBoxesBegin(cx, cy); it != g_.cellBoxesEnd(cx, cy); ++it) {
        if (!firstVisit(*it)) continue;
        const Box& b = g_.boxes()[*it];
        if (z < b.zmin() || z > b.zmax()) continue;
        double t0, t1;
        int f;
        if (boxSlab2D(*it, x, y, ex, ey, &t0, &t1, &f)) best = std::min(best, std::max(t0, 0.0));
      }
      return best > sb;
    });
    if (best >= spec.min_range && best <= spec.max_range) out->ranges[static_cast<std::size_t>(i)] = static_cast<float>(best);
  }
}

}  // namespace sim
}  // namespace acslam

#include "acslam/sim/world_generator.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace acslam {
namespace sim {
namespace {

constexpr double kWall = 0.1;  // wall thickness (m)

struct Rect {
  double x0, y0, x1, y1;
  bool overlaps(const Rect& o, double margin) const {
    return x0 - margin < o.x1 && o.x0 - margin < x1 && y0 - margin < o.y1 && o.y0 - margin < y1;
  }
};

class Writer {
 public:
  void box(const std::string& name, double cx, double cy, double cz, double sx, double sy, double sz, double texture) {
    o_ << std::fixed << std::setprecision(3) << "  - {name: " << name << ", center: [" << cx << ", " << cy << ", " << cz
       << "], size: [" << sx << ", " << sy << ", " << sz << "], texture: " << std::setprecision(2) << texture << "}\n";
  }
  std::string str() const { return o_.str(); }

 private:
  std::ostringstream o_;
};

class Generator {
 public:
  Generator(uint64_t seed, const WorldGeneratorParams& p) : p_(p), rng_(seed ^ 0x5eedc0ffeeULL) {}

  double uniform(double a, double b) { return a + (b - a) * std::generate_canonical<double, 53>(rng_); }
  int integer(int a, int b) { return a + static_cast<int>(std::floor(uniform(0.0, 1.0) * (b - a + 1) - 1e-12)); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  double texture() { return chance(p_.bare_wall) ? 0.0 : uniform(0.4, 0.9); }

  std::string run(uint64_t seed) {
    const int cols = integer(p_.min_cols, p_.max_cols), rows = integer(p_.min_rows, p_.max_rows);
    xs_.assign(1, 0.0);
    ys_.assign(1, 0.0);
    for (int c = 0; c < cols; ++c) xs_.push_back(xs_.back() + uniform(p_.min_room, p_.max_room));
    for (int r = 0; r < rows; ++r) ys_.push_back(ys_.back() + uniform(p_.min_room, p_.max_room));
    const double h = p_.wall_height;
    Writer w;
    // outer walls
    const double W = xs_.back(), H = ys_.back();
    w.box("outer_south", W / 2, 0, h / 2, W + kWall, kWall, h, texture());
    w.box("outer_north", W / 2, H, h / 2, W + kWall, kWall, h, texture());
    w.box("outer_west", 0, H / 2, h / 2, kWall, H + kWall, h, texture());
    w.box("outer_east", W, H / 2, h / 2, kWall, H + kWall, h, texture());
    // inner walls; doors along a random spanning tree of the rooms, plus extra doors
    std::vector<std::pair<int, int>> edges;  // (room a, room b), a < b, room = r * cols + c
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        if (c + 1 < cols) edges.push_back({r * cols + c, r * cols + c + 1});
        if (r + 1 < rows) edges.push_back({r * cols + c, (r + 1) * cols + c});
      }
    std::vector<bool> door(edges.size(), false), in_tree(static_cast<std::size_t>(cols * rows), false);
    in_tree[0] = true;
    for (int joined = 1; joined < cols * rows;) {  // randomized Prim
      std::vector<std::size_t> frontier;
      for (std::size_t e = 0; e < edges.size(); ++e)
        if (in_tree[static_cast<std::size_t>(edges[e].first)] != in_tree[static_cast<std::size_t>(edges[e].second)])
          frontier.push_back(e);
      const std::size_t e = frontier[static_cast<std::size_t>(integer(0, static_cast<int>(frontier.size()) - 1))];
      door[e] = true;
      in_tree[static_cast<std::size_t>(edges[e].first)] = in_tree[static_cast<std::size_t>(edges[e].second)] = true;
      ++joined;
    }
    for (std::size_t e = 0; e < edges.size(); ++e)
      if (!door[e]) door[e] = chance(p_.extra_door);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const int a = edges[e].first, b = edges[e].second;
      const int ca = a % cols, ra = a / cols;
      const bool vertical = b == a + 1;  // the wall between two rooms of a row runs along y
      const double line = vertical ? xs_[static_cast<std::size_t>(ca + 1)] : ys_[static_cast<std::size_t>(ra + 1)];
      const double s0 = vertical ? ys_[static_cast<std::size_t>(ra)] : xs_[static_cast<std::size_t>(ca)];
      const double s1 = vertical ? ys_[static_cast<std::size_t>(ra + 1)] : xs_[static_cast<std::size_t>(ca + 1)];
      std::vector<std::pair<double, double>> pieces;
      if (door[e]) {
        const double d0 = uniform(s0 + 0.4, s1 - 0.4 - p_.door_width);
        pieces = {{s0, d0}, {d0 + p_.door_width, s1}};
        doors_.push_back(vertical ? Rect{line, d0, line, d0 + p_.door_width} : Rect{d0, line, d0 + p_.door_width, line});
      } else {
        pieces = {{s0, s1}};
      }
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const double m = 0.5 * (pieces[k].first + pieces[k].second), len = pieces[k].second - pieces[k].first;
        const std::string name = "wall_" + std::to_string(e) + "_" + std::to_string(k);
        if (vertical) w.box(name, line, m, h / 2, kWall, len + kWall, h, texture());
        else w.box(name, m, line, h / 2, len + kWall, kWall, h, texture());
      }
    }
    // furniture
    const double cx = 0.5 * (xs_[0] + xs_[1]), cy = 0.5 * (ys_[0] + ys_[1]);
    const Rect spawn{cx - 1.2, cy - 1.2, cx + 1.2, cy + 1.2};
    int n = 0;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const Rect room{xs_[static_cast<std::size_t>(c)] + kWall / 2, ys_[static_cast<std::size_t>(r)] + kWall / 2,
                        xs_[static_cast<std::size_t>(c + 1)] - kWall / 2, ys_[static_cast<std::size_t>(r + 1)] - kWall / 2};
        const int pieces = integer(0, p_.max_furniture);
        for (int k = 0; k < pieces; ++k) furniture(w, room, spawn, "f" + std::to_string(n++));
      }
    std::ostringstream o;
    o << std::fixed << std::setprecision(3);
    o << "# Generated by acslam's world generator (sim_ode/include/acslam/sim/world_generator.h), seed " << seed
      << ":\n# " << cols << " x " << rows << " rooms, " << W << " x " << H << " m.\n";
    o << "name: random_" << seed << "\ndescription: \"generated, seed " << seed << "\"\nwall_height: " << h
      << "\ntexture: 0.7\nboxes:\n"
      << w.str() << "robots:\n"
      << "  - {name: robot_0, type: ground, pose: [" << cx << ", " << cy + 0.25 << ", 0.0]}\n"
      << "  - {name: robot_1, type: ground, pose: [" << cx << ", " << cy - 0.25 << ", 0.0]}\n"
      << "  - {name: uav_0, type: uav, pose: [" << cx << ", " << cy << ", 0.0], altitude: 4.0}\n";
    return o.str();
  }

 private:
  // One piece in `room`, or nothing when 20 tries find no place for it.
  void furniture(Writer& w, const Rect& room, const Rect& spawn, const std::string& name) {
    const int kind = integer(0, 2);  // table, sofa, shelf
    for (int attempt = 0; attempt < 20; ++attempt) {
      double sx = 0, sy = 0, sz = 0, x = 0, y = 0;
      if (kind == 2) {  // shelf against one of the room's walls
        const bool along_x = chance(0.5);
        sx = along_x ? 1.2 : 0.4;
        sy = along_x ? 0.4 : 1.2;
        sz = 1.8;
        if (along_x) {
          x = uniform(room.x0 + sx / 2, room.x1 - sx / 2);
          y = chance(0.5) ? room.y0 + sy / 2 + 0.02 : room.y1 - sy / 2 - 0.02;
        } else {
          y = uniform(room.y0 + sy / 2, room.y1 - sy / 2);
          x = chance(0.5) ? room.x0 + sx / 2 + 0.02 : room.x1 - sx / 2 - 0.02;
        }
      } else {
        sx = kind == 0 ? uniform(0.8, 1.4) : 1.6;
        sy = kind == 0 ? uniform(0.6, 0.9) : 0.8;
        if (chance(0.5)) std::swap(sx, sy);
        sz = kind == 0 ? 0.7 : 0.45;
        const double m = 0.35;  // room for a robot between the piece and the walls
        if (room.x1 - room.x0 < sx + 2 * m || room.y1 - room.y0 < sy + 2 * m) return;
        x = uniform(room.x0 + m + sx / 2, room.x1 - m - sx / 2);
        y = uniform(room.y0 + m + sy / 2, room.y1 - m - sy / 2);
      }
      const Rect f{x - sx / 2, y - sy / 2, x + sx / 2, y + sy / 2};
      if (f.overlaps(spawn, 0.0)) continue;
      bool clear = true;
      for (const Rect& d : doors_) clear = clear && !f.overlaps(d, 0.6);
      for (const Rect& o : placed_) clear = clear && !f.overlaps(o, 0.5);
      if (!clear) continue;
      placed_.push_back(f);
      if (kind == 0) {  // legs and a top: a ground robot passes under
        const double leg = 0.05, top = 0.04;
        for (int k = 0; k < 4; ++k) {
          const double lx = x + (k % 2 ? 1 : -1) * (sx / 2 - leg / 2), ly = y + (k / 2 ? 1 : -1) * (sy / 2 - leg / 2);
          w.box(name + "_leg" + std::to_string(k), lx, ly, (sz - top) / 2, leg, leg, sz - top, 0.5);
        }
        w.box(name + "_top", x, y, sz - top / 2, sx, sy, top, uniform(0.5, 0.9));
      } else {
        w.box(name + (kind == 1 ? "_sofa" : "_shelf"), x, y, sz / 2, sx, sy, sz, uniform(0.5, 0.95));
      }
      return;
    }
  }

  WorldGeneratorParams p_;
  std::mt19937_64 rng_;
  std::vector<double> xs_, ys_;
  std::vector<Rect> doors_, placed_;
};

}  // namespace

std::string generateWorld(uint64_t seed, const WorldGeneratorParams& p) {
  if (p.min_cols < 1 || p.max_cols < p.min_cols || p.min_rows < 1 || p.max_rows < p.min_rows || p.max_cols * p.max_rows > 64)
    throw std::invalid_argument("world generator: rooms: need 1 <= min <= max, at most 64 rooms");
  if (!(p.min_room > 0 && p.max_room >= p.min_room && p.max_room <= 50))
    throw std::invalid_argument("world generator: room size: need 0 < min_room <= max_room <= 50");
  if (!(p.door_width >= 0.4 && p.door_width + 0.8 <= p.min_room))
    throw std::invalid_argument("world generator: door_width must be >= 0.4 and leave 0.4 m each side in the smallest room");
  if (!(p.extra_door >= 0 && p.extra_door <= 1 && p.bare_wall >= 0 && p.bare_wall <= 1))
    throw std::invalid_argument("world generator: extra_door and bare_wall are probabilities in [0, 1]");
  if (p.max_furniture < 0 || p.max_furniture > 20) throw std::invalid_argument("world generator: max_furniture in [0, 20]");
  if (!(p.wall_height > 0.3 && p.wall_height <= 50)) throw std::invalid_argument("world generator: wall_height in (0.3, 50]");
  return Generator(seed, p).run(seed);
}

}  // namespace sim
}  // namespace acslam

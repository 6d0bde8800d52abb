// Plain geometric value types shared by every stage. Units: metres and radians, map frame.
#pragma once

#include <cmath>
#include <vector>

namespace acslam {

struct Point2D {
  double x = 0.0;
  double y = 0.0;
};

inline double distance(const Point2D& a, const Point2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// distance(a, b) > r, exactly, without the hypot where the squared distance decides: hypot is
// within an ulp of the true distance and dx^2 + dy^2 and r^2 within a few of theirs, so outside
// a relative band of 1e-9 around r^2 the squares give hypot's answer (the disc scans call this
// per cell, and hypot was 2 % of a MEXP run).
inline bool distanceExceeds(const Point2D& a, const Point2D& b, double r) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  if (r > 1e-150 && r < 1e150) {  // (r^2 neither overflows nor loses precision)
    const double d2 = dx * dx + dy * dy, r2 = r * r;
    if (d2 > r2 * (1.0 + 1e-9)) return true;
    if (d2 < r2 * (1.0 - 1e-9)) return false;
  }
  return std::hypot(dx, dy) > r;
}

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Point2D position() const { return {x, y}; }
};

// Integer cell coordinates of a GridMap: x is the column, y the row (row 0 at the map origin).
struct Cell {
  int x = 0;
  int y = 0;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
};

// A path in the map frame, first pose = start.
using Path = std::vector<Pose2D>;

}  // namespace acslam

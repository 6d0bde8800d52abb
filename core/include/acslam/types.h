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

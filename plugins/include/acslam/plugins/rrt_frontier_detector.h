// RrtFrontierDetector (rrt_exploration, used by the paper and by explORB-SLAM): a global and a
// local RRT grown over the configured map. Each iteration samples a point uniformly over the
// map's extent, takes the nearest vertex (linear scan, ties to the last), steers towards the
// sample by at most eta, and marches the segment in steps of 0.2 cells: an occupied cell ends
// it (obstacle, nothing added), an unknown cell reached from a free cell ends it as a frontier
// point (the point where the march stopped is detected; the local tree is then re-rooted at
// the robot; unknown space entered from anything but a free cell detects nothing), and an
// all-free segment adds the new vertex. The global tree is rooted at the robot's first
// position and never reset. Detected points are remembered (at most max_points, oldest
// dropped) and returned while their cell is still unknown, as rrt_exploration's filter keeps
// them until they are mapped. Trees, memory and random generator are kept per robot; the
// generator is seeded from `seed` and the robot's index, so a run is deterministic.
#pragma once

#include <cstdint>

#include <map>
#include <random>
#include <string>

#include "acslam/frontier_detector.h"
#include "acslam/grid_map.h"

namespace acslam {

// A bucket grid over a tree's vertices for RrtFrontierDetector::nearestVertex: the same vertex
// as the scan over all of them, from the buckets near the query (a global tree grows to tens of
// thousands of vertices; the scan was 7 % of a MEXP run).
class RrtVertexIndex {
 public:
  explicit RrtVertexIndex(double cell = 0.5) : cell_(cell) {}
  // tree[index] was appended (indices in order, from 0)
  void add(const Point2D& p, std::size_t index);
  void clear();
  // The vertex of tree (whose vertices were all added) nearest to p, as nearestVertex(tree, p).
  std::size_t nearest(const std::vector<Point2D>& tree, const Point2D& p) const;

 private:
  void rebuild();
  double cell_;
  int x0_ = 0, y0_ = 0, w_ = 0, h_ = 0;  // bucket coordinates of the grid's corner, its size
  std::vector<std::vector<uint32_t>> buckets_;
  std::vector<Point2D> points_;  // every vertex added, by index (to rebuild)
  bool plain_ = false;           // a non-finite or far-off vertex: scan them all
};

class RrtFrontierDetector : public FrontierDetector {
 public:
  Frontiers detect(const ExplorationContext& context) override;

  enum class March { Obstacle, Frontier, Free };
  // The march from a to b (b within eta of a); `reached` receives the point where it stopped.
  March march(const GridMap& map, const Point2D& a, const Point2D& b, Point2D* reached) const;
  static Point2D steer(const Point2D& from, const Point2D& to, double eta);
  // The vertex nearest to p by distance(), the last one on ties (tree not empty).
  static std::size_t nearestVertex(const std::vector<Point2D>& tree, const Point2D& p);
  // Vertices of a robot's trees (for tests and pictures).
  std::size_t globalTreeSize(const std::string& robot) const;
  std::size_t localTreeSize(const std::string& robot) const;

 protected:
  void onInitialize() override;

 private:
  struct Trees {
    std::vector<Point2D> global, local;
    RrtVertexIndex global_index, local_index;
    std::vector<Point2D> detected;
    std::mt19937 rng;
  };
  // One iteration of a tree; true when it detected a frontier point.
  bool grow(const GridMap& map, std::vector<Point2D>& tree, RrtVertexIndex& index, double eta, std::mt19937& rng,
            Point2D* detected) const;

  std::string map_ = "merged";
  OccupancyThresholds thr_;
  double global_eta_ = 1.0, local_eta_ = 0.75;
  int iterations_ = 100, max_points_ = 300;
  bool use_global_ = true, use_local_ = true;
  unsigned seed_ = 1;
  std::map<std::string, Trees> trees_;
};

}  // namespace acslam

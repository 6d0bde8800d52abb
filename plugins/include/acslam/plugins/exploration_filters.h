// The frontier filters of the paper and of the executor:
// - IouFrontierFilter (algorithm 2): the robot's points followed by the frontiers the OpenCV
//   detector finds on the IoU map, greedily de-duplicated: a point is kept only if it is at
//   least dist_thresh from every point kept before it.
// - MergePointsFilter (the merge-points server): a unique list of at most max_pts points that
//   keeps those with at least per_unk % unknown cells in the square window of radius rad, the
//   window then grown step by step while more than max_pts remain (see the class comment).
// - BlacklistFilter: drops points near the goals this robot failed to reach.
// - MeanShiftFilter (rrt_exploration / explORB-SLAM's filter): flat-kernel mean shift of the
//   points with `bandwidth` (every point a seed, shifted to the mean of the points within the
//   bandwidth until it moves less than 1e-3 bandwidth; converged centres closer than the
//   bandwidth to a centre with more points are dropped, as scikit-learn does); a centre is then
//   deleted when an occupied cell lies within `clearance` of it (the costmap test) or the
//   unknown area within gain_radius is below min_gain m2.
#pragma once

#include "acslam/frontier_filter.h"
#include "acslam/grid_map.h"
#include "acslam/plugins/opencv_frontier_detector.h"

namespace acslam {

class IouFrontierFilter : public FrontierFilter {
 public:
  Frontiers filter(const ExplorationContext& context, Frontiers frontiers) override;
  // Algorithm 2 on two lists (own first); exposed for tests.
  static Frontiers frontFil(const Frontiers& own, const Frontiers& iou, double dist_thresh);

 protected:
  void onInitialize() override;

 private:
  double dist_thresh_ = 1.0;
  bool truncate_ = false;
  OpenCvFrontierDetector iou_detector_;
};

// Selection rule (guaranteed to terminate): unique points (one per grid cell of the map);
// keep p iff u(p, R) >= per_unk and u > 0, u = % unknown in the square window of half-side
// floor(R / res) cells, R = rad. While more than max_pts remain and fewer than max_steps
// growths were made: R += rad_step and re-test the kept points (the set only shrinks). If more
// than max_pts are still left, the max_pts of highest u at the final R are kept (input order on
// ties). If fewer than min_pts remain, the best of the dropped points (by u at rad) are added
// back; with never_empty, an empty result from a non-empty input keeps the single best point.
class MergePointsFilter : public FrontierFilter {
 public:
  Frontiers filter(const ExplorationContext& context, Frontiers frontiers) override;
  // The rule on one map; `final_radius` receives R at the end.
  Frontiers select(const GridMap& map, const Frontiers& input, double* final_radius = nullptr) const;

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "merged";
  int max_pts_ = 5, min_pts_ = 0, max_steps_ = 8;
  double rad_ = 1.0, per_unk_ = 60.0, rad_step_ = 0.25;
  bool never_empty_ = true;
};

class BlacklistFilter : public FrontierFilter {
 public:
  Frontiers filter(const ExplorationContext& context, Frontiers frontiers) override;

 protected:
  void onInitialize() override;

 private:
  double radius_ = 0.5;
};

class MeanShiftFilter : public FrontierFilter {
 public:
  Frontiers filter(const ExplorationContext& context, Frontiers frontiers) override;
  // The clustering alone: centres with their member counts as size.
  static Frontiers meanShift(const Frontiers& points, double bandwidth);

 protected:
  void onInitialize() override;

 private:
  // a centre that fails the tests: deleted (rrt_exploration), or replaced by the cluster's member
  // point nearest to it that passes them ("repair"; deleted when none does)
  bool passes(const GridMap& map, const Point2D& p) const;
  std::string map_ = "merged";
  double bandwidth_ = 0.3, clearance_ = 0.2, gain_radius_ = 0.5, min_gain_ = 0.2;
  bool repair_ = false;
  OccupancyThresholds thr_;
};

}  // namespace acslam

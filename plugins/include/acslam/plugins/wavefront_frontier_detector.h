// Wavefront frontier detection (Keidar and Kaminka): breadth-first search over known free
// space from the robot's cell; every frontier cell met starts a second BFS that collects its
// connected frontier. Only frontiers reachable from the robot through known free space are found.
#pragma once

#include "acslam/frontier_detector.h"
#include "acslam/grid_map.h"

namespace acslam {

class WavefrontFrontierDetector : public FrontierDetector {
 public:
  Frontiers detect(const ExplorationContext& context) override;
  Frontiers detectOnMap(const GridMap& map, const Point2D& robot) const;

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "local";
  OccupancyThresholds thr_;
  int connectivity_ = 8;
  double start_search_radius_ = 1.0;
};

}  // namespace acslam

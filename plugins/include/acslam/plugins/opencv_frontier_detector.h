// The paper's OpenCV frontier detector: the grid as an image (occupied 0, unknown 205, free
// 255), Canny edges, edges near obstacles removed, edge cells kept where they are free cells
// touching unknown, grouped by external contours into frontiers with a size.
#pragma once

#include "acslam/frontier_detector.h"
#include "acslam/grid_map.h"

namespace acslam {

class OpenCvFrontierDetector : public FrontierDetector {
 public:
  Frontiers detect(const ExplorationContext& context) override;
  // The algorithm on one grid (what detect() runs on the configured map).
  Frontiers detectOnMap(const GridMap& map) const;

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "local";
  OccupancyThresholds thr_;
  double canny_low_ = 50, canny_high_ = 150;
  int obstacle_margin_ = 2;
  double min_radius_ = 0;
  double split_length_ = 0;
};

}  // namespace acslam

// The paper's OpenCV frontier detector: the grid as an image (occupied 0, unknown 205, free
// 255), Canny edges, edges near obstacles removed, edge cells kept where they are free cells
// touching unknown, grouped by external contours into frontiers with a size.
#pragma once

#include <mutex>
#include <vector>

#include <opencv2/core/types.hpp>

#include "acslam/frontier_detector.h"
#include "acslam/grid_map.h"

namespace acslam {

class OpenCvFrontierDetector : public FrontierDetector {
 public:
  Frontiers detect(const ExplorationContext& context) override;
  // The algorithm on one grid (what detect() runs on the configured map). A grid equal to the
  // previous one (geometry and every cell) gets the previous result without running again: the
  // robots of a team detect on the same merged map in each decision cycle.
  Frontiers detectOnMap(const GridMap& map) const;
  // how many times the detection ran (calls minus reused results; for tests)
  std::size_t runs() const;
  // cv::minEnclosingCircle(pts) has a radius > r_min (the min_radius test), decided from the
  // bounding box where it can be and by computing the circle only where it cannot.
  static bool enclosingRadiusAbove(const std::vector<cv::Point>& pts, double r_min);
  // The algorithm on every cell of the grid, without detectOnMap's crop to the box of the
  // known cells (the same frontiers; the reference of the crop's test). Not memoised.
  Frontiers detectWholeGrid(const GridMap& map) const;
  // n cells of a grid row as the detector's image (occupied 0, free 255, anything else 205) and
  // obstacle mask (occupied 255, else 0), 16 cells at a time where the CPU has SSE2.
  static void imageRow(const int8_t* cells, int n, const OccupancyThresholds& thr, unsigned char* image,
                       unsigned char* obstacles);

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "local";
  OccupancyThresholds thr_;
  double canny_low_ = 50, canny_high_ = 150;
  int obstacle_margin_ = 2;
  double min_radius_ = 0;
  double split_length_ = 0;
  Frontiers compute(const GridMap& map, bool crop) const;
  struct Memo {
    bool valid = false;
    int w = 0, h = 0;
    double res = 0;
    Pose2D origin;
    std::vector<int8_t> data;
    Frontiers out;
  };
  mutable std::mutex memo_mutex_;
  mutable Memo memo_;
  mutable std::size_t runs_ = 0;
};

}  // namespace acslam

// FrontierDetector: finds frontiers in one occupancy grid of the context.
// Receives the ExplorationContext of one robot (which map to read is a parameter of the
// plugin, usually "local", "merged" or "iou"); returns frontiers in the map frame. Several
// detectors may be listed: the executor takes the union of their outputs in list order.
// Not thread-safe per instance (detectors may keep scratch buffers); use one per thread.
#pragma once

#include "acslam/exploration_context.h"
#include "acslam/frontier.h"
#include "acslam/plugin.h"

namespace acslam {

class FrontierDetector : public Plugin {
 public:
  // Returns an empty list (never throws) when the requested map is absent or empty.
  virtual Frontiers detect(const ExplorationContext& context) = 0;
};

}  // namespace acslam

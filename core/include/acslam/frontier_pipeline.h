// Runs the frontier stages of one decision cycle: every detector (outputs united in list
// order), then the filter chain. Plain C++ over already-created plugins; used by the executor,
// the frontier node and the frontier demo.
#pragma once

#include <string>
#include <vector>

#include "acslam/frontier_detector.h"
#include "acslam/frontier_filter.h"

namespace acslam {

struct StageReport {
  std::string id;
  std::string kind;  // "detector" or "filter"
  std::size_t frontiers_out = 0;
  double ms = 0.0;
};

struct FrontierPipelineResult {
  Frontiers detected;   // union of the detectors' outputs
  Frontiers filtered;   // after the last filter
  std::vector<StageReport> stages;
};

// A plugin's exception is rethrown as acslam::PluginError prefixed with the plugin's id.
FrontierPipelineResult runFrontierPipeline(const ExplorationContext& context,
                                           const std::vector<FrontierDetector*>& detectors,
                                           const std::vector<FrontierFilter*>& filters);

}  // namespace acslam

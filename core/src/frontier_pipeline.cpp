#include "acslam/frontier_pipeline.h"

#include <chrono>

#include "acslam/errors.h"

namespace acslam {
namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FrontierPipelineResult runFrontierPipeline(const ExplorationContext& context,
                                           const std::vector<FrontierDetector*>& detectors,
                                           const std::vector<FrontierFilter*>& filters) {
  FrontierPipelineResult r;
  for (FrontierDetector* d : detectors) {
    const auto t0 = std::chrono::steady_clock::now();
    Frontiers found;
    try {
      found = d->detect(context);
    } catch (const std::exception& e) {
      throw PluginError("detector '" + d->id() + "': " + e.what());
    }
    r.stages.push_back({d->id(), "detector", found.size(), msSince(t0)});
    r.detected.insert(r.detected.end(), found.begin(), found.end());
  }
  Frontiers current = r.detected;
  for (FrontierFilter* f : filters) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      current = f->filter(context, std::move(current));
    } catch (const std::exception& e) {
      throw PluginError("filter '" + f->id() + "': " + e.what());
    }
    r.stages.push_back({f->id(), "filter", current.size(), msSince(t0)});
  }
  r.filtered = std::move(current);
  return r;
}

}  // namespace acslam

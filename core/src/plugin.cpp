#include "acslam/plugin.h"

#include "acslam/errors.h"
#include "acslam/exploration_context.h"
#include "acslam/path_planner.h"

namespace acslam {

void Plugin::requireInitialized(const char* method) const {
  if (!initialized_) throw PluginError(std::string(method) + " called before initialize()");
}

const GridMap* ExplorationContext::map(const std::string& which) const {
  if (which == "merged") return merged_map;
  if (which == "iou") return iou_map;
  if (which == "local") {
    if (robot < 0 || static_cast<std::size_t>(robot) >= robots.size()) return nullptr;
    return robots[static_cast<std::size_t>(robot)].local_map;
  }
  throw PluginError("unknown map '" + which + "' (expected local, merged or iou)");
}

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved: return "SOLVED";
    case PlanStatus::ApproximateSolution: return "APPROXIMATE_SOLUTION";
    case PlanStatus::InvalidStart: return "INVALID_START";
    case PlanStatus::InvalidGoal: return "INVALID_GOAL";
    case PlanStatus::Timeout: return "TIMEOUT";
    case PlanStatus::Failed: return "FAILED";
  }
  return "?";
}

}  // namespace acslam

// FrontierFilter: one link of the ordered filter chain (MoveIt request-adapter style).
// Receives the context and the frontiers left by the previous link; returns the frontiers it
// keeps (it may also move, merge or add points, e.g. IoU or merge-points filters). The output
// of the last link is what the utility functions score. Not thread-safe per instance.
#pragma once

#include "acslam/exploration_context.h"
#include "acslam/frontier.h"
#include "acslam/plugin.h"

namespace acslam {

class FrontierFilter : public Plugin {
 public:
  virtual Frontiers filter(const ExplorationContext& context, Frontiers frontiers) = 0;
};

}  // namespace acslam

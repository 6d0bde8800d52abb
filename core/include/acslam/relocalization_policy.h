// RelocalizationPolicy: consulted every decision cycle of a robot. Receives its context
// (SLAM state, D-optimality, saved goals, maps); returns whether exploration must be
// interrupted to re-localize, and where to go (a saved goal, a pose-graph node, or turning in
// place). The executor counts the re-localizations it starts. Not thread-safe per instance.
#pragma once

#include <string>

#include "acslam/exploration_context.h"
#include "acslam/plugin.h"

namespace acslam {

struct RelocalizationDecision {
  enum class Action { None, GoTo, TurnInPlace };
  Action action = Action::None;
  Pose2D target;          // for GoTo: where; for TurnInPlace: the heading to reach
  std::string reason;     // e.g. "LOST", "dopt 1.83 > D_MAX 1.5"
};

class RelocalizationPolicy : public Plugin {
 public:
  virtual RelocalizationDecision decide(const ExplorationContext& context) = 0;
};

}  // namespace acslam

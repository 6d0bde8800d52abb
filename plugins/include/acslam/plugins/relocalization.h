// Re-localization policies:
// - SavedGoalEntropyPolicy, the paper's algorithm 3: when SLAM is LOST or the robot's edge
//   D-optimality exceeds d_max, go to the saved goal s (a goal the robot reached) with the
//   largest 1 - H-bar along the straight ray robot -> s (as the authors' code ranks them).
//   D-opt is compared as dopt / reference, the reference being the robot's value once its pose
//   graph has reference_edges edges (dopt_reference: initial; until then only LOST triggers),
//   or as is (absolute); see the README on the scale.
//   Saved goals nearer than min_distance are skipped; after a trigger the policy waits
//   cooldown s before it triggers again (the authors trigger once per reached goal).
// - ExplorbRecoveryPolicy, explORB-SLAM's own lost recovery (MEXP): when SLAM is LOST the
//   robot first turns in place (explORB-SLAM rotates 180 degrees; the executor's turn is a full
//   circle, which includes it); if it is still LOST afterwards it goes to the keyframe whose
//   planar squared distance from it is within [min_d2, max_d2] (0.2 - 2.0 m^2, as the authors
//   compare squared distances) and that holds the most map points; with no such keyframe it
//   turns again. Back to OK resets the sequence. D-optimality is not used. acslam's addition
//   for liveness: after max_attempts recovery actions in one LOST episode the robot explores
//   on (explORB-SLAM would keep trying for as long as it stays LOST).
// - NoRelocalization: never interrupts exploration (DCM).
#pragma once

#include <map>

#include "acslam/relocalization_policy.h"

namespace acslam {

class SavedGoalEntropyPolicy : public RelocalizationPolicy {
 public:
  RelocalizationDecision decide(const ExplorationContext& context) override;
  // The D-opt value compared with d_max for this robot (after normalisation).
  double scaledDopt(const ExplorationContext& context);

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "merged";
  double d_max_ = 1.5, min_distance_ = 0.5, cooldown_ = 30.0;
  int min_saved_ = 1;
  std::size_t reference_edges_ = 50;
  bool on_lost_ = true, relative_ = true;
  std::map<std::string, double> reference_, last_trigger_;
};

class ExplorbRecoveryPolicy : public RelocalizationPolicy {
 public:
  RelocalizationDecision decide(const ExplorationContext& context) override;

 protected:
  void onInitialize() override;

 private:
  double min_d2_ = 0.2, max_d2_ = 2.0;
  int max_attempts_ = 2;
  std::map<std::string, bool> turned_;
  std::map<std::string, int> attempts_;
};

class NoRelocalization : public RelocalizationPolicy {
 public:
  RelocalizationDecision decide(const ExplorationContext&) override {
    requireInitialized("NoRelocalization::decide");
    return {};
  }
};

}  // namespace acslam

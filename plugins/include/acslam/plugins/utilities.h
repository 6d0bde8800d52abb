// Utility functions:
// - PathEntropyUtility, the paper's (from the authors' aslam_rosbot / ACSLAM code):
//   U = eta * (1 - H-bar) + exp(-decay * d), H-bar the mean binary entropy of the cells along
//   the planned path (or the straight ray), d its length (m). eta = 10^k with k the number of
//   integer digits of the utilities listed before (the spanning-tree term S: k = floor(log10 S)
//   + 1 for S >= 1, else 1), or a fixed eta.
// - InformationGainUtility (rrt_exploration's revenue): U = gain * unknown area (m2) within rad
//   of the frontier - distance_cost * path length; -infinity when less than per_unk % of the
//   rad window is unknown.
#pragma once

#include "acslam/utility_function.h"

namespace acslam {

class PathEntropyUtility : public UtilityFunction {
 public:
  void score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) override;
  // eta = 10^k for the prior utility S (k integer digits of S, 1 for S < 1).
  static double etaFor(double prior);

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "merged";
  bool along_path_ = true;
  bool eta_auto_ = true;
  double eta_ = 1.0, decay_ = 1.0;
};

class InformationGainUtility : public UtilityFunction {
 public:
  void score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) override;

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "merged";
  double rad_ = 1.0, per_unk_ = 0.0, gain_ = 3.0, distance_cost_ = 1.0;
};

}  // namespace acslam

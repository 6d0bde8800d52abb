// Utility functions:
// - PathEntropyUtility, the paper's (from the authors' aslam_rosbot / ACSLAM code):
//   U = eta * (1 - H-bar) + exp(-decay * d), H-bar the mean binary entropy of the cells along
//   the planned path (or the straight ray), d its length (m). eta = 10^k with k the number of
//   integer digits of the utilities listed before (the spanning-tree term S: k = floor(log10 S)
//   + 1 for S >= 1, else 1), or a fixed eta.
// - InformationGainUtility (rrt_exploration's revenue): U = gain * unknown area (m2) within rad
//   of the frontier - distance_cost * path length; -infinity when less than per_unk % of the
//   rad window is unknown.
// - DcmUtility (Batinovic et al., DCM): the robot's row of DCM's cost matrix, as a utility
//   U = -max(0, lambda_c * d + F - lambda_u * IG), d the path length to the frontier (the
//   intra-agent distance), IG the unknown area within info_radius, F the inter-agent term
//   sum_k lambda_f * exp(-|f - g_k|^2 / (2 r_f^2)) over the goals g_k within r_f (goal_term:
//   others = the other robots' current goals, as the paper's wording; own = the robot's own
//   goal, as the authors' code does).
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

class DcmUtility : public UtilityFunction {
 public:
  void score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) override;
  // F(f, g) of DCM.
  static double goalProximity(const Point2D& f, const Point2D& g, double lambda_f, double r_f);

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "merged";
  double lambda_c_ = 1.5, lambda_u_ = 2.0, lambda_f_ = 20.0, r_f_ = 8.0, info_radius_ = 0.1;
  bool others_ = true;
};

}  // namespace acslam

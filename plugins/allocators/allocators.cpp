#include "acslam/plugins/allocators.h"

#include <cmath>
#include <limits>

namespace acslam {
namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Index of the largest finite utility, or -1.
int argmax(const std::vector<double>& u) {
  int best = -1;
  for (std::size_t i = 0; i < u.size(); ++i)
    if (std::isfinite(u[i]) && (best < 0 || u[i] > u[static_cast<std::size_t>(best)])) best = static_cast<int>(i);
  return best;
}
}  // namespace

void RewardMatrixAllocator::onInitialize() {
  dist_thresh_ = parameters().getDouble("dist_thresh");
  squared_ = parameters().getBool("squared_distance");
}

std::vector<double> RewardMatrixAllocator::updatedUtilities(const std::vector<GoalCandidate>& candidates) const {
  std::vector<double> u;
  for (const auto& c : candidates) u.push_back(c.utility);
  if (chosen_.empty()) return u;
  double max_u = kNegInf;
  for (double x : u)
    if (std::isfinite(x)) max_u = std::max(max_u, x);
  if (!std::isfinite(max_u)) return u;
  const double K = max_u / static_cast<double>(chosen_.size());
  for (const Point2D& c : chosen_)
    for (std::size_t g = 0; g < candidates.size(); ++g) {
      const double d = distance(c, candidates[g].frontier.point);
      const double measure = squared_ ? d * d : d;
      if (d == 0.0 || measure < dist_thresh_) u[g] = kNegInf;
      else if (std::isfinite(u[g])) u[g] -= K / (d * d);
    }
  return u;
}

std::vector<GoalAssignment> RewardMatrixAllocator::allocate(const ExplorationContext&,
                                                            const std::vector<std::vector<GoalCandidate>>& candidates) {
  requireInitialized("RewardMatrixAllocator::allocate");
  std::vector<GoalAssignment> out(candidates.size());
  for (std::size_t r = 0; r < candidates.size(); ++r) {
    if (candidates[r].empty()) continue;
    const std::vector<double> u = updatedUtilities(candidates[r]);
    const int best = argmax(u);
    if (best < 0) continue;
    const Point2D g = candidates[r][static_cast<std::size_t>(best)].frontier.point;
    out[r].goal = g;
    out[r].utility = u[static_cast<std::size_t>(best)];
    chosen_.push_back(g);
  }
  return out;
}

std::vector<GoalAssignment> GreedyAllocator::allocate(const ExplorationContext&,
                                                      const std::vector<std::vector<GoalCandidate>>& candidates) {
  requireInitialized("GreedyAllocator::allocate");
  std::vector<GoalAssignment> out(candidates.size());
  for (std::size_t r = 0; r < candidates.size(); ++r) {
    std::vector<double> u;
    for (const auto& c : candidates[r]) u.push_back(c.utility);
    const int best = argmax(u);
    if (best < 0) continue;
    out[r].goal = candidates[r][static_cast<std::size_t>(best)].frontier.point;
    out[r].utility = u[static_cast<std::size_t>(best)];
  }
  return out;
}

}  // namespace acslam

#include "acslam/plugins/allocators.h"

#include <cmath>
#include <limits>

#include "acslam/exploration/assignment.h"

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

void DecentralizedAllocator::onInitialize() { exclusion_radius_ = parameters().getDouble("exclusion_radius"); }

GoalAssignment DecentralizedAllocator::decideFor(std::size_t robot, const ExplorationContext& context,
                                                 const std::vector<std::vector<GoalCandidate>>& candidates) const {
  if (robot >= candidates.size() || candidates[robot].empty()) return {};
  auto excluded = [&](const Point2D& p) {
    for (std::size_t k = 0; k < context.robots.size() && k < candidates.size(); ++k) {
      const RobotState& r = context.robots[k];
      if (!r.has_goal || !candidates[k].empty()) continue;  // robots asking now have no goal to keep
      if (distance(p, r.goal) <= exclusion_radius_) return true;
    }
    return false;
  };
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < candidates.size(); ++r)
    if (!candidates[r].empty()) rows.push_back(r);
  std::vector<Point2D> cols;
  for (std::size_t r : rows)
    for (const auto& c : candidates[r]) {
      if (excluded(c.frontier.point)) continue;
      bool seen = false;
      for (const Point2D& q : cols) seen = seen || distance(q, c.frontier.point) < 1e-6;
      if (!seen) cols.push_back(c.frontier.point);
    }
  if (cols.empty()) return {};
  constexpr double kForbidden = 1e12;
  std::vector<std::vector<double>> cost(rows.size(), std::vector<double>(cols.size(), kForbidden));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const auto& c : candidates[rows[i]]) {
      if (!c.reachable || !std::isfinite(c.utility)) continue;
      for (std::size_t j = 0; j < cols.size(); ++j)
        if (distance(cols[j], c.frontier.point) < 1e-6) cost[i][j] = std::min(cost[i][j], -c.utility);
    }
  const std::vector<int> assignment = minCostAssignment(cost);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] != robot || assignment[i] < 0) continue;
    const double c = cost[i][static_cast<std::size_t>(assignment[i])];
    if (c >= kForbidden) return {};
    GoalAssignment a;
    a.goal = cols[static_cast<std::size_t>(assignment[i])];
    a.utility = -c;
    return a;
  }
  return {};
}

std::vector<GoalAssignment> DecentralizedAllocator::allocate(const ExplorationContext& context,
                                                             const std::vector<std::vector<GoalCandidate>>& candidates) {
  requireInitialized("DecentralizedAllocator::allocate");
  std::vector<GoalAssignment> out(candidates.size());
  for (std::size_t r = 0; r < candidates.size(); ++r) out[r] = decideFor(r, context, candidates);
  return out;
}

}  // namespace acslam

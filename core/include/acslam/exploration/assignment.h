// Minimum-cost assignment (the Hungarian method, Kuhn-Munkres with potentials, O(n^2 m)) for a
// rectangular cost matrix: every row gets a distinct column when rows <= columns, every column
// a distinct row otherwise (the missing side is zero-padded, as DCM pads its matrix). Costs
// must be finite; use a large value for forbidden pairs.
#pragma once

#include <vector>

namespace acslam {

// cost[r][c]; returns, per row, its column or -1 (rows left without a column when rows > cols).
// Ties are broken towards lower indices, so the result is deterministic.
std::vector<int> minCostAssignment(const std::vector<std::vector<double>>& cost);

}  // namespace acslam

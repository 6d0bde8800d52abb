// SpanningTreeUtility, MEXP's (explORB-SLAM's) utility: how well connected the robot's pose
// graph would be after going to the frontier. The graph G of the robot's SLAM (keyframes,
// edges weighted by their D-optimality) is hallucinated along the planned path: one new node
// every node_spacing metres of path (the last at the frontier), each linked to the keyframes
// that see at least min_covisible of the map points in its camera frustum (information
// H = sum J^T J of the reprojection Jacobians over those points, times min(1, c / full_covisible))
// and to the previous node by an odometry edge carrying the information of the graph's last
// edge; all new edges are scaled by (1 + sigma), sigma the unknown fraction within
// sigma_radius of the frontier (no edges when sigma = 0, as the authors do). With L the
// weighted Laplacian of the hallucinated graph (n nodes) anchored at its first node,
// U = S = n^(1/n) * exp(log det L / n) (L + epsilon I when the graph is disconnected).
// LOST or a graph without edges: U = 0 for every candidate.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "acslam/utility_function.h"

namespace acslam {

struct WeightedEdge {
  int a = 0, b = 0;  // node indices in [0, n)
  double weight = 1.0;
};

// log det of the weighted Laplacian of a graph on n nodes with row and column `anchor`
// removed; by the weighted matrix-tree theorem it is the log of the sum over spanning trees of
// the product of their weights (log of the number of spanning trees with unit weights).
// -infinity when the graph is disconnected (singular), unless epsilon > 0, in which case
// epsilon * I is added to the anchored Laplacian first.
double logDetAnchoredLaplacian(int n, const std::vector<WeightedEdge>& edges, double epsilon = 0.0, int anchor = 0);
// S = n^(1/n) * exp(log_det / n).
double normalizedSpanningTrees(int n, double log_det);
// D-optimality of an edge's 6x6 information block as the authors compute it:
// exp(sum log lambda / 6) over the eigenvalues lambda > 1e-8 (1 when none), non-finite entries
// replaced by the largest finite magnitude.
double edgeInformationDopt(const Eigen::Matrix<double, 6, 6>& information);

class SpanningTreeUtility : public UtilityFunction {
 public:
  void score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) override;
  // The hallucinated graph of one candidate (for tests): number of nodes and weighted edges.
  struct Hallucinated {
    int nodes = 0;
    std::vector<WeightedEdge> edges;
    int new_nodes = 0, covisibility_edges = 0;
  };
  // The map points are bucketed in a planar grid of kCellSize cells; only the points in the
  // cells that overlap a hallucinated node's frustum footprint are visited, and a point outside
  // that footprint is dropped before it is projected. The points that remain are visited in
  // their order in the graph, so the result is bit-identical to projecting every point
  // (cull = false, for tests).
  Hallucinated hallucinate(const ExplorationContext& context, const GoalCandidate& candidate, bool cull = true) const;
  static constexpr double kCellSize = 0.5;  // m (grown when the points span more than kMaxCells cells)
  static constexpr std::size_t kMaxCells = std::size_t{1} << 22;

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "local";
  double node_spacing_ = 3.0, sigma_radius_ = 0.5, max_depth_ = 3.0, epsilon_ = 1e-3;
  int min_covisible_ = 60, full_covisible_ = 160;
  // The points by planar cell: cell (cx, cy) (row-major, cx = floor((x - x0) / cell)) holds
  // the indices, ascending, of the finite points in it; points with a non-finite coordinate
  // (which the exact tests may keep) are in `unbounded` and always visited.
  struct PointGrid {
    double x0 = 0, y0 = 0, cell = kCellSize;
    int w = 0, h = 0;
    std::vector<uint32_t> begin;   // w * h + 1 offsets into points
    std::vector<uint32_t> points;
    std::vector<uint32_t> unbounded;
    mutable std::vector<uint64_t> mark;  // scratch: one bit per point, the points to visit
  };
  // what every candidate of one score() call shares: node index by keyframe id, the newest
  // node, the graph's own edges with their weights, the points' grid
  struct Prepared {
    std::unordered_map<int, int> index;
    int newest = 0;
    std::vector<WeightedEdge> base_edges;
    PointGrid grid;
    // every point's observers, flattened: point i's are observers[observer_begin[i] ..
    // observer_begin[i + 1]) (one pass over the points' own vectors per call instead of one
    // per candidate and node)
    std::vector<int> observers;
    std::vector<std::size_t> observer_begin;
    std::vector<Eigen::Vector3d> positions;  // the points' positions, packed (half the stride)
    bool cull = true;
  };
  Prepared prepared_;
  static void prepare(const PoseGraphView& g, bool cull, Prepared& out);
  Hallucinated hallucinateWith(const ExplorationContext& context, const GoalCandidate& candidate,
                               const Prepared& prep) const;
  static void buildGrid(const std::vector<Eigen::Vector3d>& points, PointGrid& out);
};

}  // namespace acslam

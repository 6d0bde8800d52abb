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
  // The map points are visited in blocks of kBlockPoints consecutive points; a block whose
  // planar bounding box misses a hallucinated node's frustum is skipped whole, and a point
  // outside the frustum's planar footprint is dropped before it is projected. The points that
  // remain are visited in the same order, so the result is bit-identical to projecting every
  // point (cull = false, for tests).
  Hallucinated hallucinate(const ExplorationContext& context, const GoalCandidate& candidate, bool cull = true) const;
  static constexpr std::size_t kBlockPoints = 64;

 protected:
  void onInitialize() override;

 private:
  std::string map_ = "local";
  double node_spacing_ = 3.0, sigma_radius_ = 0.5, max_depth_ = 3.0, epsilon_ = 1e-3;
  int min_covisible_ = 60, full_covisible_ = 160;
  struct Box {
    double min_x, min_y, max_x, max_y;
  };
  // what every candidate of one score() call shares: node index by keyframe id, the newest
  // node, the graph's own edges with their weights, the point blocks' planar bounding boxes
  struct Prepared {
    std::unordered_map<int, int> index;
    int newest = 0;
    std::vector<WeightedEdge> base_edges;
    std::vector<Box> blocks;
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
  static void buildBlocks(const std::vector<PoseGraphView::MapPoint>& points, std::vector<Box>& out);
};

}  // namespace acslam

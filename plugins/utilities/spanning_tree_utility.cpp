#include "acslam/plugins/spanning_tree_utility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "acslam/errors.h"
#include "acslam/exploration/map_measures.h"

namespace acslam {
namespace {
using Matrix6d = Eigen::Matrix<double, 6, 6>;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// The planar path densified to points every `step` metres, with the heading of each point.
std::vector<Pose2D> resample(const Path& path, double step) {
  std::vector<Pose2D> out;
  if (path.size() < 2) return out;
  double carry = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Point2D a = path[i - 1].position(), b = path[i].position();
    const double len = distance(a, b);
    if (len <= 0.0) continue;
    const double yaw = std::atan2(b.y - a.y, b.x - a.x);
    double s = step - carry;
    while (s <= len + 1e-12) {
      out.push_back({a.x + (b.x - a.x) * s / len, a.y + (b.y - a.y) * s / len, yaw});
      s += step;
    }
    carry = len - (s - step);
  }
  return out;
}
}  // namespace

double logDetAnchoredLaplacian(int n, const std::vector<WeightedEdge>& edges, double epsilon, int anchor) {
  if (n <= 1) return 0.0;  // one node: the empty determinant
  if (anchor < 0 || anchor >= n) throw PluginError("logDetAnchoredLaplacian: anchor " + std::to_string(anchor) + " outside 0.." + std::to_string(n - 1));
  auto reduced = [&](int i) { return i < anchor ? i : i - 1; };
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(edges.size() * 4 + static_cast<std::size_t>(n));
  for (const auto& e : edges) {
    if (e.a == e.b || e.a < 0 || e.b < 0 || e.a >= n || e.b >= n || !(e.weight > 0.0) || !std::isfinite(e.weight)) continue;
    if (e.a != anchor) t.emplace_back(reduced(e.a), reduced(e.a), e.weight);
    if (e.b != anchor) t.emplace_back(reduced(e.b), reduced(e.b), e.weight);
    if (e.a != anchor && e.b != anchor) {
      t.emplace_back(reduced(e.a), reduced(e.b), -e.weight);
      t.emplace_back(reduced(e.b), reduced(e.a), -e.weight);
    }
  }
  if (epsilon > 0.0)
    for (int i = 0; i < n - 1; ++i) t.emplace_back(i, i, epsilon);
  Eigen::SparseMatrix<double> L(n - 1, n - 1);
  L.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(L);
  if (ldlt.info() != Eigen::Success) return kNegInf;
  const Eigen::VectorXd d = ldlt.vectorD();
  const double scale = std::max(d.cwiseAbs().maxCoeff(), 1e-300);
  double sum = 0.0;
  for (int i = 0; i < d.size(); ++i) {
    if (!(d(i) > 1e-12 * scale)) return kNegInf;  // singular: disconnected graph
    sum += std::log(d(i));
  }
  return sum;
}

double normalizedSpanningTrees(int n, double log_det) {
  if (n <= 0) return 0.0;
  return std::pow(static_cast<double>(n), 1.0 / n) * std::exp(log_det / n);
}

double edgeInformationDopt(const Matrix6d& information) {
  Matrix6d m = information;
  double max_finite = 0.0;
  for (int i = 0; i < 36; ++i)
    if (std::isfinite(m.data()[i])) max_finite = std::max(max_finite, std::fabs(m.data()[i]));
  for (int i = 0; i < 36; ++i) {
    double& x = m.data()[i];
    if (std::isnan(x) || x == std::numeric_limits<double>::infinity()) x = max_finite;
    else if (x == -std::numeric_limits<double>::infinity()) x = -max_finite;
  }
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
  double sum = 0.0;
  int kept = 0;
  for (int i = 0; i < 6; ++i)
    if (es.eigenvalues()(i) > 1e-8) {
      sum += std::log(es.eigenvalues()(i));
      ++kept;
    }
  return kept == 0 ? 1.0 : std::exp(sum / 6.0);
}

void SpanningTreeUtility::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  node_spacing_ = p.getDouble("node_spacing");
  sigma_radius_ = p.getDouble("sigma_radius");
  max_depth_ = p.getDouble("max_depth");
  epsilon_ = p.getDouble("epsilon");
  min_covisible_ = static_cast<int>(p.getInt("min_covisible"));
  full_covisible_ = static_cast<int>(p.getInt("full_covisible"));
  if (full_covisible_ < 1) full_covisible_ = 1;
}

SpanningTreeUtility::Hallucinated SpanningTreeUtility::hallucinate(const ExplorationContext& context,
                                                                  const GoalCandidate& candidate) const {
  Hallucinated h;
  const RobotState& self = context.self();
  const PoseGraphView* g = self.pose_graph;
  if (!g || g->nodes.empty()) return h;
  std::unordered_map<int, int> index;
  int newest = 0;
  for (std::size_t i = 0; i < g->nodes.size(); ++i) {
    index[g->nodes[i].id] = static_cast<int>(i);
    if (g->nodes[i].id > g->nodes[static_cast<std::size_t>(newest)].id) newest = static_cast<int>(i);
  }
  h.nodes = static_cast<int>(g->nodes.size());
  for (const auto& e : g->edges) {
    const auto a = index.find(e.from), b = index.find(e.to);
    if (a == index.end() || b == index.end()) continue;
    h.edges.push_back({a->second, b->second, edgeInformationDopt(e.information)});
  }
  if (g->edges.empty()) return h;

  const GridMap* map = context.map(map_);
  const double sigma = map && !map->empty() ? unknownFractionDisc(*map, candidate.frontier.point, sigma_radius_) : 0.0;
  // the path in the graph's (SLAM) frame
  Path path = candidate.path.size() >= 2 ? candidate.path
                                         : Path{self.pose, {candidate.frontier.point.x, candidate.frontier.point.y, 0.0}};
  const Pose2D& o = self.slam_origin;
  const double co = std::cos(o.yaw), so = std::sin(o.yaw);
  for (Pose2D& q : path) {
    const double dx = q.x - o.x, dy = q.y - o.y;
    q = {co * dx + so * dy, -so * dx + co * dy, q.yaw - o.yaw};
  }
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) length += distance(path[i - 1].position(), path[i].position());
  if (length <= 0.0) return h;
  const int k = std::max(1, static_cast<int>(std::ceil(length / node_spacing_ - 1e-9)));
  std::vector<Pose2D> nodes = resample(path, length / k);
  if (nodes.size() > static_cast<std::size_t>(k)) nodes.resize(static_cast<std::size_t>(k));
  if (nodes.empty()) return h;
  nodes.back() = {path.back().x, path.back().y, nodes.back().yaw};
  const double cam_z = g->nodes[static_cast<std::size_t>(newest)].pose(2, 3);
  const Matrix6d odom_info = g->edges.back().information;
  const double scale = 1.0 + sigma;

  int previous = newest;
  for (const Pose2D& q : nodes) {
    const int me = h.nodes++;
    ++h.new_nodes;
    if (sigma > 0.0) {
      h.edges.push_back({previous, me, edgeInformationDopt(odom_info * scale)});
      // camera at q looking along its heading (optical z forward, y down)
      Eigen::Matrix3d R;
      R.col(0) = Eigen::Vector3d(std::sin(q.yaw), -std::cos(q.yaw), 0.0);
      R.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
      R.col(2) = Eigen::Vector3d(std::cos(q.yaw), std::sin(q.yaw), 0.0);
      const Eigen::Vector3d t(q.x, q.y, cam_z);
      const CameraModel& cam = context.camera;
      std::map<int, Matrix6d> info;  // keyframe id -> accumulated J^T J
      std::map<int, int> count;
      for (const auto& mp : g->points) {
        const Eigen::Vector3d d = mp.position - t;
        if (std::fabs(d.x()) > max_depth_ || std::fabs(d.y()) > max_depth_) continue;
        const Eigen::Vector3d pc = R.transpose() * d;
        const double z = pc.z();
        if (z <= 1e-6 || z > max_depth_) continue;
        const double u = cam.fx * pc.x() / z + cam.cx, v = cam.fy * pc.y() / z + cam.cy;
        if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
        Eigen::Matrix<double, 2, 3> jp;
        jp << cam.fx / z, 0.0, -cam.fx * pc.x() / (z * z), 0.0, cam.fy / z, -cam.fy * pc.y() / (z * z);
        Eigen::Matrix<double, 3, 6> js;
        js.leftCols<3>().setIdentity();
        js.rightCols<3>() << 0.0, pc.z(), -pc.y(), -pc.z(), 0.0, pc.x(), pc.y(), -pc.x(), 0.0;  // -[pc]x
        const Eigen::Matrix<double, 2, 6> J = -jp * js;
        const Matrix6d jtj = J.transpose() * J;
        for (int kf : mp.observed_by) {
          auto it = info.find(kf);
          if (it == info.end()) it = info.emplace(kf, Matrix6d::Zero()).first;
          it->second += jtj;
          ++count[kf];
        }
      }
      for (const auto& [kf, c] : count) {
        if (c < min_covisible_) continue;
        const auto idx = index.find(kf);
        if (idx == index.end()) continue;
        const double w = std::min(1.0, static_cast<double>(c) / full_covisible_);
        h.edges.push_back({idx->second, me, edgeInformationDopt(info[kf] * (w * scale))});
        ++h.covisibility_edges;
      }
    }
    previous = me;
  }
  return h;
}

void SpanningTreeUtility::score(const ExplorationContext& context, std::vector<GoalCandidate>& candidates) {
  requireInitialized("SpanningTreeUtility::score");
  const RobotState& self = context.self();
  const bool usable = self.slam_state != SlamState::Lost && self.pose_graph && !self.pose_graph->edges.empty();
  for (GoalCandidate& c : candidates) {
    if (!usable) {
      c.utility = 0.0;
      continue;
    }
    const Hallucinated h = hallucinate(context, c);
    double ld = logDetAnchoredLaplacian(h.nodes, h.edges, 0.0);
    if (!std::isfinite(ld)) ld = logDetAnchoredLaplacian(h.nodes, h.edges, epsilon_);
    c.utility = std::isfinite(ld) ? normalizedSpanningTrees(h.nodes, ld) : 0.0;
  }
}

}  // namespace acslam

#include "acslam/plugins/spanning_tree_utility.h"

#include <algorithm>
#include <array>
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
// The upper triangle of a symmetric 6x6 matrix, row by row: J^T J is symmetric to the bit
// (entry (i, j) is J(0,i) J(0,j) + J(1,i) J(1,j) either way round), and so is a sum of them, so
// 21 sums give the 36 entries that adding whole matrices would.
using Sym6 = std::array<double, 21>;
Matrix6d fromUpper(const Sym6& s) {
  Matrix6d m;
  for (int i = 0, k = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j, ++k) m(i, j) = m(j, i) = s[static_cast<std::size_t>(k)];
  return m;
}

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

void SpanningTreeUtility::buildGrid(const std::vector<Eigen::Vector3d>& points, PointGrid& out) {
  out.begin.clear();
  out.points.clear();
  out.unbounded.clear();
  out.w = out.h = 0;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Eigen::Vector3d& q : points)
    if (std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z())) {
      x0 = std::min(x0, q.x());
      y0 = std::min(y0, q.y());
      x1 = std::max(x1, q.x());
      y1 = std::max(y1, q.y());
    }
  out.mark.assign((points.size() + 63) / 64, 0);
  std::vector<uint32_t> cell_of(points.size(), std::numeric_limits<uint32_t>::max());
  // (an extent beyond 1e9 m, or one that overflows, gets no grid: every point is then visited)
  const bool gridded = x1 >= x0 && x1 - x0 <= 1e9 && y1 - y0 <= 1e9;
  if (gridded) {
    out.x0 = x0;
    out.y0 = y0;
    out.cell = kCellSize;
    // (cells of the extent, at most kMaxCells; + 1 for the far edge)
    while ((std::floor((x1 - x0) / out.cell) + 1) * (std::floor((y1 - y0) / out.cell) + 1) > static_cast<double>(kMaxCells))
      out.cell *= 2;
    out.w = static_cast<int>(std::floor((x1 - x0) / out.cell)) + 1;
    out.h = static_cast<int>(std::floor((y1 - y0) / out.cell)) + 1;
    out.begin.assign(static_cast<std::size_t>(out.w) * static_cast<std::size_t>(out.h) + 1, 0);
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& q = points[i];
    if (!gridded || !(std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()))) {
      out.unbounded.push_back(static_cast<uint32_t>(i));
      continue;
    }
    const int cx = std::min(out.w - 1, std::max(0, static_cast<int>(std::floor((q.x() - out.x0) / out.cell))));
    const int cy = std::min(out.h - 1, std::max(0, static_cast<int>(std::floor((q.y() - out.y0) / out.cell))));
    cell_of[i] = static_cast<uint32_t>(cy * out.w + cx);
    ++out.begin[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < out.begin.size(); ++c) out.begin[c] += out.begin[c - 1];
  out.points.resize(out.begin.empty() ? 0 : out.begin.back());
  std::vector<uint32_t> fill(out.begin.begin(), out.begin.end());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (cell_of[i] != std::numeric_limits<uint32_t>::max()) out.points[fill[cell_of[i]]++] = static_cast<uint32_t>(i);
}

SpanningTreeUtility::Hallucinated SpanningTreeUtility::hallucinate(const ExplorationContext& context,
                                                                  const GoalCandidate& candidate, bool cull) const {
  Prepared prep;
  if (context.self().pose_graph) prepare(*context.self().pose_graph, cull, prep);
  return hallucinateWith(context, candidate, prep);
}

void SpanningTreeUtility::prepare(const PoseGraphView& g, bool cull, Prepared& out) {
  out.index.clear();
  out.base_edges.clear();
  out.newest = 0;
  out.cull = cull;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    out.index[g.nodes[i].id] = static_cast<int>(i);
    if (g.nodes[i].id > g.nodes[static_cast<std::size_t>(out.newest)].id) out.newest = static_cast<int>(i);
  }
  for (const auto& e : g.edges) {
    const auto a = out.index.find(e.from), b = out.index.find(e.to);
    if (a == out.index.end() || b == out.index.end()) continue;
    out.base_edges.push_back({a->second, b->second, edgeInformationDopt(e.information)});
  }
  out.observers.clear();
  out.observer_begin.clear();
  out.observer_begin.reserve(g.points.size() + 1);
  out.positions.clear();
  out.positions.reserve(g.points.size());
  for (const auto& mp : g.points) {
    out.positions.push_back(mp.position);
    out.observer_begin.push_back(out.observers.size());
    out.observers.insert(out.observers.end(), mp.observed_by.begin(), mp.observed_by.end());
  }
  out.observer_begin.push_back(out.observers.size());
  if (cull) buildGrid(out.positions, out.grid);
}

SpanningTreeUtility::Hallucinated SpanningTreeUtility::hallucinateWith(const ExplorationContext& context,
                                                                      const GoalCandidate& candidate,
                                                                      const Prepared& prep) const {
  Hallucinated h;
  const RobotState& self = context.self();
  const PoseGraphView* g = self.pose_graph;
  if (!g || g->nodes.empty()) return h;
  const auto& index = prep.index;
  const int newest = prep.newest;
  const bool cull = prep.cull;
  h.nodes = static_cast<int>(g->nodes.size());
  h.edges = prep.base_edges;
  if (g->edges.empty()) return h;

  const GridMap* map = context.map(map_);
  const double sigma = map && !map->empty()
                           ? unknownFractionDisc(*map, candidate.frontier.point, sigma_radius_)
                           : 0.0;
  // the path in the graph's (SLAM) frame
  Path path = candidate.path.size() >= 2
                  ? candidate.path
                  : Path{self.pose, {candidate.frontier.point.x, candidate.frontier.point.y, 0.0}};
  const Pose2D& o = self.slam_origin;
  const double co = std::cos(o.yaw), so = std::sin(o.yaw);
  for (Pose2D& q : path) {
    const double dx = q.x - o.x, dy = q.y - o.y;
    q = {co * dx + so * dy, -so * dx + co * dy, q.yaw - o.yaw};
  }
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += distance(path[i - 1].position(), path[i].position());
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
      // keyframe id -> slot of its accumulated J^T J and point count (the last keyframe is
      // remembered: consecutive points mostly share their keyframe)
      std::map<int, std::size_t> slot_of;
      std::vector<Sym6> info;
      std::vector<int> count;
      int last_kf = 0;
      std::size_t last_slot = std::numeric_limits<std::size_t>::max();
      // Where a point can pass the tests below: within max_depth in x and y, and in the planar
      // footprint of the frustum, the triangle from the camera to the far corners at depth
      // max_depth (optical x in [-cx, width - cx) / fx times the depth). Only the points in the
      // grid cells overlapping its box (with a margin against rounding) can pass.
      const double fwd_x = R(0, 2), fwd_y = R(1, 2), right_x = R(0, 0), right_y = R(1, 0);
      const double a = -cam.cx / cam.fx, b = (cam.width - cam.cx) / cam.fx, D = max_depth_;
      const double cx1 = D * (fwd_x + a * right_x), cy1 = D * (fwd_y + a * right_y);
      const double cx2 = D * (fwd_x + b * right_x), cy2 = D * (fwd_y + b * right_y);
      constexpr double kMargin = 1e-3, kPreMargin = 1e-6;
      const bool lateral = cam.fx > 0 && std::isfinite(a) && std::isfinite(b);
      // (a non-finite camera height makes every projection NaN, which the exact tests keep: only
      // the +-max_depth box may cull then)
      const bool wedge = std::isfinite(cx1) && std::isfinite(cy1) && std::isfinite(cx2) && std::isfinite(cy2) && std::isfinite(cam_z);
      const double lo_x = t.x() + (wedge ? std::max(-D, std::min({0.0, cx1, cx2})) : -D) - kMargin;
      const double hi_x = t.x() + (wedge ? std::min(D, std::max({0.0, cx1, cx2})) : D) + kMargin;
      const double lo_y = t.y() + (wedge ? std::max(-D, std::min({0.0, cy1, cy2})) : -D) - kMargin;
      const double hi_y = t.y() + (wedge ? std::min(D, std::max({0.0, cy1, cy2})) : D) + kMargin;
      auto visit = [&](std::size_t pi) {
        const Eigen::Vector3d d = prep.positions[pi] - t;
        if (std::fabs(d.x()) > max_depth_ || std::fabs(d.y()) > max_depth_) return;
        // (culling only) cheap planar pre-tests of the depth and the image column below, with
        // a margin so that they only drop points the exact tests drop too
        const double zq = fwd_x * d.x() + fwd_y * d.y(), xq = right_x * d.x() + right_y * d.y();
        const bool pre = cull && std::isfinite(d.z());  // a NaN z: the exact tests keep the point
        if (pre && (zq <= 1e-6 - kPreMargin || zq > D + kPreMargin)) return;
        if (pre && lateral && (xq < a * zq - kPreMargin * (1.0 + std::fabs(a)) || xq > b * zq + kPreMargin * (1.0 + std::fabs(b)))) return;
        const Eigen::Vector3d pc = R.transpose() * d;
        const double z = pc.z();
        if (z <= 1e-6 || z > max_depth_) return;
        const double u = cam.fx * pc.x() / z + cam.cx, v = cam.fy * pc.y() / z + cam.cy;
        if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) return;
        Eigen::Matrix<double, 2, 3> jp;
        jp << cam.fx / z, 0.0, -cam.fx * pc.x() / (z * z), 0.0, cam.fy / z,
            -cam.fy * pc.y() / (z * z);
        Eigen::Matrix<double, 3, 6> js;
        js.leftCols<3>().setIdentity();
        js.rightCols<3>() << 0.0, pc.z(), -pc.y(), -pc.z(), 0.0, pc.x(), pc.y(), -pc.x(),
            0.0;  // -[pc]x
        const Eigen::Matrix<double, 2, 6> J = -jp * js;
        Sym6 jtj;
        for (int r = 0, k = 0; r < 6; ++r)
          for (int c = r; c < 6; ++c, ++k) jtj[static_cast<std::size_t>(k)] = J(0, r) * J(0, c) + J(1, r) * J(1, c);
        for (std::size_t oi = prep.observer_begin[pi], oe = prep.observer_begin[pi + 1]; oi < oe; ++oi) {
          const int kf = prep.observers[oi];
          if (kf != last_kf || last_slot == std::numeric_limits<std::size_t>::max()) {
            auto it = slot_of.find(kf);
            if (it == slot_of.end()) {
              it = slot_of.emplace(kf, info.size()).first;
              info.push_back(Sym6{});
              count.push_back(0);
            }
            last_kf = kf;
            last_slot = it->second;
          }
          Sym6& acc = info[last_slot];
          for (std::size_t e = 0; e < acc.size(); ++e) acc[e] += jtj[e];
          ++count[last_slot];
        }
      };
      const PointGrid& pg = prep.grid;
      const bool finite_box = std::isfinite(lo_x) && std::isfinite(hi_x) && std::isfinite(lo_y) && std::isfinite(hi_y);
      if (!cull || !finite_box) {
        for (std::size_t pi = 0; pi < prep.positions.size(); ++pi) visit(pi);
      } else {
        // mark the points of the cells the footprint's box overlaps (a point in [lo, hi] lies
        // in a cell between lo's and hi's: floor of a rounded difference is monotonic), then
        // visit the marked ones in index order
        std::size_t first = std::numeric_limits<std::size_t>::max(), last = 0;
        // the points of a list, ascending: the words they touch span its first and last
        auto markAll = [&](const uint32_t* p, const uint32_t* e) {
          if (p == e) return;
          first = std::min<std::size_t>(first, *p >> 6);
          last = std::max<std::size_t>(last, e[-1] >> 6);
          for (; p != e; ++p) pg.mark[*p >> 6] |= uint64_t{1} << (*p & 63);
        };
        markAll(pg.unbounded.data(), pg.unbounded.data() + pg.unbounded.size());
        if (pg.w > 0 && hi_x >= pg.x0 && hi_y >= pg.y0) {
          const double fx0 = std::floor((lo_x - pg.x0) / pg.cell), fx1 = std::floor((hi_x - pg.x0) / pg.cell);
          const double fy0 = std::floor((lo_y - pg.y0) / pg.cell), fy1 = std::floor((hi_y - pg.y0) / pg.cell);
          if (fx0 < pg.w && fy0 < pg.h) {
            const int cx0 = static_cast<int>(std::max(0.0, fx0)), cx1 = static_cast<int>(std::min<double>(pg.w - 1, fx1));
            const int cy0 = static_cast<int>(std::max(0.0, fy0)), cy1 = static_cast<int>(std::min<double>(pg.h - 1, fy1));
            // A cell whose four corners (the cell grown by kCellGrow against rounding) all fail
            // one of the planar pre-tests by more than kCellSlack holds only points that fail
            // it: each test is linear in the point, so over the cell it is extreme at a corner.
            constexpr double kCellGrow = 1e-6, kCellSlack = 1e-6;
            const double ma = kPreMargin * (1.0 + std::fabs(a)) + kCellSlack, mb = kPreMargin * (1.0 + std::fabs(b)) + kCellSlack;
            // (the pre-tests apply to points of finite depth: not with a non-finite camera height)
            const bool cell_tests = std::isfinite(t.z());
            auto outside = [&](int cx, int cy) {
              if (!cell_tests) return false;
              bool behind = true, beyond = true, left = lateral, right = lateral;
              for (int k = 0; k < 4; ++k) {
                const double X = pg.x0 + (cx + (k & 1)) * pg.cell + ((k & 1) ? kCellGrow : -kCellGrow) - t.x();
                const double Y = pg.y0 + (cy + (k >> 1)) * pg.cell + ((k >> 1) ? kCellGrow : -kCellGrow) - t.y();
                const double zq = fwd_x * X + fwd_y * Y, xq = right_x * X + right_y * Y;
                behind = behind && zq <= 1e-6 - kPreMargin - kCellSlack;
                beyond = beyond && zq > D + kPreMargin + kCellSlack;
                left = left && xq < a * zq - ma;
                right = right && xq > b * zq + mb;
              }
              return behind || beyond || left || right;
            };
            for (int cy = cy0; cy <= cy1; ++cy)
              for (int cx = cx0; cx <= cx1; ++cx) {
                const std::size_t c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(pg.w) + static_cast<std::size_t>(cx);
                if (pg.begin[c] == pg.begin[c + 1] || outside(cx, cy)) continue;
                markAll(pg.points.data() + pg.begin[c], pg.points.data() + pg.begin[c + 1]);
              }
          }
        }
        for (std::size_t wi = first; wi <= last && first != std::numeric_limits<std::size_t>::max(); ++wi) {
          uint64_t bits = pg.mark[wi];
          pg.mark[wi] = 0;
          while (bits) {
            const int bit = __builtin_ctzll(bits);
            bits &= bits - 1;
            visit((wi << 6) + static_cast<std::size_t>(bit));
          }
        }
      }
      for (const auto& [kf, slot] : slot_of) {
        const int c = count[slot];
        if (c < min_covisible_) continue;
        const auto idx = index.find(kf);
        if (idx == index.end()) continue;
        const double w = std::min(1.0, static_cast<double>(c) / full_covisible_);
        h.edges.push_back({idx->second, me, edgeInformationDopt(fromUpper(info[slot]) * (w * scale))});
        ++h.covisibility_edges;
      }
    }
    previous = me;
  }
  return h;
}

void SpanningTreeUtility::score(const ExplorationContext& context,
                                std::vector<GoalCandidate>& candidates) {
  requireInitialized("SpanningTreeUtility::score");
  const RobotState& self = context.self();
  const bool usable = self.slam_state != SlamState::Lost && self.pose_graph && !self.pose_graph->edges.empty();
  if (usable) prepare(*self.pose_graph, true, prepared_);
  for (GoalCandidate& c : candidates) {
    if (!usable) {
      c.utility = 0.0;
      continue;
    }
    const Hallucinated h = hallucinateWith(context, c, prepared_);
    double ld = logDetAnchoredLaplacian(h.nodes, h.edges, 0.0);
    if (!std::isfinite(ld)) ld = logDetAnchoredLaplacian(h.nodes, h.edges, epsilon_);
    c.utility = std::isfinite(ld) ? normalizedSpanningTrees(h.nodes, ld) : 0.0;
  }
}

}  // namespace acslam

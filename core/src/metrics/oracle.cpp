#include "acslam/metrics/oracle.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <utility>

namespace acslam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kSqrt2 = 1.41421356237309505;
constexpr double kOctileOverEuclid = 1.08239220029239396;  // 1 / cos(22.5 deg): worst case of an 8-connected path
constexpr double kEps = 1e-9;

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// The map as the oracle reads it: what is a target (free) and what blocks sight (obstacle).
struct Grid {
  Grid(const GridMap& m, const OccupancyThresholds& th)
      : w(m.width()), h(m.height()), res(m.resolution()), yaw(m.origin().yaw), free(m.size()), opaque(m.size()) {
    for (std::size_t i = 0; i < m.size(); ++i) {
      free[i] = th.isFree(m.data()[i]);
      opaque[i] = th.isOccupied(m.data()[i]);
    }
  }
  bool in(int x, int y) const { return x >= 0 && y >= 0 && x < w && y < h; }
  uint32_t idx(int x, int y) const { return static_cast<uint32_t>(y) * static_cast<uint32_t>(w) + static_cast<uint32_t>(x); }
  int xOf(uint32_t i) const { return static_cast<int>(i % static_cast<uint32_t>(w)); }
  int yOf(uint32_t i) const { return static_cast<int>(i / static_cast<uint32_t>(w)); }

  int w, h;
  double res, yaw;
  std::vector<uint8_t> free, opaque;
};

// Step 3 of the header: 2D rays from a cell centre over the horizontal FOV. Each call reports
// every seen free cell once.
class ViewCaster {
 public:
  ViewCaster(const Grid& g, const OracleCamera& cam) : g_(g), stamp_(g.free.size(), 0) {
    range_ = cam.max_range / g.res;
    min_range_ = cam.min_range / g.res;
    hfov_ = std::min(2.0 * kPi, cam.hfov_deg * kPi / 180.0);
    int n = static_cast<int>(std::ceil(hfov_ / (0.5 / std::max(range_, 1.0))));
    n = std::max(2, n + n % 2);  // even: the central ray is one of them
    step_ = hfov_ / n;
    rays_ = hfov_ >= 2.0 * kPi - kEps ? n : n + 1;
  }

  // heading in the grid frame; cells are passed to f as indices.
  template <class F>
  void cast(uint32_t cell, double heading, F&& f) {
    if (++tick_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0);
      tick_ = 1;
    }
    const double ox = g_.xOf(cell) + 0.5, oy = g_.yOf(cell) + 0.5;
    for (int i = 0; i < rays_; ++i) {
      const double a = heading - 0.5 * hfov_ + i * step_;
      castRay(ox, oy, std::cos(a), std::sin(a));
      for (uint32_t c : ray_)
        if (stamp_[c] != tick_) {
          stamp_[c] = tick_;
          f(c);
        }
    }
  }

  std::vector<uint32_t> cells(uint32_t cell, double heading) {
    std::vector<uint32_t> out;
    cast(cell, heading, [&](uint32_t c) { out.push_back(c); });
    return out;
  }

 private:
  // Amanatides-Woo walk; leaves the ray's seen free cells in ray_.
  void castRay(double ox, double oy, double dx, double dy) {
    ray_.clear();
    int x = static_cast<int>(std::floor(ox)), y = static_cast<int>(std::floor(oy));
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double tdx = dx != 0 ? std::fabs(1.0 / dx) : kInf, tdy = dy != 0 ? std::fabs(1.0 / dy) : kInf;
    double tmx = dx > 0 ? (x + 1 - ox) / dx : dx < 0 ? (x - ox) / dx : kInf;
    double tmy = dy > 0 ? (y + 1 - oy) / dy : dy < 0 ? (y - oy) / dy : kInf;
    double t = 0.0;  // where the ray enters the current cell
    const double r2 = range_ * range_;
    while (g_.in(x, y)) {
      const uint32_t i = g_.idx(x, y);
      if (g_.opaque[i]) {
        if (t < min_range_) ray_.clear();  // no valid depth on this ray
        return;
      }
      const double cx = x + 0.5 - ox, cy = y + 0.5 - oy;
      if (g_.free[i] && cx * cx + cy * cy <= r2) ray_.push_back(i);
      if (tmx < tmy) {
        t = tmx;
        tmx += tdx;
        x += sx;
      } else {
        t = tmy;
        tmy += tdy;
        y += sy;
      }
      if (t > range_) return;
    }
  }

  const Grid& g_;
  double range_, min_range_, hfov_, step_;
  int rays_;
  std::vector<uint32_t> stamp_;
  uint32_t tick_ = 0;
  std::vector<uint32_t> ray_;
};

// Cells a robot of `radius` can stand on: free, and no non-free cell (or the map's edge) within
// the radius of the centre.
std::vector<uint8_t> drivableCells(const Grid& g, double radius) {
  std::vector<std::pair<int, int>> offsets;
  const int r = static_cast<int>(std::ceil(radius / g.res)) + 1;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const double ex = std::max(0.0, std::abs(dx) - 0.5) * g.res, ey = std::max(0.0, std::abs(dy) - 0.5) * g.res;
      if (std::hypot(ex, ey) < radius) offsets.emplace_back(dx, dy);
    }
  std::vector<uint8_t> out(g.free.size(), 0);
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      if (!g.free[g.idx(x, y)]) continue;
      bool ok = true;
      for (const auto& o : offsets) {
        const int nx = x + o.first, ny = y + o.second;
        if (!g.in(nx, ny) || !g.free[g.idx(nx, ny)]) {
          ok = false;
          break;
        }
      }
      out[g.idx(x, y)] = ok;
    }
  return out;
}

// Dijkstra on the 8-connected grid over `pass` cells (metres). Without corner cutting a diagonal
// step needs both orthogonal neighbours passable (the robot's path); with it, only the target.
class GridDijkstra {
 public:
  GridDijkstra(const Grid& g, const std::vector<uint8_t>& pass, bool corner_cutting)
      : g_(g), pass_(pass), cut_(corner_cutting), dist_(pass.size(), kInf), parent_(pass.size(), -1) {}

  // Stops once every target is settled (runs to the end when targets is empty); keeps the
  // parents for path().
  const std::vector<double>& run(const std::vector<uint32_t>& sources, const std::vector<uint32_t>& targets = {}) {
    std::fill(dist_.begin(), dist_.end(), kInf);
    std::fill(parent_.begin(), parent_.end(), -1);
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    for (uint32_t s : sources)
      if (pass_[s] && dist_[s] > 0) {
        dist_[s] = 0;
        q.push({0.0, s});
      }
    std::vector<uint8_t> is_target;
    std::size_t left = 0;
    if (!targets.empty()) {
      is_target.assign(pass_.size(), 0);
      for (uint32_t t : targets) {
        left += is_target[t] == 0;
        is_target[t] = 1;
      }
    }
    static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    while (!q.empty()) {
      const auto [d, i] = q.top();
      q.pop();
      if (d > dist_[i]) continue;
      if (!is_target.empty() && is_target[i]) {
        is_target[i] = 0;
        if (--left == 0) break;
      }
      const int x = g_.xOf(i), y = g_.yOf(i);
      for (int k = 0; k < 8; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (!g_.in(nx, ny)) continue;
        const uint32_t n = g_.idx(nx, ny);
        if (!pass_[n]) continue;
        if (k >= 4 && !cut_ && (!pass_[g_.idx(nx, y)] || !pass_[g_.idx(x, ny)])) continue;
        const double nd = d + (k >= 4 ? kSqrt2 : 1.0) * g_.res;
        if (nd < dist_[n]) {
          dist_[n] = nd;
          parent_[n] = static_cast<int64_t>(i);
          q.push({nd, n});
        }
      }
    }
    return dist_;
  }

  // Cells from the source to `to` after run().
  std::vector<uint32_t> path(uint32_t to) const {
    std::vector<uint32_t> out;
    if (dist_[to] == kInf) return out;
    for (int64_t c = to; c >= 0; c = parent_[static_cast<std::size_t>(c)]) out.push_back(static_cast<uint32_t>(c));
    std::reverse(out.begin(), out.end());
    return out;
  }

 private:
  const Grid& g_;
  const std::vector<uint8_t>& pass_;
  bool cut_;
  std::vector<double> dist_;
  std::vector<int64_t> parent_;
};

// Min-max open tours over nodes 0..k-1 (the starts) and k.. (the viewpoints), with a symmetric
// travel time matrix.
class TourPlanner {
 public:
  TourPlanner(const std::vector<std::vector<double>>& time, std::size_t robots) : T_(time), k_(robots) {
    tours_.resize(k_);
    for (std::size_t r = 0; r < k_; ++r) tours_[r] = {static_cast<int>(r)};
  }

  void build() {
    const std::size_t n = T_.size();
    std::vector<int> open;
    for (std::size_t v = k_; v < n; ++v) open.push_back(static_cast<int>(v));
    struct Ins {
      double delta = kInf;
      std::size_t pos = 0;
    };
    std::vector<std::vector<Ins>> best(n, std::vector<Ins>(k_));
    for (int v : open)
      for (std::size_t r = 0; r < k_; ++r) best[v][r].delta = bestInsertion(v, tours_[r], &best[v][r].pos);
    std::vector<double> times(k_, 0.0);
    double makespan = 0.0;
    while (!open.empty()) {
      // the insertion that keeps the makespan lowest; then the cheapest; then the lowest ids
      double best_span = kInf, best_delta = kInf;
      std::size_t bi = 0, br = 0;
      for (std::size_t i = 0; i < open.size(); ++i)
        for (std::size_t r = 0; r < k_; ++r) {
          const Ins& in = best[open[i]][r];
          if (in.delta == kInf) continue;
          const double span = std::max(makespan, times[r] + in.delta);
          if (span < best_span - kEps || (span < best_span + kEps && in.delta < best_delta - kEps)) {
            best_span = span;
            best_delta = in.delta;
            bi = i;
            br = r;
          }
        }
      if (best_span == kInf) throw OracleError("oracle: a viewpoint is not reachable by any robot");
      const int v = open[bi];
      tours_[br].insert(tours_[br].begin() + static_cast<long>(best[v][br].pos) + 1, v);
      times[br] += best[v][br].delta;
      makespan = std::max(makespan, times[br]);
      open.erase(open.begin() + static_cast<long>(bi));
      for (int u : open) best[u][br].delta = bestInsertion(u, tours_[br], &best[u][br].pos);
    }
  }

  void improve() {
    for (int round = 0; round < 10000; ++round) {
      bool changed = false;
      for (auto& t : tours_) changed |= localSearch(t);
      changed |= improveBetweenTours();
      if (!changed) return;
    }
  }

  const std::vector<std::vector<int>>& tours() const { return tours_; }
  double time(const std::vector<int>& t) const {
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < t.size(); ++i) s += T_[t[i]][t[i + 1]];
    return s;
  }

 private:
  // Cheapest place for v in tour t (t[0] is the start): after t[pos].
  double bestInsertion(int v, const std::vector<int>& t, std::size_t* pos) const {
    double best = kInf;
    for (std::size_t p = 0; p < t.size(); ++p) {
      const double d = T_[t[p]][v] + (p + 1 < t.size() ? T_[v][t[p + 1]] - T_[t[p]][t[p + 1]] : 0.0);
      if (d < best - kEps) {
        best = d;
        *pos = p;
      }
    }
    return best;
  }

  double edge(const std::vector<int>& t, std::size_t a, std::size_t b) const {
    return b < t.size() ? T_[t[a]][t[b]] : 0.0;
  }

  // 2-opt and or-opt (segments of 1 to 3 stops, either direction) until neither helps.
  bool localSearch(std::vector<int>& t) {
    bool any = false;
    for (bool changed = true; changed;) {
      changed = false;
      const std::size_t n = t.size();
      for (std::size_t i = 1; i + 1 < n && !changed; ++i)
        for (std::size_t j = i + 1; j < n && !changed; ++j) {
          // reverse t[i..j]
          const double d = T_[t[i - 1]][t[j]] - T_[t[i - 1]][t[i]] + (j + 1 < n ? T_[t[i]][t[j + 1]] - T_[t[j]][t[j + 1]] : 0.0);
          if (d < -kEps) {
            std::reverse(t.begin() + static_cast<long>(i), t.begin() + static_cast<long>(j) + 1);
            changed = true;
          }
        }
      for (std::size_t len = 1; len <= 3 && !changed; ++len)
        for (std::size_t i = 1; i + len <= n && !changed; ++i) {
          const std::size_t e = i + len - 1;  // segment t[i..e]
          const double removed = T_[t[i - 1]][t[i]] + edge(t, e, e + 1) -
                                 (e + 1 < n ? T_[t[i - 1]][t[e + 1]] : 0.0);
          std::vector<int> rest(t.begin(), t.begin() + static_cast<long>(i));
          rest.insert(rest.end(), t.begin() + static_cast<long>(e) + 1, t.end());
          const std::vector<int> seg(t.begin() + static_cast<long>(i), t.begin() + static_cast<long>(e) + 1);
          for (std::size_t p = 0; p < rest.size() && !changed; ++p) {
            if (p == i - 1) continue;  // where it was
            for (int rev = 0; rev < 2 && !changed; ++rev) {
              const int first = rev ? seg.back() : seg.front(), last = rev ? seg.front() : seg.back();
              const double added = T_[rest[p]][first] +
                                   (p + 1 < rest.size() ? T_[last][rest[p + 1]] - T_[rest[p]][rest[p + 1]] : 0.0);
              if (added - removed < -kEps) {
                std::vector<int> nt(rest.begin(), rest.begin() + static_cast<long>(p) + 1);
                if (rev) nt.insert(nt.end(), seg.rbegin(), seg.rend());
                else nt.insert(nt.end(), seg.begin(), seg.end());
                nt.insert(nt.end(), rest.begin() + static_cast<long>(p) + 1, rest.end());
                t = std::move(nt);
                changed = true;
              }
            }
          }
        }
      any |= changed;
    }
    return any;
  }

  // Time from the start to each stop of t (0 for the start itself).
  std::vector<double> prefixTimes(const std::vector<int>& t) const {
    std::vector<double> p(t.size(), 0.0);
    for (std::size_t i = 1; i < t.size(); ++i) p[i] = p[i - 1] + T_[t[i - 1]][t[i]];
    return p;
  }

  // What tour t saves without its stop i.
  double removalSaving(const std::vector<int>& t, std::size_t i) const {
    return T_[t[i - 1]][t[i]] + edge(t, i, i + 1) - (i + 1 < t.size() ? T_[t[i - 1]][t[i + 1]] : 0.0);
  }

  // The best move of one stop to another robot, swap of two stops of two robots, or exchange of
  // two tours' tails, by the
  // potential (makespan, sum of tour times): lower makespan first, then less total driving at
  // the same makespan (which untangles tours the makespan alone does not see). The potential
  // decreases with every move, so this terminates.
  bool improveBetweenTours() {
    std::vector<double> times(k_);
    double sum = 0.0;
    for (std::size_t r = 0; r < k_; ++r) sum += times[r] = time(tours_[r]);
    const double span = *std::max_element(times.begin(), times.end());
    double best_span = span, best_sum = sum;
    std::vector<int> best_r, best_q;
    std::size_t br = 0, bq = 0;
    auto consider = [&](std::size_t r, std::size_t q, double new_r, double new_q, auto&& make) {
      double new_span = std::max(new_r, new_q);
      for (std::size_t o = 0; o < k_; ++o)
        if (o != r && o != q) new_span = std::max(new_span, times[o]);
      const double new_sum = sum - times[r] - times[q] + new_r + new_q;
      if (new_span < best_span - kEps || (new_span < best_span + kEps && new_sum < best_sum - kEps)) {
        best_span = new_span;
        best_sum = new_sum;
        br = r;
        bq = q;
        make(&best_r, &best_q);
      }
    };
    for (std::size_t r = 0; r < k_; ++r)
      for (std::size_t q = 0; q < k_; ++q) {
        if (q == r) continue;
        const std::vector<int>& tr = tours_[r];
        const std::vector<int>& tq = tours_[q];
        for (std::size_t i = 1; i < tr.size(); ++i) {
          std::vector<int> r_less(tr);
          r_less.erase(r_less.begin() + static_cast<long>(i));
          const double r_less_time = times[r] - removalSaving(tr, i);
          // move tr[i] to q
          std::size_t pos = 0;
          const double added = bestInsertion(tr[i], tq, &pos);
          if (added < kInf)
            consider(r, q, r_less_time, times[q] + added, [&](std::vector<int>* nr, std::vector<int>* nq) {
              *nr = r_less;
              *nq = tq;
              nq->insert(nq->begin() + static_cast<long>(pos) + 1, tr[i]);
            });
          if (q < r) continue;  // each swap once
          // swap tr[i] and tq[j], each at its best place in the other tour
          for (std::size_t j = 1; j < tq.size(); ++j) {
            std::vector<int> q_less(tq);
            q_less.erase(q_less.begin() + static_cast<long>(j));
            std::size_t pr = 0, pq = 0;
            const double into_r = bestInsertion(tq[j], r_less, &pr), into_q = bestInsertion(tr[i], q_less, &pq);
            if (into_r == kInf || into_q == kInf) continue;
            consider(r, q, r_less_time + into_r, times[q] - removalSaving(tq, j) + into_q,
                     [&](std::vector<int>* nr, std::vector<int>* nq) {
                       *nr = r_less;
                       nr->insert(nr->begin() + static_cast<long>(pr) + 1, tq[j]);
                       *nq = q_less;
                       nq->insert(nq->begin() + static_cast<long>(pq) + 1, tr[i]);
                     });
          }
        }
      }
    // exchange the tails of two tours (2-opt*): r keeps its stops up to i and continues with
    // q's after j, and the other way round
    for (std::size_t r = 0; r < k_; ++r)
      for (std::size_t q = r + 1; q < k_; ++q) {
        const std::vector<int>& tr = tours_[r];
        const std::vector<int>& tq = tours_[q];
        const std::vector<double> pr = prefixTimes(tr), pq = prefixTimes(tq);
        for (std::size_t i = 0; i < tr.size(); ++i)
          for (std::size_t j = 0; j < tq.size(); ++j) {
            if (i + 1 == tr.size() && j + 1 == tq.size()) continue;  // both tails empty
            const double new_r = pr[i] + (j + 1 < tq.size() ? T_[tr[i]][tq[j + 1]] + pq.back() - pq[j + 1] : 0.0);
            const double new_q = pq[j] + (i + 1 < tr.size() ? T_[tq[j]][tr[i + 1]] + pr.back() - pr[i + 1] : 0.0);
            if (!(new_r < kInf && new_q < kInf)) continue;
            consider(r, q, new_r, new_q, [&](std::vector<int>* nr, std::vector<int>* nq) {
              nr->assign(tr.begin(), tr.begin() + static_cast<long>(i) + 1);
              nr->insert(nr->end(), tq.begin() + static_cast<long>(j) + 1, tq.end());
              nq->assign(tq.begin(), tq.begin() + static_cast<long>(j) + 1);
              nq->insert(nq->end(), tr.begin() + static_cast<long>(i) + 1, tr.end());
            });
          }
      }
    if (best_r.empty()) return false;
    tours_[br] = std::move(best_r);
    tours_[bq] = std::move(best_q);
    return true;
  }

  const std::vector<std::vector<double>>& T_;
  std::size_t k_;
  std::vector<std::vector<int>> tours_;  // node ids, the start first
};

void validate(const GridMap& truth, const std::vector<Pose2D>& starts, const OracleCamera& cam, const OracleParams& p) {
  auto bad = [](const std::string& key, double v, const std::string& want) {
    throw OracleError("oracle: " + key + " = " + fmt(v) + ", expected " + want);
  };
  if (truth.empty()) throw OracleError("oracle: the ground-truth map is empty");
  if (starts.empty()) throw OracleError("oracle: no start pose (the world has no ground robot)");
  if (!(p.spacing > 0) || !std::isfinite(p.spacing)) bad("spacing", p.spacing, "> 0 m");
  if (p.headings < 1) bad("headings", p.headings, ">= 1");
  if (!(p.max_linear_speed > 0) || !std::isfinite(p.max_linear_speed)) bad("max_linear_speed", p.max_linear_speed, "> 0 m/s");
  if (!(p.max_angular_speed > 0) || !std::isfinite(p.max_angular_speed))
    bad("max_angular_speed", p.max_angular_speed, "> 0 rad/s");
  if (!(p.robot_radius >= 0) || !std::isfinite(p.robot_radius)) bad("robot_radius", p.robot_radius, ">= 0 m");
  if (!(p.coverage_fraction > 0 && p.coverage_fraction <= 1)) bad("coverage_fraction", p.coverage_fraction, "in (0, 1]");
  if (!(cam.hfov_deg > 0 && cam.hfov_deg <= 360)) bad("camera hfov_deg", cam.hfov_deg, "in (0, 360]");
  if (!(cam.min_range >= 0) || !std::isfinite(cam.min_range)) bad("camera min_range", cam.min_range, ">= 0 m");
  if (!(cam.max_range > cam.min_range) || !std::isfinite(cam.max_range))
    bad("camera max_range", cam.max_range, "> min_range (" + fmt(cam.min_range) + " m)");
}

// The start's own cell if drivable, else the nearest drivable cell within two cells.
uint32_t startCell(const GridMap& truth, const Grid& g, const std::vector<uint8_t>& drivable, const Pose2D& s,
                   std::size_t i, double radius) {
  Cell c;
  if (!truth.worldToCell(s.position(), &c))
    throw OracleError("oracle: start " + std::to_string(i) + " (" + fmt(s.x) + ", " + fmt(s.y) + ") is outside the map");
  if (drivable[g.idx(c.x, c.y)]) return g.idx(c.x, c.y);
  double best = kInf;
  uint32_t out = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = c.x + dx, y = c.y + dy;
      if (!g.in(x, y) || !drivable[g.idx(x, y)]) continue;
      const double d = distance(truth.cellCenter(x, y), s.position());
      if (d < best - kEps) {
        best = d;
        out = g.idx(x, y);
      }
    }
  if (best == kInf)
    throw OracleError("oracle: start " + std::to_string(i) + " (" + fmt(s.x) + ", " + fmt(s.y) +
                      ") has no cell within 2 cells where a robot of radius " + fmt(radius) + " m clears the obstacles");
  return out;
}

}  // namespace

std::vector<Cell> visibleFreeCells(const GridMap& truth, const Pose2D& pose, const OracleCamera& camera,
                                   const OccupancyThresholds& thresholds) {
  validate(truth, {pose}, camera, {});
  const Grid g(truth, thresholds);
  Cell c;
  if (!truth.worldToCell(pose.position(), &c))
    throw OracleError("oracle: camera pose (" + fmt(pose.x) + ", " + fmt(pose.y) + ") is outside the map");
  ViewCaster caster(g, camera);
  std::vector<Cell> out;
  caster.cast(g.idx(c.x, c.y), pose.yaw - g.yaw, [&](uint32_t i) { out.push_back({g.xOf(i), g.yOf(i)}); });
  return out;
}

OracleResult computeOracle(const GridMap& truth, const std::vector<Pose2D>& starts, const OracleCamera& camera,
                           const OracleParams& params) {
  validate(truth, starts, camera, params);
  const Grid g(truth, params.thresholds);
  const std::size_t n_cells = truth.size();
  const double cell_area = truth.cellArea();
  OracleResult res;
  for (uint8_t f : g.free) res.free_cells += f;

  // 1. clearance and reachability
  const std::vector<uint8_t> drivable = drivableCells(g, params.robot_radius);
  std::vector<uint32_t> start_cells;
  for (std::size_t i = 0; i < starts.size(); ++i)
    start_cells.push_back(startCell(truth, g, drivable, starts[i], i, params.robot_radius));
  GridDijkstra drive(g, drivable, false);
  const std::vector<double> from_starts = drive.run(start_cells);
  std::vector<uint8_t> reachable(n_cells, 0);
  for (std::size_t i = 0; i < n_cells; ++i) reachable[i] = from_starts[i] < kInf;
  for (uint8_t r : reachable) res.reachable_cells += r;

  // 2. candidate positions: the starts' cells, then one per block
  std::vector<uint32_t> positions;
  std::vector<uint8_t> is_position(n_cells, 0);
  auto addPosition = [&](uint32_t c) {
    if (is_position[c]) return;
    is_position[c] = 1;
    positions.push_back(c);
  };
  for (uint32_t s : start_cells) addPosition(s);
  const int step = std::max(1, static_cast<int>(std::lround(params.spacing / g.res)));
  for (int by = 0; by * step < g.h; ++by)
    for (int bx = 0; bx * step < g.w; ++bx) {
      const double mx = (bx + 0.5) * step, my = (by + 0.5) * step;
      double best = kInf;
      uint32_t pick = 0;
      for (int y = by * step; y < std::min(g.h, (by + 1) * step); ++y)
        for (int x = bx * step; x < std::min(g.w, (bx + 1) * step); ++x) {
          if (!reachable[g.idx(x, y)]) continue;
          const double d = std::hypot(x + 0.5 - mx, y + 0.5 - my);
          if (d < best - kEps) {
            best = d;
            pick = g.idx(x, y);
          }
        }
      if (best < kInf) addPosition(pick);
    }
  const std::size_t H = static_cast<std::size_t>(params.headings);
  res.candidates = positions.size() * H;
  auto heading = [&](std::size_t cand) { return 2.0 * kPi * static_cast<double>(cand % H) / static_cast<double>(H); };

  // 3. visibility: what the starts see, and what any candidate could see
  ViewCaster caster(g, camera);
  std::vector<uint8_t> covered(n_cells, 0), coverable(n_cells, 0);
  std::vector<uint32_t> seen_count(n_cells, 0);  // by start views and chosen viewpoints
  for (std::size_t i = 0; i < starts.size(); ++i)
    caster.cast(start_cells[i], starts[i].yaw - g.yaw, [&](uint32_t c) {
      res.seen_at_start_cells += !covered[c];
      covered[c] = coverable[c] = 1;
      ++seen_count[c];
    });
  struct Key {
    std::size_t gain;
    uint32_t cand;
    bool operator<(const Key& o) const { return gain < o.gain || (gain == o.gain && cand > o.cand); }
  };
  std::priority_queue<Key> queue;
  for (std::size_t cand = 0; cand < res.candidates; ++cand) {
    std::size_t gain = 0;
    caster.cast(positions[cand / H], heading(cand) - g.yaw, [&](uint32_t c) {
      coverable[c] = 1;
      gain += !covered[c];
    });
    if (gain > 0) queue.push({gain, static_cast<uint32_t>(cand)});
  }
  for (std::size_t i = 0; i < n_cells; ++i) {
    if (!g.free[i]) continue;
    if (coverable[i]) ++res.coverable_cells;
    else res.uncoverable.push_back({g.xOf(static_cast<uint32_t>(i)), g.yOf(static_cast<uint32_t>(i))});
  }

  // 4. lazy greedy set cover: stored gains are upper bounds, so a recomputed gain that still
  // beats the next stored one is the true maximum
  struct Chosen {
    uint32_t cand;
    std::size_t gain;
    std::vector<uint32_t> cells;
  };
  std::vector<Chosen> chosen;
  std::size_t left = res.coverable_cells - res.seen_at_start_cells;
  while (left > 0 && !queue.empty()) {
    const Key top = queue.top();
    queue.pop();
    std::vector<uint32_t> cells = caster.cells(positions[top.cand / H], heading(top.cand) - g.yaw);
    std::size_t gain = 0;
    for (uint32_t c : cells) gain += !covered[c];
    if (gain == 0) continue;
    const Key now{gain, top.cand};
    if (!queue.empty() && now < queue.top()) {
      queue.push(now);
      continue;
    }
    for (uint32_t c : cells) {
      covered[c] = 1;
      ++seen_count[c];
    }
    left -= gain;
    chosen.push_back({top.cand, gain, std::move(cells)});
  }
  if (left > 0) throw OracleError("oracle: internal error, the set cover left " + std::to_string(left) + " cells");
  // drop views others make redundant, smallest gain first (later picks first on ties)
  std::vector<std::size_t> order(chosen.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = order.size() - 1 - i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return chosen[a].gain < chosen[b].gain; });
  std::vector<uint8_t> keep(chosen.size(), 1);
  for (std::size_t i : order) {
    bool needed = false;
    for (uint32_t c : chosen[i].cells) needed |= seen_count[c] < 2;
    if (needed) continue;
    keep[i] = 0;
    for (uint32_t c : chosen[i].cells) --seen_count[c];
  }
  std::vector<std::vector<uint32_t>> view_cells;
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (!keep[i]) continue;
    const uint32_t cell = positions[chosen[i].cand / H];
    OracleViewpoint v;
    v.cell = {g.xOf(cell), g.yOf(cell)};
    const Point2D p = truth.cellCenter(v.cell);
    v.pose = {p.x, p.y, std::remainder(heading(chosen[i].cand), 2.0 * kPi)};
    v.cells = chosen[i].cells.size();
    v.gain = chosen[i].gain;
    res.viewpoints.push_back(v);
    view_cells.push_back(std::move(chosen[i].cells));
  }

  // 5. travel times between the starts (nodes 0..k-1) and the viewpoints (k..), then the tours
  const std::size_t k = starts.size(), m = res.viewpoints.size(), nodes = k + m;
  std::vector<uint32_t> node_cell(start_cells);
  std::vector<double> node_heading;
  for (const Pose2D& s : starts) node_heading.push_back(s.yaw);
  for (const auto& v : res.viewpoints) {
    node_cell.push_back(g.idx(v.cell.x, v.cell.y));
    node_heading.push_back(v.pose.yaw);
  }
  std::vector<std::vector<double>> dist(nodes, std::vector<double>(nodes, kInf));
  for (std::size_t a = k; a < nodes; ++a) {
    const std::vector<double>& d = drive.run({node_cell[a]}, node_cell);
    for (std::size_t b = 0; b < nodes; ++b) dist[a][b] = dist[b][a] = d[node_cell[b]];
  }
  std::vector<std::vector<double>> time(nodes, std::vector<double>(nodes, kInf));
  for (std::size_t a = 0; a < nodes; ++a)
    for (std::size_t b = 0; b < nodes; ++b)
      time[a][b] = dist[a][b] / params.max_linear_speed +
                   std::fabs(std::remainder(node_heading[b] - node_heading[a], 2.0 * kPi)) / params.max_angular_speed;
  TourPlanner planner(time, k);
  planner.build();
  if (params.improve_tours) planner.improve();

  struct Event {
    double t;
    std::size_t robot, stop, view;
  };
  std::vector<Event> events;
  for (std::size_t r = 0; r < k; ++r) {
    const std::vector<int>& t = planner.tours()[r];
    OracleTour tour;
    const Point2D sp = truth.cellCenter(g.xOf(start_cells[r]), g.yOf(start_cells[r]));
    tour.start = {sp.x, sp.y, starts[r].yaw};
    tour.path.push_back(sp);
    double clock = 0.0;
    for (std::size_t i = 1; i < t.size(); ++i) {
      const std::size_t a = static_cast<std::size_t>(t[i - 1]), b = static_cast<std::size_t>(t[i]);
      clock += time[a][b];
      tour.length_m += dist[a][b];
      tour.turn_rad += std::fabs(std::remainder(node_heading[b] - node_heading[a], 2.0 * kPi));
      tour.stops.push_back(b - k);
      tour.arrival_s.push_back(clock);
      events.push_back({clock, r, i - 1, b - k});
      if (node_cell[a] != node_cell[b]) {
        drive.run({node_cell[a]}, {node_cell[b]});
        const std::vector<uint32_t> cells = drive.path(node_cell[b]);
        for (std::size_t j = 1; j < cells.size(); ++j) tour.path.push_back(truth.cellCenter(g.xOf(cells[j]), g.yOf(cells[j])));
      }
    }
    tour.time_s = clock;
    res.tours.push_back(std::move(tour));
  }

  // the coverage timeline along the tours
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t < b.t || (a.t == b.t && (a.robot < b.robot || (a.robot == b.robot && a.stop < b.stop)));
  });
  std::fill(covered.begin(), covered.end(), 0);
  std::size_t seen = 0;
  auto see = [&](uint32_t c) {
    seen += !covered[c];
    covered[c] = 1;
  };
  for (std::size_t i = 0; i < k; ++i) caster.cast(start_cells[i], starts[i].yaw - g.yaw, see);
  const double target90 = params.coverage_fraction * static_cast<double>(res.coverable_cells);
  bool have90 = static_cast<double>(seen) >= target90 - kEps;
  res.coverage.push_back({0.0, seen * cell_area});
  for (const Event& e : events) {
    for (uint32_t c : view_cells[e.view]) see(c);
    res.coverage.push_back({e.t, seen * cell_area});
    if (!have90 && static_cast<double>(seen) >= target90 - kEps) {
      have90 = true;
      res.t_oracle90_s = e.t;
    }
    if (seen == res.coverable_cells) {
      res.t_oracle_s = e.t;
      break;
    }
  }

  // lower bound: 8-connected distance through everything that is not an obstacle
  std::vector<uint8_t> open(n_cells, 0);
  for (std::size_t i = 0; i < n_cells; ++i) open[i] = !g.opaque[i];
  std::vector<uint32_t> lb_sources;
  for (const Pose2D& s : starts) {
    Cell c;
    truth.worldToCell(s.position(), &c);
    lb_sources.push_back(g.idx(c.x, c.y));
  }
  lb_sources.insert(lb_sources.end(), start_cells.begin(), start_cells.end());
  GridDijkstra sight(g, open, true);
  const std::vector<double>& d_open = sight.run(lb_sources);
  std::fill(covered.begin(), covered.end(), 0);
  for (std::size_t i = 0; i < k; ++i) caster.cast(start_cells[i], starts[i].yaw - g.yaw, [&](uint32_t c) { covered[c] = 1; });
  std::vector<double> earliest;
  const double slack = camera.max_range + 2.0 * g.res;
  for (std::size_t i = 0; i < n_cells; ++i) {
    if (!g.free[i] || !coverable[i]) continue;
    earliest.push_back(covered[i] ? 0.0 : std::max(0.0, d_open[i] / kOctileOverEuclid - slack) / params.max_linear_speed);
  }
  if (!earliest.empty()) {
    std::sort(earliest.begin(), earliest.end());
    res.t_lower_bound_s = earliest.back();
    const std::size_t q = static_cast<std::size_t>(std::ceil(target90 - kEps));
    res.t_lower_bound90_s = earliest[std::min(earliest.size(), std::max<std::size_t>(q, 1)) - 1];
  }

  res.free_area_m2 = res.free_cells * cell_area;
  res.reachable_m2 = res.reachable_cells * cell_area;
  res.coverable_m2 = res.coverable_cells * cell_area;
  res.uncoverable_m2 = res.uncoverable.size() * cell_area;
  res.seen_at_start_m2 = res.seen_at_start_cells * cell_area;
  return res;
}

}  // namespace acslam

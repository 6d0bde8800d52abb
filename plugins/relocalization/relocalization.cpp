#include "acslam/plugins/relocalization.h"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "acslam/errors.h"
#include "acslam/exploration/map_measures.h"

namespace acslam {

void SavedGoalEntropyPolicy::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  d_max_ = p.getDouble("d_max");
  relative_ = p.getString("dopt_reference") == "initial";
  reference_edges_ = static_cast<std::size_t>(p.getInt("reference_edges"));
  min_saved_ = static_cast<int>(p.getInt("min_saved_goals"));
  min_distance_ = p.getDouble("min_distance");
  cooldown_ = p.getDouble("cooldown");
  on_lost_ = p.getBool("trigger_on_lost");
}

double SavedGoalEntropyPolicy::scaledDopt(const ExplorationContext& context) {
  const RobotState& self = context.self();
  if (!relative_) return self.dopt;
  auto it = reference_.find(self.name);
  if (it == reference_.end()) {
    if (self.dopt <= 0.0) return 0.0;
    // warm-up: the first edges (a robot turning on the spot at a close wall) are far more
    // certain than the graph's average will ever be again; a reference taken from them keeps
    // D-opt / reference above D_MAX for the whole run. Without a pose graph in the context the
    // first value is the reference.
    if (self.pose_graph && self.pose_graph->edges.size() < reference_edges_) return 0.0;
    it = reference_.emplace(self.name, self.dopt).first;
  }
  return self.dopt / it->second;
}

RelocalizationDecision SavedGoalEntropyPolicy::decide(const ExplorationContext& context) {
  requireInitialized("SavedGoalEntropyPolicy::decide");
  RelocalizationDecision d;
  const RobotState& self = context.self();
  const double dopt = scaledDopt(context);
  const bool lost = on_lost_ && self.slam_state == SlamState::Lost;
  if (!lost && !(dopt > d_max_)) return d;
  const auto last = last_trigger_.find(self.name);
  if (last != last_trigger_.end() && context.time - last->second < cooldown_) return d;
  const GridMap* map = context.map(map_);
  if (!map || map->empty()) return d;
  int eligible = 0;
  double best = -1.0;
  Point2D win;
  for (const Point2D& s : context.saved_goals) {
    if (distance(s, self.pose.position()) < min_distance_) continue;
    ++eligible;
    const double v = rayEntropy(*map, self.pose.position(), s).term();
    if (v > best) {
      best = v;
      win = s;
    }
  }
  if (eligible < min_saved_) return d;
  last_trigger_[self.name] = context.time;
  d.action = RelocalizationDecision::Action::GoTo;
  d.target = {win.x, win.y, std::atan2(win.y - self.pose.y, win.x - self.pose.x)};
  std::ostringstream why;
  if (lost) why << "LOST";
  else why << "D-opt " << dopt << " > D_MAX " << d_max_;
  d.reason = why.str();
  return d;
}

void ExplorbRecoveryPolicy::onInitialize() {
  min_d2_ = parameters().getDouble("min_d2");
  max_d2_ = parameters().getDouble("max_d2");
  max_attempts_ = static_cast<int>(parameters().getInt("max_attempts"));
  if (max_d2_ < min_d2_)
    throw PluginError("ExplorbRecoveryPolicy '" + id() + "': max_d2 " + std::to_string(max_d2_) + " < min_d2 " +
                         std::to_string(min_d2_));
}

RelocalizationDecision ExplorbRecoveryPolicy::decide(const ExplorationContext& context) {
  requireInitialized("ExplorbRecoveryPolicy::decide");
  RelocalizationDecision d;
  const RobotState& self = context.self();
  if (self.slam_state != SlamState::Lost) {
    turned_[self.name] = false;
    attempts_[self.name] = 0;
    return d;
  }
  int& attempts = attempts_[self.name];
  if (attempts >= max_attempts_) return d;
  ++attempts;
  bool& turned = turned_[self.name];
  if (!turned || !self.pose_graph) {
    turned = true;
    d.action = RelocalizationDecision::Action::TurnInPlace;
    d.target = {self.pose.x, self.pose.y, std::remainder(self.pose.yaw + M_PI, 2 * M_PI)};
    d.reason = "LOST: turn in place";
    return d;
  }
  const PoseGraphView& g = *self.pose_graph;
  std::unordered_map<int, int> points;
  for (const auto& mp : g.points)
    for (int kf : mp.observed_by) ++points[kf];
  const Pose2D& o = self.slam_origin;
  const double co = std::cos(o.yaw), so = std::sin(o.yaw);
  int best = -1;
  Pose2D target;
  for (const auto& n : g.nodes) {
    // the keyframe's camera centre and optical axis in the common frame
    const double x = n.pose(0, 3), y = n.pose(1, 3);
    const Point2D c{o.x + co * x - so * y, o.y + so * x + co * y};
    const double dx = c.x - self.pose.x, dy = c.y - self.pose.y, d2 = dx * dx + dy * dy;
    if (d2 < min_d2_ || d2 > max_d2_) continue;
    const auto it = points.find(n.id);
    const int count = it == points.end() ? 0 : it->second;
    if (count > best) {
      best = count;
      target = {c.x, c.y, std::atan2(n.pose(1, 2), n.pose(0, 2)) + o.yaw};
    }
  }
  turned = false;  // the next LOST decision starts with a turn again
  if (best < 0) {
    d.action = RelocalizationDecision::Action::TurnInPlace;
    d.target = {self.pose.x, self.pose.y, std::remainder(self.pose.yaw + M_PI, 2 * M_PI)};
    d.reason = "LOST: no keyframe within the recovery ring, turn in place";
    return d;
  }
  d.action = RelocalizationDecision::Action::GoTo;
  d.target = target;
  std::ostringstream why;
  why << "LOST: to the keyframe seeing " << best << " map points";
  d.reason = why.str();
  return d;
}

}  // namespace acslam

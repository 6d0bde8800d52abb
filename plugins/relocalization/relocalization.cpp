#include "acslam/plugins/relocalization.h"

#include <cmath>
#include <sstream>

#include "acslam/exploration/map_measures.h"

namespace acslam {

void SavedGoalEntropyPolicy::onInitialize() {
  const ParamSet& p = parameters();
  map_ = p.getString("map");
  d_max_ = p.getDouble("d_max");
  relative_ = p.getString("dopt_reference") == "initial";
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

}  // namespace acslam

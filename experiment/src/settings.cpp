#include "acslam/experiment/settings.h"

#include <cmath>
#include <map>
#include <sstream>

#include "acslam/errors.h"

namespace acslam {
namespace experiment {
namespace {

struct Key {
  double* value;
  double min, max;
  bool integer;
  bool* flag = nullptr;  // a boolean key instead of a number
};

// One line (flow style), as errors are.
std::string formatNode(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return "'" + std::string(e.c_str()) + "'";
}

void readSection(const YAML::Node& root, const std::string& file, const std::string& section,
                 const std::map<std::string, Key>& keys) {
  const YAML::Node s = root[section];
  if (!s) return;
  const int line = s.Mark().line + 1;
  if (!s.IsMap()) throw ConfigError(file, "line " + std::to_string(line) + ": '" + section + "' must be a map");
  std::map<std::string, int> seen;  // key -> line (yaml-cpp keeps a repeated key: the last would win silently)
  for (const auto& kv : s) {
    if (!kv.first.IsScalar())
      throw ConfigError(file, "line " + std::to_string(kv.first.Mark().line + 1) + ": " + section + ": key " +
                                  formatNode(kv.first) + " is not a name");
    const std::string key = kv.first.Scalar();
    const auto it = keys.find(key);
    const std::string where = "line " + std::to_string(kv.first.Mark().line + 1) + ": " + section + "." + key;
    const auto first = seen.emplace(key, kv.first.Mark().line + 1);
    if (!first.second)
      throw ConfigError(file, where + " = " + formatNode(kv.second) + ": given twice (first at line " +
                                  std::to_string(first.first->second) + ")");
    if (it == keys.end()) {
      std::string accepted;
      for (const auto& [k, v] : keys) accepted += (accepted.empty() ? "" : ", ") + k;
      throw ConfigError(file, where + ": unknown key (accepted: " + accepted + ")");
    }
    const Key& k = it->second;
    if (k.flag) {
      try {
        *k.flag = kv.second.as<bool>();
      } catch (const YAML::Exception&) {
        throw ConfigError(file, where + " = " + formatNode(kv.second) + ": not a boolean (true or false)");
      }
      continue;
    }
    double v = 0;
    try {
      v = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file, where + " = " + formatNode(kv.second) + ": not a number");
    }
    if (!(v >= k.min && v <= k.max) || (k.integer && v != std::floor(v))) {
      std::ostringstream r;
      r << where << " = " << formatNode(kv.second) << ": out of range [" << k.min << ", " << k.max << "]"
        << (k.integer ? " (an integer)" : "");
      throw ConfigError(file, r.str());
    }
    *k.value = v;
  }
}

}  // namespace

const std::vector<std::string>& settingsSections() {
  static const std::vector<std::string> s = {"executor", "experiment"};
  return s;
}

Settings parseSettings(const YAML::Node& root, const std::string& file) {
  // a list or a scalar has no sections (and yaml-cpp throws BadSubscript on a scalar's [])
  if (root && !root.IsNull() && !root.IsMap())
    throw ConfigError(file, "line " + std::to_string(root.Mark().line + 1) + ": the file must be a mapping of " +
                                "sections, got " + formatNode(root));
  Settings s;
  ExecutorParams& e = s.executor;
  PathFollowerParams& f = e.follower;
  readSection(root, file, "executor",
              {{"decision_period", {&e.decision_period, 0.05, 60, false}},
               {"replan_period", {&e.replan_period, 0.1, 600, false}},
               {"goal_timeout", {&e.goal_timeout, 1, 1e5, false}},
               {"progress_window", {&e.progress_window, 1, 1e5, false}},
               {"progress_min", {&e.progress_min, 0, 100, false}},
               {"blacklist_expiry", {&e.blacklist_expiry, 0, 1e6, false}},
               {"min_goal_distance", {&e.min_goal_distance, 0, 100, false}},
               {"explored_radius", {&e.explored_radius, 0, 100, false}},
               {"turn_rate", {&e.turn_rate, 0.05, 1.5, false}},
               {"share_frontiers", {nullptr, 0, 0, false, &e.share_frontiers}},
               {"plan_on_local_map", {nullptr, 0, 0, false, &e.plan_on_local_map}},
               {"laser_layer_range", {&e.laser_layer_range, 0, 100, false}},
               {"max_speed", {&f.max_speed, 0.01, 0.5, false}},
               {"max_turn_rate", {&f.max_turn_rate, 0.05, 1.5, false}},
               {"lookahead", {&f.lookahead, 0.05, 10, false}},
               {"goal_tolerance", {&f.goal_tolerance, 0.01, 10, false}},
               {"stop_distance", {&f.stop_distance, 0, 5, false}},
               {"slow_distance", {&f.slow_distance, 0, 10, false}}});
  double features = s.orb_features, levels = s.orb_levels, fast = s.orb_fast_threshold;
  double min_inliers = s.min_inliers, reloc_min_inliers = s.reloc_min_inliers, guided_max = s.guided_max_distance;
  readSection(root, file, "experiment",
              {{"control_rate", {&s.control_rate, 1, 100, false}},
               {"slam_rate", {&s.slam_rate, 0.5, 10, false}},
               {"orb_features", {&features, 50, 5000, true}},
               {"orb_levels", {&levels, 1, 8, true}},
               {"orb_fast_threshold", {&fast, 1, 100, true}},
               {"keyframe_rotation_deg", {&s.keyframe_rotation_deg, 1, 90, false}},
               {"keyframe_translation", {&s.keyframe_translation, 0.05, 5, false}},
               {"map_rebuild_interval", {&s.map_rebuild_interval, 0, 1e6, false}},
               {"odom_fusion", {nullptr, 0, 0, false, &s.odom_fusion}},
               {"level_motion", {nullptr, 0, 0, false, &s.level_motion}},
               {"ground_fixed_height", {nullptr, 0, 0, false, &s.ground_fixed_height}},
               {"min_inliers", {&min_inliers, 3, 1000, true}},
               {"reloc_min_inliers", {&reloc_min_inliers, 3, 1000, true}},
               {"guided_radius", {&s.guided_radius, 1, 100, false}},
               {"guided_ratio", {&s.guided_ratio, 0.05, 1, false}},
               {"guided_max_distance", {&guided_max, 1, 256, true}},
               {"inlier_threshold", {&s.inlier_threshold, 0.005, 1, false}},
               {"uav_inlier_threshold", {&s.uav_inlier_threshold, 0.005, 1, false}},
               {"loop_information_scale", {&s.loop_information_scale, 0.001, 1000, false}},
               {"uav_loop_information_scale", {&s.uav_loop_information_scale, 0.001, 1000, false}},
               {"depth_icp", {nullptr, 0, 0, false, &s.depth_icp}},
               {"uav_depth_icp", {nullptr, 0, 0, false, &s.uav_depth_icp}},
               {"loop_icp_information_scale", {&s.loop_icp_information_scale, 0.001, 1000, false}},
               {"loop_icp_verify", {nullptr, 0, 0, false, &s.loop_icp_verify}},
               {"inlier_sigma_px", {&s.inlier_sigma_px, 0, 20, false}},
               {"lawnmower_spacing", {&s.lawnmower_spacing, 0.2, 100, false}},
               {"uav_speed", {&s.uav_speed, 0.05, 10, false}},
               {"uav_hold_heading", {nullptr, 0, 0, false, &s.uav_hold_heading}},
               {"uav_offline", {nullptr, 0, 0, false, &s.uav_offline}},
               {"sample_period", {&s.sample_period, 0.1, 3600, false}}});
  s.orb_features = static_cast<int>(features);
  s.orb_levels = static_cast<int>(levels);
  s.orb_fast_threshold = static_cast<int>(fast);
  s.min_inliers = static_cast<int>(min_inliers);
  s.reloc_min_inliers = static_cast<int>(reloc_min_inliers);
  s.guided_max_distance = static_cast<int>(guided_max);
  if (f.slow_distance < f.stop_distance)
    throw ConfigError(file, "executor.slow_distance must be >= executor.stop_distance");
  return s;
}

}  // namespace experiment
}  // namespace acslam

#include "acslam/ros/experiment_launcher.h"

#include <sys/stat.h>

#include <dirent.h>

#include <algorithm>
#include <ostream>

#include <ros/package.h>

#include "acslam/config.h"
#include "acslam/errors.h"
#include "acslam/ros/plugin_host.h"

namespace acslam {
namespace {
bool isFile(const std::string& p) {
  struct stat s {};
  return ::stat(p.c_str(), &s) == 0 && S_ISREG(s.st_mode);
}
}  // namespace

std::string resolveMethod(const std::string& method) {
  if (isFile(method)) return method;
  const std::string dir = ros::package::getPath("acslam") + "/config/methods";
  const std::string file = dir + "/" + method + ".yaml";
  if (isFile(file)) return file;
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") names.push_back(n.substr(0, n.size() - 5));
    }
    ::closedir(d);
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ConfigError(method, "--method '" + method + "' is neither a file nor a preset (presets: " + list + ")");
}

LoadedMethod loadMethod(const std::string& method, PluginHost& host) {
  LoadedMethod m;
  m.file = resolveMethod(method);
  ConfigOptions co;
  for (const auto& s : experiment::settingsSections()) co.extra_sections.insert(s);
  co.required_slots = {"frontier_detectors", "goal_allocators", "path_planners"};
  const PipelineConfig cfg = loadConfig(m.file, host.catalog(), co);
  YAML::Node root;
  try {
    root = YAML::LoadFile(m.file);
  } catch (const YAML::Exception& e) {
    throw ConfigError(m.file, e.what());
  }
  m.settings = experiment::parseSettings(root, m.file);
  m.loaded = host.load(cfg);
  ExecutorPlugins& p = m.plugins;
  const LoadedPlugins& loaded = m.loaded;
  p.detectors = loaded.detectorPtrs();
  p.filters = loaded.filterPtrs();
  for (const auto& f : loaded.server_filters) p.server_filters.push_back(f.get());
  for (const auto& u : loaded.utilities)
    p.utilities.emplace_back(u.get(), u->parameters().has("weight") ? u->parameters().getDouble("weight") : 1.0);
  p.allocator = loaded.allocators.empty() ? nullptr : loaded.allocators.front().get();
  p.relocalization = loaded.relocalization.empty() ? nullptr : loaded.relocalization.front().get();
  p.planner = loaded.planners.empty() ? nullptr : loaded.planners.front().get();
  return m;
}

experiment::Summary runExperiment(const ExperimentRequest& rq, std::ostream& progress) {
  PluginHost host;
  LoadedMethod m = loadMethod(rq.method, host);
  const std::string& file = m.file;
  const LoadedPlugins& loaded = m.loaded;
  const ExecutorPlugins& p = m.plugins;
  const experiment::Settings& settings = m.settings;
  experiment::Options o;
  o.world = rq.world;
  o.method = rq.method;
  o.seed = rq.seed;
  o.duration = rq.duration;
  o.out = rq.out;
  o.images = rq.images;
  o.faults = rq.faults;
  o.on_cycle = rq.on_cycle;
  o.uav_survey_dir = rq.uav_survey_dir;
  progress << "method " << rq.method << " (" << file << "): ";
  for (std::size_t i = 0; i < loaded.summary.size(); ++i) progress << (i ? ", " : "") << loaded.summary[i];
  progress << std::endl;
  return experiment::run(o, settings, p, progress);
}

}  // namespace acslam

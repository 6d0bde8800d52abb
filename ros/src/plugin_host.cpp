#include "acslam/ros/plugin_host.h"

#include <set>

#include <pluginlib/class_loader.hpp>

#include "acslam/errors.h"

namespace acslam {

struct PluginHost::Loaders {
  pluginlib::ClassLoader<FrontierDetector> detectors{"acslam", "acslam::FrontierDetector"};
  pluginlib::ClassLoader<FrontierFilter> filters{"acslam", "acslam::FrontierFilter"};
  pluginlib::ClassLoader<UtilityFunction> utilities{"acslam", "acslam::UtilityFunction"};
  pluginlib::ClassLoader<GoalAllocator> allocators{"acslam", "acslam::GoalAllocator"};
  pluginlib::ClassLoader<RelocalizationPolicy> relocalization{"acslam", "acslam::RelocalizationPolicy"};
  pluginlib::ClassLoader<PathPlanner> planners{"acslam", "acslam::PathPlanner"};
};

namespace {

template <class T>
void collectManifests(pluginlib::ClassLoader<T>& loader, std::set<std::string>* out) {
  for (const auto& type : loader.getDeclaredClasses()) out->insert(loader.getPluginManifestPath(type));
}

template <class T>
PluginPtr<T> createOne(pluginlib::ClassLoader<T>& loader, const std::string& type, const std::string& context) {
  try {
    auto p = loader.createUniqueInstance(type);
    return PluginPtr<T>(p.release(), p.get_deleter());
  } catch (const pluginlib::PluginlibException& e) {
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    throw ConfigError(context, "cannot create plugin '" + type + "': " + what);
  }
}

template <class T>
void loadSlot(pluginlib::ClassLoader<T>& loader, const PipelineConfig& cfg, const std::string& slot,
              std::vector<PluginPtr<T>>* out, std::vector<std::string>* summary) {
  for (const PluginConfig& pc : cfg.slot(slot)) {
    const std::string where = pc.line > 0 ? cfg.file + ":" + std::to_string(pc.line) : cfg.file;
    PluginPtr<T> p = createOne(loader, pc.type, where + ": id '" + pc.id + "'");
    try {
      p->initialize(pc.id, pc.params);
    } catch (const std::exception& e) {
      throw ConfigError(where, "id '" + pc.id + "' (" + pc.type + "): initialize failed: " + e.what());
    }
    out->push_back(std::move(p));
    summary->push_back(pc.id + "=" + pc.type);
  }
}

template <class T>
PluginPtr<Plugin> upcast(PluginPtr<T> p) {
  auto deleter = p.get_deleter();
  T* raw = p.release();
  return PluginPtr<Plugin>(raw, [deleter](Plugin* q) { deleter(static_cast<T*>(q)); });
}

}  // namespace

PluginHost::PluginHost() {
  try {
    loaders_ = std::make_shared<Loaders>();
  } catch (const pluginlib::PluginlibException& e) {
    throw Error(std::string("cannot set up pluginlib (is devel/setup.bash sourced?): ") + e.what());
  }
  std::set<std::string> manifests;
  collectManifests(loaders_->detectors, &manifests);
  collectManifests(loaders_->filters, &manifests);
  collectManifests(loaders_->utilities, &manifests);
  collectManifests(loaders_->allocators, &manifests);
  collectManifests(loaders_->relocalization, &manifests);
  collectManifests(loaders_->planners, &manifests);
  for (const auto& m : manifests) catalog_.addXmlFile(m);
}

PluginHost::~PluginHost() = default;

PluginPtr<Plugin> PluginHost::create(const std::string& base_class, const std::string& type) {
  const std::string ctx = "plugin '" + type + "'";
  if (base_class == "acslam::FrontierDetector") return upcast(createOne(loaders_->detectors, type, ctx));
  if (base_class == "acslam::FrontierFilter") return upcast(createOne(loaders_->filters, type, ctx));
  if (base_class == "acslam::UtilityFunction") return upcast(createOne(loaders_->utilities, type, ctx));
  if (base_class == "acslam::GoalAllocator") return upcast(createOne(loaders_->allocators, type, ctx));
  if (base_class == "acslam::RelocalizationPolicy") return upcast(createOne(loaders_->relocalization, type, ctx));
  if (base_class == "acslam::PathPlanner") return upcast(createOne(loaders_->planners, type, ctx));
  throw ConfigError("", "unknown plugin interface '" + base_class + "'");
}

LoadedPlugins PluginHost::load(const PipelineConfig& cfg) {
  LoadedPlugins out;
  out.loaders = loaders_;
  loadSlot(loaders_->detectors, cfg, "frontier_detectors", &out.detectors, &out.summary);
  loadSlot(loaders_->filters, cfg, "frontier_filters", &out.filters, &out.summary);
  loadSlot(loaders_->filters, cfg, "server_filters", &out.server_filters, &out.summary);
  loadSlot(loaders_->utilities, cfg, "utility_functions", &out.utilities, &out.summary);
  loadSlot(loaders_->allocators, cfg, "goal_allocators", &out.allocators, &out.summary);
  loadSlot(loaders_->relocalization, cfg, "relocalization_policies", &out.relocalization, &out.summary);
  loadSlot(loaders_->planners, cfg, "path_planners", &out.planners, &out.summary);
  return out;
}

std::vector<FrontierDetector*> LoadedPlugins::detectorPtrs() const {
  std::vector<FrontierDetector*> v;
  for (const auto& p : detectors) v.push_back(p.get());
  return v;
}

std::vector<FrontierFilter*> LoadedPlugins::filterPtrs() const {
  std::vector<FrontierFilter*> v;
  for (const auto& p : filters) v.push_back(p.get());
  return v;
}

}  // namespace acslam

// pluginlib glue: discovers every declared acslam plugin (in this package and in any other
// package that exports `<acslam plugin="..."/>`), builds the PluginCatalog from their
// description XML, and creates and initializes the plugins a validated PipelineConfig lists.
// Needs the ROS package environment (source devel/setup.bash), but no ROS master.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "acslam/config.h"
#include "acslam/frontier_detector.h"
#include "acslam/frontier_filter.h"
#include "acslam/goal_allocator.h"
#include "acslam/path_planner.h"
#include "acslam/plugin_catalog.h"
#include "acslam/relocalization_policy.h"
#include "acslam/utility_function.h"

namespace acslam {

template <class T>
using PluginPtr = std::unique_ptr<T, std::function<void(T*)>>;

class PluginHost;

// The created plugins of one configuration, per slot in list order. Keeps the class loaders
// alive for as long as the plugins exist.
struct LoadedPlugins {
  std::shared_ptr<void> loaders;  // declared first: destroyed after the plugins
  std::vector<PluginPtr<FrontierDetector>> detectors;
  std::vector<PluginPtr<FrontierFilter>> filters;
  std::vector<PluginPtr<FrontierFilter>> server_filters;
  std::vector<PluginPtr<UtilityFunction>> utilities;
  std::vector<PluginPtr<GoalAllocator>> allocators;
  std::vector<PluginPtr<RelocalizationPolicy>> relocalization;
  std::vector<PluginPtr<PathPlanner>> planners;

  std::vector<FrontierDetector*> detectorPtrs() const;
  std::vector<FrontierFilter*> filterPtrs() const;
  // "id=type" per loaded plugin, in slot order.
  std::vector<std::string> summary;
};

class PluginHost {
 public:
  PluginHost();
  ~PluginHost();

  const PluginCatalog& catalog() const { return catalog_; }
  // Creates one plugin by type without initializing it. Throws acslam::ConfigError.
  PluginPtr<Plugin> create(const std::string& base_class, const std::string& type);
  // Creates and initializes everything in `config`; on failure throws acslam::ConfigError
  // naming the file, id and type (a library that does not load, a constructor or
  // onInitialize() that throws).
  LoadedPlugins load(const PipelineConfig& config);

 private:
  struct Loaders;
  std::shared_ptr<Loaders> loaders_;
  PluginCatalog catalog_;
};

}  // namespace acslam

// Common base of every acslam plugin interface (nav_core / costmap_2d::Layer style):
// pluginlib creates the object with its default constructor, then the host calls
// initialize(id, parameters) exactly once; initialize() stores both and calls onInitialize(),
// where the plugin reads its parameters. `parameters` always holds every parameter the plugin
// declares (defaults filled in, values validated against the declared ranges).
#pragma once

#include <string>

#include "acslam/parameters.h"

namespace acslam {

class Plugin {
 public:
  virtual ~Plugin() = default;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;

  void initialize(const std::string& id, const ParamSet& parameters) {
    id_ = id;
    params_ = parameters;
    onInitialize();
    initialized_ = true;
  }

  // The id under which the YAML listed this instance (e.g. "opencv"); log lines use it.
  const std::string& id() const { return id_; }
  const ParamSet& parameters() const { return params_; }
  bool initialized() const { return initialized_; }

 protected:
  Plugin() = default;
  // Read parameters here; throw acslam::PluginError on a combination that is invalid.
  virtual void onInitialize() {}
  // Throws acslam::PluginError when called before initialize().
  void requireInitialized(const char* method) const;

 private:
  std::string id_;
  ParamSet params_;
  bool initialized_ = false;
};

}  // namespace acslam

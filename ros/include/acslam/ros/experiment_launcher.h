// Loading a method preset and running the experiment with its plugins (pluginlib): shared by
// the acslam_experiment command line and the experiment node that experiment.launch starts.
// Needs the package environment, no ROS master.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

#include "acslam/experiment/runner.h"
#include "acslam/ros/plugin_host.h"

namespace acslam {

struct ExperimentRequest {
  std::string world;    // world YAML
  std::string method;   // a preset name (config/methods/<name>.yaml) or a YAML file
  uint64_t seed = 1;
  double duration = 900.0;
  std::string out;
  bool images = true;
  std::string faults;   // optional faults file (sim::loadFaults)
  experiment::CycleCallback on_cycle;  // optional
  std::string uav_survey_dir;  // optional (experiment::Options::uav_survey_dir)
};

// The preset file for `method`: an existing path as is, else <package>/config/methods/<method>.yaml.
// Throws ConfigError listing the presets when neither exists.
std::string resolveMethod(const std::string& method);

// A method preset, validated and loaded: its file, its executor/experiment settings and its
// plugins (kept alive by `loaded`), wired into ExecutorPlugins.
struct LoadedMethod {
  std::string file;
  experiment::Settings settings;
  LoadedPlugins loaded;
  ExecutorPlugins plugins;
};
// Validates the whole preset (plugins, parameters, sections) and loads its plugins; `host`
// must outlive the result. Throws ConfigError naming the file, key and value for bad input.
LoadedMethod loadMethod(const std::string& method, PluginHost& host);

// Validates the whole preset (plugins, parameters, sections) before anything runs, loads the
// plugins and runs. Throws acslam::Error subclasses (ConfigError for bad input).
experiment::Summary runExperiment(const ExperimentRequest& request, std::ostream& progress);

}  // namespace acslam

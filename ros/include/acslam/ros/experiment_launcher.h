// Loading a method preset and running the experiment with its plugins (pluginlib): shared by
// the acslam_experiment command line and the experiment node that experiment.launch starts.
// Needs the package environment, no ROS master.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

#include "acslam/experiment/runner.h"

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
};

// The preset file for `method`: an existing path as is, else <package>/config/methods/<method>.yaml.
// Throws ConfigError listing the presets when neither exists.
std::string resolveMethod(const std::string& method);

// Validates the whole preset (plugins, parameters, sections) before anything runs, loads the
// plugins and runs. Throws acslam::Error subclasses (ConfigError for bad input).
experiment::Summary runExperiment(const ExperimentRequest& request, std::ostream& progress);

}  // namespace acslam

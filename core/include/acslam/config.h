// The plugin configuration (nav2 style). Each slot lists ids in order; each id's block holds
// `plugin:` (the pluginlib type) and that plugin's parameters:
//
//   frontier_detectors: [opencv, wavefront]
//   frontier_filters: [min_size]
//   opencv:
//     plugin: acslam::OpenCvFrontierDetector
//   wavefront:
//     plugin: acslam::WavefrontFrontierDetector
//     connectivity: 8
//   min_size:
//     plugin: acslam::MinSizeFilter
//     min_size: 10
//
// loadConfig() validates the whole file against a PluginCatalog before anything is loaded and
// throws acslam::ConfigError naming the file, line, id, key and value on the first problem.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "acslam/parameters.h"
#include "acslam/plugin_catalog.h"

namespace acslam {

struct SlotSpec {
  std::string key;         // YAML key, e.g. "frontier_filters"
  std::string base_class;  // e.g. "acslam::FrontierFilter"
  int max_count;           // -1 = unlimited
  std::string description;
};

// The swappable stages of the executor, in pipeline order.
const std::vector<SlotSpec>& standardSlots();
const SlotSpec* findSlot(const std::string& key);

struct PluginConfig {
  std::string id;
  std::string type;
  std::string slot;
  ParamSet params;  // every declared parameter, defaults filled in
  int line = 0;     // 1-based line of the id's block in the file, 0 if unknown
};

struct PipelineConfig {
  std::string file;
  std::map<std::string, std::vector<PluginConfig>> slots;  // slot key -> ids in order
  const std::vector<PluginConfig>& slot(const std::string& key) const;
  std::size_t pluginCount() const;
};

struct ConfigOptions {
  // Top-level keys that are not plugin slots or ids but belong to the caller (validated there).
  std::set<std::string> extra_sections;
  // Slots that must list at least one id.
  std::set<std::string> required_slots;
};

PipelineConfig loadConfig(const std::string& path, const PluginCatalog& catalog,
                          const ConfigOptions& options = {});
// Same, from text; `file` names it in errors.
PipelineConfig parseConfig(const std::string& text, const std::string& file,
                           const PluginCatalog& catalog, const ConfigOptions& options = {});

}  // namespace acslam

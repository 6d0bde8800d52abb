// The fuzz targets of acslam: one function per input format, shared by the libFuzzer entry
// points (fuzz/fuzz_<target>.cpp, built by fuzz/CMakeLists.txt with clang) and the regression
// test (test/test_fuzz_regressions.cpp, built with the normal workspace).
//
// A target accepts an input when the code under test returns or throws acslam::Error (the
// documented, user-facing error); the functions return kAccepted or kRejected. Any other
// exception escapes, and a crash, sanitizer report, hang or OOM is left to the caller: all of
// these are findings.
//
// ACSLAM_SOURCE_DIR must name the repository (the plugin catalog is read from its
// plugin_descriptions/). Files are written to a temporary directory per process under $TMPDIR.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "acslam/config.h"
#include "acslam/errors.h"
#include "acslam/experiment/settings.h"
#include "acslam/map_io.h"
#include "acslam/plugin_catalog.h"
#include "acslam/sim/geometry.h"
#include "acslam/sim/world.h"

namespace acslam_fuzz {

constexpr int kAccepted = 0;  // returned normally
constexpr int kRejected = 1;  // threw acslam::Error

// The map target's input is the map YAML, optionally followed by this line and the image bytes
// (written as map.img beside map.yaml; the seeds say `image: map.img`).
constexpr char kImageSeparator[] = "\n#acslam-fuzz-image\n";

// openWorld() rasterises the world; the fuzz target opens worlds whose raster stays below this
// many cells (worlds/empty_room.yaml and corridor_loop.yaml have 17 k and 35 k, house.yaml 160 k,
// ~0.1 s under the sanitizers) so that the fuzzer spends its time on many inputs rather than on
// large rasters, and those beyond sim::kMaxRasterCells (which openWorld must refuse before
// allocating). The ones in between are only parsed.
constexpr double kMaxFuzzRasterCells = 1 << 16;

inline std::string text(const uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A directory of this process, created on first use, removed at exit.
inline const std::string& scratchDir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/acslam_fuzz_XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) throw std::runtime_error("acslam_fuzz: mkdtemp failed for " + tmpl);
    const std::string d = buf.data();
    static std::string to_remove = d;
    std::atexit([] {
      for (const char* f : {"/map.yaml", "/map.img", "/faults.yaml"}) std::remove((to_remove + f).c_str());
      ::rmdir(to_remove.c_str());
    });
    return d;
  }();
  return dir;
}

inline void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  if (!out) throw std::runtime_error("acslam_fuzz: cannot write " + path);
}

// The package's plugin catalog, read from the XML files (no pluginlib).
inline const acslam::PluginCatalog& packageCatalog() {
  static const acslam::PluginCatalog catalog = [] {
    std::vector<std::string> files;
    for (const char* f : {"frontier_detectors", "frontier_filters", "utility_functions", "goal_allocators",
                          "relocalization_policies", "path_planners"})
      files.push_back(std::string(ACSLAM_SOURCE_DIR) + "/plugin_descriptions/" + f + ".xml");
    return acslam::PluginCatalog::fromXmlFiles(files);
  }();
  return catalog;
}

// World files: parseWorld() on the text, openWorld() on the spec when it has no map (maps are
// the map target's) and a raster as above, and loadFaults() on the same text as a faults file
// (against the parsed robots, or three default ones).
inline int fuzzWorld(const uint8_t* data, std::size_t size) {
  const std::string yaml = text(data, size);
  int result = kAccepted;
  std::vector<acslam::sim::RobotSpec> robots(3);
  robots[0].name = "robot_0";
  robots[1].name = "robot_1";
  robots[2].name = "uav_0";
  robots[2].type = acslam::sim::AgentType::Uav;
  try {
    acslam::sim::WorldSpec spec = acslam::sim::parseWorld(yaml, "fuzz/world.yaml");
    robots = spec.robots;
    if (spec.map_path.empty()) {
      const acslam::sim::RasterExtent e = acslam::sim::rasterExtent(spec);
      const double cells = e.width * e.height;
      if (cells <= kMaxFuzzRasterCells || !(cells <= acslam::sim::kMaxRasterCells))
        acslam::sim::openWorld(std::move(spec));
    }
  } catch (const acslam::Error&) {
    result = kRejected;
  }
  const std::string faults = scratchDir() + "/faults.yaml";
  writeFile(faults, yaml);
  try {
    acslam::sim::loadFaults(faults, robots);
  } catch (const acslam::Error&) {
    result = kRejected;
  }
  return result;
}

// Maps: the YAML and (after kImageSeparator) the image bytes, written to map.yaml and map.img
// of the scratch directory, then loadMap().
inline int fuzzMap(const uint8_t* data, std::size_t size) {
  const std::string input = text(data, size);
  const std::string dir = scratchDir();
  const auto sep = input.find(kImageSeparator);
  writeFile(dir + "/map.yaml", input.substr(0, sep));
  if (sep == std::string::npos)
    std::remove((dir + "/map.img").c_str());
  else
    writeFile(dir + "/map.img", input.substr(sep + sizeof(kImageSeparator) - 1));
  try {
    acslam::loadMap(dir + "/map.yaml");
  } catch (const acslam::Error&) {
    return kRejected;
  }
  return kAccepted;
}

// Plugin configurations: parseConfig() against the package's catalog, once with the options of
// the experiment launcher (method presets) and once with none (the frontier tool).
inline int fuzzConfig(const uint8_t* data, std::size_t size) {
  const std::string yaml = text(data, size);
  int result = kAccepted;
  acslam::ConfigOptions preset;
  for (const auto& s : acslam::experiment::settingsSections()) preset.extra_sections.insert(s);
  preset.required_slots = {"frontier_detectors", "goal_allocators", "path_planners"};
  for (const acslam::ConfigOptions& options : {preset, acslam::ConfigOptions{}}) {
    try {
      acslam::parseConfig(yaml, "fuzz/config.yaml", packageCatalog(), options);
    } catch (const acslam::Error&) {
      result = kRejected;
    }
  }
  return result;
}

// The `executor:` / `experiment:` sections of a method preset: parseSettings() on the parsed
// YAML. A YAML syntax error is a rejection (the experiment launcher turns it into ConfigError).
inline int fuzzSettings(const uint8_t* data, std::size_t size) {
  YAML::Node root;
  try {
    root = YAML::Load(text(data, size));
  } catch (const YAML::ParserException&) {
    return kRejected;
  }
  try {
    acslam::experiment::parseSettings(root, "fuzz/settings.yaml");
  } catch (const acslam::Error&) {
    return kRejected;
  }
  return kAccepted;
}

struct Target {
  const char* name;
  int (*run)(const uint8_t*, std::size_t);
};

inline const std::vector<Target>& targets() {
  static const std::vector<Target> t = {
      {"world", fuzzWorld}, {"map", fuzzMap}, {"config", fuzzConfig}, {"settings", fuzzSettings}};
  return t;
}

}  // namespace acslam_fuzz

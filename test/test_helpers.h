// Small helpers shared by acslam's tests.
#pragma once

#include <memory>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

#include "acslam/grid_map.h"
#include "acslam/plugin_catalog.h"

namespace acslam_test {

inline std::string sourceDir() { return ACSLAM_SOURCE_DIR; }
// ../shared beside the repository (real maps); tests that need it fail loudly without it.
inline std::string sharedDir() { return ACSLAM_SHARED_DIR; }
inline std::string houseMap() { return sharedDir() + "/maps/aws_small_house/map.yaml"; }
inline std::string warehouseMap() { return sharedDir() + "/maps/aws_small_warehouse/map.yaml"; }

inline bool fileExists(const std::string& p) { return std::ifstream(p).good(); }

// The directories makeTempDir made, removed with their contents when the test binary exits,
// unless a test failed or ACSLAM_KEEP_TEST_DIRS is set: then they stay, and their paths are
// printed, for a look at what the failing test wrote.
class TempDirs {
 public:
  static TempDirs& instance() {
    static TempDirs dirs;  // constructed after gtest's UnitTest (in a test), so destroyed before it
    return dirs;
  }
  void add(const std::string& dir) { dirs_.push_back(dir); }
  TempDirs(const TempDirs&) = delete;
  TempDirs& operator=(const TempDirs&) = delete;
  ~TempDirs() {
    const bool failed = ::testing::UnitTest::GetInstance()->Failed();
    if (failed || std::getenv("ACSLAM_KEEP_TEST_DIRS")) {
      for (const std::string& d : dirs_) std::fprintf(stderr, "acslam test: kept %s\n", d.c_str());
      return;
    }
    for (const std::string& d : dirs_) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
      if (ec) std::fprintf(stderr, "acslam test: could not remove %s: %s\n", d.c_str(), ec.message().c_str());
    }
  }

 private:
  TempDirs() = default;
  std::vector<std::string> dirs_;
};

// A fresh temporary directory per call (removed at exit, see TempDirs).
inline std::string makeTempDir() {
  std::string tmpl = "/tmp/acslam_test_XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* d = mkdtemp(buf.data());
  if (!d) throw std::runtime_error("mkdtemp failed");
  TempDirs::instance().add(d);
  return d;
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The catalog of this package's plugin descriptions, read directly (no pluginlib).
inline acslam::PluginCatalog packageCatalog() {
  std::vector<std::string> files;
  for (const char* f : {"frontier_detectors", "frontier_filters", "utility_functions", "goal_allocators",
                        "relocalization_policies", "path_planners"})
    files.push_back(sourceDir() + "/plugin_descriptions/" + f + ".xml");
  return acslam::PluginCatalog::fromXmlFiles(files);
}

// A plugin created directly (no pluginlib), initialized with its declared defaults plus
// `overrides`; its id is the type without the "acslam::" prefix.
template <class T>
std::unique_ptr<T> makePlugin(const std::string& base, const std::string& type,
                              const std::vector<std::pair<std::string, acslam::ParamValue>>& overrides = {}) {
  static const acslam::PluginCatalog cat = packageCatalog();
  const auto* d = cat.find(base, type);
  if (!d) throw std::runtime_error("not declared: " + type);
  acslam::ParamSet ps = d->defaults();
  for (const auto& [k, v] : overrides) ps.set(k, v);
  auto p = std::make_unique<T>();
  p->initialize(type.rfind("acslam::", 0) == 0 ? type.substr(8) : type, ps);
  return p;
}

// Grid from rows of characters, first string = top row: '.' free, '#' occupied, '?' unknown.
inline acslam::GridMap gridFromAscii(const std::vector<std::string>& rows, double res = 0.1) {
  const int h = static_cast<int>(rows.size()), w = static_cast<int>(rows[0].size());
  acslam::GridMap m(w, h, res);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) {
      const char c = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
      m.set(x, h - 1 - r, c == '.' ? 0 : (c == '#' ? 100 : -1));
    }
  return m;
}

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

inline CommandResult runCommand(const std::string& cmd) {
  CommandResult r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace acslam_test

// Helpers for the simulator tests: worlds written to temporary files.
#pragma once

#include <memory>
#include <string>

#include "acslam/sim/geometry.h"
#include "test_helpers.h"

namespace acslam_test {

inline std::string writeWorld(const std::string& yaml, const std::string& name = "w.yaml") {
  const std::string dir = makeTempDir();
  writeFile(dir + "/" + name, yaml);
  return dir + "/" + name;
}

inline std::unique_ptr<acslam::sim::World> worldFrom(const std::string& yaml) {
  return acslam::sim::openWorld(writeWorld(yaml));
}

inline std::string worldError(const std::string& yaml) {
  try {
    acslam::sim::openWorld(writeWorld(yaml));
  } catch (const acslam::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "world accepted:\n" << yaml;
  return "";
}

// A 6 x 5 m room (inner faces at x = 0.1, 5.9 and y = 0.1, 4.9), walls 2.5 m high.
inline std::string roomWalls(double texture = 0.7) {
  const std::string t = std::to_string(texture);
  return "boxes:\n"
         "  - {name: south, center: [3.0, 0.05, 1.25], size: [6.0, 0.1, 2.5], texture: " + t + "}\n"
         "  - {name: north, center: [3.0, 4.95, 1.25], size: [6.0, 0.1, 2.5], texture: " + t + "}\n"
         "  - {name: west, center: [0.05, 2.5, 1.25], size: [0.1, 5.0, 2.5], texture: " + t + "}\n"
         "  - {name: east, center: [5.95, 2.5, 1.25], size: [0.1, 5.0, 2.5], texture: " + t + "}\n";
}

}  // namespace acslam_test

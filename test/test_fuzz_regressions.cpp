// Regression inputs of the fuzz targets (fuzz/fuzz_targets.h): every file of
// test/fixtures/fuzz/<target>/ (inputs that once crashed a parser or made it throw something else
// than acslam::Error) goes through the same target function as under libFuzzer. Each must return
// or throw acslam::Error, which the function reports as kAccepted / kRejected.
#include <dirent.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "acslam/experiment/runner.h"
#include "acslam/sim/slam_adapters.h"
#include "fuzz_targets.h"
#include "test_helpers.h"

namespace acslam_fuzz {
// gtest prints the parameter of a failing test with this
inline void PrintTo(const Target& t, std::ostream* os) { *os << t.name; }
}  // namespace acslam_fuzz

namespace {

std::vector<std::string> filesIn(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') out.push_back(dir + "/" + e->d_name);
    ::closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

class FuzzRegressions : public ::testing::TestWithParam<acslam_fuzz::Target> {};

TEST_P(FuzzRegressions, EveryFixtureReturnsOrThrowsAcslamError) {
  const acslam_fuzz::Target& target = GetParam();
  for (const std::string& file : filesIn(acslam_test::sourceDir() + "/test/fixtures/fuzz/" + target.name)) {
    SCOPED_TRACE(file);
    const std::string bytes = acslam_test::readFile(file);
    int result = -1;
    try {
      result = target.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "target " << target.name << " threw " << typeid(e).name() << " (not acslam::Error): "
                    << e.what();
    } catch (...) {
      ADD_FAILURE() << "target " << target.name << " threw a non-std exception";
    }
    if (result != -1) {
      EXPECT_TRUE(result == acslam_fuzz::kAccepted || result == acslam_fuzz::kRejected);
    }
  }
}

// The fixtures are where the test looks (a wrong path would pass vacuously).
TEST(FuzzRegressionsSetup, FixturesArePresent) {
  for (const char* t : {"world", "config", "settings"})
    EXPECT_FALSE(filesIn(acslam_test::sourceDir() + "/test/fixtures/fuzz/" + t).empty()) << t;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegressions, ::testing::ValuesIn(acslam_fuzz::targets()),
                         [](const ::testing::TestParamInfo<acslam_fuzz::Target>& i) { return std::string(i.param.name); });

// The seeds are valid inputs: the repository's own worlds, presets and maps are accepted.
TEST(FuzzTargets, RepositoryFilesAreAccepted) {
  const std::string root = acslam_test::sourceDir();
  auto run = [](int (*f)(const uint8_t*, std::size_t), const std::string& bytes) {
    return f(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  };
  for (const char* w : {"empty_room", "two_rooms", "house"}) {
    SCOPED_TRACE(w);
    const std::string file = root + "/worlds/" + w + ".yaml";
    EXPECT_NO_THROW(acslam::sim::openWorld(acslam::sim::parseWorld(acslam_test::readFile(file), file)));
  }
  for (const char* m : {"ours", "mexp", "dcm"}) {
    SCOPED_TRACE(m);
    const std::string text = acslam_test::readFile(root + "/config/methods/" + m + ".yaml");
    EXPECT_EQ(run(acslam_fuzz::fuzzSettings, text), acslam_fuzz::kAccepted);
    // accepted with the launcher's options; the frontier tool's options reject the sections
    EXPECT_EQ(run(acslam_fuzz::fuzzConfig, text), acslam_fuzz::kRejected);
    EXPECT_NO_THROW(acslam::parseConfig(text, m, acslam_fuzz::packageCatalog(),
                                        {{"executor", "experiment"}, {"frontier_detectors", "goal_allocators", "path_planners"}}));
  }
  const std::string map = "image: map.img\nresolution: 0.05\norigin: [0, 0, 0]\n" +
                          std::string(acslam_fuzz::kImageSeparator) + acslam_test::readFile(root + "/maps/demo_house.pgm");
  EXPECT_EQ(run(acslam_fuzz::fuzzMap, map), acslam_fuzz::kAccepted);
  EXPECT_EQ(run(acslam_fuzz::fuzzMap, "image: map.img\nresolution: 0.05\norigin: [0, 0, 0]\n"), acslam_fuzz::kRejected);
}

// The raster limit of worlds without a map (a far box once overflowed the int cell counts or
// asked for petabytes; a box 1000 km away is refused quickly with or without the limit).
TEST(FuzzTargets, HugeWorldRasterIsAWorldError) {
  acslam::sim::WorldSpec spec = acslam::sim::parseWorld(
      "name: far\nresolution: 0.05\nboxes:\n  - {center: [1e6, 1e6, 0.5], size: [1, 1, 1]}\n"
      "robots:\n  - {name: robot_0, pose: [0, 0, 0]}\n", "far.yaml");
  try {
    acslam::sim::openWorld(spec);
    FAIL() << "no error for a 2e7 x 2e7 raster";
  } catch (const acslam::WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("far.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  }
}

// What the fixed parsers say about a key that is a list or a mapping: the file and line.
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const acslam::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FuzzTargets, NonScalarKeysAreNamedErrors) {
  EXPECT_EQ(errorOf([] { acslam::sim::parseWorld("name: w\nrobots: []\n[a]: 1\n", "w.yaml"); }),
            "world w.yaml: line 3: key '[a]' is not a name; accepted keys: name, description, map, wall_height, "
            "texture, floor_texture, resolution, odometry_noise, camera, boxes, robots, faults");
  EXPECT_EQ(errorOf([] {
              acslam::parseConfig("frontier_detectors: [a]\n? [x]\n: 1\n", "c.yaml", acslam_fuzz::packageCatalog());
            }),
            "c.yaml:2: a top-level key is a list, not a name (a slot or an id)");
  EXPECT_EQ(errorOf([] { acslam::experiment::parseSettings(YAML::Load("executor:\n  {a: 1}: 2\n"), "s.yaml"); }),
            "s.yaml: line 2: executor: key '{a: 1}' is not a name");
  EXPECT_EQ(errorOf([] { acslam::experiment::parseSettings(YAML::Load("text"), "s.yaml"); }),
            "s.yaml: line 1: the file must be a mapping of sections, got 'text'");
}

// The SLAM knobs of a preset's experiment: section reach the SLAM of every agent, and a bad
// value names the file, line, key and value.
TEST(ExperimentSettings, SlamKnobsReachEveryAgentsSlam) {
  const acslam::experiment::Settings s = acslam::experiment::parseSettings(
      YAML::Load("experiment:\n  orb_features: 250\n  orb_levels: 3\n  orb_fast_threshold: 20\n"
                 "  keyframe_rotation_deg: 25\n  keyframe_translation: 0.4\n  map_rebuild_interval: 240\n"),
      "m.yaml");
  for (const auto type : {acslam::sim::AgentType::Ground, acslam::sim::AgentType::Uav}) {
    acslam::sim::RobotSpec r;
    r.type = type;
    r.altitude = 5.0;
    const acslam::AgentSlamParams p = acslam::experiment::slamParams(r, s, {});
    EXPECT_EQ(p.orb.features, 250);
    EXPECT_EQ(p.orb.levels, 3);
    EXPECT_EQ(p.orb.fast_threshold, 20);
    EXPECT_EQ(p.tracker.kf_rotation_deg, 25.0);
    EXPECT_EQ(p.rebuild_min_interval, 240.0);
    // the ground robots' keyframe distance; a UAV keeps the one its altitude gives
    EXPECT_EQ(p.tracker.kf_translation, type == acslam::sim::AgentType::Ground ? 0.4 : acslam::sim::uavKeyframeTranslation(r));
  }
  // the defaults are the SLAM's own
  const acslam::experiment::Settings d = acslam::experiment::parseSettings(YAML::Load("experiment: {}"), "m.yaml");
  acslam::sim::RobotSpec r;
  const acslam::AgentSlamParams p = acslam::experiment::slamParams(r, d, {});
  EXPECT_EQ(p.orb.levels, acslam::OrbParams().levels);
  EXPECT_EQ(p.orb.fast_threshold, acslam::OrbParams().fast_threshold);
  EXPECT_EQ(p.tracker.kf_rotation_deg, acslam::TrackerParams().kf_rotation_deg);
  EXPECT_EQ(p.rebuild_min_interval, acslam::AgentSlamParams().rebuild_min_interval);
  EXPECT_EQ(p.tracker.kf_translation, acslam::TrackerParams().kf_translation);

  auto error = [](const std::string& yaml) {
    return errorOf([&] { acslam::experiment::parseSettings(YAML::Load(yaml), "m.yaml"); });
  };
  EXPECT_EQ(error("experiment:\n  orb_levels: 0\n"),
            "m.yaml: line 2: experiment.orb_levels = '0': out of range [1, 8] (an integer)");
  EXPECT_EQ(error("experiment:\n  orb_fast_threshold: 12.5\n"),
            "m.yaml: line 2: experiment.orb_fast_threshold = '12.5': out of range [1, 100] (an integer)");
  EXPECT_EQ(error("experiment:\n  keyframe_rotation_deg: 0.5\n"),
            "m.yaml: line 2: experiment.keyframe_rotation_deg = '0.5': out of range [1, 90]");
  EXPECT_EQ(error("experiment:\n  keyframe_translation: 0.01\n"),
            "m.yaml: line 2: experiment.keyframe_translation = '0.01': out of range [0.05, 5]");
  EXPECT_EQ(error("experiment:\n  map_rebuild_interval: -1\n"),
            "m.yaml: line 2: experiment.map_rebuild_interval = '-1': out of range [0, 1e+06]");
}

// A key given twice in a section is an error naming both lines (yaml-cpp keeps both, and the
// last one used to win without a word).
TEST(ExperimentSettings, RepeatedKeyIsAnError) {
  auto error = [](const std::string& yaml) {
    return errorOf([&] { acslam::experiment::parseSettings(YAML::Load(yaml), "m.yaml"); });
  };
  EXPECT_EQ(error("experiment:\n  slam_rate: 3\n  orb_levels: 3\n  slam_rate: 5\n"),
            "m.yaml: line 4: experiment.slam_rate = '5': given twice (first at line 2)");
  EXPECT_EQ(error("executor:\n  decision_period: 2\n  decision_period: 2\n"),
            "m.yaml: line 3: executor.decision_period = '2': given twice (first at line 2)");
  // the same key in the two sections is two keys
  EXPECT_EQ(error("executor:\n  max_speed: 0.4\nexperiment:\n  slam_rate: 5\n"), "(no error)");
}

// Every experiment: key the parser accepts either changes the UAV survey's key (the survey
// reads it: a shared survey must not be reused across it) or is one the survey does not read.
// The accepted keys come from the parser's own error, so a new key is checked here too.
TEST(ExperimentSettings, EverySurveySettingIsInTheSurveyKey) {
  const std::string err = errorOf([] { acslam::experiment::parseSettings(YAML::Load("experiment:\n  bogus: 1\n"), "m.yaml"); });
  const auto open = err.find("(accepted: "), close = err.rfind(')');
  ASSERT_NE(open, std::string::npos) << err;
  std::vector<std::string> keys;
  std::stringstream list(err.substr(open + 11, close - open - 11));
  for (std::string k; std::getline(list, k, ',');) keys.push_back(k.substr(k.find_first_not_of(' ')));
  ASSERT_GE(keys.size(), 15u) << err;
  // the ground robots' loop, the CSV, the ground robots' camera height
  // and the ground robots' depth alignment
  const std::set<std::string> not_read = {"control_rate", "sample_period", "ground_fixed_height", "depth_icp"};
  const acslam::experiment::Settings d = acslam::experiment::parseSettings(YAML::Load("experiment: {}"), "m.yaml");
  const std::string base = acslam::experiment::surveySettingsKey(d);
  for (const std::string& k : keys) {
    // another valid value: a boolean flipped, else the first of a few numbers the range accepts
    std::string changed;
    for (const char* v : {"false", "true", "3", "0.3", "0.07", "7", "1.7", "60"}) {
      try {
        const auto s = acslam::experiment::parseSettings(YAML::Load("experiment:\n  " + k + ": " + v + "\n"), "m.yaml");
        const std::string key = acslam::experiment::surveySettingsKey(s);
        if (key != base || not_read.count(k)) {
          changed = key;
          break;
        }
      } catch (const acslam::ConfigError&) {
      }
    }
    if (not_read.count(k)) continue;
    EXPECT_NE(changed, "") << "experiment." << k << " does not change the UAV survey's key (surveySettingsKey)";
  }
}

// The tracker's RANSAC inlier threshold per agent type, and the UAV's heading mode.
TEST(ExperimentSettings, InlierThresholdsReachTheirAgentsAndTheUavHeadingParses) {
  const acslam::experiment::Settings s = acslam::experiment::parseSettings(
      YAML::Load("experiment:\n  inlier_threshold: 0.06\n  uav_inlier_threshold: 0.08\n  uav_hold_heading: true\n"), "m.yaml");
  EXPECT_TRUE(s.uav_hold_heading);
  acslam::sim::RobotSpec g, u;
  u.type = acslam::sim::AgentType::Uav;
  u.altitude = 5.0;
  EXPECT_EQ(acslam::experiment::slamParams(g, s, {}).tracker.ransac.inlier_threshold, 0.06);
  EXPECT_EQ(acslam::experiment::slamParams(u, s, {}).tracker.ransac.inlier_threshold, 0.08);
  EXPECT_EQ(acslam::experiment::slamParams(g, s, {}).tracker.ransac.depth_noise, 0.0);  // off unless asked for
  // depth-scaled thresholds: the camera's depth noise, and 1.5 px over its focal length
  const acslam::experiment::Settings ds =
      acslam::experiment::parseSettings(YAML::Load("experiment:\n  inlier_sigma_px: 1.5\n"), "m.yaml");
  g.camera.depth_noise = 0.0012;
  const acslam::RansacParams rp = acslam::experiment::slamParams(g, ds, {}).tracker.ransac;
  EXPECT_EQ(rp.depth_noise, 0.0012);
  EXPECT_NEAR(rp.pixel_sigma, 1.5 / acslam::sim::pinholeCamera(g.camera).fx, 1e-15);
  // the defaults are the tracker's own, and the UAV turns toward its waypoints
  const acslam::experiment::Settings d = acslam::experiment::parseSettings(YAML::Load("experiment: {}"), "m.yaml");
  EXPECT_FALSE(d.uav_hold_heading);
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.ransac.inlier_threshold, acslam::RansacParams().inlier_threshold);
  EXPECT_EQ(acslam::experiment::slamParams(u, d, {}).tracker.ransac.inlier_threshold, acslam::RansacParams().inlier_threshold);
  EXPECT_EQ(errorOf([] { acslam::experiment::parseSettings(YAML::Load("experiment:\n  uav_inlier_threshold: 0\n"), "m.yaml"); }),
            "m.yaml: line 2: experiment.uav_inlier_threshold = '0': out of range [0.005, 1]");
  // the tracker's thresholds and the ground robots' fixed height
  const acslam::experiment::Settings t = acslam::experiment::parseSettings(
      YAML::Load("experiment:\n  min_inliers: 12\n  reloc_min_inliers: 15\n  ground_fixed_height: true\n"), "m.yaml");
  EXPECT_EQ(acslam::experiment::slamParams(g, t, {}).tracker.min_inliers, 12);
  EXPECT_EQ(acslam::experiment::slamParams(u, t, {}).tracker.reloc_min_inliers, 15);
  EXPECT_TRUE(acslam::experiment::slamParams(g, t, {}).tracker.fixed_height);
  EXPECT_FALSE(acslam::experiment::slamParams(u, t, {}).tracker.fixed_height);
  EXPECT_FALSE(acslam::experiment::slamParams(g, d, {}).tracker.fixed_height);
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.min_inliers, acslam::TrackerParams().min_inliers);
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.reloc_min_inliers, acslam::TrackerParams().reloc_min_inliers);
  // guided matching: the defaults are the tracker's, and each key reaches both agent types
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.guided_radius, acslam::TrackerParams().guided_radius);
  EXPECT_EQ(acslam::experiment::slamParams(u, d, {}).tracker.guided_ratio, acslam::TrackerParams().guided_ratio);
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.guided_max_distance, acslam::TrackerParams().guided_max_distance);
  const acslam::experiment::Settings gm = acslam::experiment::parseSettings(
      YAML::Load("experiment:\n  guided_radius: 12\n  guided_ratio: 0.8\n  guided_max_distance: 64\n"), "m.yaml");
  for (const auto* r : {&g, &u}) {
    EXPECT_EQ(acslam::experiment::slamParams(*r, gm, {}).tracker.guided_radius, 12.0);
    EXPECT_EQ(acslam::experiment::slamParams(*r, gm, {}).tracker.guided_ratio, 0.8);
    EXPECT_EQ(acslam::experiment::slamParams(*r, gm, {}).tracker.guided_max_distance, 64);
  }
  // the loop closures' information scale per agent type
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.loop_information_scale, d.loop_information_scale);
  EXPECT_EQ(acslam::experiment::slamParams(u, d, {}).tracker.loop_information_scale, d.uav_loop_information_scale);
  const acslam::experiment::Settings li = acslam::experiment::parseSettings(
      YAML::Load("experiment:\n  loop_information_scale: 0.5\n  uav_loop_information_scale: 2\n"), "m.yaml");
  EXPECT_EQ(acslam::experiment::slamParams(g, li, {}).tracker.loop_information_scale, 0.5);
  EXPECT_EQ(acslam::experiment::slamParams(u, li, {}).tracker.loop_information_scale, 2.0);
  // the depth alignment: on for the ground robots and off for the UAVs by default, each key its
  // agents', the LOST frames and the loop closures together, with the camera's depth noise
  g.camera.depth_noise = 0.0012;
  EXPECT_TRUE(acslam::experiment::slamParams(g, d, {}).tracker.depth_icp);
  EXPECT_TRUE(acslam::experiment::slamParams(g, d, {}).tracker.loop_icp);
  EXPECT_FALSE(acslam::experiment::slamParams(u, d, {}).tracker.depth_icp);
  EXPECT_FALSE(acslam::experiment::slamParams(u, d, {}).tracker.loop_icp);
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.icp.depth_noise, 0.0012);
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.loop_icp_params.depth_noise, 0.0012);
  EXPECT_EQ(acslam::experiment::slamParams(g, d, {}).tracker.loop_icp_params.information_scale, 1.0);
  EXPECT_TRUE(acslam::experiment::slamParams(g, d, {}).tracker.loop_icp_verify);
  EXPECT_FALSE(acslam::experiment::slamParams(
                   g, acslam::experiment::parseSettings(YAML::Load("experiment:\n  loop_icp_verify: false\n"), "m.yaml"), {})
                   .tracker.loop_icp_verify);
  const acslam::experiment::Settings di = acslam::experiment::parseSettings(
      YAML::Load("experiment:\n  depth_icp: false\n  uav_depth_icp: true\n  loop_icp_information_scale: 4\n"), "m.yaml");
  EXPECT_FALSE(acslam::experiment::slamParams(g, di, {}).tracker.depth_icp);
  EXPECT_FALSE(acslam::experiment::slamParams(g, di, {}).tracker.loop_icp);
  EXPECT_TRUE(acslam::experiment::slamParams(u, di, {}).tracker.depth_icp);
  EXPECT_TRUE(acslam::experiment::slamParams(u, di, {}).tracker.loop_icp);
  EXPECT_EQ(acslam::experiment::slamParams(u, di, {}).tracker.loop_icp_params.information_scale, 4.0);
  EXPECT_EQ(errorOf([] { acslam::experiment::parseSettings(YAML::Load("experiment:\n  loop_icp_information_scale: 0\n"), "m.yaml"); }),
            "m.yaml: line 2: experiment.loop_icp_information_scale = '0': out of range [0.001, 1000]");
  EXPECT_EQ(errorOf([] { acslam::experiment::parseSettings(YAML::Load("experiment:\n  loop_information_scale: 0\n"), "m.yaml"); }),
            "m.yaml: line 2: experiment.loop_information_scale = '0': out of range [0.001, 1000]");
  EXPECT_EQ(errorOf([] { acslam::experiment::parseSettings(YAML::Load("experiment:\n  guided_max_distance: 64.5\n"), "m.yaml"); }),
            "m.yaml: line 2: experiment.guided_max_distance = '64.5': out of range [1, 256] (an integer)");
  EXPECT_NE(errorOf([] { acslam::experiment::parseSettings(YAML::Load("experiment:\n  min_inliers: 2\n"), "m.yaml"); })
                .find("experiment.min_inliers = '2'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { acslam::experiment::parseSettings(YAML::Load("experiment:\n  uav_hold_heading: sideways\n"), "m.yaml"); })
                .find("experiment.uav_hold_heading"),
            std::string::npos);
}

}  // namespace

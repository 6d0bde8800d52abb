// The SLAM benchmark's scripted 900 s tour of the house (`bench-slam`, seed 1): after it the
// merged map of the two ground robots and the UAV matches the ground truth (SSIM above 0.50,
// where an empty map scores 0.469; MSE below 0.8 of the empty map's), and every agent's final
// keyframe trajectory is within the 0.10 m ATE target (aligned, the TUM benchmark's ATE). Takes
// about 21 s, so the sanitized CI run leaves it out (scripts/acslam test --sanitize --quick).
#include <cstdio>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "test_helpers.h"

using namespace acslam_test;

TEST(SlamTour, MergedMapMatchesTheTruthAndTheAteTargetHolds) {
  const std::string out = makeTempDir();
  const auto r = runCommand(std::string(ACSLAM_SIM_CLI) + " bench-slam --world " + sourceDir() + "/worlds/house.yaml --route " +
                            sourceDir() + "/worlds/routes/house_tour.yaml --duration 900 --seed 1 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto at = r.out.rfind("BENCH ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const YAML::Node b = YAML::Load(r.out.substr(at + 6));
  // the map: seeds 1 - 7 gave SSIM 0.514 - 0.583 and MSE 0.155 - 0.172 at b4eecf0 (seed 1: 0.524, 0.163)
  const double ssim = b["merged_ssim"].as<double>(), empty_ssim = b["empty_map_ssim"].as<double>();
  EXPECT_GT(ssim, 0.50) << r.out;
  EXPECT_GT(ssim, empty_ssim + 0.03) << r.out;
  EXPECT_LT(b["merged_mse"].as<double>(), 0.8 * b["empty_map_mse"].as<double>()) << r.out;
  EXPECT_GT(b["merged_ncc"].as<double>(), 0.35) << r.out;
  EXPECT_GT(b["coverage_pct"].as<double>(), 85.0) << r.out;
  // the trajectories: with loop closures within the target, without them not (the comparison
  // bench slam exists for)
  ASSERT_EQ(b["ate_kf_aligned_rmse_m"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(b["ate_kf_aligned_rmse_m"][i].as<double>(), 0.10) << i << "\n" << r.out;
    EXPECT_LT(b["ate_kf_aligned_rmse_m"][i].as<double>(), b["ate_kf_aligned_rmse_no_lc_m"][i].as<double>()) << i;
    EXPECT_GT(b["loop_closures"][i].as<int>(), 0) << i;
  }
  // both tours completed: every waypoint reached
  for (const char* robot : {"robot_0", "robot_1"}) {
    const auto k = r.out.find(std::string(robot) + " tour: ");
    ASSERT_NE(k, std::string::npos) << robot;
    int reached = 0, total = -1;
    ASSERT_EQ(std::sscanf(r.out.c_str() + k, "%*s tour: %d of %d", &reached, &total), 2) << robot;
    EXPECT_EQ(reached, total) << robot;
  }
  std::ifstream image(out + "/merged_vs_truth.png");
  EXPECT_TRUE(image.good());
}

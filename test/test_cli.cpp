// The command-line tool: the frontier demo end to end, `plugins`, and bad input (one-line
// error, non-zero exit, never a crash).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "acslam/metrics/trajectory_error.h"

#include "test_helpers.h"

using namespace acslam_test;

namespace {

std::string cli() { return ACSLAM_CLI; }

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

std::string defaultConfig() { return sourceDir() + "/config/frontiers.yaml"; }

CommandResult frontiers(const std::string& args) { return runCommand(cli() + " frontiers " + args); }

}  // namespace

TEST(Cli, FrontierDemoOnTheRealHouse) {
  const std::string out = makeTempDir() + "/demo";
  const auto r = frontiers("--map " + houseMap() + " --config " + defaultConfig() + " --start 0 0 --radius 4 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "opencv")) << r.out;
  EXPECT_TRUE(has(r.out, "wavefront")) << r.out;
  EXPECT_TRUE(has(r.out, "frontiers: detected")) << r.out;
  const cv::Mat png = cv::imread(out + "/frontiers.png");
  EXPECT_FALSE(png.empty());
  EXPECT_TRUE(fileExists(out + "/frontiers.csv"));
  EXPECT_TRUE(fileExists(out + "/partial_map.yaml"));
}

TEST(Cli, FrontierDemoOnTheProjectMapWithDefaults) {
  const std::string out = makeTempDir();
  const auto r = frontiers("--map " + sourceDir() + "/maps/demo_house.yaml --config " + defaultConfig() + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "after filters")) << r.out;
}

TEST(Cli, UnknownDetectorListsDeclaredTypes) {
  const std::string dir = makeTempDir();
  writeFile(dir + "/c.yaml", "frontier_detectors: [d]\nd:\n  plugin: acslam::NoSuchDetector\n");
  const auto r = frontiers("--map " + houseMap() + " --config " + dir + "/c.yaml --out " + dir);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "acslam::NoSuchDetector")) << r.out;
  EXPECT_TRUE(has(r.out, "acslam::OpenCvFrontierDetector")) << r.out;
  EXPECT_TRUE(has(r.out, "acslam::WavefrontFrontierDetector")) << r.out;
  EXPECT_TRUE(has(r.out, dir + "/c.yaml:3")) << r.out;
  EXPECT_EQ(lines(r.out), 1u) << r.out;
}

TEST(Cli, BadInputsAreOneLineErrors) {
  const std::string dir = makeTempDir();
  writeFile(dir + "/syntax.yaml", "frontier_detectors: [d\nd: {plugin: acslam::OpenCvFrontierDetector}\n");
  writeFile(dir + "/garbage.png", "not an image at all");
  writeFile(dir + "/corrupt.yaml", "image: garbage.png\nresolution: 0.05\norigin: [0, 0, 0]\n");
  cv::imwrite(dir + "/ok.pgm", cv::Mat(20, 20, CV_8UC1, cv::Scalar(254)));
  writeFile(dir + "/res.yaml", "image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n");
  writeFile(dir + "/range.yaml", "frontier_detectors: [d]\nd: {plugin: acslam::OpenCvFrontierDetector, canny_low: 5000}\n");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--map " + dir + "/missing.yaml --config " + defaultConfig(), "missing.yaml"},
      {"--map " + dir + "/corrupt.yaml --config " + defaultConfig(), "garbage.png"},
      {"--map " + dir + "/res.yaml --config " + defaultConfig(), "resolution"},
      {"--map " + houseMap() + " --config " + dir + "/syntax.yaml", "syntax.yaml:"},
      {"--map " + houseMap() + " --config " + dir + "/range.yaml", "canny_low' = '5000' is out of range [0, 1000]"},
      {"--map " + houseMap() + " --config " + dir + "/nope.yaml", "nope.yaml"},
      {"--map " + houseMap() + " --config " + defaultConfig() + " --start 100 100", "outside the map"},
      {"--map " + houseMap() + " --config " + defaultConfig() + " --radius -2", "--radius"},
      {"--map " + houseMap() + " --config " + defaultConfig() + " --start 1 x", "'x' is not a number"},
      {"--map " + houseMap() + " --config " + defaultConfig() + " --bogus", "--bogus"},
  };
  for (const auto& c : cases) {
    const auto r = frontiers(c.args + " --out " + dir + "/out");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_TRUE(has(r.out, c.expect)) << c.args << "\n" << r.out;
    EXPECT_EQ(lines(r.out), 1u) << c.args << "\n" << r.out;
  }
}

TEST(Cli, StartInAWallIsRejected) {
  const std::string dir = makeTempDir();
  // a 10 x 10 map, all occupied except the centre
  cv::Mat img(10, 10, CV_8UC1, cv::Scalar(0));
  img.at<unsigned char>(5, 5) = 254;
  cv::imwrite(dir + "/w.pgm", img);
  writeFile(dir + "/w.yaml", "image: w.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const auto r = frontiers("--map " + dir + "/w.yaml --config " + defaultConfig() + " --start 0.15 0.15 --out " + dir);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "not in a free cell")) << r.out;
}

TEST(Cli, PluginsListsEveryPluginWithParameters) {
  const auto r = runCommand(cli() + " plugins");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* s : {"acslam::FrontierDetector", "acslam::OpenCvFrontierDetector", "acslam::WavefrontFrontierDetector",
                        "acslam::FrontierFilter", "acslam::MinSizeFilter", "acslam::PassThroughFilter", "canny_low",
                        "connectivity", "min_size", "[1, 1000000]", "one of {local, merged, iou}",
                        "acslam::PathPlanner"})
    EXPECT_TRUE(has(r.out, s)) << s << "\n" << r.out;
}

TEST(SimCli, OracleJsonPictureAndBadInput) {
  const std::string sim = ACSLAM_SIM_CLI;
  const std::string dir = makeTempDir();
  auto r = runCommand(sim + " oracle " + sourceDir() + "/worlds/two_rooms.yaml --spacing 0.5 --headings 8 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(lines(r.out), 1u) << r.out;
  for (const char* key : {"\"world\": \"two_rooms\"", "\"free_area_m2\": 29.360", "\"coverable_m2\": ", "\"viewpoints\": ",
                          "\"t_oracle_s\": ", "\"t_oracle90_s\": ", "\"t_lower_bound_s\": ", "{\"name\": \"robot_1\", \"stops\": ",
                          "\"wall_s\": "})
    EXPECT_TRUE(has(r.out, key)) << key << "\n" << r.out;
  EXPECT_FALSE(has(r.out, "uav_0")) << "the oracle team is the ground robots";
  EXPECT_FALSE(cv::imread(dir + "/oracle.png").empty());
  ASSERT_TRUE(fileExists(dir + "/oracle.json"));
  const std::string json = readFile(dir + "/oracle.json");
  EXPECT_TRUE(has(json, "\"viewpoint_poses\": [{\"x\": ")) << json;
  EXPECT_TRUE(has(json, "\"coverage\": [[0.000, ")) << json;
  const std::string world = sourceDir() + "/worlds/two_rooms.yaml";
  for (const std::string& args : {"oracle " + dir + "/none.yaml", "oracle " + world + " --spacing 0",
                                  "oracle " + world + " --spacing -1", "oracle " + world + " --headings 0",
                                  "oracle " + world + " --spacing", std::string("oracle"), "oracle " + world + " --colour red"}) {
    r = runCommand(sim + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_EQ(lines(r.out), 1u) << args << "\n" << r.out;
  }
  r = runCommand(sim + " oracle " + world + " --spacing 0");
  EXPECT_TRUE(has(r.out, "--spacing '0' must be > 0")) << r.out;
}

// bench-orb: one BENCH line whose counts are ordered (inliers <= correct <= matches) and fall
// with the size of the motion; the blur raises the matches of a 10 deg turn; the UAV's level fit
// errs less than its 6-dof fit; bad options exit 2.
TEST(SimCli, OrbRepeatabilityBenchmark) {
  const std::string sim = ACSLAM_SIM_CLI;
  const std::string house = sourceDir() + "/worlds/house.yaml";
  auto bench = [&](const std::string& blur) {
    const auto r = runCommand(sim + " bench-orb --world " + house + " --poses 6 --blur " + blur);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    const auto at = r.out.rfind("BENCH ");
    EXPECT_NE(at, std::string::npos) << r.out;
    return YAML::Load(at == std::string::npos ? "{}" : r.out.substr(at + 6));
  };
  const YAML::Node sharp = bench("0"), soft = bench("0.9");
  ASSERT_EQ(sharp["motions"].size(), 7u);
  ASSERT_EQ(soft["motions"].size(), 7u);
  for (const auto& m : soft["motions"]) {
    EXPECT_LE(m["inliers"].as<double>(), m["correct"].as<double>() + 1e-9);
    EXPECT_LE(m["correct"].as<double>(), m["matches"].as<double>() + 1e-9);
  }
  // turns of 5, 10, 30 deg: fewer matches as the turn grows
  EXPECT_GT(soft["motions"][2]["matches"].as<double>(), soft["motions"][3]["matches"].as<double>());
  EXPECT_GT(soft["motions"][3]["matches"].as<double>(), soft["motions"][6]["matches"].as<double>());
  EXPECT_GT(soft["motions"][3]["correct"].as<double>(), sharp["motions"][3]["correct"].as<double>());
  // guided by the true motion, the tracker's window, ratio and cap keep more correct matches
  // than the stricter ones before d138ccc, on every motion
  for (const auto& m : soft["motions"]) {
    EXPECT_LE(m["guided_correct"].as<double>(), m["guided_matches"].as<double>() + 1e-9);
    EXPECT_GT(m["guided_correct"].as<double>(), m["guided_before_correct"].as<double>());
  }
  // the UAV's camera: the level fit's pose error below the 6-dof RANSAC's on the straight moves
  // (forward 0.1 and 0.2 m), where the floor's depth noise tilts the 6-dof estimate
  const auto u = runCommand(sim + " bench-orb --world " + house + " --agent uav --poses 8");
  ASSERT_EQ(u.exit_code, 0) << u.out;
  const YAML::Node uav = YAML::Load(u.out.substr(u.out.rfind("BENCH ") + 6));
  EXPECT_EQ(uav["agent"].as<std::string>(), "uav");
  for (int k = 0; k < 2; ++k)
    EXPECT_LT(uav["motions"][k]["level_error_mm"].as<double>(), uav["motions"][k]["error_mm"].as<double>()) << k;
  for (const char* bad : {"--blur x", "--blur 7", "--features 3", "--nope 1", "--agent boat", "--agent"}) {
    const auto r = runCommand(sim + " bench-orb --world " + house + " " + std::string(bad));
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.out;
    EXPECT_EQ(lines(r.out), 1u) << bad << "\n" << r.out;
  }
}

// bench-slam, 30 s of the house tour: the BENCH line's per-agent fields, and the two CSVs it
// writes; the keyframe ATE recomputed from keyframes.csv equals the reported one.
TEST(SimCli, SlamBenchmarkWritesTrajectoriesAndTheKeyframeAte) {
  const std::string sim = ACSLAM_SIM_CLI;
  const std::string out = makeTempDir();
  const auto r = runCommand(sim + " bench-slam --world " + sourceDir() + "/worlds/house.yaml --route " + sourceDir() +
                            "/worlds/routes/house_tour.yaml --duration 30 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto at = r.out.rfind("BENCH ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const YAML::Node b = YAML::Load(r.out.substr(at + 6));
  for (const char* k : {"ate_rmse_m", "ate_rmse_no_lc_m", "ate_kf_rmse_m", "ate_kf_rmse_no_lc_m", "ate_aligned_rmse_m",
                        "ate_aligned_rmse_no_lc_m", "ate_kf_aligned_rmse_m", "ate_kf_aligned_rmse_no_lc_m", "loop_closures", "lost_events"})
    ASSERT_EQ(b[k].size(), 3u) << k;
  for (const char* k : {"rtf", "peak_rss_mb", "coverage_pct", "merged_ssim", "merged_mse", "empty_map_ssim"})
    EXPECT_GT(b[k].as<double>(), 0.0) << k;
  std::map<std::string, std::pair<double, int>> se;  // agent -> squared errors, keyframes
  std::map<std::string, std::pair<std::vector<acslam::Point2D>, std::vector<acslam::Point2D>>> kf_xy;  // estimate, truth
  std::ifstream kf(out + "/keyframes.csv");
  std::string line;
  std::getline(kf, line);
  EXPECT_EQ(line, "agent,t,x,y,yaw,true_x,true_y");
  while (std::getline(kf, line)) {
    std::stringstream ss(line);
    std::string agent, v;
    std::getline(ss, agent, ',');
    std::vector<double> x;
    while (std::getline(ss, v, ',')) x.push_back(std::stod(v));
    ASSERT_EQ(x.size(), 6u) << line;
    se[agent].first += (x[1] - x[4]) * (x[1] - x[4]) + (x[2] - x[5]) * (x[2] - x[5]);
    ++se[agent].second;
    kf_xy[agent].first.push_back({x[1], x[2]});
    kf_xy[agent].second.push_back({x[4], x[5]});
  }
  ASSERT_EQ(se.size(), 3u);
  const std::vector<std::string> agents = {"robot_0", "robot_1", "uav_0"};
  for (std::size_t i = 0; i < agents.size(); ++i) {
    ASSERT_GT(se[agents[i]].second, 5) << agents[i];
    EXPECT_NEAR(std::sqrt(se[agents[i]].first / se[agents[i]].second), b["ate_kf_rmse_m"][i].as<double>(), 2e-4) << agents[i];
    // the aligned (TUM) ATE of the same keyframes, from the CSV's rounded figures
    const double aligned = b["ate_kf_aligned_rmse_m"][i].as<double>();
    EXPECT_NEAR(acslam::alignedAte2D(kf_xy[agents[i]].first, kf_xy[agents[i]].second).rmse, aligned, 2e-4) << agents[i];
    EXPECT_LE(aligned, b["ate_kf_rmse_m"][i].as<double>() + 1e-6) << agents[i];
    EXPECT_LE(b["ate_aligned_rmse_m"][i].as<double>(), b["ate_rmse_m"][i].as<double>() + 1e-6) << agents[i];
  }
  std::ifstream tr(out + "/trajectories.csv");
  std::getline(tr, line);
  EXPECT_EQ(line, "agent,t,state,x,y,yaw,no_lc_state,no_lc_x,no_lc_y,no_lc_yaw,true_x,true_y,true_yaw,odom_x,odom_y,odom_yaw");
  long rows = 0;
  while (std::getline(tr, line)) ++rows;
  EXPECT_EQ(rows, 3 * 150);  // 5 Hz for 30 s, three agents
  // the edge calibration line after each agent's: every keyframe but the first has its tracking
  // or odometry edge, and the tracking edges' errors and claimed sigmas are positive numbers
  std::stringstream printed(r.out);
  long keyframes = -1;
  int calibrations = 0;
  while (std::getline(printed, line)) {
    const auto k = line.find(" keyframes, D-opt");
    if (k != std::string::npos) keyframes = std::stol(line.substr(line.rfind(", ", k) + 2));
    if (line.find("edge yaw vs truth") == std::string::npos) continue;
    ++calibrations;
    long tracking = 0, odometry = 0;
    double err = 0, sigma = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + line.find(" tracking "), " tracking %ld edges %lf deg, %lf deg", &tracking, &err, &sigma), 3) << line;
    if (line.find(" odometry ") != std::string::npos) {
      ASSERT_EQ(std::sscanf(line.c_str() + line.find(" odometry "), " odometry %ld", &odometry), 1) << line;
    }
    EXPECT_EQ(tracking + odometry, keyframes - 1) << line;
    EXPECT_GT(err, 0.0) << line;
    EXPECT_GT(sigma, 0.0) << line;
  }
  EXPECT_EQ(calibrations, 3) << r.out;
  // the merged map next to the ground truth: two panels of the same size (a 24 px title row, an
  // 8 px gap), each with free (white) and occupied (black) cells
  const cv::Mat both = cv::imread(out + "/merged_vs_truth.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(both.empty());
  ASSERT_EQ((both.cols - 8) % 2, 0);
  const int panel = (both.cols - 8) / 2;
  for (const cv::Mat& half : {both(cv::Rect(0, 24, panel, both.rows - 24)), both(cv::Rect(panel + 8, 24, panel, both.rows - 24))}) {
    EXPECT_GT(cv::countNonZero(half == 255), 1000);
    EXPECT_GT(cv::countNonZero(half == 0), 100);
  }
  // the plot of the same directory (scripts/slam_plot.py, which scripts/acslam bench slam runs):
  // three agents' columns; a CSV with a non-number is one line naming the file and the line
  const std::string plot = "/usr/bin/python3 " + sourceDir() + "/scripts/slam_plot.py ";
  const auto p = runCommand(plot + out);
  ASSERT_EQ(p.exit_code, 0) << p.out;
  const cv::Mat traj_png = cv::imread(out + "/trajectories.png");
  ASSERT_FALSE(traj_png.empty()) << p.out;
  EXPECT_GT(traj_png.cols, 3 * traj_png.rows / 2);  // three columns of 5.2 x 9 in
  {
    std::ifstream in(out + "/trajectories.csv");
    std::ofstream bad(out + "/bad.csv");
    std::string l;
    for (int k = 0; std::getline(in, l); ++k) bad << (k == 5 ? l.substr(0, l.find(',')) + ",oops" + l.substr(l.find(',', l.find(',') + 1)) : l) << "\n";
  }
  const std::string bad_dir = makeTempDir();
  std::filesystem::copy_file(out + "/bad.csv", bad_dir + "/trajectories.csv");
  std::filesystem::copy_file(out + "/keyframes.csv", bad_dir + "/keyframes.csv");
  const auto pb = runCommand(plot + bad_dir);
  EXPECT_EQ(pb.exit_code, 2) << pb.out;
  EXPECT_EQ(lines(pb.out), 1u) << pb.out;
  EXPECT_NE(pb.out.find("trajectories.csv: line 6"), std::string::npos) << pb.out;
  EXPECT_EQ(runCommand(plot + makeTempDir()).exit_code, 2);
  for (const char* bad : {"--odom-fusion-gate x", "--odom-fusion-gate -1", "--odom-fusion-gate", "--uav-inlier-threshold 0",
                          "--uav-inlier-threshold 2", "--uav-inlier-threshold", "--uav-heading sideways", "--inlier-threshold -0.1",
                          "--inlier-sigma-px 0", "--min-inliers 2", "--min-inliers 12.5", "--min-inliers",
                          "--reloc-min-inliers 1001", "--guided-radius 0.5", "--guided-ratio 1.5",
                          "--guided-max-distance 300", "--guided-max-distance 50.5", "--loop-information-scale 0",
                          "--uav-loop-information-scale 2000", "--loop-information-scale",
                          "--loop-icp-information-scale 0", "--loop-icp-information-scale"}) {
    const auto e = runCommand(sim + " bench-slam --world " + sourceDir() + "/worlds/house.yaml --duration 1 --out " + out +
                              " " + bad);
    EXPECT_EQ(e.exit_code, 2) << bad << "\n" << e.out;
    EXPECT_TRUE(has(e.out, std::string(bad).substr(0, std::string(bad).find(' ')))) << bad << "\n" << e.out;
    EXPECT_EQ(lines(e.out), 1u) << bad << "\n" << e.out;
  }
}

// scripts/slam_windows.py on a hand-made trajectories.csv: the SLAM overestimates a straight
// drive by 10 %, the odometry is exact; a window with a LOST frame is skipped.
TEST(SimCli, SlamWindowsScriptOnAKnownTrajectory) {
  const std::string dir = makeTempDir();
  {
    std::ofstream f(dir + "/trajectories.csv");
    f << "agent,t,state,x,y,yaw,no_lc_state,no_lc_x,no_lc_y,no_lc_yaw,true_x,true_y,true_yaw,odom_x,odom_y,odom_yaw\n";
    for (int k = 0; k <= 15; ++k) {
      const double x = 0.1 * k;
      // the state that counts is the twin's (no_lc_state); the other LOST frame must not matter
      f << "robot_0," << 0.2 * k << "," << (k == 3 ? "lost" : "ok") << ",0,0,0," << (k == 12 ? "lost" : "ok") << ","
        << 1.1 * x << ",0,0," << x << ",0,0," << x << ",0,0\n";
    }
  }
  const auto r = runCommand("/usr/bin/python3 " + sourceDir() + "/scripts/slam_windows.py " + dir + "/trajectories.csv");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // windows [0, 5] and [5, 10]; [10, 15] holds the LOST frame
  EXPECT_TRUE(has(r.out, "robot_0          2   0.0500    0.0000   0.0000    0.0000   0.500")) << r.out;
  const auto bad = runCommand("/usr/bin/python3 " + sourceDir() + "/scripts/slam_windows.py " + dir + "/missing.csv");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_TRUE(has(bad.out, "missing.csv")) << bad.out;
}

TEST(SimCli, WorldInfoAndBadInput) {
  const std::string sim = ACSLAM_SIM_CLI;
  auto r = runCommand(sim + " world-info " + sourceDir() + "/worlds/two_rooms.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "\"free_area_m2\": 29.360")) << r.out;
  EXPECT_TRUE(has(r.out, "\"bounds\": [")) << r.out;
  EXPECT_TRUE(has(r.out, "\"robots\": [{\"name\": \"robot_0\"")) << r.out;
  EXPECT_EQ(lines(r.out), 1u);
  const std::string dir = makeTempDir();
  writeFile(dir + "/w.yaml", "name: w\nboxes: [{name: block, center: [1, 1, 0.5], size: [1, 1, 1]}]\n"
                             "robots: [{name: r, pose: [1.2, 1.0, 0.0]}]\n");
  for (const std::string& args : {"world-info " + dir + "/w.yaml", "world-info " + dir + "/none.yaml",
                                  "run --world " + sourceDir() + "/worlds/two_rooms.yaml --duration -1",
                                  "run --world " + sourceDir() + "/worlds/two_rooms.yaml --seed 1.5"}) {
    r = runCommand(sim + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_EQ(lines(r.out), 1u) << args << "\n" << r.out;
  }
  r = runCommand(sim + " world-info " + dir + "/w.yaml");
  EXPECT_TRUE(has(r.out, "robots[0].pose")) << r.out;
  EXPECT_TRUE(has(r.out, "box 'block'")) << r.out;
  // the demo writes its pictures
  r = runCommand(sim + " run --world " + sourceDir() + "/worlds/two_rooms.yaml --duration 5 --out " + dir + "/demo");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* f : {"top_view.png", "robot_0_depth.png", "robot_0_intensity.png", "uav_0_depth.png", "trajectories.csv"})
    EXPECT_TRUE(fileExists(dir + "/demo/" + f)) << f;
}

TEST(ExperimentCli, ShortRunWritesTheSummaryAndBadInputIsRejected) {
  const std::string exp = ACSLAM_EXPERIMENT_CLI;
  const std::string dir = makeTempDir();
  const std::string world = sourceDir() + "/worlds/two_rooms.yaml";
  auto r = runCommand(exp + " --world " + world + " --duration 20 --seed 3 --out " + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "t = 20 / 20 s, coverage")) << r.out;
  for (const char* f : {"summary.json", "timeseries.csv", "map.png"}) EXPECT_TRUE(fileExists(dir + "/run/" + f)) << f;
  std::ifstream js(dir + "/run/summary.json");
  const std::string summary((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"world\": \"two_rooms\"", "\"method\": \"ours\"", "\"seed\": 3", "\"duration_s\": 20.0000",
                          "\"wall_s\"", "\"rtf\"", "\"coverage_pct\"", "\"coverage_ground_pct\"", "\"iou_area_m2\"",
                          "\"frontiers_detected_total\"", "\"frontiers_after_filter_total\"", "\"relocalizations\": {",
                          "\"lost_events\": {", "\"dopt_final\": {", "\"ate_rmse_m\": {", "\"map_quality\": {\"mse\""})
    EXPECT_TRUE(has(summary, key)) << key << "\n" << summary;
  // bad input: one line naming what is wrong, exit 2, and the finished run's files are kept
  writeFile(dir + "/bad_key.yaml", "frontier_detectors: [o]\ngoal_allocators: [g]\npath_planners: [p]\n"
                                   "o: {plugin: acslam::OpenCvFrontierDetector}\ng: {plugin: acslam::GreedyAllocator}\n"
                                   "p: {plugin: acslam::OmplPlanner}\nexecutor: {goal_timeot: 5}\n");
  writeFile(dir + "/bad_range.yaml", "frontier_detectors: [o]\ngoal_allocators: [g]\npath_planners: [p]\n"
                                     "o: {plugin: acslam::OpenCvFrontierDetector}\ng: {plugin: acslam::GreedyAllocator}\n"
                                     "p: {plugin: acslam::OmplPlanner}\nexecutor: {max_speed: 3}\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--world " + world + " --method nosuch --out " + dir + "/run", "presets: dcm, mexp, ours"},
      {"--world " + world + " --method " + dir + "/bad_key.yaml --out " + dir + "/run", "executor.goal_timeot"},
      {"--world " + world + " --method " + dir + "/bad_range.yaml --out " + dir + "/run", "executor.max_speed = '3'"},
      {"--world " + dir + "/none.yaml --out " + dir + "/run", "none.yaml"},
      {"--world " + world + " --duration 0", "--duration"},
      {"--world " + world + " --seed -2", "--seed"}};
  for (const auto& [args, needle] : cases) {
    r = runCommand(exp + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_TRUE(has(r.out, needle)) << needle << "\n" << r.out;
  }
  EXPECT_TRUE(fileExists(dir + "/run/summary.json"));
  // the figure of runs, and its errors
  const std::string plot = sourceDir() + "/scripts/plot_runs.py";
  r = runCommand(plot + " " + dir + "/run " + dir + "/run --out " + dir + "/figure.png");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fileExists(dir + "/figure.png"));
  r = runCommand(plot + " " + dir + "/nosuch --out " + dir + "/figure2.png");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "nosuch: missing timeseries.csv")) << r.out;
  EXPECT_FALSE(fileExists(dir + "/figure2.png"));
}

namespace {

// A run's summary.json without its wall-clock lines (and the lines with any of `also`).
std::string summaryWithoutWall(const std::string& run, const std::vector<std::string>& also = {}) {
  std::istringstream in(readFile(run + "/summary.json"));
  std::string line, kept;
  while (std::getline(in, line)) {
    bool skip = false;
    for (const char* k : {"\"wall_s\"", "\"rtf\"", "\"decision_cycle_ms", "\"wall_breakdown_s\"", "\"peak_rss_mb\""})
      skip = skip || has(line, k);
    for (const std::string& k : also) skip = skip || has(line, k);
    if (!skip) kept += line + "\n";
  }
  return kept;
}

// A run's timeseries.csv without its wall_s column (the second).
std::string seriesWithoutWall(const std::string& run) {
  std::istringstream in(readFile(run + "/timeseries.csv"));
  std::string line, kept;
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    kept += line.substr(0, a) + line.substr(b) + "\n";
  }
  return kept;
}

}  // namespace

// Same world, method and seed: byte-identical results apart from the wall-clock fields; another
// seed: different results (so the comparison can tell).
TEST(ExperimentCli, SameSeedGivesByteIdenticalResults) {
  const std::string exp = ACSLAM_EXPERIMENT_CLI;
  const std::string dir = makeTempDir();
  auto run = [&](const std::string& world, const std::string& method, int seed, const std::string& out) {
    const auto r = runCommand(exp + " --world " + sourceDir() + "/worlds/" + world + ".yaml --method " + method +
                              " --duration 40 --seed " + std::to_string(seed) + " --out " + dir + "/" + out);
    EXPECT_EQ(r.exit_code, 0) << r.out;
  };
  auto summary = [&](const std::string& out) { return summaryWithoutWall(dir + "/" + out); };
  auto series = [&](const std::string& out) { return seriesWithoutWall(dir + "/" + out); };
  for (const auto& [world, method] : std::vector<std::pair<std::string, std::string>>{{"two_rooms", "ours"}, {"house", "mexp"}}) {
    run(world, method, 5, world + "_a");
    run(world, method, 5, world + "_b");
    run(world, method, 6, world + "_c");
    const std::string a = summary(world + "_a");
    ASSERT_TRUE(has(a, "\"coverage_pct\"")) << a;
    EXPECT_EQ(a, summary(world + "_b")) << world;
    EXPECT_EQ(series(world + "_a"), series(world + "_b")) << world;
    EXPECT_EQ(readFile(dir + "/" + world + "_a/goals.csv"), readFile(dir + "/" + world + "_b/goals.csv")) << world;
    EXPECT_EQ(readFile(dir + "/" + world + "_a/merged_map.pgm"), readFile(dir + "/" + world + "_b/merged_map.pgm")) << world;
    EXPECT_NE(series(world + "_a"), series(world + "_c")) << world << ": the seed changes nothing";
  }
}

namespace {

// timeseries.csv as columns by name
std::map<std::string, std::vector<std::string>> readCsv(const std::string& path) {
  std::istringstream in(readFile(path));
  std::string line;
  std::vector<std::string> names;
  std::map<std::string, std::vector<std::string>> cols;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  if (std::getline(in, line)) names = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    for (std::size_t k = 0; k < names.size() && k < f.size(); ++k) cols[names[k]].push_back(f[k]);
  }
  return cols;
}

}  // namespace

// Each injected fault is survived: the run ends normally and the counters show the fault.
TEST(ExperimentCli, InjectedFaultsAreSurvived) {
  const std::string exp = ACSLAM_EXPERIMENT_CLI;
  const std::string dir = makeTempDir();
  const std::string world = sourceDir() + "/worlds/two_rooms.yaml";
  auto run = [&](const std::string& name, const std::string& faults) {
    writeFile(dir + "/" + name + ".yaml", "faults:\n  - " + faults + "\n");
    const auto r = runCommand(exp + " --world " + world + " --duration 90 --seed 2 --faults " + dir + "/" + name +
                              ".yaml --out " + dir + "/" + name);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return readCsv(dir + "/" + name + "/timeseries.csv");
  };
  auto num = [](const std::string& s) { return std::stod(s); };
  // camera blackout of robot_0 for 45 - 55 s (after its first goals, so that it has saved goals
  // to re-localize to): LOST inside the window, a re-localization, tracking again after
  auto ts = run("blackout", "{type: camera_blackout, agent: robot_0, start: 45, duration: 10}");
  ASSERT_GT(ts["t"].size(), 12u);
  std::size_t in_window = 0, at_start = 0, ok_after = 0;
  for (std::size_t k = 0; k < ts["t"].size(); ++k) {
    const double t = num(ts["t"][k]);
    if (t == 45.0) at_start = k;
    if (t > 45.0 && t < 55.0) {
      ++in_window;
      EXPECT_EQ(ts["robot_0_slam"][k], "lost") << "t = " << t;
    }
    if (t > 55.0 && ts["robot_0_slam"][k] == "ok") ++ok_after;
  }
  EXPECT_GT(in_window, 0u);
  EXPECT_GT(ok_after, 0u) << "SLAM never tracked again after the blackout";
  ASSERT_GT(at_start, 0u);
  const std::size_t later = std::min(at_start + 5, ts["t"].size() - 1);  // 25 s on
  EXPECT_GT(num(ts["robot_0_lost_events"][later]), num(ts["robot_0_lost_events"][at_start]));
  EXPECT_GT(num(ts["robot_0_relocalizations"][later]), num(ts["robot_0_relocalizations"][at_start]));
  const std::string s = readFile(dir + "/blackout/summary.json");
  EXPECT_TRUE(has(s, "\"faults\": [{\"type\": \"camera_blackout\", \"agent\": \"robot_0\"")) << s;

  // robot_1 stops responding at 10 s: it stays put, its goals fail, robot_0 explores on
  ts = run("unresponsive", "{type: unresponsive, agent: robot_1, start: 10, duration: 1000}");
  const YAML::Node u = YAML::LoadFile(dir + "/unresponsive/summary.json");
  EXPECT_GT(num(ts["coverage_ground_pct"].back()), 90.0);
  EXPECT_GE(u["goals_failed"]["robot_1"].as<int>(), 1);
  EXPECT_LT(u["distance_m"]["robot_1"].as<double>(), 0.6);
  EXPECT_GT(u["distance_m"]["robot_0"].as<double>(), 10.0);

  // wheel slip on robot_0 for 5 - 25 s: the SLAM keeps the trajectory bounded, exploration goes on
  ts = run("slip", "{type: wheel_slip, agent: robot_0, start: 5, duration: 20, slip: 0.5}");
  EXPECT_GT(num(ts["coverage_ground_pct"].back()), 90.0);
  EXPECT_LT(YAML::LoadFile(dir + "/slip/summary.json")["ate_rmse_m"]["robot_0"].as<double>(), 0.3);
  // a bad faults file is an error before the run: exit 2, the key named
  writeFile(dir + "/bad.yaml", "faults:\n  - {type: unresponsive, agent: robot_9, start: 1, duration: 1}\n");
  const auto r = runCommand(exp + " --world " + world + " --duration 5 --faults " + dir + "/bad.yaml --out " + dir + "/bad");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "faults[0].agent' = 'robot_9'")) << r.out;
}

// The paper's offline drone map (experiment.uav_offline, the default): the UAV flies its
// lawnmower once before the ground robots start. The ground robots never read the UAV's map, so
// their run is the one they have with the UAV flying along (uav_offline: false), to the byte;
// only the team's coverage (the UAV's map is there from the start) and the UAV's own figures
// differ. A fault on the surveyed UAV is rejected.
TEST(ExperimentCli, OfflineUavSurveyLeavesTheGroundRunUnchanged) {
  const std::string exp = ACSLAM_EXPERIMENT_CLI;
  const std::string dir = makeTempDir();
  const std::string world = sourceDir() + "/worlds/two_rooms.yaml";
  std::string preset = readFile(sourceDir() + "/config/methods/ours.yaml");
  const auto at = preset.find("\nexperiment:\n");
  ASSERT_NE(at, std::string::npos);
  preset.insert(at + 13, "  uav_offline: false\n");
  writeFile(dir + "/online.yaml", preset);
  auto r = runCommand(exp + " --world " + world + " --duration 40 --seed 4 --out " + dir + "/offline");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "UAV survey done: ")) << r.out;
  r = runCommand(exp + " --world " + world + " --method " + dir + "/online.yaml --duration 40 --seed 4 --out " + dir + "/online");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(has(r.out, "UAV survey")) << r.out;
  EXPECT_EQ(readFile(dir + "/offline/goals.csv"), readFile(dir + "/online/goals.csv"));
  auto off = readCsv(dir + "/offline/timeseries.csv"), on = readCsv(dir + "/online/timeseries.csv");
  ASSERT_EQ(off["t"].size(), on["t"].size());
  ASSERT_GT(off["t"].size(), 5u);
  for (const auto& [name, column] : off) {
    if (name == "wall_s" || name == "coverage_pct") continue;
    EXPECT_EQ(column, on[name]) << name;
  }
  // at t = 0 only the surveyed UAV has a map
  EXPECT_GT(std::stod(off["coverage_pct"][0]), 50.0);
  EXPECT_EQ(std::stod(on["coverage_pct"][0]), 0.0);
  const YAML::Node so = YAML::LoadFile(dir + "/offline/summary.json"), sn = YAML::LoadFile(dir + "/online/summary.json");
  EXPECT_GT(so["uav_survey_s"].as<double>(), 10.0);
  EXPECT_EQ(sn["uav_survey_s"].as<double>(), 0.0);
  EXPECT_GT(so["wall_breakdown_s"]["uav_survey"].as<double>(), 0.0);
  EXPECT_LT(so["wall_breakdown_s"]["uav_survey"].as<double>(), so["wall_s"].as<double>());
  EXPECT_EQ(sn["wall_breakdown_s"]["uav_survey"].as<double>(), 0.0);
  // the UAV flew the whole pattern in the survey (1 m/s), then hovered
  EXPECT_GT(so["distance_m"]["uav_0"].as<double>(), 0.8 * so["uav_survey_s"].as<double>());
  EXPECT_LT(so["distance_m"]["uav_0"].as<double>(), 1.2 * so["uav_survey_s"].as<double>());
  EXPECT_GT(so["ate_rmse_m"]["uav_0"].as<double>(), 0.0);
  EXPECT_LT(so["ate_rmse_m"]["uav_0"].as<double>(), 0.5);
  EXPECT_GE(so["coverage_pct"].as<double>(), so["coverage_ground_pct"].as<double>());
  // a fault on the surveyed UAV: exit 2 before the run, naming the fault and the switch
  writeFile(dir + "/uav_fault.yaml", "faults:\n  - {type: camera_blackout, agent: uav_0, start: 5, duration: 5}\n");
  r = runCommand(exp + " --world " + world + " --duration 10 --faults " + dir + "/uav_fault.yaml --out " + dir + "/fault");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "fault camera_blackout on uav_0")) << r.out;
  EXPECT_TRUE(has(r.out, "uav_offline: false")) << r.out;
  r = runCommand(exp + " --world " + world + " --method " + dir + "/online.yaml --duration 10 --faults " + dir +
                 "/uav_fault.yaml --out " + dir + "/fault_online");
  EXPECT_EQ(r.exit_code, 0) << r.out;
}

// --uav-survey-dir: the first run flies the UAV's survey and keeps it, the next of the same
// world, seed and survey settings reads it (another method too), and every result is the same
// as a run that flies its own; other survey settings or another seed fly again; a damaged
// survey file is an error naming it.
TEST(ExperimentCli, SharedUavSurveyGivesTheSameRun) {
  const std::string exp = ACSLAM_EXPERIMENT_CLI;
  const std::string dir = makeTempDir();
  const std::string world = sourceDir() + "/worlds/two_rooms.yaml", surveys = dir + "/surveys";
  auto run = [&](const std::string& method, int seed, const std::string& out, bool shared) {
    return runCommand(exp + " --world " + world + " --method " + method + " --duration 30 --seed " + std::to_string(seed) +
                      " --out " + dir + "/" + out + (shared ? " --uav-survey-dir " + surveys : std::string()));
  };
  auto files = [&]() {
    std::vector<std::string> f;
    for (const auto& e : std::filesystem::directory_iterator(surveys))
      if (e.path().extension() == ".bin") f.push_back(e.path().string());
    return f;
  };
  // (the reuse flag differs by design)
  auto summary = [&](const std::string& out) { return summaryWithoutWall(dir + "/" + out, {"\"uav_survey_reused\""}); };
  auto series = [&](const std::string& out) { return seriesWithoutWall(dir + "/" + out); };
  auto same = [&](const std::string& a, const std::string& b) {
    EXPECT_EQ(summary(a), summary(b)) << a << " / " << b;
    EXPECT_EQ(series(a), series(b)) << a << " / " << b;
    EXPECT_EQ(readFile(dir + "/" + a + "/goals.csv"), readFile(dir + "/" + b + "/goals.csv")) << a << " / " << b;
    EXPECT_EQ(readFile(dir + "/" + a + "/merged_map.pgm"), readFile(dir + "/" + b + "/merged_map.pgm")) << a << " / " << b;
  };
  auto reused = [&](const std::string& out) { return YAML::LoadFile(dir + "/" + out + "/summary.json")["uav_survey_reused"].as<bool>(); };

  auto r = run("ours", 3, "own", false);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = run("ours", 3, "first", true);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "UAV survey done: ")) << r.out;
  EXPECT_TRUE(has(r.out, ", kept in " + surveys + "/uav_survey_")) << r.out;
  ASSERT_EQ(files().size(), 1u);
  r = run("ours", 3, "second", true);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "UAV survey (the paper's offline drone map): read from " + files()[0])) << r.out;
  EXPECT_FALSE(has(r.out, "UAV survey done")) << r.out;
  EXPECT_FALSE(reused("own"));
  EXPECT_FALSE(reused("first"));
  EXPECT_TRUE(reused("second"));
  same("own", "first");
  same("own", "second");
  // another method reads it: its run equals its own-survey run
  ASSERT_EQ(run("dcm", 3, "dcm_own", false).exit_code, 0);
  ASSERT_EQ(run("dcm", 3, "dcm_shared", true).exit_code, 0);
  EXPECT_TRUE(reused("dcm_shared"));
  same("dcm_own", "dcm_shared");
  EXPECT_EQ(files().size(), 1u);
  // another seed, or a survey setting changed: a survey of its own
  ASSERT_EQ(run("ours", 4, "seed4", true).exit_code, 0);
  EXPECT_FALSE(reused("seed4"));
  EXPECT_EQ(files().size(), 2u);
  std::string preset = readFile(sourceDir() + "/config/methods/ours.yaml");
  const auto at = preset.find("\nexperiment:\n");
  ASSERT_NE(at, std::string::npos);
  preset.insert(at + 13, "  uav_speed: 1.5\n");
  writeFile(dir + "/speed.yaml", preset);
  ASSERT_EQ(run(dir + "/speed.yaml", 3, "speed", true).exit_code, 0);
  EXPECT_FALSE(reused("speed"));
  EXPECT_EQ(files().size(), 3u);
  // a damaged survey file (cut short, one byte changed, not one at all): exit 1 naming it,
  // earlier runs kept
  const std::vector<std::string> all = files();
  std::vector<std::string> original;
  for (const std::string& f : all) original.push_back(readFile(f));
  for (int damage = 0; damage < 3; ++damage) {
    for (std::size_t k = 0; k < all.size(); ++k) {
      std::string bytes = original[k];
      if (damage == 0) bytes = bytes.substr(0, bytes.size() / 2);
      if (damage == 1) bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
      if (damage == 2) bytes = "not a survey\n";
      writeFile(all[k], bytes);
    }
    r = run("ours", 3, "damaged", true);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_TRUE(has(r.out, surveys + "/uav_survey_")) << r.out;
    EXPECT_TRUE(has(r.out, ": not a complete acslam UAV survey file (")) << r.out;
    EXPECT_TRUE(has(r.out, "delete it and the next run flies the survey again")) << r.out;
    EXPECT_FALSE(fileExists(dir + "/damaged/summary.json"));
  }
  EXPECT_TRUE(fileExists(dir + "/first/summary.json"));
  EXPECT_TRUE(fileExists(dir + "/second/summary.json"));
}

// Results are never lost: an output folder that cannot be created or a disk without room is a
// clear error before the run starts, and the files of an earlier run stay as they were.
TEST(ExperimentCli, UnwritableOutputOrFullDiskFailsBeforeTheRun) {
  const std::string exp = ACSLAM_EXPERIMENT_CLI;
  const std::string dir = makeTempDir();
  const std::string world = " --world " + sourceDir() + "/worlds/two_rooms.yaml --duration 30";
  writeFile(dir + "/file", "x");
  auto r = runCommand(exp + world + " --out " + dir + "/file/run");  // a path through a regular file
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "--out: cannot create directory '" + dir + "/file/")) << r.out;
  EXPECT_FALSE(has(r.out, "t = 30 / 30 s")) << "the run started";
  r = runCommand(exp + world + " --out " + dir + "/run");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string before = readFile(dir + "/run/summary.json");
  r = runCommand("ACSLAM_MIN_FREE_MB=1000000000 " + exp + world + " --seed 9 --out " + dir + "/run");
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "KiB free on the file system of '" + dir + "/run'")) << r.out;
  EXPECT_FALSE(has(r.out, "t = 30 / 30 s")) << "the run started";
  EXPECT_EQ(readFile(dir + "/run/summary.json"), before);
  r = runCommand("ACSLAM_MIN_FREE_MB=lots " + exp + world + " --out " + dir + "/run");
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "ACSLAM_MIN_FREE_MB = 'lots': not a whole number of MB")) << r.out;
  EXPECT_EQ(readFile(dir + "/run/summary.json"), before);
}

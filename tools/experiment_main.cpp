// acslam_experiment: runs one experiment (world, method preset, seed, duration) headless and
// writes timeseries.csv, map.png and summary.json into --out. Exit 2 for bad input
// (arguments, preset, world), 1 for anything else. Needs the package environment (pluginlib),
// no ROS master; experiment.launch runs the same through the experiment node.
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "acslam/errors.h"
#include "acslam/memory_tuning.h"
#include "acslam/ros/experiment_launcher.h"
#include "acslam/sim/world.h"

namespace {

struct UsageError : acslam::Error {
  using acslam::Error::Error;
};

const char* kUsage =
    "usage: acslam_experiment --world W.yaml [--method NAME|FILE] [--seed N] [--duration S] [--out DIR] [--no-images]\n"
    "                         [--faults FAULTS.yaml] [--uav-survey-dir DIR] [--bench]\n"
    "  method: a preset of config/methods (ours, mexp, dcm) or a YAML file (default ours)\n"
    "  --faults: inject faults (camera_blackout, wheel_slip, unresponsive) into the simulator\n"
    "  --uav-survey-dir: read the UAVs' offline survey from DIR when a run of the same world, seed, UAV settings\n"
    "    and build flew it, else fly it and keep it there (the methods of a campaign share their surveys)\n"
    "  --bench: end with a line BENCH {json} (rtf, coverage, decision cycle per stage, peak RSS)\n";

bool g_bench = false;

double number(const std::string& flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size() && std::isfinite(d)) return d;
  } catch (const std::exception&) {
  }
  throw UsageError(flag + " '" + v + "' is not a number");
}

acslam::ExperimentRequest parse(const std::vector<std::string>& a) {
  acslam::ExperimentRequest r;
  r.method = "ours";
  r.out = "results/run";
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--bench") {
      g_bench = true;
      continue;
    }
    if (a[i] == "--no-images") {
      r.images = false;
      continue;
    }
    if (a[i] == "-h" || a[i] == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= a.size()) throw UsageError(a[i] + " needs a value");
    const std::string& v = a[++i];
    if (a[i - 1] == "--world") r.world = v;
    else if (a[i - 1] == "--method") r.method = v;
    else if (a[i - 1] == "--out") r.out = v;
    else if (a[i - 1] == "--faults") r.faults = v;
    else if (a[i - 1] == "--uav-survey-dir") r.uav_survey_dir = v;
    else if (a[i - 1] == "--duration") {
      r.duration = number("--duration", v);
      if (!(r.duration > 0)) throw UsageError("--duration '" + v + "' must be > 0");
    } else if (a[i - 1] == "--seed") {
      const double s = number("--seed", v);
      if (s < 0 || s != std::floor(s) || s > 4294967295.0) throw UsageError("--seed '" + v + "' must be an integer in [0, 4294967295]");
      r.seed = static_cast<uint64_t>(s);
    } else {
      throw UsageError("unknown option '" + a[i - 1] + "'");
    }
  }
  if (r.world.empty()) throw UsageError("--world WORLD.yaml is required");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  acslam::keepFreedMemory();
  cv::setNumThreads(0);
  try {
    const auto rq = parse(std::vector<std::string>(argv + 1, argv + argc));
    const auto s = acslam::runExperiment(rq, std::cerr);
    std::cout << "coverage " << s.coverage_pct << " % (ground robots " << s.coverage_ground_pct << " %), rtf " << s.rtf
              << ", summary: " << rq.out << "/summary.json" << std::endl;
    if (g_bench) std::cout << "BENCH " << s.benchJson() << std::endl;
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "acslam_experiment: error: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const acslam::ConfigError& e) {
    std::cerr << "acslam_experiment: error: " << e.what() << std::endl;
    return 2;
  } catch (const acslam::WorldError& e) {
    std::cerr << "acslam_experiment: error: " << e.what() << std::endl;
    return 2;
  } catch (const acslam::MapError& e) {
    std::cerr << "acslam_experiment: error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "acslam_experiment: error: " << e.what() << std::endl;
    return 1;
  }
}

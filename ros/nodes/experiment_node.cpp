// experiment node: runs one experiment (the same code as acslam_experiment) from private
// parameters, the node experiment.launch starts. Parameters: ~world, ~method (preset name or
// YAML file), ~seed, ~duration (s of sim time), ~out, ~visualize, ~viz_rate. With visualize it
// publishes the run for rviz and rosbag (ExperimentVisualizer: /clock, tf, maps, trajectories,
// frontiers, goals, plans, pose graphs) at most ~viz_rate times per simulated second (default
// 1 Hz); it only reads, so the results are the same as without. The run is lockstep and faster
// than real time; ROS time is not used (stamps are the simulated time). At the end it publishes
// ~summary (std_msgs/String, latched): the summary.json text, or {"error": "..."} on failure.
// Exit code 0 on success, 2 for bad input, 1 otherwise; roslaunch ends with it
// (required="true"). With ~wait_for_recorder_s > 0 (the launch file's record:=true) and
// ~visualize, the folder of ~bag is created and the run starts once /clock and /tf have a subscriber (at most that many seconds of
// wall time, then a warning), so that rosbag records them from the start. With ~linger it keeps running after the end until shut down, so that a
// rostest can read ~summary and the latched topics.
#include <iomanip>
#include <iostream>

#include <memory>

#include <std_msgs/String.h>
#include <opencv2/core.hpp>
#include <ros/ros.h>

#include "acslam/errors.h"
#include "acslam/fs_utils.h"
#include "acslam/memory_tuning.h"
#include "acslam/report.h"
#include "acslam/ros/experiment_launcher.h"
#include "acslam/ros/experiment_visualizer.h"
#include "acslam/sim/world.h"

namespace {
int run(ros::NodeHandle& pnh, ros::Publisher& summary);
}

int main(int argc, char** argv) {
  acslam::keepFreedMemory();
  ros::init(argc, argv, "experiment");
  ros::NodeHandle pnh("~");
  ros::Publisher summary = pnh.advertise<std_msgs::String>("summary", 1, true);
  const int code = run(pnh, summary);
  bool linger = false;
  pnh.param("linger", linger, false);
  if (linger) {
    std::cerr << "experiment: finished (exit code " << code << "); lingering until shutdown (~linger)" << std::endl;
    ros::spin();
  }
  return code;
}

namespace {
void publishError(ros::Publisher& summary, const std::string& what) {
  std_msgs::String m;
  m.data = "{\"error\": \"" + acslam::jsonEscape(what) + "\"}";
  summary.publish(m);
}

int run(ros::NodeHandle& pnh, ros::Publisher& summary) {
  cv::setNumThreads(0);
  acslam::ExperimentRequest rq;
  int seed = 1;
  bool visualize = false;
  pnh.param<std::string>("world", rq.world, "");
  pnh.param<std::string>("method", rq.method, "ours");
  pnh.param("seed", seed, 1);
  pnh.param("duration", rq.duration, 900.0);
  pnh.param<std::string>("out", rq.out, "results/run");
  pnh.param("visualize", visualize, false);
  auto fail = [&](const std::string& key, const std::string& msg) {
    std::cerr << "experiment: error: ~" << key << ": " << msg << std::endl;
    publishError(summary, "~" + key + ": " + msg);
    return 2;
  };
  if (rq.world.empty()) return fail("world", "is required (a world YAML)");
  if (seed < 0) return fail("seed", "'" + std::to_string(seed) + "' must be >= 0");
  if (!(rq.duration > 0)) return fail("duration", "'" + std::to_string(rq.duration) + "' must be > 0");
  rq.seed = static_cast<uint64_t>(seed);
  double viz_rate = 1.0;
  pnh.param("viz_rate", viz_rate, 1.0);
  if (!(viz_rate > 0)) return fail("viz_rate", "'" + std::to_string(viz_rate) + "' must be > 0 (Hz of simulated time)");
  double wait_s = 0.0;
  pnh.param("wait_for_recorder_s", wait_s, 0.0);
  if (!(wait_s >= 0)) return fail("wait_for_recorder_s", "'" + std::to_string(wait_s) + "' must be >= 0 (s of wall time)");
  std::unique_ptr<acslam::ExperimentVisualizer> viz;
  if (visualize) {
    viz = std::make_unique<acslam::ExperimentVisualizer>(pnh, viz_rate);
    // rosbag record opens its bag as soon as it has a valid time: the bag's folder (usually ~out,
    // which the run creates only when it starts) must exist before that
    std::string bag;
    pnh.param<std::string>("bag", bag, "");
    if (wait_s > 0 && bag.find('/') != std::string::npos) {
      try {
        acslam::makeDirectories(bag.substr(0, bag.rfind('/')), "~bag");
      } catch (const std::exception& e) {
        return fail("bag", e.what());
      }
    }
    if (wait_s > 0 && !viz->waitForSubscribers(wait_s))
      std::cerr << "experiment: warning: /clock and /tf have no subscriber after " << wait_s
                << " s (~wait_for_recorder_s); a bag may miss the start of the run" << std::endl;
    rq.on_cycle = [v = viz.get()](double t, const acslam::Executor& e,
                                  const std::vector<acslam::experiment::AgentSlamView>& s) { v->onCycle(t, e, s); };
  }
  const int code = [&] {
    try {
      const auto s = acslam::runExperiment(rq, std::cerr);
      std::cout << "coverage " << s.coverage_pct << " % (ground robots " << s.coverage_ground_pct << " %), rtf " << s.rtf
                << ", summary: " << rq.out << "/summary.json" << std::endl;
      if (viz)
        std::cerr << "experiment: visualisation: " << viz->updates() << " updates (every " << std::setprecision(3)
                  << viz->period() << " s of sim time), " << viz->wallSeconds() << " s wall" << std::endl;
      std_msgs::String m;
      m.data = s.toJson();
      summary.publish(m);
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "experiment: error: " << e.what() << std::endl;
      publishError(summary, e.what());
      // bad input (preset, world, map) is exit 2, anything else 1
      const bool bad_input = dynamic_cast<const acslam::ConfigError*>(&e) || dynamic_cast<const acslam::WorldError*>(&e) ||
                             dynamic_cast<const acslam::MapError*>(&e);
      return bad_input ? 2 : 1;
    }
  }();
  // ~hold_s: keep the latched topics up a little after the end (the visualiser lives until this
  // function returns), so that a recorder that finds topics by polling the master (rosbag record
  // --regex) has every one of them
  double hold = 0.0;
  pnh.param("hold_s", hold, 0.0);
  if (hold > 0.0 && ros::ok()) ros::WallDuration(hold).sleep();
  return code;
}
}  // namespace

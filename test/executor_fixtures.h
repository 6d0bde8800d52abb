// Fixtures of the executor tests (test_executor, test_distributed_core): the ours preset built
// directly, a two-rooms ground truth and a kinematic stand-in for the simulator (FakeTeam):
// robots move exactly as commanded and map what a 360-degree 3 m sensor sees (revealFrom).
#pragma once

#include <cmath>
#include <memory>

#include "acslam/exploration/executor.h"
#include "acslam/map_tools.h"
#include "acslam/plugins/allocators.h"
#include "acslam/plugins/exploration_filters.h"
#include "acslam/plugins/ompl_planner.h"
#include "acslam/plugins/opencv_frontier_detector.h"
#include "acslam/plugins/relocalization.h"
#include "acslam/plugins/utilities.h"
#include "test_helpers.h"

namespace acslam_test {
using namespace acslam;

template <class T>
inline std::unique_ptr<T> make(const std::string& base, const std::string& type,
                        const std::vector<std::pair<std::string, ParamValue>>& overrides = {}) {
  return makePlugin<T>(base, type, overrides);
}

// Two 4.8 x 4.8 m rooms side by side at 0.1 m, joined by a 1 m door, walls all round.
inline GridMap twoRooms() {
  GridMap m(100, 50, 0.1, {0, 0, 0}, 0);
  for (int x = 0; x < 100; ++x) m.set(x, 0, 100), m.set(x, 49, 100);
  for (int y = 0; y < 50; ++y) m.set(0, y, 100), m.set(99, y, 100);
  for (int y = 0; y < 50; ++y)
    if (y < 20 || y >= 30) m.set(50, y, 100);
  return m;
}

// The ours preset, built directly.
struct Ours {
  std::unique_ptr<OpenCvFrontierDetector> opencv =
      make<OpenCvFrontierDetector>("acslam::FrontierDetector", "acslam::OpenCvFrontierDetector",
                                   {{"map", std::string("merged")}, {"split_length", 1.5}});
  std::unique_ptr<IouFrontierFilter> iou = make<IouFrontierFilter>("acslam::FrontierFilter", "acslam::IouFrontierFilter");
  std::unique_ptr<BlacklistFilter> blacklist = make<BlacklistFilter>("acslam::FrontierFilter", "acslam::BlacklistFilter");
  std::unique_ptr<MergePointsFilter> merge = make<MergePointsFilter>("acslam::FrontierFilter", "acslam::MergePointsFilter");
  std::unique_ptr<PathEntropyUtility> entropy = make<PathEntropyUtility>("acslam::UtilityFunction", "acslam::PathEntropyUtility");
  std::unique_ptr<RewardMatrixAllocator> choose =
      make<RewardMatrixAllocator>("acslam::GoalAllocator", "acslam::RewardMatrixAllocator");
  std::unique_ptr<SavedGoalEntropyPolicy> reloc =
      make<SavedGoalEntropyPolicy>("acslam::RelocalizationPolicy", "acslam::SavedGoalEntropyPolicy");
  std::unique_ptr<OmplPlanner> ompl = make<OmplPlanner>("acslam::PathPlanner", "acslam::OmplPlanner");
  ExecutorPlugins plugins() {
    ExecutorPlugins p;
    p.detectors = {opencv.get()};
    p.filters = {iou.get()};
    p.server_filters = {blacklist.get(), merge.get()};
    p.utilities = {{entropy.get(), 1.0}};
    p.allocator = choose.get();
    p.relocalization = reloc.get();
    p.planner = ompl.get();
    return p;
  }
};

struct FakeTeam {
  GridMap truth;
  std::vector<Pose2D> pose;
  std::vector<GridMap> known;
  std::vector<bool> wheels_blocked;
  FakeTeam(GridMap t, std::vector<Pose2D> p) : truth(std::move(t)), pose(std::move(p)) {
    known.assign(pose.size(), GridMap(truth.width(), truth.height(), truth.resolution(), truth.origin()));
    wheels_blocked.assign(pose.size(), false);
    for (std::size_t i = 0; i < pose.size(); ++i) sense(i);
  }
  void sense(std::size_t i) {
    const GridMap seen = revealFrom(truth, pose[i].position(), 3.0);
    for (std::size_t k = 0; k < seen.size(); ++k)
      if (seen.data()[k] >= 0) known[i].data()[k] = seen.data()[k];
  }
  std::vector<AgentInput> inputs() const {
    std::vector<AgentInput> in(pose.size());
    for (std::size_t i = 0; i < pose.size(); ++i) {
      in[i].pose = pose[i];
      in[i].state = SlamState::Ok;
      in[i].grid = &known[i];
    }
    return in;
  }
  double coverage() const {  // % of the true free cells some robot knows
    long free = 0, seen = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      if (truth.data()[k] != 0) continue;
      ++free;
      for (const auto& m : known)
        if (m.data()[k] == 0) {
          ++seen;
          break;
        }
    }
    return 100.0 * seen / free;
  }
  // Runs the loop for `seconds`; returns the time coverage reached `target` (or -1).
  double run(Executor& ex, double seconds, double target) {
    const double dt = 0.05;
    for (double t = 0; t < seconds; t += dt) {
      ex.maybeDecide(t, inputs());
      const auto in = inputs();
      for (std::size_t i = 0; i < pose.size(); ++i) {
        const VelocityCommand c = ex.control(i, t, in[i]);
        if (wheels_blocked[i]) continue;
        pose[i].yaw = std::remainder(pose[i].yaw + c.w * dt, 2 * M_PI);
        pose[i].x += c.v * dt * std::cos(pose[i].yaw);
        pose[i].y += c.v * dt * std::sin(pose[i].yaw);
        if (std::fmod(t, 0.5) < dt) sense(i);
      }
      if (coverage() >= target) return t;
    }
    return -1;
  }
};

inline std::vector<AgentSpec> team(std::size_t n) {
  std::vector<AgentSpec> t;
  for (std::size_t i = 0; i < n; ++i) t.push_back({"robot_" + std::to_string(i), false, {}});
  return t;
}

}  // namespace acslam_test

// The UAVs' offline survey (Settings::uav_offline: the paper's offline drone map) kept as a file,
// so that the runs of one world and seed with different methods fly it once: the paper merges
// the same offline drone maps into every method's team map. A survey file holds what a run
// reads of a surveyed UAV afterwards (its map, pose, tracking state, D-optimality, counters and
// its trajectory error samples) and the key of everything the survey depends on: the world's
// files, the seed, the simulator's step, the survey-relevant settings and the running code
// (every mapped file, by path, size and modification time), so that a file is never reused
// after any of them changed. Plain C++, no ROS.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "acslam/exploration_context.h"
#include "acslam/experiment/settings.h"
#include "acslam/grid_map.h"

namespace acslam {
namespace experiment {

struct SurveyedUav {
  std::string name;
  GridMap grid;  // its 2D map in its SLAM frame, projected
  Pose2D pose;   // its SLAM estimate at the end of the survey
  SlamState state = SlamState::NotInitialized;
  double dopt = 0.0;
  int lost_events = 0, loop_closures = 0, keyframes = 0;
  std::vector<double> ate_err;  // its position error per frame (m), metrics only
  double distance_m = 0.0;      // odometry distance flown
};

struct UavSurvey {
  std::string key;         // surveyKey() of the run that flew it
  double survey_s = 0.0;   // sim time of the survey
  std::vector<SurveyedUav> uavs;
};

// What a survey depends on, as text: the world file and the map files it references (by
// content hash), the seed, the step, the settings the UAVs' SLAM and flight read, and the code.
std::string surveyKey(const std::string& world_file, uint64_t seed, double step_s, const Settings& settings);
// The world file and the map and image it references, by content (part of surveyKey; the
// runner takes it before loading the world too, and shares no survey when the two differ).
std::string surveyFilesKey(const std::string& world_file);
// The survey-relevant part of the settings (for surveyKey and its test).
std::string surveySettingsKey(const Settings& settings);
// <dir>/uav_survey_<16 hex digits of the key's hash>.bin
std::string surveyPath(const std::string& dir, const std::string& key);

void saveSurvey(const std::string& path, const UavSurvey& survey);  // atomically
// Throws acslam::Error naming the file when it is not a complete survey file of this format.
UavSurvey loadSurvey(const std::string& path);

// An exclusive advisory lock on <path>.lock held while the object lives (so that concurrent
// runs fly a survey once: the second waits, then reads the first's file). A file system
// without locks leaves it a no-op.
class SurveyLock {
 public:
  explicit SurveyLock(const std::string& path);
  ~SurveyLock();
  SurveyLock(const SurveyLock&) = delete;
  SurveyLock& operator=(const SurveyLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace experiment
}  // namespace acslam

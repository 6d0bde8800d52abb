// Settings of a method preset outside the plugin slots: the `executor:` and `experiment:`
// sections of the YAML. Kept apart from the runner so that the parser links with yaml-cpp alone
// (the fuzz targets of fuzz/ build it without the simulator and SLAM).
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "acslam/exploration/executor.h"

namespace acslam {
namespace experiment {

struct Settings {
  ExecutorParams executor;
  double control_rate = 20.0;      // Hz of the path follower
  double slam_rate = 5.0;          // Hz of SLAM on the 10 Hz camera
  int orb_features = 300;
  int orb_levels = 4;              // pyramid levels of ORB (OrbParams::levels)
  int orb_fast_threshold = 12;     // FAST threshold of ORB (OrbParams::fast_threshold)
  double keyframe_rotation_deg = 15.0;  // rotation from the reference keyframe that makes a keyframe (TrackerParams::kf_rotation_deg)
  // distance from the reference keyframe that makes a keyframe, ground robots (TrackerParams::
  // kf_translation; a UAV's follows its altitude and camera, sim::uavKeyframeTranslation)
  double keyframe_translation = 0.25;
  double map_rebuild_interval = 120.0;  // s between map rebuilds after loop closures (AgentSlamParams::rebuild_min_interval)
  bool odom_fusion = true;         // the tracker fuses each frame with the odometry (TrackerParams)
  // the tracker estimates level poses, 4 degrees of freedom (TrackerParams::level_motion): the
  // ground robots drive on a flat floor, the UAV flies level
  bool level_motion = true;
  // with level_motion, a ground robot's camera also keeps its height above the floor (3-dof:
  // TrackerParams::fixed_height); a UAV's altitude is always estimated
  bool ground_fixed_height = false;
  // inliers below which a frame is LOST, and that a relocalization needs (TrackerParams::
  // min_inliers, reloc_min_inliers)
  int min_inliers = 20, reloc_min_inliers = 25;
  // tracking's matches guided by the predicted pose: window (px), Lowe's ratio (1 = none) and
  // Hamming distance cap (TrackerParams::guided_radius, guided_ratio, guided_max_distance)
  double guided_radius = 6.0, guided_ratio = 0.9;
  int guided_max_distance = 100;
  // RANSAC inlier threshold of the tracker (RansacParams::inlier_threshold, m) for the ground
  // robots and for the UAVs, whose points lie 2.5 - 5 m below the camera
  double inlier_threshold = 0.04, uav_inlier_threshold = 0.04;
  // loop-closure edges' information scale (TrackerParams::loop_information_scale) for the
  // ground robots and for the UAVs. 1: the RANSAC's information. The calibrated values of
  // `bench slam`'s edge calibration line (0.18 and 0.72, see the README) lower its ATE but were
  // not made the default: in the campaign the ground coverage fell (warehouse -10 points, p = 0.08)
  double loop_information_scale = 1.0, uav_loop_information_scale = 1.0;
  // the depth alignment (TrackerParams::depth_icp and loop_icp, acslam/slam/depth_icp.h) of the
  // ground robots' LOST frames and loop closures, and the UAVs'; the loop closures' depth
  // information scale (TrackerParams::loop_icp_params.information_scale)
  bool depth_icp = true, uav_depth_icp = false;
  double loop_icp_information_scale = 1.0;
  // a loop closure the depth cannot align is refused (TrackerParams::loop_icp_verify)
  bool loop_icp_verify = true;
  // > 0: depth-scaled inlier thresholds from the camera's depth noise and a keypoint sigma of
  // this many px (RansacParams::depth_noise, pixel_sigma); 0: the fixed thresholds above only
  double inlier_sigma_px = 0.0;
  double lawnmower_spacing = 2.0;  // m between the UAV's lines
  double uav_speed = 1.0;          // m/s
  bool uav_hold_heading = false;   // the UAV flies its lawnmower sideways, keeping its heading (false: it turns toward each waypoint)
  // The paper's offline drone map: each UAV flies its lawnmower once before the ground robots
  // start (a survey, sim time outside `duration`), and its map is merged as it stands; false:
  // the UAV flies the pattern over and over while the ground robots explore.
  bool uav_offline = true;
  double sample_period = 5.0;      // s between rows of timeseries.csv
};

// Reads the two sections of `root` (either may be absent); throws ConfigError naming the
// file, section, key and value for an unknown key or a value out of range.
Settings parseSettings(const YAML::Node& root, const std::string& file);
// The top-level sections parseSettings() owns (for ConfigOptions::extra_sections).
const std::vector<std::string>& settingsSections();

}  // namespace experiment
}  // namespace acslam

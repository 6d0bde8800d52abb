// World files of the sim_ode simulator (YAML). Accepted schema (paths relative to the file):
//
//   name: house
//   map: ../maps/house.yaml   # optional map_server map: every cell that is not free is a solid column
//   wall_height: 2.5          # height of those columns (m)
//   texture: 0.7              # default texture density in [0, 1] of every surface; 0 = plain
//   floor_texture: 0.15       # optional: texture density of the floor
//   resolution: 0.05          # optional: raster cell (m) when there is no map
//   odometry_noise: {per_m: 0.02, per_rad: 0.01}   # optional wheel odometry noise
//   boxes:
//     - {center: [x, y, z], size: [sx, sy, sz], yaw: 0.0, texture: 0.9, name: table_top}
//   robots:
//     - {name: robot_0, type: ground, pose: [x, y, yaw]}
//     - {name: uav_0, type: uav, pose: [x, y, yaw], altitude: 5.0}
//
// Robots may also carry `camera: {...}` and `laser: {...}` blocks (see CameraSpec, LaserSpec).
// A top-level `camera: {...}` block sets the defaults of every robot's camera.
// Errors (unknown keys, types, ranges, robots inside solids) are acslam::WorldError naming the
// file, the key and the value.
#pragma once

#include <string>
#include <vector>

#include "acslam/errors.h"
#include "acslam/grid_map.h"
#include "acslam/types.h"

namespace acslam {

class WorldError : public Error {
 public:
  explicit WorldError(const std::string& what) : Error(what) {}
};

namespace sim {

struct Box {
  std::string name;
  double center[3] = {0, 0, 0};
  double size[3] = {1, 1, 1};
  double yaw = 0.0;
  double texture = 0.7;
  double zmin() const { return center[2] - 0.5 * size[2]; }
  double zmax() const { return center[2] + 0.5 * size[2]; }
  // True when the footprint (a rotated rectangle) contains (x, y).
  bool containsXY(double x, double y, double margin = 0.0) const;
};

// Pinhole RGB-D camera: optical frame z forward, x right, y down.
struct CameraSpec {
  int width = 160;
  int height = 120;
  double hfov_deg = 60.0;
  double min_range = 0.3;   // m, depth (z in the optical frame)
  double max_range = 5.0;
  double mount_height = 0.3;  // m above the ground robot's base (UAV: ignored, camera at altitude)
  double pitch_deg = 0.0;     // 0 = level, -90 = looking straight down
  double rate_hz = 10.0;
  // Depth noise: Gaussian with standard deviation depth_noise * z^2 (a Kinect-like model; 0.0012
  // gives 5 mm at 2 m and 19 mm at 4 m); 0 = exact depth.
  double depth_noise = 0.0;
  // Optical blur of the intensity image: a Gaussian point spread function of this standard
  // deviation (pixels), the lens and the pixel's area that a point-sampled render lacks; 0 = none.
  // Without it the 6 cm texels alias at a few pixels each and ORB keypoints barely repeat
  // between frames a few degrees apart (see the README's SLAM section).
  double blur_sigma = 0.0;
  double fx() const;
  double fy() const { return fx(); }
  // Principal point in the OpenCV / ROS convention (pixel centres at integer coordinates): the
  // image centre, so pixel u's ray has x = (u - cx) / fx.
  double cx() const { return 0.5 * (width - 1); }
  double cy() const { return 0.5 * (height - 1); }
};

struct LaserSpec {
  bool enabled = true;
  int beams = 180;
  double fov_deg = 360.0;
  double min_range = 0.1;
  double max_range = 6.0;
  double height = 0.15;  // m above the floor
  double rate_hz = 10.0;
};

enum class AgentType { Ground, Uav };

struct RobotSpec {
  std::string name;
  AgentType type = AgentType::Ground;
  Pose2D pose;
  double altitude = 5.0;  // UAV only
  CameraSpec camera;
  LaserSpec laser;
};

struct OdometryNoise {
  double per_m = 0.02;    // std of the translation error after 1 m (grows with sqrt of distance)
  double per_rad = 0.01;  // std of the heading error after 1 rad of rotation
};

// A fault injected into one agent for [start, start + duration) of sim time (world key `faults:`
// or a faults file): camera_blackout (the RGB-D camera delivers black frames without depth),
// wheel_slip (the body moves `slip` less than commanded while the wheel odometry reports the
// commanded motion), unresponsive (the agent ignores commands and stops, its sensors deliver
// nothing: a robot whose computer hangs).
struct Fault {
  enum class Type { CameraBlackout, WheelSlip, Unresponsive };
  Type type = Type::CameraBlackout;
  std::string agent;
  std::size_t agent_index = 0;
  double start = 0, duration = 0;
  double slip = 0.5;
  bool active(double t) const { return t >= start && t < start + duration; }
};
const char* toString(Fault::Type t);

struct WorldSpec {
  std::string file;
  std::string name;
  std::string map_path;  // resolved, empty if none
  double wall_height = 2.5;
  double texture = 0.7;
  double floor_texture = 0.15;
  double resolution = 0.05;
  OdometryNoise odometry_noise;
  std::vector<Box> boxes;
  std::vector<RobotSpec> robots;
  std::vector<Fault> faults;
};

// Parses a faults file (a mapping with the single key `faults:`, the list of the world key of the
// same name) against the world's robots; throws WorldError naming the file, key and value.
std::vector<Fault> loadFaults(const std::string& path, const std::vector<RobotSpec>& robots);

// Ground robots: ROSbot 2 size.
constexpr double kGroundRobotSize = 0.2;    // footprint side (m)
constexpr double kGroundRobotHeight = 0.2;  // body height (m)
constexpr double kMaxLinearSpeed = 0.5;     // m/s
constexpr double kMaxAngularSpeed = 1.5;    // rad/s

// Parses and validates the schema, types and ranges; throws WorldError. Geometric checks
// (a robot inside a solid, a UAV inside geometry) need the raster: see openWorld() in
// geometry.h, which does both.
WorldSpec loadWorld(const std::string& path);
WorldSpec parseWorld(const std::string& text, const std::string& file);

}  // namespace sim
}  // namespace acslam

// Rigid-body physics of sim_ode on ODE: ground robots are planar (dPlane2D) boxes of ROSbot 2
// size driven by velocity commands (cmd_vel semantics, clamped to the speed limits) and stopped
// by contacts with boxes, map columns and each other; UAVs are kinematic bodies that hold their
// altitude and fly to waypoints. Fixed step, lockstep, single-threaded and deterministic.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "acslam/sim/geometry.h"

namespace acslam {
namespace sim {

struct BodyState {
  double x = 0, y = 0, z = 0, yaw = 0;
  double v = 0, w = 0;  // forward speed and yaw rate actually achieved (m/s, rad/s)
};

class Physics {
 public:
  Physics(const WorldGeometry& geometry, const std::vector<RobotSpec>& robots, double step = 0.01);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  double step() const { return dt_; }
  std::size_t size() const { return agents_.size(); }
  // Velocity command of a ground robot (clamped to kMaxLinearSpeed / kMaxAngularSpeed).
  void setCommand(std::size_t agent, double v, double w);
  // Target of a UAV: it flies there at `speed`, turning toward the direction of flight
  // (face_travel) or keeping its heading (a multirotor flies sideways as well as forwards).
  void setWaypoint(std::size_t agent, double x, double y, double speed, bool face_travel = true);
  bool waypointReached(std::size_t agent, double tolerance = 0.05) const;
  // Advances one fixed step.
  void advance();
  BodyState state(std::size_t agent) const;
  // Number of contact points generated in the last step for an agent (robot against solid).
  int contacts(std::size_t agent) const;
  std::size_t staticGeoms() const { return static_geoms_; }

 private:
  struct Agent;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::unique_ptr<Agent>> agents_;
  double dt_;
  std::size_t static_geoms_ = 0;
};

// Rectangles covering the solid map cells (greedy row-run merging), as (x0, y0, x1, y1) in m.
std::vector<std::array<double, 4>> mergeWallCells(const WorldGeometry& g);

}  // namespace sim
}  // namespace acslam

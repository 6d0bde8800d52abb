// Procedurally generated worlds for soak tests: a one-floor building of rooms on a grid, joined
// by doors, with furniture and some bare walls, written as a world file of boxes.
//
// The generator (deterministic per seed):
// - a building of `cols` x `rows` rooms (each drawn in [min_cols, max_cols] x [min_rows, max_rows]),
//   column widths and row heights in [min_room, max_room] m; 0.1 m walls, `wall_height` high;
// - doors of `door_width` between adjacent rooms along a random spanning tree of the room grid
//   (every room reachable), plus each remaining inner wall with probability `extra_door` (loops);
//   a door sits at least 0.4 m from the wall's ends;
// - every wall segment has a texture in [0.4, 0.9], or 0 (a bare wall) with probability `bare_wall`;
// - 0 to `max_furniture` pieces per room: tables (four legs and a top at 0.7 m that a ground robot
//   passes under), low sofas (0.45 m), tall shelves (1.8 m) against a wall; furniture keeps 0.6 m
//   from the doors and leaves the spawn area (1.2 m around the first room's centre) free;
// - robot_0 and robot_1 (ground) 0.5 m apart at the first room's centre, uav_0 above it at 4 m.
#pragma once

#include <cstdint>
#include <string>

namespace acslam {
namespace sim {

struct WorldGeneratorParams {
  int min_cols = 2, max_cols = 3, min_rows = 1, max_rows = 3;
  double min_room = 3.0, max_room = 5.5;  // m
  double door_width = 1.0;                // m
  double extra_door = 0.3;                // probability of a door in a wall off the spanning tree
  double bare_wall = 0.15;                // probability of a featureless wall segment
  int max_furniture = 3;                  // per room
  double wall_height = 2.5;
};

// The world file's text (name `random_<seed>`); throws std::invalid_argument for parameters out
// of range (min > max, a door wider than a room can hold, ...).
std::string generateWorld(uint64_t seed, const WorldGeneratorParams& params = {});

}  // namespace sim
}  // namespace acslam

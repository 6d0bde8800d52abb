# Test world: one 5 x 4 m room (x 0..5, y 0..4), walls 0.1 m thick and 2.5 m high.
# Exact geometry:
#   wall_south x 0..5,     y 0..0.1,  texture 0.8
#   wall_north x 0..5,     y 3.9..4.0, texture 0.8
#   wall_west  x 0..0.1,   y 0.1..3.9, texture 0.8
#   bare_wall  x 4.9..5.0, y 0..4.0,  texture 0 (plain, featureless): the east wall, inner face at x = 4.9
# Free floor 4.8 x 3.8 = 18.24 m2 (x 0.1..4.9, y 0.1..3.9).
# Spawn: robot_0 at the centre (2.5, 2.0) with yaw 0, facing the bare wall 2.4 m ahead.
# Measured with `acslam_sim_cli world-info`: free_area_m2 = 18.240.
name: bare_wall_room
description: "5 x 4 m room, east wall (x 4.9..5.0) plain"
wall_height: 2.5
texture: 0.8
boxes:
  # textured walls (0.8)
  - {name: wall_south, center: [2.5, 0.05, 1.25], size: [5.0, 0.1, 2.5], texture: 0.8}
  - {name: wall_north, center: [2.5, 3.95, 1.25], size: [5.0, 0.1, 2.5], texture: 0.8}
  - {name: wall_west, center: [0.05, 2.0, 1.25], size: [0.1, 3.8, 2.5], texture: 0.8}
  # the bare (featureless) east wall: inner face at x = 4.9, spans y 0..4, z 0..2.5
  - {name: bare_wall, center: [4.95, 2.0, 1.25], size: [0.1, 4.0, 2.5], texture: 0.0}
robots:
  - {name: robot_0, type: ground, pose: [2.5, 2.0, 0.0]}

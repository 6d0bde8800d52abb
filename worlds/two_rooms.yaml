# Test world: two 4 x 4 m rooms side by side (outer 8 x 4 m, x 0..8, y 0..4, walls 0.1 m, 2.5 m high,
# texture 0.7; partition wall x 3.95..4.05, texture 0.8) joined by one 1.0 m door at y 1.5..2.5.
# Free floor: room A 3.85 x 3.8 + room B 3.85 x 3.8 + door 0.1 x 1.0.
# Spawn: robot_0 (1.5, 2.0, 0) and robot_1 (1.5, 1.4, 0) in room A (west); uav_0 at (2, 2), altitude 4.0.
# Measured with `acslam_sim_cli world-info`: free_area_m2 = 29.360.
name: two_rooms
description: "two 4 x 4 m rooms joined by one 1 m door"
wall_height: 2.5
texture: 0.7
boxes:
  # outer walls (0.1 m) and partition x = 4 with a 1 m door at y 1.5..2.5
  - {name: wall_south, center: [4.0, 0.05, 1.25], size: [8.0, 0.1, 2.5]}
  - {name: wall_north, center: [4.0, 3.95, 1.25], size: [8.0, 0.1, 2.5]}
  - {name: wall_west, center: [0.05, 2.0, 1.25], size: [0.1, 3.8, 2.5]}
  - {name: wall_east, center: [7.95, 2.0, 1.25], size: [0.1, 3.8, 2.5]}
  - {name: wall_partition_1, center: [4.0, 0.8, 1.25], size: [0.1, 1.4, 2.5], texture: 0.8}
  - {name: wall_partition_2, center: [4.0, 3.2, 1.25], size: [0.1, 1.4, 2.5], texture: 0.8}
robots:
  - {name: robot_0, type: ground, pose: [1.5, 2.0, 0.0]}
  - {name: robot_1, type: ground, pose: [1.5, 1.4, 0.0]}
  - {name: uav_0, type: uav, pose: [2.0, 2.0, 0.0], altitude: 4.0}

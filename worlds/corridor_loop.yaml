# Test world: rectangular corridor loop for loop-closure tests. Outer walls 10 x 7 m (x 0..10, y 0..7,
# 0.1 m thick, 2.5 m high, texture 0.7); inner solid block x 1.6..8.4, y 1.6..5.4 (2.5 m high, texture 0.8),
# so the corridor is 1.5 m wide all around (south y 0.1..1.6, north y 5.4..6.9, west x 0.1..1.6,
# east x 8.4..9.9). Driving around the block returns to the start.
# Free floor: 9.8 x 6.8 - 6.8 x 3.8 = 40.8 m2.
# Spawn: robot_0 (3.0, 0.85, 0) and robot_1 (2.4, 0.85, 0) in the south corridor, facing east.
# Measured with `acslam_sim_cli world-info`: free_area_m2 = 40.800.
name: corridor_loop
description: "rectangular corridor loop around a solid block (loop-closure tests)"
wall_height: 2.5
texture: 0.7
boxes:
  # outer walls (0.1 m)
  - {name: wall_south, center: [5.0, 0.05, 1.25], size: [10.0, 0.1, 2.5]}
  - {name: wall_north, center: [5.0, 6.95, 1.25], size: [10.0, 0.1, 2.5]}
  - {name: wall_west, center: [0.05, 3.5, 1.25], size: [0.1, 6.8, 2.5]}
  - {name: wall_east, center: [9.95, 3.5, 1.25], size: [0.1, 6.8, 2.5]}
  # inner solid block (its faces are the inner corridor walls)
  - {name: inner_block, center: [5.0, 3.5, 1.25], size: [6.8, 3.8, 2.5], texture: 0.8}
robots:
  - {name: robot_0, type: ground, pose: [3.0, 0.85, 0.0]}
  - {name: robot_1, type: ground, pose: [2.4, 0.85, 0.0]}

# Test world: one 6 x 5 m room, textured walls, nothing inside. Free floor 5.8 x 4.8 = 27.84 m2.
name: empty_room
wall_height: 2.5
texture: 0.7
boxes:
  - {name: wall_south, center: [3.0, 0.05, 1.25], size: [6.0, 0.1, 2.5]}
  - {name: wall_north, center: [3.0, 4.95, 1.25], size: [6.0, 0.1, 2.5]}
  - {name: wall_west, center: [0.05, 2.5, 1.25], size: [0.1, 5.0, 2.5]}
  - {name: wall_east, center: [5.95, 2.5, 1.25], size: [0.1, 5.0, 2.5]}
robots:
  - {name: robot_0, type: ground, pose: [1.5, 2.5, 0.0]}
  - {name: uav_0, type: uav, pose: [3.0, 2.5, 0.0], altitude: 4.0}

# House world of acslam (own design, boxes only). Footprint 16.0 x 12.3 m (x 0..16, y 0..12.3),
# outer walls 0.15 m, partitions 0.1 m, all walls 2.5 m high, default texture 0.7.
#   South half (y 0.15..4.95): living room x 0.15..8.45 (sofas 0.45 m, coffee table h 0.42 and dining
#     table h 0.74 made of legs + top, TV stand, 2.0 m bookshelf), kitchen x 8.55..15.85 (0.9 m counters,
#     1.9 m fridge, 2.2 m pantry, kitchen table legs + top). Living <-> kitchen door 1.0 m at y 1.2..2.2.
#   Corridor y 5.05..6.35 (1.3 m wide) along the whole house; its north wall is bare (texture 0).
#     Doors from the corridor: living 1.6 m (x 6.4..8.0), kitchen 1.0 m (x 10.1..11.1),
#     bedroom 1 (x 2..3), bedroom 2 (x 8..9), laundry (x 12..13), all 1.0 m.
#   North half (y 6.45..12.15): bedroom 1 x 0.15..5.95 (bed, nightstands, 2.1 m wardrobe, desk legs + top;
#     its east wall x = 6 is bare, texture 0), bedroom 2 x 6.05..10.95 (double bed, wardrobe, 2.0 m shelf,
#     side table), laundry x 11.05..15.85 y 6.45..9.35 (washer, dryer, shelf) and bathroom y 9.45..12.15
#     (bathtub, toilet, sink cabinet, shower screen) reached from the laundry by a 0.9 m door (x 14.6..15.5).
#   No door to the outside (the flood fill stays inside).
# Spawn: robot_0 (2.1, 2.9, 0) and robot_1 (2.1, 3.5, 0), 0.6 m apart in the living room; uav_0 above the
# living room at altitude 5.0.
# Measured with `acslam_sim_cli world-info`: free_area_m2 = 157.113 (target 157 +- 3 %).
name: house
description: "one-floor house: living room, kitchen, corridor, 2 bedrooms, laundry, bathroom"
wall_height: 2.5
texture: 0.7
floor_texture: 0.15
boxes:
  # outer walls (0.15 m); the north wall is split per room
  - {name: wall_outer_south, center: [8.0, 0.075, 1.25], size: [16.0, 0.15, 2.5]}
  - {name: wall_outer_west, center: [0.075, 6.15, 1.25], size: [0.15, 12.0, 2.5]}
  - {name: wall_outer_east, center: [15.925, 6.15, 1.25], size: [0.15, 12.0, 2.5]}
  - {name: wall_outer_north_bed1, center: [3.0, 12.225, 1.25], size: [6.0, 0.15, 2.5]}
  - {name: wall_outer_north_bed2, center: [8.5, 12.225, 1.25], size: [5.0, 0.15, 2.5]}
  - {name: wall_outer_north_bath, center: [13.5, 12.225, 1.25], size: [5.0, 0.15, 2.5]}
  # corridor walls: south one textured, north one bare (texture 0)
  - {name: wall_corridor_south_1, center: [3.275, 5.0, 1.25], size: [6.25, 0.1, 2.5]}
  - {name: wall_corridor_south_2, center: [9.05, 5.0, 1.25], size: [2.1, 0.1, 2.5]}
  - {name: wall_corridor_south_3, center: [13.475, 5.0, 1.25], size: [4.75, 0.1, 2.5]}
  - {name: wall_corridor_north_bare_1, center: [1.075, 6.4, 1.25], size: [1.85, 0.1, 2.5], texture: 0.0}
  - {name: wall_corridor_north_bare_2, center: [5.5, 6.4, 1.25], size: [5.0, 0.1, 2.5], texture: 0.0}
  - {name: wall_corridor_north_bare_3, center: [10.5, 6.4, 1.25], size: [3.0, 0.1, 2.5], texture: 0.0}
  - {name: wall_corridor_north_bare_4, center: [14.425, 6.4, 1.25], size: [2.85, 0.1, 2.5], texture: 0.0}
  # room partitions (0.1 m)
  - {name: wall_living_kitchen_1, center: [8.5, 0.675, 1.25], size: [0.1, 1.05, 2.5]}
  - {name: wall_living_kitchen_2, center: [8.5, 3.575, 1.25], size: [0.1, 2.75, 2.5]}
  - {name: wall_bed1_bed2_bare, center: [6.0, 9.3, 1.25], size: [0.1, 5.7, 2.5], texture: 0.0}
  - {name: wall_bed2_laundry, center: [11.0, 9.3, 1.25], size: [0.1, 5.7, 2.5]}
  - {name: wall_laundry_bath_1, center: [12.825, 9.4, 1.25], size: [3.55, 0.1, 2.5]}
  - {name: wall_laundry_bath_2, center: [15.675, 9.4, 1.25], size: [0.35, 0.1, 2.5]}
  # living room: sofas, coffee table, dining table + chairs, TV stand, bookshelf
  - {name: living_sofa_south, center: [3.2, 0.6, 0.225], size: [2.2, 0.9, 0.45]}
  - {name: living_sofa_west, center: [0.6, 2.4, 0.225], size: [0.9, 1.8, 0.45]}
  - {name: living_coffee_table_leg1, center: [2.655, 1.855, 0.19], size: [0.05, 0.05, 0.38]}
  - {name: living_coffee_table_leg2, center: [3.745, 1.855, 0.19], size: [0.05, 0.05, 0.38]}
  - {name: living_coffee_table_leg3, center: [3.745, 2.345, 0.19], size: [0.05, 0.05, 0.38]}
  - {name: living_coffee_table_leg4, center: [2.655, 2.345, 0.19], size: [0.05, 0.05, 0.38]}
  - {name: living_coffee_table_top, center: [3.2, 2.1, 0.4], size: [1.2, 0.6, 0.04]}
  - {name: living_tv_stand, center: [3.2, 4.75, 0.25], size: [1.6, 0.4, 0.5]}
  - {name: living_bookshelf_tall, center: [8.25, 3.7, 1.0], size: [0.4, 1.6, 2.0]}
  - {name: living_dining_table_leg1, center: [5.455, 1.205, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: living_dining_table_leg2, center: [6.945, 1.205, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: living_dining_table_leg3, center: [6.945, 1.995, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: living_dining_table_leg4, center: [5.455, 1.995, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: living_dining_table_top, center: [6.2, 1.6, 0.72], size: [1.6, 0.9, 0.04]}
  - {name: living_chair_1, center: [5.75, 0.75, 0.23], size: [0.42, 0.42, 0.46]}
  - {name: living_chair_2, center: [6.65, 0.75, 0.23], size: [0.42, 0.42, 0.46]}
  - {name: living_chair_3, center: [5.75, 2.45, 0.23], size: [0.42, 0.42, 0.46]}
  - {name: living_chair_4, center: [6.65, 2.45, 0.23], size: [0.42, 0.42, 0.46]}
  - {name: living_armchair, center: [1.3, 4.2, 0.225], size: [0.8, 0.8, 0.45], yaw: 0.5}
  - {name: living_plant, center: [8.15, 0.45, 0.6], size: [0.4, 0.4, 1.2]}
  # kitchen: counters, fridge, tall pantry, kitchen table
  - {name: kitchen_counter_south, center: [12.875, 0.45, 0.45], size: [5.95, 0.6, 0.9]}
  - {name: kitchen_counter_east, center: [15.55, 1.75, 0.45], size: [0.6, 2.0, 0.9]}
  - {name: kitchen_fridge, center: [15.5, 4.575, 0.95], size: [0.7, 0.75, 1.9]}
  - {name: kitchen_pantry_tall, center: [9.05, 4.65, 1.1], size: [1.0, 0.6, 2.2]}
  - {name: kitchen_table_leg1, center: [10.955, 2.255, 0.355], size: [0.05, 0.05, 0.71]}
  - {name: kitchen_table_leg2, center: [12.045, 2.255, 0.355], size: [0.05, 0.05, 0.71]}
  - {name: kitchen_table_leg3, center: [12.045, 2.945, 0.355], size: [0.05, 0.05, 0.71]}
  - {name: kitchen_table_leg4, center: [10.955, 2.945, 0.355], size: [0.05, 0.05, 0.71]}
  - {name: kitchen_table_top, center: [11.5, 2.6, 0.73], size: [1.2, 0.8, 0.04]}
  - {name: kitchen_stool_1, center: [11.1, 1.9, 0.325], size: [0.35, 0.35, 0.65]}
  - {name: kitchen_stool_2, center: [11.9, 3.3, 0.325], size: [0.35, 0.35, 0.65]}
  # bedroom 1: bed, nightstands, wardrobe, desk
  - {name: bed1_bed, center: [2.5, 11.125, 0.25], size: [1.6, 2.05, 0.5]}
  - {name: bed1_nightstand_1, center: [1.425, 11.925, 0.25], size: [0.45, 0.45, 0.5]}
  - {name: bed1_nightstand_2, center: [3.575, 11.925, 0.25], size: [0.45, 0.45, 0.5]}
  - {name: bed1_wardrobe_tall, center: [0.45, 8.3, 1.05], size: [0.6, 1.8, 2.1]}
  - {name: bed1_desk_leg1, center: [4.055, 6.505, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: bed1_desk_leg2, center: [5.145, 6.505, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: bed1_desk_leg3, center: [5.145, 6.995, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: bed1_desk_leg4, center: [4.055, 6.995, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: bed1_desk_top, center: [4.6, 6.75, 0.72], size: [1.2, 0.6, 0.04]}
  - {name: bed1_chair, center: [4.6, 7.35, 0.23], size: [0.42, 0.42, 0.46]}
  # bedroom 2: double bed, wardrobe, shelf, small round-ish table
  - {name: bed2_bed, center: [8.5, 11.1, 0.275], size: [1.8, 2.1, 0.55]}
  - {name: bed2_nightstand, center: [9.675, 11.925, 0.25], size: [0.45, 0.45, 0.5]}
  - {name: bed2_wardrobe_tall, center: [10.65, 8.3, 1.05], size: [0.6, 1.8, 2.1]}
  - {name: bed2_shelf_tall, center: [6.25, 11.15, 1.0], size: [0.4, 1.2, 2.0]}
  - {name: bed2_side_table_leg1, center: [6.655, 7.055, 0.33], size: [0.05, 0.05, 0.66]}
  - {name: bed2_side_table_leg2, center: [7.345, 7.055, 0.33], size: [0.05, 0.05, 0.66]}
  - {name: bed2_side_table_leg3, center: [7.345, 7.745, 0.33], size: [0.05, 0.05, 0.66]}
  - {name: bed2_side_table_leg4, center: [6.655, 7.745, 0.33], size: [0.05, 0.05, 0.66]}
  - {name: bed2_side_table_top, center: [7.0, 7.4, 0.68], size: [0.8, 0.8, 0.04]}
  # laundry: washer, dryer, tall shelf
  - {name: laundry_washer, center: [14.95, 6.75, 0.425], size: [0.6, 0.6, 0.85]}
  - {name: laundry_dryer, center: [15.55, 6.75, 0.425], size: [0.6, 0.6, 0.85]}
  - {name: laundry_shelf_tall, center: [11.25, 8.375, 1.0], size: [0.4, 1.95, 2.0]}
  # bathroom: bathtub, toilet, sink cabinet, shower tray
  - {name: bath_bathtub, center: [15.0, 11.775, 0.275], size: [1.7, 0.75, 0.55]}
  - {name: bath_toilet, center: [11.375, 10.75, 0.225], size: [0.65, 0.4, 0.45]}
  - {name: bath_sink_cabinet, center: [11.3, 11.65, 0.425], size: [0.5, 0.8, 0.85]}
  - {name: bath_shower_wall, center: [11.625, 9.925, 1.0], size: [0.05, 0.95, 2.0]}
  # corridor: shoe cabinet, console table
  - {name: corridor_shoe_cabinet, center: [0.35, 5.45, 0.5], size: [0.4, 0.8, 1.0]}
  - {name: corridor_console_leg1, center: [15.405, 5.255, 0.38], size: [0.05, 0.05, 0.76]}
  - {name: corridor_console_leg2, center: [15.795, 5.255, 0.38], size: [0.05, 0.05, 0.76]}
  - {name: corridor_console_leg3, center: [15.795, 6.045, 0.38], size: [0.05, 0.05, 0.76]}
  - {name: corridor_console_leg4, center: [15.405, 6.045, 0.38], size: [0.05, 0.05, 0.76]}
  - {name: corridor_console_top, center: [15.6, 5.65, 0.78], size: [0.5, 0.9, 0.04]}
robots:
  - {name: robot_0, type: ground, pose: [2.1, 2.9, 0.0]}
  - {name: robot_1, type: ground, pose: [2.1, 3.5, 0.0]}
  - {name: uav_0, type: uav, pose: [4.0, 3.0, 0.0], altitude: 5.0}

# Warehouse world of acslam (own design, boxes only). Hall 24.0 x 16.0 m (x 0..24, y 0..16), outer walls
# 0.15 m and 4.0 m high, default texture 0.9 (floor 0.3); every box is below 4.0 m (uav_0 flies at 5.0).
#   West: shelving zone x 1.7..13.6, five rows (2.2-3.0 m high) split by a 1.6 m cross aisle at x 7.1..8.7:
#     row a y 0.15..1.15 (against the south wall), back-to-back rows b y 3.15..5.15, c y 7.15..9.15,
#     d y 11.15..13.15, row e y 14.85..15.85 (against the north wall). Long aisles 2.0 m (1.7 m at the north),
#     1.55 m aisle along the west wall, a 2 m front aisle at x 13.6..15.6 (pallets staged at the ends of rows b
#     and c, a cart in aisle a-b).
#   East: open bays with pallet blocks (1.2 x 1.0 m, 0.15-1.2 m high), three 0.4 m columns, a forklift,
#   two loading-dock levelers in front of two closed (plain, texture 0) dock doors in the south wall,
#   two packing tables (legs + top, h 0.9) and an office in the north-east corner (x 19.75..23.85,
#   y 12.85..15.85, 2.5 m partitions, 1.0 m door at x 20.35..21.35) with a desk (legs + top) and a cabinet.
# Spawn: robot_0 (14.8, 2.6, pi) and robot_1 (14.8, 3.3, pi), 0.7 m apart in the front aisle, facing the
# racks; uav_0 at (15, 8), altitude 5.0.
# Measured with `acslam_sim_cli world-info`: free_area_m2 = 260.780 (target 260 +- 3 %).
name: warehouse
description: "warehouse: shelving rows with 1.7-2 m aisles, open pallet bays, loading dock, small office"
wall_height: 4.0
texture: 0.9
floor_texture: 0.3
boxes:
  # outer walls (0.15 m, 4.0 m high); the south wall has two closed dock doors (plain boxes)
  - {name: wall_south_1, center: [8.5, 0.075, 2.0], size: [17.0, 0.15, 4.0]}
  - {name: dock_door_1, center: [18.25, 0.075, 2.0], size: [2.5, 0.15, 4.0], texture: 0.0}
  - {name: wall_south_2, center: [19.85, 0.075, 2.0], size: [0.7, 0.15, 4.0]}
  - {name: dock_door_2, center: [21.45, 0.075, 2.0], size: [2.5, 0.15, 4.0], texture: 0.0}
  - {name: wall_south_3, center: [23.35, 0.075, 2.0], size: [1.3, 0.15, 4.0]}
  - {name: wall_north, center: [12.0, 15.925, 2.0], size: [24.0, 0.15, 4.0]}
  - {name: wall_west, center: [0.075, 8.0, 2.0], size: [0.15, 15.7, 4.0]}
  - {name: wall_east, center: [23.925, 8.0, 2.0], size: [0.15, 15.7, 4.0]}
  # shelving row_a: y 0.15..1.15
  - {name: shelf_a1, center: [4.4, 0.65, 1.5], size: [5.4, 1.0, 3.0]}
  - {name: shelf_a2, center: [11.15, 0.65, 1.5], size: [4.9, 1.0, 3.0]}
  # shelving row_b: y 3.15..5.15
  - {name: shelf_b1_s, center: [4.4, 3.65, 1.3], size: [5.4, 1.0, 2.6]}
  - {name: shelf_b1_n, center: [4.4, 4.65, 1.5], size: [5.4, 1.0, 3.0]}
  - {name: shelf_b2_s, center: [11.15, 3.65, 1.3], size: [4.9, 1.0, 2.6]}
  - {name: shelf_b2_n, center: [11.15, 4.65, 1.5], size: [4.9, 1.0, 3.0]}
  # shelving row_c: y 7.15..9.15
  - {name: shelf_c1_s, center: [4.4, 7.65, 1.5], size: [5.4, 1.0, 3.0]}
  - {name: shelf_c1_n, center: [4.4, 8.65, 1.2], size: [5.4, 1.0, 2.4]}
  - {name: shelf_c2_s, center: [11.15, 7.65, 1.5], size: [4.9, 1.0, 3.0]}
  - {name: shelf_c2_n, center: [11.15, 8.65, 1.2], size: [4.9, 1.0, 2.4]}
  # shelving row_d: y 11.15..13.15
  - {name: shelf_d1_s, center: [4.4, 11.65, 1.4], size: [5.4, 1.0, 2.8]}
  - {name: shelf_d1_n, center: [4.4, 12.65, 1.4], size: [5.4, 1.0, 2.8]}
  - {name: shelf_d2_s, center: [11.15, 11.65, 1.4], size: [4.9, 1.0, 2.8]}
  - {name: shelf_d2_n, center: [11.15, 12.65, 1.4], size: [4.9, 1.0, 2.8]}
  # shelving row_e: y 14.85..15.85
  - {name: shelf_e1, center: [4.4, 15.35, 1.1], size: [5.4, 1.0, 2.2]}
  - {name: shelf_e2, center: [11.15, 15.35, 1.1], size: [4.9, 1.0, 2.2]}
  # pallets staged at the row ends and a cart in aisle a-b
  - {name: pallet_rowend_b, center: [14.2, 4.15, 0.075], size: [1.2, 1.0, 0.15]}
  - {name: pallet_rowend_c, center: [14.2, 8.15, 0.45], size: [1.2, 1.0, 0.9]}
  - {name: cart_aisle_b, center: [4.0, 2.2, 0.45], size: [0.9, 0.6, 0.9]}
  # structural columns of the open area
  - {name: column_1, center: [17.0, 4.0, 2.0], size: [0.4, 0.4, 4.0]}
  - {name: column_2, center: [17.0, 12.0, 2.0], size: [0.4, 0.4, 4.0]}
  - {name: column_3, center: [20.0, 8.0, 2.0], size: [0.4, 0.4, 4.0]}
  # open bays: pallet blocks (1.2 x 1.0 m pallets, 0.15-1.2 m high)
  - {name: pallet_bay1_1, center: [16.6, 1.7, 0.075], size: [1.2, 1.0, 0.15]}
  - {name: pallet_bay1_2, center: [16.6, 2.8, 0.3], size: [1.2, 1.0, 0.6]}
  - {name: pallet_bay1_3, center: [17.9, 1.7, 0.6], size: [1.2, 1.0, 1.2]}
  - {name: pallet_bay1_4, center: [17.9, 2.8, 0.45], size: [1.2, 1.0, 0.9]}
  - {name: pallet_bay2_1, center: [19.6, 1.7, 0.15], size: [1.2, 1.0, 0.3]}
  - {name: pallet_bay2_2, center: [19.6, 2.8, 0.6], size: [1.2, 1.0, 1.2]}
  - {name: pallet_bay2_3, center: [20.9, 1.7, 0.075], size: [1.2, 1.0, 0.15]}
  - {name: pallet_bay2_4, center: [20.9, 2.8, 0.3], size: [1.2, 1.0, 0.6]}
  - {name: pallet_stack_tall, center: [16.8, 8.0, 0.6], size: [1.2, 1.0, 1.2]}
  - {name: pallet_empty_1, center: [18.5, 7.6, 0.075], size: [1.2, 1.0, 0.15], yaw: 0.3}
  - {name: pallet_empty_2, center: [18.5, 8.9, 0.15], size: [1.2, 1.0, 0.3]}
  - {name: pallet_wrapped, center: [18.5, 5.0, 0.55], size: [1.2, 1.0, 1.1]}
  - {name: pallet_crates, center: [21.0, 5.2, 0.35], size: [1.2, 1.0, 0.7], yaw: -0.2}
  - {name: pallet_east_1, center: [23.3, 8.4, 0.6], size: [1.0, 1.2, 1.2]}
  - {name: pallet_east_2, center: [23.3, 9.7, 0.225], size: [1.0, 1.2, 0.45]}
  # loading dock area (south-east) and forklift
  - {name: dock_leveler_1, center: [18.25, 0.55, 0.075], size: [2.0, 0.8, 0.15]}
  - {name: dock_leveler_2, center: [21.45, 0.55, 0.075], size: [2.0, 0.8, 0.15]}
  - {name: forklift_body, center: [16.0, 4.8, 0.65], size: [1.2, 2.0, 1.3]}
  - {name: forklift_mast, center: [16.0, 6.0, 1.2], size: [1.0, 0.3, 2.4]}
  # packing tables: legs + top (ground robots pass under)
  - {name: packing_table_1_leg1, center: [20.06, 8.91, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_1_leg2, center: [21.94, 8.91, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_1_leg3, center: [21.94, 9.69, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_1_leg4, center: [20.06, 9.69, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_1_top, center: [21.0, 9.3, 0.875], size: [2.0, 0.9, 0.05]}
  - {name: packing_table_2_leg1, center: [20.06, 10.51, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_2_leg2, center: [21.94, 10.51, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_2_leg3, center: [21.94, 11.29, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_2_leg4, center: [20.06, 11.29, 0.425], size: [0.06, 0.06, 0.85]}
  - {name: packing_table_2_top, center: [21.0, 10.9, 0.875], size: [2.0, 0.9, 0.05]}
  # office in the north-east corner: 2.5 m partition walls, 1 m door
  - {name: office_wall_south_1, center: [20.1, 12.85, 1.25], size: [0.5, 0.1, 2.5]}
  - {name: office_wall_south_2, center: [22.6, 12.85, 1.25], size: [2.5, 0.1, 2.5]}
  - {name: office_wall_west, center: [19.8, 14.325, 1.25], size: [0.1, 3.05, 2.5]}
  - {name: office_desk_leg1, center: [22.005, 15.055, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: office_desk_leg2, center: [23.295, 15.055, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: office_desk_leg3, center: [23.295, 15.645, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: office_desk_leg4, center: [22.005, 15.645, 0.35], size: [0.05, 0.05, 0.7]}
  - {name: office_desk_top, center: [22.65, 15.35, 0.72], size: [1.4, 0.7, 0.04]}
  - {name: office_cabinet_tall, center: [23.6, 13.7, 1.0], size: [0.5, 1.4, 2.0]}
  - {name: office_chair, center: [22.65, 14.65, 0.25], size: [0.5, 0.5, 0.5]}
robots:
  - {name: robot_0, type: ground, pose: [14.8, 2.6, 3.142]}
  - {name: robot_1, type: ground, pose: [14.8, 3.3, 3.142]}
  - {name: uav_0, type: uav, pose: [15.0, 8.0, 0.0], altitude: 5.0}

# acslam's own demo map (14 x 10 m flat: three rooms, a corridor, doors, furniture), drawn for
# the frontier demo and tests. map_server format.
image: demo_house.pgm
resolution: 0.05
origin: [-0.5, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196

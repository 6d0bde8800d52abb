# An agent's SLAM: tracking state in the ORB-SLAM2 sense and its uncertainty.
uint8 NOT_INITIALIZED=0
uint8 OK=1
uint8 LOST=2
uint8 state
float64 dopt                   # edge D-optimality scalar over its pose graph (higher = more uncertain)
int32 keyframes
int32 loop_closures
int32 lost_events
int32 frames                   # RGB-D frames tracked so far
float64 frame_lag              # s of ROS time between a frame's stamp and its tracking, the largest since the last status

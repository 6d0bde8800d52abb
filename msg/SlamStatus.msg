# An agent's SLAM: tracking state in the ORB-SLAM2 sense and its uncertainty.
uint8 NOT_INITIALIZED=0
uint8 OK=1
uint8 LOST=2
uint8 state
float64 dopt                   # edge D-optimality scalar over its pose graph (higher = more uncertain)
int32 keyframes
int32 loop_closures
int32 lost_events

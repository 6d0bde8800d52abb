# An agent's heartbeat (agent_node, every decision cycle): what the server, the other agents
# and the experiment monitor know of it.
Header header                  # stamp: sim time; frame: the common frame (robot_0/map)
string robot
bool is_uav
geometry_msgs/Pose2D pose      # its estimate in the common frame
geometry_msgs/Pose2D slam_pose # its estimate in its own SLAM frame (<robot>/map)
SlamStatus slam
string mode                    # idle, exploring, relocalizing, turning
bool has_goal
geometry_msgs/Point goal       # common frame
string last_event
int32 goals_issued
int32 goals_reached
int32 goals_failed
int32 relocalizations
int64 frontiers_detected       # summed over its decision cycles
int64 frontiers_after_filter
int64 server_failures          # merge-points or choose-goals calls that failed (server down, timeout)
float64 distance_m             # odometry distance driven

# One goal an agent was given, when it is issued (outcome "active") and again when it ends.
Header header                  # stamp: sim time of the event; frame: the common frame
string robot
int32 seq                      # its index among the agent's goals (0, 1, ...)
float64 t_issued
geometry_msgs/Point goal       # common frame
string mode                    # exploring or relocalizing
float64 t_end                  # -1 while active
string outcome                 # active, reached, failed, abandoned, preempted
string reason                  # the event that ended it

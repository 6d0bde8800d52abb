# An agent's frontiers after its local filter chain (or the server's merged points).
Header header                  # frame: the common frame (robot_0/map)
string robot
FrontierPoint[] frontiers

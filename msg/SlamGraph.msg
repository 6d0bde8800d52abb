# An agent's SLAM pose graph: keyframes and edges with their information.
Header header                  # frame: the agent's SLAM frame (<robot>/map)
string robot
SlamGraphNode[] nodes
SlamGraphEdge[] edges

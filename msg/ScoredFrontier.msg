# A frontier scored by the asking agent's utilities, with its planned path length.
FrontierPoint frontier
bool reachable
float64 utility
float64 path_length            # m

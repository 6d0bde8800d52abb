# A frontier goal point (acslam::Frontier), in the frame of the array's header.
geometry_msgs/Point point      # the goal point (z = 0)
geometry_msgs/Point centroid   # centroid of its cells
int32 size                     # number of frontier cells (1 for a point-only frontier)
string source                  # id of the detector (or filter) that produced it

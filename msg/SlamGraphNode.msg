int32 id
geometry_msgs/Pose pose        # SLAM frame <- camera

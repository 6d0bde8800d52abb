// pluginlib registration of the path planners (library acslam_path_planners).
#include <pluginlib/class_list_macros.hpp>

#include "acslam/plugins/ompl_planner.h"

PLUGINLIB_EXPORT_CLASS(acslam::OmplPlanner, acslam::PathPlanner)

// pluginlib registration of the utility functions (library acslam_utility_functions).
#include <pluginlib/class_list_macros.hpp>

#include "acslam/plugins/utilities.h"

PLUGINLIB_EXPORT_CLASS(acslam::PathEntropyUtility, acslam::UtilityFunction)
PLUGINLIB_EXPORT_CLASS(acslam::InformationGainUtility, acslam::UtilityFunction)

// pluginlib registration of the utility functions (library acslam_utility_functions).
#include <pluginlib/class_list_macros.hpp>

#include "acslam/plugins/utilities.h"

PLUGINLIB_EXPORT_CLASS(acslam::PathEntropyUtility, acslam::UtilityFunction)
PLUGINLIB_EXPORT_CLASS(acslam::InformationGainUtility, acslam::UtilityFunction)

#include "acslam/plugins/spanning_tree_utility.h"

PLUGINLIB_EXPORT_CLASS(acslam::SpanningTreeUtility, acslam::UtilityFunction)
PLUGINLIB_EXPORT_CLASS(acslam::DcmUtility, acslam::UtilityFunction)

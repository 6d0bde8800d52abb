// pluginlib registration of the frontier filters (library acslam_frontier_filters).
#include <pluginlib/class_list_macros.hpp>

#include "acslam/plugins/basic_filters.h"

PLUGINLIB_EXPORT_CLASS(acslam::MinSizeFilter, acslam::FrontierFilter)
PLUGINLIB_EXPORT_CLASS(acslam::PassThroughFilter, acslam::FrontierFilter)

#include "acslam/plugins/exploration_filters.h"

PLUGINLIB_EXPORT_CLASS(acslam::IouFrontierFilter, acslam::FrontierFilter)
PLUGINLIB_EXPORT_CLASS(acslam::MergePointsFilter, acslam::FrontierFilter)
PLUGINLIB_EXPORT_CLASS(acslam::BlacklistFilter, acslam::FrontierFilter)
PLUGINLIB_EXPORT_CLASS(acslam::MeanShiftFilter, acslam::FrontierFilter)

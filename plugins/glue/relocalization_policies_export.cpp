// pluginlib registration of the re-localization policies (library acslam_relocalization_policies).
#include <pluginlib/class_list_macros.hpp>

#include "acslam/plugins/relocalization.h"

PLUGINLIB_EXPORT_CLASS(acslam::SavedGoalEntropyPolicy, acslam::RelocalizationPolicy)
PLUGINLIB_EXPORT_CLASS(acslam::NoRelocalization, acslam::RelocalizationPolicy)
PLUGINLIB_EXPORT_CLASS(acslam::ExplorbRecoveryPolicy, acslam::RelocalizationPolicy)

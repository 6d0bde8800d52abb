// pluginlib registration of the goal allocators (library acslam_goal_allocators).
#include <pluginlib/class_list_macros.hpp>

#include "acslam/plugins/allocators.h"

PLUGINLIB_EXPORT_CLASS(acslam::RewardMatrixAllocator, acslam::GoalAllocator)
PLUGINLIB_EXPORT_CLASS(acslam::GreedyAllocator, acslam::GoalAllocator)
PLUGINLIB_EXPORT_CLASS(acslam::DecentralizedAllocator, acslam::GoalAllocator)

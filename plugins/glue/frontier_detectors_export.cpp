// pluginlib registration of the frontier detectors (library acslam_frontier_detectors).
// The algorithms live in acslam_plugin_algorithms, which tests link without pluginlib.
#include <pluginlib/class_list_macros.hpp>

#include "acslam/plugins/opencv_frontier_detector.h"
#include "acslam/plugins/wavefront_frontier_detector.h"

PLUGINLIB_EXPORT_CLASS(acslam::OpenCvFrontierDetector, acslam::FrontierDetector)
PLUGINLIB_EXPORT_CLASS(acslam::WavefrontFrontierDetector, acslam::FrontierDetector)

#include "acslam/plugins/rrt_frontier_detector.h"

PLUGINLIB_EXPORT_CLASS(acslam::RrtFrontierDetector, acslam::FrontierDetector)

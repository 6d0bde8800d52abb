# Configuration of the frontier_node rostest: both detectors, two filters.
frontier_detectors: [cv, wf]
frontier_filters: [big_enough, pass]
cv:
  plugin: acslam::OpenCvFrontierDetector
  obstacle_margin: 0
wf:
  plugin: acslam::WavefrontFrontierDetector
big_enough:
  plugin: acslam::MinSizeFilter
  min_size: 3
pass:
  plugin: acslam::PassThroughFilter

# Frontier stages of the demo (`scripts/acslam frontiers`) and of frontier_node.
# Each slot lists ids in order; each id's block names its pluginlib type and parameters
# (see `scripts/acslam plugins` for every declared parameter, its default and range).
frontier_detectors: [opencv, wavefront]
frontier_filters: [min_size]

opencv:
  plugin: acslam::OpenCvFrontierDetector
  map: local
  canny_low: 50
  canny_high: 150

wavefront:
  plugin: acslam::WavefrontFrontierDetector
  connectivity: 8

min_size:
  plugin: acslam::MinSizeFilter
  min_size: 10

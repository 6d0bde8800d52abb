# DCM (Batinovic et al., IFAC 2020), the paper's second baseline: decentralized. The robots
# share one map (DCM's single Cartographer map; here the ground robots' merged map) and one
# frontier set, clustered centrally; every robot that needs a goal solves the team's Hungarian
# assignment itself from the shared frontiers and the others' poses and goals, with DCM's cost
# W = max(0, lambda_c d + F - lambda_u IG). No re-localization.
frontier_detectors: [opencv]
frontier_filters: [pass]
server_filters: [blacklist, clusters]
utility_functions: [dcm]
goal_allocators: [decentralized]
relocalization_policies: [none]
path_planners: [ompl]

opencv:
  plugin: acslam::OpenCvFrontierDetector
  map: merged
  split_length: 1.5
pass:
  plugin: acslam::PassThroughFilter
blacklist:
  plugin: acslam::BlacklistFilter
  radius: 0.5
clusters:
  plugin: acslam::MeanShiftFilter      # DCM clusters with a 3 m agglomerative threshold; mean shift stands in
  map: merged
  bandwidth: 1.5
  min_gain: 0.0
  blocked: repair                      # acslam: a centre on speckle moves to its nearest clear member (rrt_exploration deletes it)
dcm:
  plugin: acslam::DcmUtility
  lambda_c: 1.5
  lambda_u: 2.0
  lambda_f: 20.0
  r_f: 8.0
  info_radius: 0.1                     # DCM's launch value (the information term is then negligible)
decentralized:
  plugin: acslam::DecentralizedAllocator
none:
  plugin: acslam::NoRelocalization
ompl:
  plugin: acslam::OmplPlanner
  planner: rrtconnect

executor:
  decision_period: 1.0
experiment:
  slam_rate: 5.0
  lawnmower_spacing: 2.0
  # uav_offline: true (the default): the UAV flies its lawnmower once before the ground robots
  # start, the paper's offline drone map; false: it flies during the exploration

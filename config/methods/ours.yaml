# The paper's method (ICARCV 2024, "Ours"), with the paper's runtime values:
# PER_UNK 60 %, RAD 1 m, MIN_PTS 0, MAX_PTS 5, DIST_THRESH 1 m, D_MAX 1.5 (relative to the
# robot's first edge D-optimality, see the README). Each slot lists plugin ids in order; each
# id's block names its pluginlib type and parameters (`scripts/acslam plugins` lists them all).
frontier_detectors: [opencv]           # OpenCV/Canny on the merged map of the ground robots
frontier_filters: [iou]                # algorithm 2 against the IoU map's frontiers
server_filters: [blacklist, merge_points]
utility_functions: [spanning_tree, path_entropy]   # U = S + eta (1 - H-bar) + exp(-d)
goal_allocators: [choose_goals]
relocalization_policies: [saved_goal]
path_planners: [ompl]

opencv:
  plugin: acslam::OpenCvFrontierDetector
  map: merged
  split_length: 1.5                    # several goals along a long border (the paper adds RRT points)
iou:
  plugin: acslam::IouFrontierFilter
  dist_thresh: 1.0                     # DIST_THRESH
blacklist:
  plugin: acslam::BlacklistFilter
  radius: 0.5
merge_points:
  plugin: acslam::MergePointsFilter
  map: merged
  max_pts: 5                           # MAX_PTS
  min_pts: 0                           # MIN_PTS
  rad: 1.0                             # RAD
  per_unk: 60                          # PER_UNK
spanning_tree:
  plugin: acslam::SpanningTreeUtility  # S of explORB-SLAM, which the paper extends
  map: merged
path_entropy:
  plugin: acslam::PathEntropyUtility
  along: path                          # eta = 10^k from S (eta_mode: auto)
choose_goals:
  plugin: acslam::RewardMatrixAllocator
  dist_thresh: 1.0                     # DIST_THRESH of choose goals
saved_goal:
  plugin: acslam::SavedGoalEntropyPolicy
  d_max: 1.5                           # D_MAX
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

# MEXP: multi-robot explORB-SLAM, the paper's first baseline. One explORB-SLAM per robot with
# no coordination (no MEXP code was published; this is the reading the paper's description
# allows, see the README): each robot detects frontiers on its own map (OpenCV and RRT),
# clusters them with mean shift, scores them with the spanning-tree utility only (U = S) and
# takes its own best (greedy); LOST -> turn in place, then the nearby keyframe that sees most
# map points. Paths are planned on the robot's own map.
frontier_detectors: [opencv, rrt]
frontier_filters: [mean_shift]
server_filters: [blacklist]
utility_functions: [spanning_tree]
goal_allocators: [greedy]
relocalization_policies: [explorb_recovery]
path_planners: [ompl]

opencv:
  plugin: acslam::OpenCvFrontierDetector
  map: local
  min_radius: 5                        # explORB-SLAM keeps enclosing circles > 5 px
rrt:
  plugin: acslam::RrtFrontierDetector
  map: local
  global_eta: 1.0                      # the launch files' eta of the global tree
  local_eta: 0.75                      # ... and of the local tree
mean_shift:
  plugin: acslam::MeanShiftFilter
  map: local
  bandwidth: 0.3
  blocked: repair                      # acslam: a centre on speckle moves to its nearest clear member (rrt_exploration deletes it)
blacklist:
  plugin: acslam::BlacklistFilter
  radius: 0.5
spanning_tree:
  plugin: acslam::SpanningTreeUtility
  map: local
greedy:
  plugin: acslam::GreedyAllocator
explorb_recovery:
  plugin: acslam::ExplorbRecoveryPolicy
ompl:
  plugin: acslam::OmplPlanner
  planner: rrtconnect

executor:
  decision_period: 1.0
  share_frontiers: false               # no coordination: a robot sees only its own frontiers
  plan_on_local_map: true
experiment:
  slam_rate: 5.0
  lawnmower_spacing: 2.0
  # uav_offline: true (the default): the UAV flies its lawnmower once before the ground robots
  # start, the paper's offline drone map; false: it flies during the exploration

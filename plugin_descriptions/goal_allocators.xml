<library path="lib/libacslam_goal_allocators">
  <class name="acslam::RewardMatrixAllocator" type="acslam::RewardMatrixAllocator" base_class_type="acslam::GoalAllocator">
    <description>The paper's choose-goals server: remembers every goal issued; candidates within dist_thresh of one get -inf, the others lose K/d^2 per issued goal (K = max U / number issued); argmax; requests served in robot order.</description>
    <param name="dist_thresh" type="double" default="1.0" min="0" max="100" description="DIST_THRESH (m) to issued goals"/>
    <param name="squared_distance" type="bool" default="false" description="compare dist_thresh with the squared distance, as the authors' code (5.0 there)"/>
  </class>
  <class name="acslam::GreedyAllocator" type="acslam::GreedyAllocator" base_class_type="acslam::GoalAllocator">
    <description>Each robot takes its own best candidate; no coordination (MEXP).</description>
  </class>
  <class name="acslam::DecentralizedAllocator" type="acslam::DecentralizedAllocator" base_class_type="acslam::GoalAllocator">
    <description>DCM: no central server; each robot asking for a goal solves the Hungarian assignment of the robots asking this cycle to the shared candidates (cost = -utility) and keeps its own row. Candidates near another robot's current goal are dropped.</description>
    <param name="exclusion_radius" type="double" default="0.5" min="0" max="100" description="candidates this close (m) to another robot's current goal are not offered"/>
  </class>
</library>

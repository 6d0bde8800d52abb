<library path="lib/libacslam_utility_functions">
  <class name="acslam::PathEntropyUtility" type="acslam::PathEntropyUtility" base_class_type="acslam::UtilityFunction">
    <description>The paper's path-entropy utility: eta * (1 - mean binary entropy of the cells along the planned path) + exp(-decay * length); unknown cells p = 0.10, known p = 0.45; eta = 10^k from the utilities listed before (auto) or fixed.</description>
    <param name="weight" type="double" default="1.0" min="-1000000" max="1000000" description="weight in the executor's sum"/>
    <param name="map" type="string" default="merged" choices="local,merged,iou" description="map the entropy is read from"/>
    <param name="along" type="string" default="path" choices="path,ray" description="the planned path, or the straight ray as the authors' code"/>
    <param name="eta_mode" type="string" default="auto" choices="auto,fixed" description="auto: eta = 10^k, k integer digits of the prior utilities (10 when below 1)"/>
    <param name="eta" type="double" default="1.0" min="0" max="1e12" description="eta when eta_mode is fixed"/>
    <param name="decay" type="double" default="1.0" min="0" max="100" description="distance decay (1/m); the authors' 0.1 per 0.1 m cell"/>
  </class>
  <class name="acslam::InformationGainUtility" type="acslam::InformationGainUtility" base_class_type="acslam::UtilityFunction">
    <description>Information gain: gain * unknown area (m2) within rad of the frontier - distance_cost * path length; -inf when less than per_unk % of the rad window is unknown.</description>
    <param name="weight" type="double" default="1.0" min="-1000000" max="1000000" description="weight in the executor's sum"/>
    <param name="map" type="string" default="merged" choices="local,merged,iou" description="map the gain is measured on"/>
    <param name="rad" type="double" default="1.0" min="0.01" max="100" description="RAD (m)"/>
    <param name="per_unk" type="double" default="0" min="0" max="100" description="PER_UNK (%), 0 = no threshold"/>
    <param name="gain" type="double" default="3.0" min="0" max="1e6" description="multiplier of the unknown area (rrt_exploration info_multiplier)"/>
    <param name="distance_cost" type="double" default="1.0" min="0" max="1e6" description="cost per metre of path"/>
  </class>
  <class name="acslam::SpanningTreeUtility" type="acslam::SpanningTreeUtility" base_class_type="acslam::UtilityFunction">
    <description>MEXP's (explORB-SLAM's) utility: the robot's pose graph hallucinated along the planned path (covisibility edges to keyframes seeing the new nodes' frustums, an odometry chain, all scaled by 1 + sigma); U = n^(1/n) exp(log det L / n) of the anchored weighted Laplacian (edge weights: D-optimality of their information). 0 when LOST or without graph edges.</description>
    <param name="weight" type="double" default="1.0" min="-1000000" max="1000000" description="weight in the executor's sum"/>
    <param name="map" type="string" default="local" choices="local,merged,iou" description="map sigma (unknown fraction near the frontier) is read from"/>
    <param name="node_spacing" type="double" default="3.0" min="0.05" max="100" description="m of path per hallucinated node (the authors: 60 plan points of 0.05 m)"/>
    <param name="sigma_radius" type="double" default="0.5" min="0.01" max="100" description="radius of sigma (m)"/>
    <param name="max_depth" type="double" default="3.0" min="0.1" max="100" description="depth of a hallucinated node's frustum (m)"/>
    <param name="min_covisible" type="int" default="60" min="1" max="100000" description="map points a keyframe must share with a node for an edge (the authors: 150 of ORB-SLAM2's 1000 features; scaled to acslam's 400)"/>
    <param name="full_covisible" type="int" default="160" min="1" max="100000" description="shared points for full edge weight, w = min(1, c / this) (the authors: 400)"/>
    <param name="epsilon" type="double" default="0.001" min="0" max="1" description="regularisation of a disconnected graph's Laplacian"/>
  </class>
  <class name="acslam::DcmUtility" type="acslam::DcmUtility" base_class_type="acslam::UtilityFunction">
    <description>DCM (Batinovic et al.): U = -max(0, lambda_c * path length + F - lambda_u * IG), F = lambda_f exp(-d^2 / 2 r_f^2) for goals within r_f (the other robots' goals, or the robot's own as coded), IG = unknown area within info_radius.</description>
    <param name="weight" type="double" default="1.0" min="-1000000" max="1000000" description="weight in the executor's sum"/>
    <param name="map" type="string" default="merged" choices="local,merged,iou" description="map the information gain is measured on"/>
    <param name="lambda_c" type="double" default="1.5" min="0" max="1e6" description="weight of the distance"/>
    <param name="lambda_u" type="double" default="2.0" min="0" max="1e6" description="weight of the information gain"/>
    <param name="lambda_f" type="double" default="20.0" min="0" max="1e6" description="peak of the goal-proximity term"/>
    <param name="r_f" type="double" default="8.0" min="0" max="1000" description="radius of the goal-proximity term (m)"/>
    <param name="info_radius" type="double" default="0.1" min="0.01" max="100" description="radius of the information gain (m); DCM's launch 0.1"/>
    <param name="goal_term" type="string" default="others" choices="others,own" description="F over the other robots' current goals (the paper), or the robot's own goal (the authors' code)"/>
  </class>
</library>

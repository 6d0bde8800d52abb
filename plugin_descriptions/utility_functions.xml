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
</library>

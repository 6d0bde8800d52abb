<library path="lib/libacslam_relocalization_policies">
  <class name="acslam::SavedGoalEntropyPolicy" type="acslam::SavedGoalEntropyPolicy" base_class_type="acslam::RelocalizationPolicy">
    <description>The paper's algorithm 3: when SLAM is LOST or edge D-opt exceeds d_max, go to the saved goal with the largest 1 - mean entropy along the ray to it.</description>
    <param name="d_max" type="double" default="1.5" min="0" max="1e12" description="D_MAX, in the units of dopt_reference"/>
    <param name="dopt_reference" type="string" default="initial" choices="initial,absolute" description="initial: D-opt relative to the robot's value once its pose graph has reference_edges edges; absolute: as the SLAM reports it"/>
    <param name="reference_edges" type="int" default="50" min="1" max="100000" description="edges in the robot's pose graph before its D-opt becomes the reference (dopt_reference: initial); until then only LOST triggers"/>
    <param name="trigger_on_lost" type="bool" default="true" description="trigger when SLAM is LOST"/>
    <param name="min_saved_goals" type="int" default="1" min="1" max="1000" description="fewest eligible saved goals to trigger (the authors' code: more than 3)"/>
    <param name="min_distance" type="double" default="0.5" min="0" max="100" description="saved goals nearer than this (m) are not eligible"/>
    <param name="cooldown" type="double" default="30" min="0" max="1e6" description="s between two triggers of one robot"/>
    <param name="map" type="string" default="merged" choices="local,merged,iou" description="map the ray entropy is read from"/>
  </class>
  <class name="acslam::NoRelocalization" type="acslam::NoRelocalization" base_class_type="acslam::RelocalizationPolicy">
    <description>Never interrupts exploration.</description>
  </class>
  <class name="acslam::ExplorbRecoveryPolicy" type="acslam::ExplorbRecoveryPolicy" base_class_type="acslam::RelocalizationPolicy">
    <description>explORB-SLAM's lost recovery (MEXP): LOST -> turn in place; still LOST -> the keyframe within the squared-distance ring [min_d2, max_d2] that holds the most map points.</description>
    <param name="min_d2" type="double" default="0.2" min="0" max="10000" description="least squared planar distance (m2) of a recovery keyframe"/>
    <param name="max_d2" type="double" default="2.0" min="0" max="10000" description="largest squared planar distance (m2) of a recovery keyframe"/>
    <param name="max_attempts" type="int" default="2" min="1" max="1000" description="recovery actions per LOST episode before the robot explores on (acslam's addition for liveness)"/>
  </class>
</library>

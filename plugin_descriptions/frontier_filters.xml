<library path="lib/libacslam_frontier_filters">
  <class name="acslam::MinSizeFilter" type="acslam::MinSizeFilter" base_class_type="acslam::FrontierFilter">
    <description>Drops frontiers with fewer cells than min_size (point frontiers count as 1 cell).</description>
    <param name="min_size" type="int" default="5" min="1" max="1000000"
           description="minimum number of frontier cells"/>
  </class>
  <class name="acslam::PassThroughFilter" type="acslam::PassThroughFilter" base_class_type="acslam::FrontierFilter">
    <description>Keeps every frontier: the neutral link of a filter chain.</description>
  </class>
</library>

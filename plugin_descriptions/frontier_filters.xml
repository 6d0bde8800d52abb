<library path="lib/libacslam_frontier_filters">
  <class name="acslam::MinSizeFilter" type="acslam::MinSizeFilter" base_class_type="acslam::FrontierFilter">
    <description>Drops frontiers with fewer cells than min_size (point frontiers count as 1 cell).</description>
    <param name="min_size" type="int" default="5" min="1" max="1000000"
           description="minimum number of frontier cells"/>
  </class>
  <class name="acslam::PassThroughFilter" type="acslam::PassThroughFilter" base_class_type="acslam::FrontierFilter">
    <description>Keeps every frontier: the neutral link of a filter chain.</description>
  </class>
  <class name="acslam::IouFrontierFilter" type="acslam::IouFrontierFilter" base_class_type="acslam::FrontierFilter">
    <description>The paper's algorithm 2: the robot's points, then the OpenCV frontiers of the IoU map, greedily de-duplicated at dist_thresh (a point is kept if it is at least dist_thresh from every kept point).</description>
    <param name="dist_thresh" type="double" default="1.0" min="0" max="100"
           description="DIST_THRESH (m): minimum distance between kept points"/>
    <param name="truncate_to_metres" type="bool" default="false"
           description="truncate every point to whole metres first, as the authors' code does"/>
    <param name="free_threshold" type="int" default="25" min="1" max="100"
           description="IoU-map detector: cells with 0 &lt;= value &lt; this are free"/>
    <param name="occupied_threshold" type="int" default="65" min="1" max="100"
           description="IoU-map detector: cells with value &gt;= this are obstacles"/>
    <param name="canny_low" type="double" default="50" min="0" max="1000" description="IoU-map detector: Canny low threshold"/>
    <param name="canny_high" type="double" default="150" min="0" max="1000" description="IoU-map detector: Canny high threshold"/>
    <param name="obstacle_margin" type="int" default="2" min="0" max="50"
           description="IoU-map detector: edges within this many cells of an obstacle are dropped"/>
  </class>
  <class name="acslam::MergePointsFilter" type="acslam::MergePointsFilter" base_class_type="acslam::FrontierFilter">
    <description>The merge-points server: a unique list of at most max_pts points with at least per_unk % unknown cells within rad (square window); the window grows by rad_step while more than max_pts remain (at most max_steps times), then the max_pts most unknown are kept.</description>
    <param name="map" type="string" default="merged" choices="local,merged,iou" description="map the unknown percentage is measured on"/>
    <param name="max_pts" type="int" default="5" min="1" max="10000" description="MAX_PTS: most points returned"/>
    <param name="min_pts" type="int" default="0" min="0" max="10000" description="MIN_PTS: fewest points returned (refilled with the best dropped ones)"/>
    <param name="rad" type="double" default="1.0" min="0.01" max="100" description="RAD (m): half-side of the window"/>
    <param name="per_unk" type="double" default="60" min="0" max="100" description="PER_UNK (%): least unknown percentage kept"/>
    <param name="rad_step" type="double" default="0.25" min="0" max="100" description="growth of the window per tightening step (m)"/>
    <param name="max_steps" type="int" default="8" min="0" max="1000" description="most tightening steps"/>
    <param name="never_empty" type="bool" default="true" description="keep the best point when none passes (exploration never stops on an empty list)"/>
  </class>
  <class name="acslam::BlacklistFilter" type="acslam::BlacklistFilter" base_class_type="acslam::FrontierFilter">
    <description>Drops frontiers within radius of a goal this robot failed to reach (no progress, timeout or no path); entries expire (executor blacklist_expiry).</description>
    <param name="radius" type="double" default="0.5" min="0" max="100" description="m"/>
  </class>
  <class name="acslam::MeanShiftFilter" type="acslam::MeanShiftFilter" base_class_type="acslam::FrontierFilter">
    <description>rrt_exploration's filter: flat-kernel mean shift of the points (bandwidth), then centres with an occupied cell within clearance or less than min_gain m2 unknown within gain_radius are deleted (or, with blocked: repair, moved to the nearest member point that passes).</description>
    <param name="map" type="string" default="merged" choices="local,merged,iou" description="map the clearance and gain are measured on"/>
    <param name="bandwidth" type="double" default="0.3" min="0.01" max="100" description="mean-shift bandwidth (m)"/>
    <param name="clearance" type="double" default="0.2" min="0" max="10" description="a centre with an occupied cell this close (m) is deleted (the costmap &gt; 70 test)"/>
    <param name="gain_radius" type="double" default="0.5" min="0.01" max="100" description="radius of the gain test (m): 0.5 * info_radius"/>
    <param name="min_gain" type="double" default="0.2" min="0" max="1e6" description="least unknown area (m2) within gain_radius"/>
    <param name="occupied_threshold" type="int" default="65" min="1" max="100" description="cells with value &gt;= this are obstacles"/>
    <param name="blocked" type="string" default="delete" choices="delete,repair" description="a centre that fails the clearance or gain test: deleted (rrt_exploration), or replaced by its cluster's member point nearest to it that passes both (deleted when none does)"/>
  </class>
</library>

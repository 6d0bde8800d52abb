<library path="lib/libacslam_frontier_detectors">
  <class name="acslam::OpenCvFrontierDetector" type="acslam::OpenCvFrontierDetector"
         base_class_type="acslam::FrontierDetector">
    <description>
      The paper's OpenCV detector: the grid as an image, Canny edges, edges next to obstacles
      removed, free cells touching unknown on those edges grouped by contours into frontiers.
    </description>
    <param name="map" type="string" default="local" choices="local,merged,iou"
           description="which map of the context to search"/>
    <param name="free_threshold" type="int" default="25" min="1" max="100"
           description="cells with 0 &lt;= value &lt; this are free"/>
    <param name="occupied_threshold" type="int" default="65" min="1" max="100"
           description="cells with value &gt;= this are obstacles"/>
    <param name="canny_low" type="double" default="50" min="0" max="1000"
           description="Canny hysteresis low threshold (a free/unknown step gives a gradient of 200)"/>
    <param name="canny_high" type="double" default="150" min="0" max="1000"
           description="Canny hysteresis high threshold"/>
    <param name="obstacle_margin" type="int" default="2" min="0" max="50"
           description="edges within this many cells of an obstacle are dropped"/>
    <param name="min_radius" type="double" default="0" min="0" max="1000"
           description="keep a frontier only if its enclosing circle is larger (cells); explORB-SLAM uses 5"/>
    <param name="split_length" type="double" default="0" min="0" max="1000"
           description="split frontiers into pieces about this long (m) so a long border offers several goals; 0 = one frontier per contour"/>
  </class>
  <class name="acslam::WavefrontFrontierDetector" type="acslam::WavefrontFrontierDetector"
         base_class_type="acslam::FrontierDetector">
    <description>
      Wavefront frontier detection: BFS over known free space from the robot; each frontier
      cell met starts a BFS that collects its 8-connected frontier. Finds reachable frontiers only.
    </description>
    <param name="map" type="string" default="local" choices="local,merged,iou"
           description="which map of the context to search"/>
    <param name="free_threshold" type="int" default="25" min="1" max="100"
           description="cells with 0 &lt;= value &lt; this are free"/>
    <param name="occupied_threshold" type="int" default="65" min="1" max="100"
           description="cells with value &gt;= this are obstacles"/>
    <param name="connectivity" type="int" default="8" min="4" max="8"
           description="neighbourhood of the free-space BFS: 4 or 8"/>
    <param name="start_search_radius" type="double" default="1.0" min="0" max="10"
           description="if the robot's cell is not free, start from the nearest free cell within this radius (m)"/>
  </class>
  <class name="acslam::RrtFrontierDetector" type="acslam::RrtFrontierDetector"
         base_class_type="acslam::FrontierDetector">
    <description>
      rrt_exploration's global and local RRT frontier detectors: trees grown over the map's
      extent; a steered segment that reaches unknown space detects a frontier point (the local
      tree is then re-rooted at the robot). Detected points are kept while their cell is unknown.
    </description>
    <param name="map" type="string" default="merged" choices="local,merged,iou"
           description="which map of the context the trees grow on"/>
    <param name="trees" type="string" default="both" choices="both,global,local"
           description="which trees grow"/>
    <param name="global_eta" type="double" default="1.0" min="0.01" max="100"
           description="steering step of the global tree (m); the paper's launch uses 1.0"/>
    <param name="local_eta" type="double" default="0.75" min="0.01" max="100"
           description="steering step of the local tree (m); the paper's launch uses 0.75"/>
    <param name="iterations" type="int" default="100" min="1" max="100000"
           description="samples per tree and decision cycle (the authors' 10 Hz loop makes 10 per second)"/>
    <param name="max_points" type="int" default="300" min="1" max="100000"
           description="detected points remembered per robot (oldest dropped)"/>
    <param name="seed" type="int" default="1" min="0" max="1000000"
           description="seed of the per-robot random generator (combined with the robot index)"/>
    <param name="free_threshold" type="int" default="25" min="1" max="100"
           description="cells with 0 &lt;= value &lt; this are free"/>
    <param name="occupied_threshold" type="int" default="65" min="1" max="100"
           description="cells with value &gt;= this stop a segment as an obstacle"/>
  </class>
</library>

<library path="lib/libacslam_path_planners">
  <class name="acslam::OmplPlanner" type="acslam::OmplPlanner" base_class_type="acslam::PathPlanner">
    <description>OMPL geometric planning in R^2 over the inflated occupancy grid (validity at cell resolution), with path simplification.</description>
    <param name="planner" type="string" default="rrtconnect" choices="rrtconnect,rrt,rrtstar,prmstar,lazyprmstar,bitstar" description="OMPL planner"/>
    <param name="time_limit" type="double" default="1.0" min="0.001" max="60" description="wall-clock s per plan, a safety net only: max_iterations ends the search deterministically, a wall-clock stop would make results depend on the machine's load"/>
    <param name="max_iterations" type="int" default="5000" min="1" max="100000000" description="termination checks per plan (deterministic limit)"/>
    <param name="inflation_radius" type="double" default="0.15" min="0" max="10" description="m of clearance to occupied cells"/>
    <param name="allow_unknown" type="bool" default="true" description="unknown cells are traversable (navfn's default); the path is re-planned as the map fills in"/>
    <param name="occupied_threshold" type="int" default="65" min="1" max="100" description="cells with value &gt;= this are obstacles"/>
    <param name="obstacle_min_neighbours" type="int" default="1" min="0" max="8" description="an occupied cell is an obstacle only with at least this many occupied 8-neighbours (0 keeps single-cell speckle of noisy map points; the laser still avoids them)"/>
    <param name="simplify" type="bool" default="true" description="reduce vertices and shortcut the path"/>
    <param name="start_search_radius" type="double" default="0.6" min="0" max="10" description="m to look for a valid start cell"/>
    <param name="goal_search_radius" type="double" default="0.5" min="0" max="10" description="m to look for a valid goal cell"/>
    <param name="seed" type="int" default="1" min="0" max="4294967295" description="OMPL's random seed (set once per process)"/>
  </class>
</library>

<?xml version="1.0"?>
<package format="3">
  <name>acslam</name>
  <version>0.1.0</version>
  <description>
    Active collaborative visual SLAM: ORB-feature SLAM per robot, OctoMap height-band mapping,
    frontier detection and filtering, goal allocation and re-localization as pluginlib plugins
    chosen in YAML, OMPL planning and an ODE-based lightweight simulator.
  </description>
  <maintainer email="dev@acslam.invalid">acslam developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>pluginlib</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>octomap</depend>
  <depend>ompl</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>tinyxml2</depend>
  <depend>libode-dev</depend>

  <exec_depend>rosbag</exec_depend>  <!-- experiment.launch record:=true; rviz (rviz:=true) is optional -->

  <test_depend>rostest</test_depend>
  <test_depend>rosbag_storage</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <acslam plugin="${prefix}/plugin_descriptions/frontier_detectors.xml"/>
    <acslam plugin="${prefix}/plugin_descriptions/frontier_filters.xml"/>
    <acslam plugin="${prefix}/plugin_descriptions/utility_functions.xml"/>
    <acslam plugin="${prefix}/plugin_descriptions/goal_allocators.xml"/>
    <acslam plugin="${prefix}/plugin_descriptions/relocalization_policies.xml"/>
    <acslam plugin="${prefix}/plugin_descriptions/path_planners.xml"/>
  </export>
</package>

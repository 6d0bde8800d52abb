<launch>
  <!-- One robot's acslam nodes (agent_node: SLAM, mapping, local frontiers and filters, path
       follower, re-localization). On a robot computer: export ROS_MASTER_URI=http://<server>:11311
       and ROS_IP, then roslaunch acslam agent.launch robot:=robot_1 world:=<the team's world file>.
       Interop: map_topic (a nav_msgs/OccupancyGrid from any SLAM; then pose_source:=tf),
       pose_source:=tf with map_frame/base_frame, move_base:=move_base (goals to an external
       move_base instead of the internal path follower). -->
  <!-- glibc malloc tunables: the heap in transparent huge pages and a larger per-thread cache (as
       scripts/acslam sets them; GLIBC_TUNABLES from the environment wins): a few % faster, the same results -->
  <env name="GLIBC_TUNABLES" value="$(optenv GLIBC_TUNABLES glibc.malloc.hugetlb=1:glibc.malloc.tcache_count=2000)"/>
  <arg name="robot"/>
  <arg name="world"/>
  <arg name="method" default="ours"/>
  <arg name="server_timeout" default="1.0"/>
  <arg name="map_topic" default=""/>
  <arg name="pose_source" default="slam"/>
  <arg name="map_frame" default=""/>
  <arg name="base_frame" default=""/>
  <arg name="move_base" default=""/>
  <arg name="required" default="false"/>
  <node pkg="acslam" type="agent_node" name="$(arg robot)_agent" output="screen" required="$(arg required)">
    <param name="robot" value="$(arg robot)"/>
    <param name="world" value="$(arg world)"/>
    <param name="method" value="$(arg method)"/>
    <param name="server_timeout" value="$(arg server_timeout)"/>
    <param name="map_topic" value="$(arg map_topic)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="move_base" value="$(arg move_base)"/>
  </node>
</launch>

<launch>
  <!-- Frontier detection on an OccupancyGrid topic with plugins chosen in a YAML file. -->
  <arg name="config" default="$(find acslam)/config/frontiers.yaml"/>
  <arg name="map_topic" default="map"/>
  <arg name="global_frame" default="map"/>
  <arg name="robot_frame" default="base_link"/>
  <arg name="robot_x" default="0.0"/>
  <arg name="robot_y" default="0.0"/>
  <node pkg="acslam" type="frontier_node" name="frontier_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="global_frame" value="$(arg global_frame)"/>
    <param name="robot_frame" value="$(arg robot_frame)"/>
    <param name="robot_x" value="$(arg robot_x)"/>
    <param name="robot_y" value="$(arg robot_y)"/>
    <remap from="map" to="$(arg map_topic)"/>
  </node>
</launch>

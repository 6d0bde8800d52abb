<launch>
  <!-- The sim_ode world simulator: /clock, tf, odometry, RGB-D cameras and scans per robot. -->
  <arg name="world" default="$(find acslam)/worlds/house.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="rtf" default="1.0"/>
  <arg name="tf_rate" default="50.0"/>
  <arg name="uav_pattern" default="true"/>
  <arg name="uav_hold_heading" default="false"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="acslam" type="sim_ode" name="sim_ode" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rtf" value="$(arg rtf)"/>
    <param name="tf_rate" value="$(arg tf_rate)"/>
    <param name="uav_pattern" value="$(arg uav_pattern)"/>
    <param name="uav_hold_heading" value="$(arg uav_hold_heading)"/>
  </node>
</launch>

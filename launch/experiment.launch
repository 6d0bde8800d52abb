<launch>
  <!-- The paper's experiment, headless: sim_ode world + per-agent ORB SLAM + the exploration
       executor with a method preset, lockstep and faster than real time. Writes
       out/timeseries.csv, out/map.png and out/summary.json. -->
  <arg name="world" default="$(find acslam)/worlds/house.yaml"/>
  <arg name="method" default="ours"/>  <!-- a preset of config/methods or a YAML file -->
  <arg name="seed" default="1"/>
  <arg name="duration" default="900"/>  <!-- s of simulated time -->
  <arg name="out" default="$(env PWD)/results/run"/>
  <arg name="visualize" default="false"/>  <!-- publish ~merged_map, ~ground_map, ~goals for rviz -->
  <arg name="required" default="true"/>  <!-- roslaunch ends with the experiment (false in rostests) -->
  <arg name="linger" default="false"/>    <!-- keep the node up after the end, to read ~summary -->
  <node pkg="acslam" type="experiment" name="experiment" output="screen" required="$(arg required)">
    <param name="world" value="$(arg world)"/>
    <param name="method" value="$(arg method)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="out" value="$(arg out)"/>
    <param name="visualize" value="$(arg visualize)"/>
    <param name="linger" value="$(arg linger)"/>
  </node>
</launch>

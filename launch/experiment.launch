<launch>
  <!-- The paper's experiment, headless: sim_ode world + per-agent ORB SLAM + the exploration
       executor with a method preset, lockstep and faster than real time. Writes
       out/timeseries.csv, out/map.png and out/summary.json. -->
  <!-- glibc malloc tunables: the heap in transparent huge pages and a larger per-thread cache (as
       scripts/acslam sets them; GLIBC_TUNABLES from the environment wins): a few % faster, the same results -->
  <env name="GLIBC_TUNABLES" value="$(optenv GLIBC_TUNABLES glibc.malloc.hugetlb=1:glibc.malloc.tcache_count=2000)"/>
  <arg name="world" default="$(find acslam)/worlds/house.yaml"/>
  <arg name="method" default="ours"/>  <!-- a preset of config/methods or a YAML file -->
  <arg name="seed" default="1"/>
  <arg name="duration" default="900"/>  <!-- s of simulated time -->
  <arg name="out" default="$(env PWD)/results/run"/>
  <!-- publish /clock, tf, maps, trajectories, frontiers, goals, plans and pose graphs (see
       ros/include/acslam/ros/experiment_visualizer.h); implied by rviz and record -->
  <arg name="visualize" default="false"/>
  <arg name="viz_rate" default="1.0"/>  <!-- Hz of simulated time at which they are published -->
  <arg name="rviz" default="false"/>    <!-- start rviz with config/acslam.rviz (apt-get install rviz) -->
  <arg name="record" default="false"/>  <!-- rosbag record of the published topics into bag -->
  <arg name="bag" default="$(arg out)/run.bag"/>
  <arg name="required" default="true"/>  <!-- roslaunch ends with the experiment (false in rostests) -->
  <arg name="linger" default="false"/>    <!-- keep the node up after the end, to read ~summary -->

  <arg name="publish" value="$(eval arg('visualize') or arg('rviz') or arg('record'))"/>
  <!-- the stamps and /clock are the simulated time: rviz and rosbag follow it -->
  <param name="/use_sim_time" value="true" if="$(arg publish)"/>

  <node pkg="acslam" type="experiment" name="experiment" output="screen" required="$(arg required)">
    <param name="world" value="$(arg world)"/>
    <param name="method" value="$(arg method)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="out" value="$(arg out)"/>
    <param name="visualize" value="$(arg publish)"/>
    <param name="viz_rate" value="$(arg viz_rate)"/>
    <param name="linger" value="$(arg linger)"/>
    <param name="hold_s" value="$(eval 3.0 if arg('record') else 0.0)"/>  <!-- let rosbag find every latched topic -->
    <param name="wait_for_recorder_s" value="$(eval 20.0 if arg('record') else 0.0)"/>  <!-- start when rosbag has /clock and /tf -->
    <param if="$(arg record)" name="bag" value="$(arg bag)"/>  <!-- its folder is created before rosbag opens it -->
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find acslam)/config/acslam.rviz"/>

  <!-- roslaunch stops it with SIGINT at shutdown, so the bag is closed (no .bag.active left) -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record" output="log"
        args="--lz4 --output-name=$(arg bag) --regex '/(clock|tf|tf_static)|.*/experiment/.*'"/>
</launch>

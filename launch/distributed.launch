<launch>
  <!-- The paper's architecture on one machine: sim_ode (/clock paced to rtf), one agent_node per
       robot, server_node (merge points, choose goals), map_merger_node, iou_mapper_node, and the
       experiment_monitor that writes summary.json at the end of `duration` and ends the launch.
       scripts/acslam run -\-distributed starts this. Agents are robot_0, robot_1 (robots:=1 or 2)
       and uav_0 (uav:=true), the names of the bundled worlds. On real robots: sim:=false robots:=0
       uav:=false here, and launch/agent.launch on each robot computer. -->
  <!-- glibc malloc tunables: the heap in transparent huge pages and a larger per-thread cache (as
       scripts/acslam sets them; GLIBC_TUNABLES from the environment wins): a few % faster, the same results -->
  <env name="GLIBC_TUNABLES" value="$(optenv GLIBC_TUNABLES glibc.malloc.hugetlb=1:glibc.malloc.tcache_count=2000)"/>
  <arg name="world" default="$(find acslam)/worlds/house.yaml"/>
  <arg name="method" default="ours"/>
  <arg name="seed" default="1"/>
  <arg name="duration" default="900"/>
  <arg name="out" default="results/distributed"/>
  <arg name="rtf" default="4.0"/>
  <arg name="robots" default="2"/>
  <arg name="uav" default="true"/>
  <arg name="agent_timeout" default="10.0"/>
  <arg name="respawn_server" default="false"/>
  <arg name="monitor" default="true"/>
  <arg name="wait_for_agents" default="true"/>
  <arg name="monitor_required" default="true"/>  <!-- false in rostests: the test decides when to end -->
  <arg name="monitor_hold" default="0" doc="wall s the monitor keeps ~summary up after the end"/>
  <arg name="agents_required" default="true"/>   <!-- an agent that fails (e.g. a bad preset) ends the run -->
  <!-- sim:=false on real robots: no sim_ode, no monitor (it needs the ground truth), wall-clock time -->
  <arg name="sim" default="true"/>
  <param name="/use_sim_time" value="$(arg sim)"/>

  <node pkg="acslam" type="sim_ode" name="sim_ode" output="screen" required="true" if="$(arg sim)">
    <param name="world" value="$(arg world)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rtf" value="$(arg rtf)"/>
    <!-- the lockstep experiment's camera settings (experiment::configureCameras) -->
    <param name="camera_rate" value="5.0"/>
    <param name="depth_noise" value="0.0012"/>
    <param name="blur_sigma" value="0.9"/>
    <param name="uav_camera_range" value="8.0"/>
    <param name="wait_for_agents" value="$(arg wait_for_agents)"/>
  </node>
  <node pkg="acslam" type="server_node" name="server" output="screen" respawn="$(arg respawn_server)" respawn_delay="1">
    <param name="world" value="$(arg world)"/>
    <param name="method" value="$(arg method)"/>
    <param name="agent_timeout" value="$(arg agent_timeout)"/>
  </node>
  <node pkg="acslam" type="map_merger_node" name="map_merger" output="screen">
    <param name="world" value="$(arg world)"/>
  </node>
  <node pkg="acslam" type="iou_mapper_node" name="iou_mapper" output="screen">
    <param name="world" value="$(arg world)"/>
  </node>
  <include file="$(find acslam)/launch/agent.launch" if="$(eval int(arg('robots')) >= 1)">
    <arg name="robot" value="robot_0"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="method" value="$(arg method)"/>
    <arg name="required" value="$(arg agents_required)"/>
  </include>
  <include file="$(find acslam)/launch/agent.launch" if="$(eval int(arg('robots')) >= 2)">
    <arg name="robot" value="robot_1"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="method" value="$(arg method)"/>
    <arg name="required" value="$(arg agents_required)"/>
  </include>
  <include file="$(find acslam)/launch/agent.launch" if="$(arg uav)">
    <arg name="robot" value="uav_0"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="method" value="$(arg method)"/>
    <arg name="required" value="$(arg agents_required)"/>
  </include>
  <node pkg="acslam" type="experiment_monitor" name="experiment_monitor" output="screen" required="$(arg monitor_required)"
        if="$(eval arg('monitor') and arg('sim'))">
    <param name="hold_s" value="$(arg monitor_hold)"/>
    <param name="world" value="$(arg world)"/>
    <param name="method" value="$(arg method)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="out" value="$(arg out)"/>
  </node>
</launch>

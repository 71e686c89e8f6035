<launch>
  <!-- The whole mission: simulator and flight software, lockstep on the truth's /clock.
       `adcs_launch mission.launch ...` runs it with a private master, ends it quietly when the
       mission ends and exits with the mission's status (plain roslaunch always exits 0). -->
  <!-- An optional argument has a non-empty default (none, config): roslaunch's argument list
       (its ros-args option, roslaunch/arg_dump.py) shows one with an empty default as required. -->
  <arg name="actuators" default="wheels_and_jets" doc="jets | wheels_and_jets"/>
  <arg name="config_dir" default="$(eval optenv('ADCS_CONFIG_DIR', find('cubesat_adcs') + '/config'))" doc="configuration directory (default: the environment variable ADCS_CONFIG_DIR, else the package's config/)"/>
  <arg name="overrides" default="none" doc="YAML file of parameter overrides, loaded after config_dir's files; none: no overrides"/>
  <arg name="duration" default="0" doc="simulated time [s]; 0: detumbling plus two orbits"/>
  <arg name="seed" default="1" doc="run seed"/>
  <arg name="realtime_factor" default="0" doc="0: lockstep, as fast as the graph allows; r > 0: paced to r x wall clock"/>
  <arg name="in_process" default="false" doc="all nodes as nodelets in one manager"/>
  <arg name="worker_threads" default="1" doc="worker threads of the nodelet manager (in_process)"/>
  <arg name="one_process" default="false" doc="the six nodes of the tick in one process on one thread (adcs_graph), no nodelet manager"/>
  <arg name="rviz" default="false" doc="rviz with the mission markers (launch/rviz.launch)"/>
  <arg name="record" default="false" doc="record the mission into a bag (mission_recorder)"/>
  <arg name="bag" default="$(env HOME)/mission.bag" doc="bag file written when record:=true (default: ~/mission.bag)"/>
  <arg name="record_profile" default="default" doc="full (every topic, every tick: replay.launch needs it) | default (truth and applied commands every tick, the rest at 1 Hz, diagnostics on change) | minimal (truth, applied commands, modes)"/>
  <arg name="end_on_completion" default="true" doc="truth_dynamics ends the ROS graph when the mission ends (adcs_launch sets false and ends the launch itself)"/>
  <arg name="required" default="true" doc="end the launch when a node dies or the mission ends"/>
  <arg name="monitor" default="true" doc="progress lines, transitions and the end-of-mission summary"/>
  <arg name="estimator" default="config" doc="mekf | wahba | config (estimator/type of the configuration, mekf)"/>
  <arg name="faults" default="[]" doc="injected faults as in config mission/faults, e.g. &quot;[star_tracker_blackout start=3000 duration=600]&quot;"/>
  <arg name="respawn" default="false" doc="restart flight-software processes that die (standalone only)"/>
  <arg name="summary_file" default="none" doc="the monitor also writes its summary to this file; none: no file"/>
  <arg name="required_nodes" default="$(eval '[gyro, star_tracker, estimator, mode_manager, allocator' + (', mission_monitor' if arg('monitor') else '') + (', mission_recorder' if arg('record') else '') + ']')"
       doc="nodes the truth waits for before the first tick"/>

  <include file="$(find cubesat_adcs)/launch/config.launch">
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="faults" value="$(arg faults)"/>
    <arg name="estimator" value="$(arg estimator)"/>
  </include>

  <!-- One process: every message stays in memory; every node's inputs come from it. -->
  <param if="$(arg in_process)" name="adcs/manager" value="/adcs_manager"/>
  <node if="$(arg in_process)" pkg="nodelet" type="nodelet" name="adcs_manager" args="manager" required="$(arg required)" output="log">
    <param name="num_worker_threads" value="$(arg worker_threads)"/>
  </node>
  <param if="$(arg one_process)" name="adcs/manager" value="/adcs_graph"/>
  <!-- The monitor runs in adcs_graph too (its per-tick inputs then cost no serialization),
       so that process's output goes to the screen when the monitor is on. -->
  <node if="$(arg one_process)" pkg="cubesat_adcs" type="adcs_graph" name="adcs_graph" required="$(arg required)" output="$(eval 'screen' if monitor else 'log')">
    <rosparam param="nodes" subst_value="true">$(eval '[truth_dynamics, gyro, star_tracker, estimator, mode_manager, allocator' + (', mission_monitor' if arg('monitor') else '') + ']')</rosparam>
  </node>
  <include file="$(find cubesat_adcs)/launch/sim.launch">
    <arg name="load_config" value="false"/>
    <arg name="start_nodes" value="$(eval not one_process)"/>
    <arg name="in_process" value="$(arg in_process)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="required_nodes" value="$(arg required_nodes)"/>
    <arg name="end_on_completion" value="$(arg end_on_completion)"/>
    <arg name="monitor" value="$(arg monitor)"/>
    <arg name="title" value="ROS graph, actuators $(arg actuators), seed $(arg seed)"/>
    <arg name="summary_file" value="$(arg summary_file)"/>
  </include>
  <include file="$(find cubesat_adcs)/launch/fsw.launch">
    <arg name="actuators" value="$(arg actuators)"/>
    <arg name="in_process" value="$(arg in_process)"/>
    <arg name="start_nodes" value="$(eval not one_process)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <node if="$(arg record)" pkg="cubesat_adcs" type="mission_recorder_node" name="mission_recorder" output="log">
    <param name="bag" value="$(arg bag)"/>
    <param name="profile" value="$(arg record_profile)"/>
    <param name="actuators" value="$(arg actuators)"/>
  </node>
  <include if="$(arg rviz)" file="$(find cubesat_adcs)/launch/rviz.launch"/>
</launch>

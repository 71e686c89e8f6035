<launch>
  <!-- Simulator side: truth dynamics (owns /clock) and the sensor models, with the ground
       monitor. Alone, it is the simulator host of a hardware-in-the-loop bench: it loads the
       configuration and waits for the flight software (fsw.launch) on the same master. -->
  <!-- An optional argument has a non-empty default (none, config): roslaunch's argument list
       (its ros-args option, roslaunch/arg_dump.py) shows one with an empty default as required. -->
  <arg name="in_process" default="false" doc="load the nodes as nodelets into the manager"/>
  <arg name="manager" default="adcs_manager" doc="nodelet manager name (in_process)"/>
  <arg name="start_nodes" default="true" doc="false: only the parameters (mission.launch one_process:=true runs the nodes in adcs_graph)"/>
  <arg name="end_on_completion" default="true" doc="truth_dynamics ends the ROS graph when the mission ends (adcs_launch sets false and ends the launch itself)"/>
  <arg name="required" default="true" doc="end the launch when a node of this side dies"/>
  <arg name="load_config" default="true" doc="load the configuration (false when an including launch already did)"/>
  <arg name="config_dir" default="$(eval optenv('ADCS_CONFIG_DIR', find('cubesat_adcs') + '/config'))" doc="configuration directory"/>
  <arg name="overrides" default="none" doc="YAML override file (config.launch); none: no overrides"/>
  <arg name="duration" default="0" doc="simulated time [s]; 0: detumbling plus two orbits"/>
  <arg name="seed" default="1" doc="run seed"/>
  <arg name="realtime_factor" default="0" doc="0: lockstep; r > 0: paced to r x wall clock"/>
  <arg name="faults" default="[]" doc="injected faults (config.launch)"/>
  <arg name="estimator" default="config" doc="mekf | wahba | config, for the flight software (config.launch)"/>
  <arg name="monitor" default="true" doc="progress lines, transitions and the summary (mission_monitor)"/>
  <arg name="title" default="simulator, seed $(arg seed)" doc="title of the monitor's lines"/>
  <arg name="summary_file" default="none" doc="the monitor also writes its summary here; none: no file"/>
  <arg name="required_nodes" default="$(eval '[gyro, star_tracker, estimator, mode_manager, allocator' + (', mission_monitor' if arg('monitor') else '') + ']')"
       doc="nodes the truth waits for (adcs/ready) before the first tick"/>

  <include if="$(arg load_config)" file="$(find cubesat_adcs)/launch/config.launch">
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="faults" value="$(arg faults)"/>
    <arg name="estimator" value="$(arg estimator)"/>
  </include>

  <rosparam param="truth_dynamics/required_nodes" subst_value="true">$(arg required_nodes)</rosparam>
  <param name="truth_dynamics/end_on_completion" value="$(arg end_on_completion)"/>
  <group if="$(eval start_nodes and not in_process)">
    <node pkg="cubesat_adcs" type="truth_dynamics_node" name="truth_dynamics" required="$(arg required)" output="log"/>
    <node pkg="cubesat_adcs" type="gyro_node" name="gyro" required="$(arg required)" output="log"/>
    <node pkg="cubesat_adcs" type="star_tracker_node" name="star_tracker" required="$(arg required)" output="log"/>
  </group>
  <group if="$(eval start_nodes and in_process)">
    <node pkg="nodelet" type="nodelet" name="truth_dynamics" args="load cubesat_adcs/TruthDynamics $(arg manager)" required="$(arg required)" output="log"/>
    <node pkg="nodelet" type="nodelet" name="gyro" args="load cubesat_adcs/Gyro $(arg manager)" required="$(arg required)" output="log"/>
    <node pkg="nodelet" type="nodelet" name="star_tracker" args="load cubesat_adcs/StarTracker $(arg manager)" required="$(arg required)" output="log"/>
  </group>
  <param name="mission_monitor/title" value="$(arg title)"/>
  <param name="mission_monitor/summary_file" value="$(eval '' if arg('summary_file') in ('', 'none') else arg('summary_file'))"/>
  <node if="$(eval monitor and start_nodes)" pkg="cubesat_adcs" type="mission_monitor_node" name="mission_monitor" output="screen"/>
</launch>

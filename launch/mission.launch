<launch>
  <!-- The whole mission: simulator and flight software, lockstep on the truth's /clock. -->
  <arg name="actuators" default="wheels_and_jets" doc="jets | wheels_and_jets"/>
  <arg name="duration" default="0" doc="simulated time [s]; 0: detumbling plus two orbits"/>
  <arg name="seed" default="1"/>
  <arg name="realtime_factor" default="0"/>
  <arg name="in_process" default="false" doc="all nodes as nodelets in one manager"/>
  <arg name="rviz" default="false" doc="rviz with the mission markers (launch/rviz.launch)"/>
  <arg name="record" default="false"/>
  <arg name="bag" default="$(env HOME)/mission.bag"/>
  <arg name="required" default="true" doc="end the launch when a node dies or the mission ends"/>
  <arg name="monitor" default="true" doc="progress lines and the end-of-mission summary"/>
  <arg name="faults" default="[]" doc="injected faults as in config mission/faults, e.g. &quot;[star_tracker_blackout start=3000 duration=600]&quot;"/>
  <arg name="respawn" default="false" doc="restart flight-software processes that die (standalone only)"/>
  <arg name="summary_file" default=""/>
  <arg name="required_nodes" default="$(eval '[gyro, star_tracker, estimator, mode_manager, allocator' + (', mission_monitor' if arg('monitor') else '') + (', mission_recorder' if arg('record') else '') + ']')"
       doc="nodes the truth waits for before the first tick"/>

  <include file="$(find cubesat_adcs)/launch/config.launch">
    <arg name="duration" value="$(arg duration)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="faults" value="$(arg faults)"/>
  </include>

  <!-- Four worker threads: truth_dynamics passes sensor fault requests on to the sensor
       nodes' services from inside its own service call. -->
  <node if="$(arg in_process)" pkg="nodelet" type="nodelet" name="adcs_manager" args="manager" required="$(arg required)" output="screen">
    <param name="num_worker_threads" value="4"/>
  </node>
  <include file="$(find cubesat_adcs)/launch/sim.launch">
    <arg name="in_process" value="$(arg in_process)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="required_nodes" value="$(arg required_nodes)"/>
  </include>
  <include file="$(find cubesat_adcs)/launch/fsw.launch">
    <arg name="actuators" value="$(arg actuators)"/>
    <arg name="in_process" value="$(arg in_process)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <node if="$(arg monitor)" pkg="cubesat_adcs" type="mission_monitor_node" name="mission_monitor" output="screen">
    <param name="title" value="ROS graph, actuators $(arg actuators), seed $(arg seed)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
  </node>
  <node if="$(arg record)" pkg="cubesat_adcs" type="mission_recorder_node" name="mission_recorder" output="screen">
    <param name="bag" value="$(arg bag)"/>
  </node>
  <include if="$(arg rviz)" file="$(find cubesat_adcs)/launch/rviz.launch"/>
</launch>

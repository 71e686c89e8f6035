<launch>
  <!-- Flight software: estimator, mode manager, allocator. They read only the on-board view
       of the configuration (the nominal values and onboard/ overrides) that the simulator
       side loaded on the shared master. Alone, it is the flight computer of a
       hardware-in-the-loop bench (README "Hardware in the loop"). -->
  <arg name="actuators" default="wheels_and_jets" doc="jets | wheels_and_jets"/>
  <arg name="in_process" default="false" doc="load the nodes as nodelets into the manager"/>
  <arg name="manager" default="adcs_manager" doc="nodelet manager name (in_process)"/>
  <arg name="required" default="true" doc="end the launch when a flight-software node dies"/>
  <arg name="respawn" default="false" doc="restart a flight-software process that dies (standalone nodes; then not required)"/>
  <arg name="start_nodes" default="true" doc="false: only the parameters (mission.launch one_process:=true runs the nodes in adcs_graph)"/>
  <arg name="req" value="$(eval arg('required') and not arg('respawn'))"/>

  <param name="mode_manager/actuators" value="$(arg actuators)"/>
  <group if="$(eval start_nodes and not in_process)">
    <node pkg="cubesat_adcs" type="estimator_node" name="estimator" required="$(arg req)" respawn="$(arg respawn)" output="log"/>
    <node pkg="cubesat_adcs" type="mode_manager_node" name="mode_manager" required="$(arg req)" respawn="$(arg respawn)" output="log"/>
    <node pkg="cubesat_adcs" type="allocator_node" name="allocator" required="$(arg req)" respawn="$(arg respawn)" output="log"/>
  </group>
  <group if="$(eval start_nodes and in_process)">
    <node pkg="nodelet" type="nodelet" name="estimator" args="load cubesat_adcs/Estimator $(arg manager)" required="$(arg required)" output="log"/>
    <node pkg="nodelet" type="nodelet" name="mode_manager" args="load cubesat_adcs/ModeManager $(arg manager)" required="$(arg required)" output="log"/>
    <node pkg="nodelet" type="nodelet" name="allocator" args="load cubesat_adcs/Allocator $(arg manager)" required="$(arg required)" output="log"/>
  </group>
</launch>

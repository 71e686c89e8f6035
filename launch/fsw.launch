<launch>
  <!-- Flight software: estimator, mode manager, allocator. Alone, it runs against a
       simulator on another machine (see the README's HIL section). -->
  <arg name="actuators" default="wheels_and_jets" doc="jets | wheels_and_jets"/>
  <arg name="in_process" default="false"/>
  <arg name="manager" default="adcs_manager"/>
  <arg name="required" default="true"/>
  <arg name="respawn" default="false" doc="restart a flight-software process that dies (standalone nodes; then not required)"/>
  <arg name="req" value="$(eval arg('required') and not arg('respawn'))"/>

  <group unless="$(arg in_process)">
    <node pkg="cubesat_adcs" type="estimator_node" name="estimator" required="$(arg req)" respawn="$(arg respawn)" output="screen"/>
    <node pkg="cubesat_adcs" type="mode_manager_node" name="mode_manager" required="$(arg req)" respawn="$(arg respawn)" output="screen">
      <param name="actuators" value="$(arg actuators)"/>
    </node>
    <node pkg="cubesat_adcs" type="allocator_node" name="allocator" required="$(arg req)" respawn="$(arg respawn)" output="screen"/>
  </group>
  <group if="$(arg in_process)">
    <node pkg="nodelet" type="nodelet" name="estimator" args="load cubesat_adcs/Estimator $(arg manager)" required="$(arg required)" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="mode_manager" args="load cubesat_adcs/ModeManager $(arg manager)" required="$(arg required)" output="screen">
      <param name="actuators" value="$(arg actuators)"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="allocator" args="load cubesat_adcs/Allocator $(arg manager)" required="$(arg required)" output="screen"/>
  </group>
</launch>

<launch>
  <!-- Simulator side: truth dynamics (owns /clock) and the sensor models. -->
  <arg name="in_process" default="false" doc="load the nodes as nodelets into manager"/>
  <arg name="manager" default="adcs_manager"/>
  <arg name="required" default="true"/>
  <arg name="required_nodes" default="[gyro, star_tracker, estimator, mode_manager, allocator]"/>

  <group unless="$(arg in_process)">
    <node pkg="cubesat_adcs" type="truth_dynamics_node" name="truth_dynamics" required="$(arg required)" output="screen">
      <rosparam param="required_nodes" subst_value="true">$(arg required_nodes)</rosparam>
    </node>
    <node pkg="cubesat_adcs" type="gyro_node" name="gyro" required="$(arg required)" output="screen"/>
    <node pkg="cubesat_adcs" type="star_tracker_node" name="star_tracker" required="$(arg required)" output="screen"/>
  </group>
  <group if="$(arg in_process)">
    <node pkg="nodelet" type="nodelet" name="truth_dynamics" args="load cubesat_adcs/TruthDynamics $(arg manager)" required="$(arg required)" output="screen">
      <rosparam param="required_nodes" subst_value="true">$(arg required_nodes)</rosparam>
    </node>
    <node pkg="nodelet" type="nodelet" name="gyro" args="load cubesat_adcs/Gyro $(arg manager)" required="$(arg required)" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="star_tracker" args="load cubesat_adcs/StarTracker $(arg manager)" required="$(arg required)" output="screen"/>
  </group>
</launch>

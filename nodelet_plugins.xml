<!-- One library per side of the hardware-in-the-loop split (CMakeLists.txt). -->
<class_libraries>
<library path="lib/libadcs_nodes_plant">
  <class name="cubesat_adcs/TruthDynamics" type="adcs::nodes::TruthDynamicsNodelet" base_class_type="nodelet::Nodelet">
    <description>Truth dynamics, /clock owner, lockstep tick, tf frames.</description>
  </class>
  <class name="cubesat_adcs/Gyro" type="adcs::nodes::GyroNodelet" base_class_type="nodelet::Nodelet">
    <description>Gyro model (sensor_msgs/Imu).</description>
  </class>
  <class name="cubesat_adcs/StarTracker" type="adcs::nodes::StarTrackerNodelet" base_class_type="nodelet::Nodelet">
    <description>Star tracker model.</description>
  </class>
</library>
<library path="lib/libadcs_nodes_fsw">
  <class name="cubesat_adcs/Estimator" type="adcs::nodes::EstimatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Wahba / gyro propagation / extended state observer.</description>
  </class>
  <class name="cubesat_adcs/ModeManager" type="adcs::nodes::ModeManagerNodelet" base_class_type="nodelet::Nodelet">
    <description>Mode machine, guidance and control laws.</description>
  </class>
  <class name="cubesat_adcs/Allocator" type="adcs::nodes::AllocatorNodelet" base_class_type="nodelet::Nodelet">
    <description>Jet selection, wheel allocation, desaturation.</description>
  </class>
</library>
<library path="lib/libadcs_nodes_ground">
  <class name="cubesat_adcs/MissionMonitor" type="adcs::nodes::MissionMonitorNodelet" base_class_type="nodelet::Nodelet">
    <description>Progress lines and the end-of-mission summary.</description>
  </class>
  <class name="cubesat_adcs/MissionRecorder" type="adcs::nodes::MissionRecorderNodelet" base_class_type="nodelet::Nodelet">
    <description>Records every topic of the graph into one bag, nothing dropped.</description>
  </class>
</library>
</class_libraries>

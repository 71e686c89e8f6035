<launch>
  <!-- The configuration every node reads: config/*.yaml on the parameter server (global
       namespaces mission, orbit, environment, ...) and the directory relative file names
       in it are resolved against. Scenario overrides come in as arguments. -->
  <arg name="duration" default="0" doc="simulated time [s]; 0: detumbling plus two orbits"/>
  <arg name="seed" default="1" doc="run seed"/>
  <arg name="realtime_factor" default="0" doc="0: lockstep as fast as possible; r: paced to r x wall clock"/>
  <arg name="config_dir" default="$(find cubesat_adcs)/config"/>
  <arg name="faults" default="[]" doc="injected faults, a YAML list as in mission/faults, e.g. &quot;[wheel_failed unit=2 start=4000]&quot;"/>

  <param name="/use_sim_time" value="true"/>
  <param name="adcs/config_dir" value="$(arg config_dir)"/>
  <rosparam command="load" file="$(arg config_dir)/mission.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/orbit.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/environment.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/spacecraft.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/actuators.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/sensors.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/estimator.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/control.yaml"/>
  <rosparam command="load" file="$(arg config_dir)/allocation.yaml"/>
  <param name="mission/duration_s" type="double" value="$(arg duration)"/>
  <param name="mission/seed" type="int" value="$(arg seed)"/>
  <param name="mission/realtime_factor" type="double" value="$(arg realtime_factor)"/>
  <rosparam param="mission/faults" subst_value="true">$(arg faults)</rosparam>
</launch>

<launch>
  <!-- The configuration every node reads: config/*.yaml on the parameter server (global
       namespaces mission, orbit, environment, ...), an optional override file on top (it may
       hold nominal keys and the plant/ and onboard/ override trees: docs/architecture.md
       "Configuration"), and the scenario arguments. -->
  <!-- An optional argument has a non-empty default (none, config): roslaunch's argument list
       (its ros-args option, roslaunch/arg_dump.py) shows one with an empty default as required. -->
  <arg name="config_dir" default="$(eval optenv('ADCS_CONFIG_DIR', find('cubesat_adcs') + '/config'))"
       doc="directory of the configuration files (default: the environment variable ADCS_CONFIG_DIR, else the package's config/)"/>
  <arg name="overrides" default="none" doc="YAML file loaded after config_dir's files, e.g. plant: {spacecraft: {mass_kg: 8.2}}; none: no overrides"/>
  <arg name="duration" default="0" doc="simulated time [s]; 0: detumbling plus two orbits (mission/default_duration)"/>
  <arg name="seed" default="1" doc="run seed (every random source of the plant derives from it)"/>
  <arg name="realtime_factor" default="0" doc="0: lockstep as fast as possible; r > 0: paced to r x wall clock"/>
  <arg name="estimator" default="config" doc="mekf | wahba | config (estimator/type of the configuration)"/>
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
  <rosparam if="$(eval arg('overrides') not in ('', 'none'))" command="load" file="$(arg overrides)"/>
  <!-- The simulator side checks the file's top-level names too (a misspelt `plnt:` lands
       outside every configuration namespace the nodes read). -->
  <param if="$(eval arg('overrides') not in ('', 'none'))" name="adcs/overrides_file" value="$(arg overrides)"/>
  <param name="mission/duration_s" type="double" value="$(arg duration)"/>
  <param name="mission/seed" type="int" value="$(arg seed)"/>
  <param name="mission/realtime_factor" type="double" value="$(arg realtime_factor)"/>
  <rosparam param="mission/faults" subst_value="true">$(arg faults)</rosparam>
  <param if="$(eval arg('estimator') not in ('', 'config'))" name="estimator/type" value="$(arg estimator)"/>
</launch>

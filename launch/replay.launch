<launch>
  <!-- Offline re-estimation: play the recorded sensor topics and the allocator's record of its
       commands (fsw/allocation) of a mission bag
       (rosbag play with the recorded clock) into a fresh estimator that reads the current
       configuration, so a user can retune it. The replayed estimate is published on
       replay/attitude, next to the recorded fsw/attitude in the bag. At the default rate of
       10 a full default-mission bag (13,914 sim-s) plays in about 23 minutes. The launch ends
       when the player has played the bag: `adcs_launch replay.launch bag:=...` ends it quietly
       (exit 0, "player ended"); plain roslaunch ends it through the player's required flag,
       with roslaunch's red "REQUIRED process [player-N] has died" banner. -->
  <!-- An optional argument has a non-empty default (none, config): roslaunch's argument list
       (its ros-args option, roslaunch/arg_dump.py) shows one with an empty default as required. -->
  <arg name="bag" doc="mission bag recorded with record:=true"/>
  <arg name="rate" default="10" doc="playback speed, x real time"/>
  <arg name="config_dir" default="$(eval optenv('ADCS_CONFIG_DIR', find('cubesat_adcs') + '/config'))" doc="configuration directory the fresh estimator reads"/>
  <arg name="required" default="true" doc="end the launch when the player has played the bag (adcs_launch sets false and ends it itself)"/>
  <arg name="overrides" default="none" doc="YAML override file, e.g. onboard: {estimator: {k_a_1_s: 0.1}}; none: no overrides"/>

  <include file="$(find cubesat_adcs)/launch/config.launch">
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="overrides" value="$(arg overrides)"/>
  </include>
  <!-- The inputs come from the bag player, not from the graph's nodes. -->
  <param name="adcs/trusted_publisher" value="/player"/>
  <node pkg="cubesat_adcs" type="estimator_node" name="replay_estimator" output="screen">
    <remap from="fsw/attitude" to="replay/attitude"/>
    <remap from="fsw/faults" to="replay/faults"/>
    <remap from="fsw/estimator_health" to="replay/estimator_health"/>
    <param name="command_wait_ticks" value="100000"/>
  </node>
  <node pkg="rosbag" type="play" name="player" required="$(arg required)" output="screen"
        args="--clock --quiet --delay=1 --queue=100000 --rate=$(arg rate) --wait-for-subscribers $(arg bag) --topics /sensors/gyro /sensors/star_tracker /sensors/wheels /fsw/allocation"/>
</launch>

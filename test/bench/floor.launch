<launch>
  <!-- Middleware floor of the lockstep graph (scripts/bench_floor): FloorDriver and hops-1
       FloorHops pass one message round after round, nothing else. mode:=in_process: nodelets
       in one manager with `threads` worker threads (as mission.launch in_process:=true);
       mode:=standalone: one process per node, TCPROS on loopback with tcpNoDelay;
       mode:=one_thread: every node in the driver's process on its one spinner thread, no
       nodelet manager (roscpp's own floor). The driver appends its JSON line to `out` and ends
       the launch. -->
  <arg name="mode" default="in_process" doc="in_process | standalone | one_thread"/>
  <arg name="hops" default="5" doc="messages per round, 2..8 (5: truth, sensor, estimator, mode manager, allocator, truth)"/>
  <arg name="threads" default="1" doc="worker threads of the nodelet manager (in_process)"/>
  <arg name="rounds" default="20000" doc="measured rounds, after the warm-up"/>
  <arg name="warmup" default="2000" doc="rounds run before measuring"/>
  <arg name="msg" default="chain" doc="chain (the graph's message types) | truth (TruthState on every hop) | empty (std_msgs/Empty)"/>
  <arg name="by_value" default="false" doc="publish by value (serialized even in process) instead of by const shared_ptr"/>
  <arg name="out" default="" doc="file the driver appends its JSON line to"/>
  <arg name="label" default="$(arg mode)" doc="label of the JSON line"/>
  <arg name="check" value="$(eval 1 if mode in ('in_process', 'standalone', 'one_thread') and 2 &lt;= hops &lt;= 8 else int('floor.launch: mode in_process, standalone or one_thread; hops 2..8'))"/>
  <arg name="nodelet" value="$(eval mode == 'in_process')"/>
  <arg name="separate" value="$(eval mode != 'one_thread')" doc="hops outside the driver's process"/>
  <arg name="pkg" value="$(eval 'nodelet' if nodelet else 'cubesat_adcs')"/>
  <arg name="hop" value="$(eval 'nodelet' if nodelet else 'floor_hop')"/>
  <arg name="hop_args" value="$(eval 'load cubesat_adcs/FloorHop floor_manager' if nodelet else '')"/>

  <group ns="floor">
    <param name="hops" value="$(arg hops)"/>
    <param name="msg" value="$(arg msg)"/>
    <param name="by_value" value="$(arg by_value)"/>
    <node if="$(arg nodelet)" pkg="nodelet" type="nodelet" name="floor_manager" args="manager" required="true" output="screen">
      <param name="num_worker_threads" value="$(arg threads)"/>
    </node>
    <node name="driver" pkg="$(arg pkg)" type="$(eval 'nodelet' if nodelet else 'floor_driver')" args="$(eval 'load cubesat_adcs/FloorDriver floor_manager' if nodelet else '')" required="true" output="screen">
      <param name="rounds" value="$(arg rounds)"/>
      <param name="warmup" value="$(arg warmup)"/>
      <param name="out_file" value="$(arg out)"/>
      <param name="label" value="$(arg label)"/>
      <param name="local_hops" value="$(eval mode == 'one_thread')"/>
      <remap from="~out" to="m0"/>
      <remap from="~in" to="$(eval 'm%d' % (hops - 1))"/>
    </node>
    <node if="$(arg separate)" name="hop1" pkg="$(arg pkg)" type="$(arg hop)" args="$(arg hop_args)" required="true" output="log">
      <param name="stage" value="1"/><remap from="~in" to="m0"/><remap from="~out" to="m1"/>
    </node>
    <node if="$(eval separate and hops > 2)" name="hop2" pkg="$(arg pkg)" type="$(arg hop)" args="$(arg hop_args)" required="true" output="log">
      <param name="stage" value="2"/><remap from="~in" to="m1"/><remap from="~out" to="m2"/>
    </node>
    <node if="$(eval separate and hops > 3)" name="hop3" pkg="$(arg pkg)" type="$(arg hop)" args="$(arg hop_args)" required="true" output="log">
      <param name="stage" value="3"/><remap from="~in" to="m2"/><remap from="~out" to="m3"/>
    </node>
    <node if="$(eval separate and hops > 4)" name="hop4" pkg="$(arg pkg)" type="$(arg hop)" args="$(arg hop_args)" required="true" output="log">
      <param name="stage" value="4"/><remap from="~in" to="m3"/><remap from="~out" to="m4"/>
    </node>
    <node if="$(eval separate and hops > 5)" name="hop5" pkg="$(arg pkg)" type="$(arg hop)" args="$(arg hop_args)" required="true" output="log">
      <param name="stage" value="5"/><remap from="~in" to="m4"/><remap from="~out" to="m5"/>
    </node>
    <node if="$(eval separate and hops > 6)" name="hop6" pkg="$(arg pkg)" type="$(arg hop)" args="$(arg hop_args)" required="true" output="log">
      <param name="stage" value="6"/><remap from="~in" to="m5"/><remap from="~out" to="m6"/>
    </node>
    <node if="$(eval separate and hops > 7)" name="hop7" pkg="$(arg pkg)" type="$(arg hop)" args="$(arg hop_args)" required="true" output="log">
      <param name="stage" value="7"/><remap from="~in" to="m6"/><remap from="~out" to="m7"/>
    </node>
  </group>
</launch>

<launch>
  <!-- rviz on the mission: the marker node viz_markers (viz/markers) and rviz with
       rviz/mission.rviz (fixed frame lvlh, camera on the spacecraft). Included by
       mission.launch when rviz:=true; alone, it attaches to a running mission (it needs the
       mission's parameters from config.launch and /use_sim_time). -->
  <!-- An optional argument has a non-empty default (none, config): roslaunch's argument list
       (its ros-args option, roslaunch/arg_dump.py) shows one with an empty default as required. -->
  <arg name="config" default="$(find cubesat_adcs)/rviz/mission.rviz" doc="rviz display config"/>
  <arg name="rviz_args" default="none" doc="extra rviz command-line arguments; none: no extra arguments"/>

  <node pkg="cubesat_adcs" type="viz_markers" name="viz_markers">
    <!-- [Hz] marker updates per WALL second (the sim runs up to ~100x real time) -->
    <param name="publish_rate_hz" type="double" value="10.0"/>
    <!-- [m] drawn solar panel, BODY x by y: 0.1 m^2 (spacecraft.yaml panel_plus area) -->
    <rosparam param="panel_size_m">[0.4, 0.25]</rosparam>
    <!-- [m] drawn panel thickness: blue cells on +z, grey back -->
    <param name="panel_thickness_m" type="double" value="0.006"/>
    <!-- [m] Sun direction arrow, the SUN frame's z axis, labelled at its tip; short enough to
         stay in the default view -->
    <param name="sun_arrow_length_m" type="double" value="0.5"/>
    <!-- [m] axes at the spacecraft, each labelled at its tip: BODY (the panel reaches 0.2 m
         along x from the CoM), LVLH x, y, z and SUN x and y (z is the Sun arrow above). Of
         different lengths, so that labels stay apart where axes align: Sun pointing turns
         BODY onto SUN, SUN y is always within the Sun's beta angle of LVLH y, and LVLH z is
         shorter than the Sun arrow for a Sun overhead -->
    <param name="body_axis_length_m" type="double" value="0.22"/>
    <rosparam param="lvlh_axis_length_m">[0.45, 0.45, 0.3]</rosparam>
    <param name="sun_axis_length_m" type="double" value="0.36"/>
    <!-- [-] the bus outline at the estimated attitude (body_est), this many times the bus,
         so that it shows around the true outline -->
    <param name="body_est_outline_scale" type="double" value="1.08"/>
    <!-- [-] ECI axes in the inset, from the Earth's centre, in (inset) Earth radii -->
    <param name="eci_axis_length_earth_radii" type="double" value="1.9"/>
    <!-- [m] wheel momentum arrow at |h| = actuators/wheels/max_momentum_nms -->
    <param name="wheel_arrow_length_at_limit_m" type="double" value="0.5"/>
    <!-- [-] the wheel arrow turns red above this fraction of the momentum limit -->
    <param name="saturation_warning_fraction" type="double" value="0.9"/>
    <!-- [m] wheel label at the arrow tip, at least this far out along the spin axis -->
    <param name="wheel_label_distance_m" type="double" value="0.12"/>
    <!-- [m] plume of a jet open during a whole update interval -->
    <param name="jet_plume_length_m" type="double" value="0.18"/>
    <!-- [-] inset Earth and orbit, 1:40 000 000: R = 0.16 m, orbit radius 0.17 m -->
    <param name="inset_scale" type="double" value="2.5e-8"/>
    <!-- [m] inset Earth centre below the spacecraft, along LVLH -z (nadir) -->
    <param name="inset_depth_m" type="double" value="0.45"/>
    <!-- [s] orbit trail: one point per this much simulated time -->
    <param name="trail_sample_s" type="double" value="20.0"/>
    <!-- [-] orbit trail length: 600 x 20 s = 2.1 orbits of 5677 s -->
    <param name="trail_max_points" type="int" value="600"/>
    <!-- [m] height of a text line -->
    <param name="text_height_m" type="double" value="0.04"/>
    <!-- [m] status text, LVLH from the spacecraft: upper left in the default view -->
    <rosparam param="text_offset_m">[-0.2, 0.29, 0.2]</rosparam>
  </node>
  <!-- rviz 1.14 looks for the optional package media_export (extra Ogre media paths) at every
       start, unconditionally (RenderSystem::setupResources), through librospack without its
       quiet flag: without such a package (Debian ships none) that prints
         [rospack] Error: no such package media_export
         [librospack]: error while executing command
       on stderr. No parameter or environment variable skips the lookup, so rviz's stderr
       passes through sed, which drops exactly that pair of lines (exec: the node's process is
       still rviz itself, roslaunch signals it directly). -->
  <node pkg="rviz" type="rviz" name="rviz" args="$(eval '-d ' + arg('config') + ('' if arg('rviz_args') in ('', 'none') else ' ' + arg('rviz_args')))"
        launch-prefix="bash -c 'exec &quot;$0&quot; &quot;$@&quot; 2&gt; &gt;(exec sed -u -e &quot;/^\[rospack\] Error: no such package media_export$/{N;/\n\[librospack\]: error while executing command$/d}&quot; &gt;&amp;2)'"/>
</launch>

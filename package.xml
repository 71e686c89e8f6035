<?xml version="1.0"?>
<package format="3">
  <name>cubesat_adcs</name>
  <version>0.1.0</version>
  <description>
    Attitude determination and control of a 6U CubeSat as a ROS 1 node graph,
    hardware-in-the-loop style: truth dynamics and sensor models on one side, estimator,
    mode manager and allocator on the other, only ROS topics between them. The physics
    lives in the ROS-free library adcs_core.
  </description>
  <maintainer email="team@cubesat-adcs.invalid">cubesat_adcs team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>geometry_msgs</depend>
  <depend>message_filters</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>topic_tools</depend>
  <depend>visualization_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>liberfa-dev</build_depend>
  <exec_depend>liberfa1</exec_depend>

  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-nose</test_depend>
  <test_depend>genmsg</test_depend>
  <test_depend>genpy</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <nodelet plugin="${prefix}/test/bench/floor_plugins.xml"/>
  </export>
</package>

cmake_minimum_required(VERSION 3.10)
project(cubesat_adcs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Werror)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs diagnostic_updater geometry_msgs message_filters message_generation nodelet
  pluginlib rosbag roscpp rosgraph_msgs sensor_msgs std_msgs tf2 tf2_msgs tf2_ros topic_tools
  visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
catkin_python_setup()
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)

add_message_files(FILES
  ActuatorCommand.msg AttitudeEstimate.msg Disturbances.msg EstimatorHealth.msg MissionMetadata.msg
  MissionStatus.msg ModeStatus.msg RecorderStatus.msg StarTrackerMeasurement.msg TorqueCommand.msg TruthState.msg
  WheelMeasurement.msg)
add_service_files(FILES GetStatus.srv InjectFault.srv SetMode.srv)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES adcs_common adcs_plant adcs_fsw adcs_mission adcs_config adcs_bridge adcs_nodes
  CATKIN_DEPENDS
    diagnostic_msgs diagnostic_updater geometry_msgs message_filters message_runtime nodelet
    pluginlib rosbag roscpp rosgraph_msgs sensor_msgs std_msgs tf2 tf2_msgs tf2_ros topic_tools
    visualization_msgs
  DEPENDS EIGEN3
)

set(ADCS_CONFIG_DIR "${PROJECT_SOURCE_DIR}/config")

include_directories(include)
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})

# ---- the ROS-free core, split along the hardware-in-the-loop boundary ----
# adcs_common: time, frames, orbit, Sun, configuration, spacecraft and sensor descriptions,
#              the plant <-> flight-software interface structs.
# adcs_plant:  environment, torques, truth dynamics, sensor models, injected faults (the sim).
# adcs_fsw:    estimation, control, allocation, fault detection, guidance, modes. It links
#              adcs_common only: flight software never sees the plant (test_layering checks).
# adcs_mission: the headless runner chaining both sides' stages, and the mission statistics.
file(GLOB ADCS_COMMON_SOURCES CONFIGURE_DEPENDS src/core/common/*.cpp)
add_library(adcs_common ${ADCS_COMMON_SOURCES})
target_link_libraries(adcs_common PUBLIC PkgConfig::ERFA)
file(GLOB ADCS_PLANT_SOURCES CONFIGURE_DEPENDS src/core/plant/*.cpp)
add_library(adcs_plant ${ADCS_PLANT_SOURCES})
target_link_libraries(adcs_plant PUBLIC adcs_common)
file(GLOB ADCS_FSW_SOURCES CONFIGURE_DEPENDS src/core/fsw/*.cpp)
add_library(adcs_fsw ${ADCS_FSW_SOURCES})
target_link_libraries(adcs_fsw PUBLIC adcs_common)
file(GLOB ADCS_MISSION_SOURCES CONFIGURE_DEPENDS src/core/mission/*.cpp)
add_library(adcs_mission ${ADCS_MISSION_SOURCES})
target_link_libraries(adcs_mission PUBLIC adcs_plant adcs_fsw)

# ---- adcs_config: YAML configuration files -> ParamSource ----
add_library(adcs_config src/config/yaml_config.cpp)
target_link_libraries(adcs_config PUBLIC adcs_common ${YAML_CPP_LIBRARIES})

# ---- adcs_bridge: where ROS meets the core, and nothing else: message <-> core struct
# conversions (validating), the tick clock (sim time <-> ROS stamps), the parameter-server
# ParamSource and the graph's names (names.h; the recorder's plan of topics per bag profile).
# Tested without a master (test_msg_conversions).
add_library(adcs_bridge
  src/bridge/mission_bag.cpp src/bridge/msg_conversions.cpp src/bridge/record_plan.cpp
  src/bridge/ros_param_source.cpp
  src/bridge/tick_clock.cpp)
target_link_libraries(adcs_bridge PUBLIC adcs_mission adcs_config ${catkin_LIBRARIES})
add_dependencies(adcs_bridge ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

# ---- ROS nodes: one nodelet library, one standalone executable per node ----
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE ADCS_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
add_library(adcs_nodes
  src/nodes/allocator_node.cpp src/nodes/estimator_node.cpp src/nodes/gyro_node.cpp
  src/nodes/mission_monitor_node.cpp src/nodes/mission_recorder_node.cpp
  src/nodes/mode_manager_node.cpp src/nodes/node_base.cpp src/nodes/pace_thread.cpp
  src/nodes/star_tracker_node.cpp
  src/nodes/truth_dynamics_node.cpp)
target_link_libraries(adcs_nodes adcs_mission adcs_bridge ${catkin_LIBRARIES})
target_compile_definitions(adcs_nodes PRIVATE
  ADCS_SOFTWARE_VERSION="${PROJECT_NAME} 0.2.0 ${ADCS_GIT_VERSION}")
add_dependencies(adcs_nodes ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
# The middleware floor (scripts/bench_floor): FloorHop / FloorDriver nodelets and executables.
include(test/bench/floor.cmake)

set(ADCS_NODE_EXECUTABLES)
foreach(node_name allocator estimator gyro mission_monitor mission_recorder mode_manager
        star_tracker truth_dynamics)
  add_executable(${node_name}_node src/nodes/graph_main.cpp)
  target_compile_definitions(${node_name}_node PRIVATE ADCS_NODE_NAME="${node_name}")
  target_include_directories(${node_name}_node PRIVATE src/nodes)
  target_link_libraries(${node_name}_node adcs_nodes)
  list(APPEND ADCS_NODE_EXECUTABLES ${node_name}_node)
endforeach()
# The six nodes of the tick in one process on one thread (mission.launch one_process:=true).
add_executable(adcs_graph src/nodes/graph_main.cpp)
target_include_directories(adcs_graph PRIVATE src/nodes)
target_link_libraries(adcs_graph adcs_nodes)
list(INSERT ADCS_NODE_EXECUTABLES 0 adcs_graph)

# ---- command-line tools ----
foreach(tool adcs_env adcs_propagate adcs_sim)
  add_executable(${tool} src/tools/${tool}.cpp src/tools/cli.cpp)
  target_compile_definitions(${tool} PRIVATE ADCS_CONFIG_DIR="${ADCS_CONFIG_DIR}")
endforeach()
target_link_libraries(adcs_env adcs_mission adcs_config)
target_link_libraries(adcs_propagate adcs_mission adcs_config)
# adcs_sim, the Monte Carlo engine, links the same core sources as one static, link-time
# optimised library (inlined across the layers, no position-independent code): 9 % faster,
# every number bit for bit the same (no FMA contraction on baseline x86-64; docs/results.md
# "Throughput", test_graph_matches_sim compares it tick by tick with the graph's nodes).
include(CheckIPOSupported)
check_ipo_supported(RESULT ADCS_IPO LANGUAGES CXX)
add_library(adcs_engine STATIC ${ADCS_COMMON_SOURCES} ${ADCS_PLANT_SOURCES}
  ${ADCS_FSW_SOURCES} ${ADCS_MISSION_SOURCES} src/config/yaml_config.cpp)
target_link_libraries(adcs_engine PUBLIC PkgConfig::ERFA ${YAML_CPP_LIBRARIES})
set_target_properties(adcs_engine PROPERTIES POSITION_INDEPENDENT_CODE OFF
  INTERPROCEDURAL_OPTIMIZATION ${ADCS_IPO})
set_target_properties(adcs_sim PROPERTIES INTERPROCEDURAL_OPTIMIZATION ${ADCS_IPO})
target_link_libraries(adcs_sim adcs_engine)

install(TARGETS ${ADCS_NODE_EXECUTABLES}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS adcs_bridge adcs_common adcs_config adcs_env adcs_fsw adcs_mission adcs_nodes adcs_plant adcs_propagate adcs_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/bench scripts/profile_tick scripts/ros_env scripts/run_default scripts/setup DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/adcs_campaign scripts/adcs_dask_scheduler scripts/adcs_dask_worker
  scripts/adcs_launch scripts/analyze scripts/viz_markers
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests ----
if(CATKIN_ENABLE_TESTING)
  file(GLOB ADCS_UNIT_TESTS CONFIGURE_DEPENDS test/unit/test_*.cpp)
  foreach(test_src ${ADCS_UNIT_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    catkin_add_gtest(${test_name} ${test_src})
    target_link_libraries(${test_name} adcs_mission adcs_config GTest::gtest_main)
    target_compile_definitions(${test_name} PRIVATE
      ADCS_CONFIG_DIR="${ADCS_CONFIG_DIR}"
      ADCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ADCS_TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}")
  endforeach()
  add_dependencies(test_tools adcs_env adcs_propagate adcs_sim)
  add_dependencies(test_plant_stages adcs_sim)
  # The conversion layer needs the generated messages but no master.
  target_link_libraries(test_msg_conversions adcs_bridge)
endif()

# ---- benchmarks (make bench; not part of the default build) ----
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB ADCS_BENCH_SOURCES CONFIGURE_DEPENDS test/bench/bench_*.cpp)
  # Built on demand by `make bench`; installed only if it was built.
  add_executable(adcs_bench EXCLUDE_FROM_ALL ${ADCS_BENCH_SOURCES})
  target_link_libraries(adcs_bench adcs_mission adcs_config benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(adcs_bench PRIVATE ADCS_CONFIG_DIR="${ADCS_CONFIG_DIR}")
  install(TARGETS adcs_bench OPTIONAL RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# ---- integration tests (rostest: each starts its own master) ----
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_graph_matches_sim test/integration/graph_matches_sim.test
    test/integration/test_graph_matches_sim.cpp)
  target_link_libraries(test_graph_matches_sim adcs_nodes)
  target_include_directories(test_graph_matches_sim PRIVATE src/nodes)
  add_dependencies(test_graph_matches_sim ${ADCS_NODE_EXECUTABLES})
  add_rostest(test/integration/graph_seeds.test DEPENDENCIES test_graph_matches_sim)
  add_rostest(test/integration/graph_jets.test DEPENDENCIES test_graph_matches_sim)
  add_rostest(test/integration/graph_one_process.test DEPENDENCIES test_graph_matches_sim adcs_graph)
  add_rostest(test/integration/interfaces.test DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  # Fault injection, bad input and dead nodes, through the whole graph.
  add_rostest(test/integration/faults.test DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  add_rostest(test/integration/fuzz.test DEPENDENCIES ${ADCS_NODE_EXECUTABLES} adcs_sim)
  add_rostest(test/integration/stray_publisher.test DEPENDENCIES ${ADCS_NODE_EXECUTABLES} adcs_sim)
  add_rostest(test/integration/bad_params.test DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  add_rostest(test/integration/dead_nodes.test DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  # The bag analysis (Python): metrics on synthetic data, and whole runs on synthetic bags.
  catkin_add_nosetests(test/python)
  # A real recorded mission through the graph, analysed.
  catkin_add_nosetests(test/integration/test_record_and_analyze.py
    DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  catkin_add_nosetests(test/integration/test_replay.py DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  # Recording under load (stress-ng), on a full disk and with stray commands: nothing lost
  # without a word.
  catkin_add_nosetests(test/integration/test_lossless_recording.py
    DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  # The README's hardware-in-the-loop recipe: sim.launch and fsw.launch on one master.
  catkin_add_nosetests(test/integration/test_hil_split.py DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  catkin_add_nosetests(test/integration/test_hil_net.py DEPENDENCIES ${ADCS_NODE_EXECUTABLES} test_graph_matches_sim adcs_sim)
  # Clean stops: SIGINT / SIGTERM to adcs_launch and to `make run`, make killed; attaching and
  # the master's URI file; every short shell block of README.md as printed.
  catkin_add_nosetests(test/integration/test_signals.py DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  catkin_add_nosetests(test/integration/test_attach.py DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
  catkin_add_nosetests(test/integration/test_readme_blocks.py
    DEPENDENCIES ${ADCS_NODE_EXECUTABLES} adcs_sim adcs_env adcs_propagate)
  # rviz with the mission config under xvfb (software GL): it stays up, loads the config
  # without errors, and renders a non-blank view.
  catkin_run_tests_target(integration rviz_screenshot rviz_screenshot.xml
    COMMAND "${PROJECT_SOURCE_DIR}/test/integration/test_rviz_screenshot.sh ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rviz_screenshot.png ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rviz_screenshot.xml"
    DEPENDENCIES ${ADCS_NODE_EXECUTABLES})
endif()

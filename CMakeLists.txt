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
  ActuationRecord.msg ActuatorCommand.msg AttitudeEstimate.msg Disturbances.msg EstimatorHealth.msg FaultDeclaration.msg FaultStatus.msg
  MissionMetadata.msg
  MissionStatus.msg ModeStatus.msg RecorderStatus.msg StarTrackerMeasurement.msg TorqueCommand.msg TruthState.msg
  WheelMeasurement.msg)
add_service_files(FILES GetStatus.srv InjectFault.srv SetMode.srv)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES adcs_common adcs_plant adcs_fsw adcs_mission adcs_config adcs_graph_plumbing
    adcs_bridge_common adcs_bridge_plant adcs_bridge_fsw adcs_bridge_ground adcs_nodes_common
    adcs_nodes_plant adcs_nodes_fsw adcs_nodes_ground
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
# adcs_graph_plumbing: what the graph's nodes do with their inputs, without ROS: the tick
#              gate, the input health, the tick join, the previous-command queue.
file(GLOB ADCS_GRAPH_SOURCES CONFIGURE_DEPENDS src/graph/*.cpp)
add_library(adcs_graph_plumbing ${ADCS_GRAPH_SOURCES})
target_link_libraries(adcs_graph_plumbing PUBLIC adcs_common)
file(GLOB ADCS_MISSION_SOURCES CONFIGURE_DEPENDS src/core/mission/*.cpp)
add_library(adcs_mission ${ADCS_MISSION_SOURCES})
# The truth's Lockstep reads the command input's counts (InputHealth).
target_link_libraries(adcs_mission PUBLIC adcs_plant adcs_fsw adcs_graph_plumbing)

# ---- adcs_config: YAML configuration files -> ParamSource ----
add_library(adcs_config src/config/yaml_config.cpp)
target_link_libraries(adcs_config PUBLIC adcs_common ${YAML_CPP_LIBRARIES})

# ---- the graph's names: the registry src/adcs_names/names.yaml (also read by the Python
# module adcs_names) generates cubesat_adcs/bridge/names.h into the devel space's include
# directory (ahead of include/ on the include path), again whenever the registry or its
# generator changes.
set(ADCS_NAMES_YAML ${PROJECT_SOURCE_DIR}/src/adcs_names/names.yaml)
set(ADCS_NAMES_H ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}/${PROJECT_NAME}/bridge/names.h)
add_custom_command(OUTPUT ${ADCS_NAMES_H}
  COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/src/adcs_names/cpp_header.py
    ${ADCS_NAMES_YAML} ${ADCS_NAMES_H}
  DEPENDS ${ADCS_NAMES_YAML} src/adcs_names/cpp_header.py src/adcs_names/registry.py
  COMMENT "Generating names.h from src/adcs_names/names.yaml" VERBATIM)
add_custom_target(adcs_names_header DEPENDS ${ADCS_NAMES_H})
# catkin_lint sees no file there (it is generated above), not that the custom command makes it.
#catkin_lint: ignore_once external_file
install(FILES ${ADCS_NAMES_H} DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}/bridge)

# ---- the bridge: where ROS meets the core, and nothing else: message <-> core struct
# conversions (validating), the tick clock (sim time <-> ROS stamps), the parameter-server
# ParamSource and the graph's names (names.h, generated above), one library per side of the hardware-in-the-
# loop split like the core's. Tested without a master (test_msg_conversions).
# adcs_bridge_common: fields, the sensor and actuator messages, diagnostics, the clock, the
#                     parameter server; adcs_bridge_fsw: estimate, torque command, mode;
# adcs_bridge_plant:  the truth, faults, the run, the simulator's configuration check;
# adcs_bridge_ground: the bag (metadata, writing, the recorder's plan of topics).
add_library(adcs_bridge_common src/bridge/common/msg_conversions.cpp
  src/bridge/ros_param_source.cpp src/bridge/tick_clock.cpp)
target_link_libraries(adcs_bridge_common PUBLIC adcs_common ${catkin_LIBRARIES})
add_library(adcs_bridge_fsw src/bridge/fsw/msg_conversions.cpp)
target_link_libraries(adcs_bridge_fsw PUBLIC adcs_bridge_common adcs_fsw)
add_library(adcs_bridge_plant src/bridge/plant/config_check.cpp src/bridge/plant/msg_conversions.cpp)
target_link_libraries(adcs_bridge_plant PUBLIC adcs_bridge_common adcs_mission adcs_config)
add_library(adcs_bridge_ground src/bridge/ground/msg_conversions.cpp src/bridge/mission_bag.cpp
  src/bridge/record_plan.cpp)
target_link_libraries(adcs_bridge_ground PUBLIC adcs_bridge_plant adcs_bridge_fsw)
foreach(lib adcs_bridge_common adcs_bridge_fsw adcs_bridge_plant adcs_bridge_ground)
  add_dependencies(${lib} ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS}
    adcs_names_header)
endforeach()

# ---- ROS nodes: the common node base, one nodelet library per side, one standalone
# executable per node. A flight-software node's executable links the flight software's
# libraries only, never the plant's (test_repository reads the link lines).
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE ADCS_GIT_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
add_library(adcs_nodes_common src/nodes/node_base.cpp)
target_link_libraries(adcs_nodes_common PUBLIC adcs_bridge_common adcs_graph_plumbing
  ${catkin_LIBRARIES})
add_library(adcs_nodes_plant src/nodes/gyro_node.cpp src/nodes/pace_thread.cpp
  src/nodes/plant_node_base.cpp src/nodes/star_tracker_node.cpp src/nodes/truth_dynamics_node.cpp)
target_link_libraries(adcs_nodes_plant PUBLIC adcs_nodes_common adcs_bridge_plant)
add_library(adcs_nodes_fsw src/nodes/allocator_node.cpp src/nodes/estimator_node.cpp
  src/nodes/fsw_node_base.cpp src/nodes/mode_manager_node.cpp)
target_link_libraries(adcs_nodes_fsw PUBLIC adcs_nodes_common adcs_bridge_fsw)
add_library(adcs_nodes_ground src/nodes/ground_node_base.cpp src/nodes/mission_monitor_node.cpp
  src/nodes/mission_recorder_node.cpp)
target_link_libraries(adcs_nodes_ground PUBLIC adcs_nodes_common adcs_bridge_ground)
target_compile_definitions(adcs_nodes_ground PRIVATE
  ADCS_SOFTWARE_VERSION="${PROJECT_NAME} 0.2.0 ${ADCS_GIT_VERSION}")
foreach(lib adcs_nodes_common adcs_nodes_plant adcs_nodes_fsw adcs_nodes_ground)
  add_dependencies(${lib} ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
endforeach()
# The middleware floor (scripts/bench_floor): FloorHop / FloorDriver nodelets and executables.
include(test/bench/floor.cmake)

# Each node's executable links its side's node library (the nodes register themselves when
# it loads: --no-as-needed keeps a library no symbol of the main refers to).
set(ADCS_PLANT_NODES gyro star_tracker truth_dynamics)
set(ADCS_FSW_NODES allocator estimator mode_manager)
set(ADCS_GROUND_NODES mission_monitor mission_recorder)
set(ADCS_NODE_EXECUTABLES)
foreach(side plant fsw ground)
  string(TOUPPER ${side} SIDE)
  foreach(node_name ${ADCS_${SIDE}_NODES})
    add_executable(${node_name}_node src/nodes/graph_main.cpp)
    target_compile_definitions(${node_name}_node PRIVATE ADCS_NODE_NAME="${node_name}")
    target_include_directories(${node_name}_node PRIVATE src/nodes)
    target_link_libraries(${node_name}_node -Wl,--no-as-needed adcs_nodes_${side})
    list(APPEND ADCS_NODE_EXECUTABLES ${node_name}_node)
  endforeach()
endforeach()
# The six nodes of the tick in one process on one thread (mission.launch one_process:=true),
# and the monitor: every side.
add_executable(adcs_graph src/nodes/graph_main.cpp)
target_include_directories(adcs_graph PRIVATE src/nodes)
target_link_libraries(adcs_graph -Wl,--no-as-needed adcs_nodes_plant adcs_nodes_fsw
  adcs_nodes_ground)
list(INSERT ADCS_NODE_EXECUTABLES 0 adcs_graph)

# ---- command-line tools ----
foreach(tool adcs_env adcs_propagate adcs_sim)
  add_executable(${tool} src/tools/${tool}.cpp src/tools/cli.cpp)
  target_compile_definitions(${tool} PRIVATE ADCS_CONFIG_DIR="${ADCS_CONFIG_DIR}")
endforeach()
# The summary JSON (adcs_sim --summary-json, adcs_bag_metrics): nlohmann::json, in the tool
# layer only (the core's MissionSummary is a plain struct).
find_package(nlohmann_json 3 REQUIRED)
target_sources(adcs_sim PRIVATE src/tools/summary_json.cpp)
target_link_libraries(adcs_sim nlohmann_json::nlohmann_json)
# adcs_bag_metrics: a recorded bag's mission metrics, through the bridge's conversions and
# MissionStatistics, as the same JSON.
add_executable(adcs_bag_metrics src/tools/adcs_bag_metrics.cpp src/tools/cli.cpp
  src/tools/summary_json.cpp)
target_compile_definitions(adcs_bag_metrics PRIVATE ADCS_CONFIG_DIR="${ADCS_CONFIG_DIR}")
target_link_libraries(adcs_bag_metrics adcs_bridge_ground nlohmann_json::nlohmann_json
  ${catkin_LIBRARIES})
target_link_libraries(adcs_env adcs_mission adcs_config)
target_link_libraries(adcs_propagate adcs_mission adcs_config)
# adcs_sim, the Monte Carlo engine, links the same core sources as one static, link-time
# optimised library (inlined across the layers, no position-independent code): 9 % faster,
# every number bit for bit the same (no FMA contraction on baseline x86-64; docs/results.md
# "Throughput", test_graph_matches_sim compares it tick by tick with the graph's nodes).
include(CheckIPOSupported)
check_ipo_supported(RESULT ADCS_IPO LANGUAGES CXX)
add_library(adcs_engine STATIC ${ADCS_COMMON_SOURCES} ${ADCS_PLANT_SOURCES}
  ${ADCS_FSW_SOURCES} ${ADCS_MISSION_SOURCES} ${ADCS_GRAPH_SOURCES} src/config/yaml_config.cpp)
target_link_libraries(adcs_engine PUBLIC PkgConfig::ERFA ${YAML_CPP_LIBRARIES})
set_target_properties(adcs_engine PROPERTIES POSITION_INDEPENDENT_CODE OFF
  INTERPROCEDURAL_OPTIMIZATION ${ADCS_IPO})
set_target_properties(adcs_sim PROPERTIES INTERPROCEDURAL_OPTIMIZATION ${ADCS_IPO})
target_link_libraries(adcs_sim adcs_engine)

install(TARGETS ${ADCS_NODE_EXECUTABLES}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS adcs_bag_metrics adcs_bridge_common adcs_bridge_fsw adcs_bridge_ground adcs_bridge_plant adcs_common
  adcs_config adcs_env adcs_fsw adcs_graph_plumbing adcs_mission adcs_nodes_common adcs_nodes_fsw
  adcs_nodes_ground adcs_nodes_plant adcs_plant adcs_propagate adcs_sim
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
  add_dependencies(test_tools adcs_env adcs_propagate adcs_sim adcs_bag_metrics)
  add_dependencies(test_plant_stages adcs_sim)
  # The flight-software nodes' executables, whose libraries it reads (ldd).
  add_dependencies(test_repository ${ADCS_NODE_EXECUTABLES})
  # The graph plumbing, without ROS.
  target_link_libraries(test_graph_plumbing adcs_graph_plumbing)
  # The lockstep and recorder tests spell the graph's names from the generated names.h.
  add_dependencies(test_lockstep adcs_names_header)
  # The conversion layer needs the generated messages but no master.
  target_link_libraries(test_msg_conversions adcs_bridge_ground)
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
  target_link_libraries(test_graph_matches_sim adcs_nodes_common adcs_bridge_plant)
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
  # One node alone, its neighbours played by a test node (test/nodes/node_harness.py).
  foreach(node truth_dynamics gyro star_tracker estimator mode_manager allocator mission_monitor
      mission_recorder)
    add_rostest(test/nodes/${node}_node.test DEPENDENCIES ${node}_node)
  endforeach()
  # The bag analysis (Python): metrics on synthetic data, and whole runs on synthetic bags.
  catkin_add_nosetests(test/python DEPENDENCIES adcs_bag_metrics adcs_sim)
  # A real recorded mission through the graph, analysed; its metrics are adcs_sim's.
  catkin_add_nosetests(test/integration/test_record_and_analyze.py
    DEPENDENCIES ${ADCS_NODE_EXECUTABLES} adcs_bag_metrics adcs_sim)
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

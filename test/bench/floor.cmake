# Middleware floor of the graph (scripts/bench_floor, test/bench/floor.launch): the nodelets
# cubesat_adcs/FloorHop and cubesat_adcs/FloorDriver (test/bench/floor_plugins.xml) and the
# same nodes as standalone executables floor_hop, floor_driver. include()d from CMakeLists.txt
# after adcs_nodes_common: it needs the generated messages and catkin's include directories.
add_library(adcs_floor src/bench/floor_nodelets.cpp)
target_include_directories(adcs_floor PRIVATE src/nodes)
target_link_libraries(adcs_floor adcs_nodes_common ${catkin_LIBRARIES})
add_dependencies(adcs_floor ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})
add_executable(floor_driver src/bench/floor_main.cpp)
target_compile_definitions(floor_driver PRIVATE
  FLOOR_NAME="floor_driver" FLOOR_FACTORY=makeFloorDriver)
target_link_libraries(floor_driver adcs_floor)
add_executable(floor_hop src/bench/floor_main.cpp)
target_compile_definitions(floor_hop PRIVATE FLOOR_NAME="floor_hop" FLOOR_FACTORY=makeFloorHop)
target_link_libraries(floor_hop adcs_floor)
install(TARGETS adcs_floor floor_driver floor_hop
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES test/bench/floor.launch test/bench/floor_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/bench)
install(PROGRAMS scripts/bench_floor DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The operating system's floor of real-time pacing (no ROS): wake-up lateness and spin stalls.
add_executable(adcs_wake_floor src/bench/wake_floor.cpp)
install(TARGETS adcs_wake_floor RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

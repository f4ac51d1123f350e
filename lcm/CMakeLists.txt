# The LCM side. lcmtypes/*.lcm are generated with lcm-gen at build time
# (Debian ships no CMake config for LCM: pkg-config and the lcm-gen program,
# found by the top-level CMakeLists.txt). rail_planner::lcmtypes is the
# generated C++; rail_planner::lcm_bridge the pure conversions to the core
# (the bridge and the robot agent come with the fleet session, phase 2).
set(RAIL_PLANNER_LCM_TYPES robot_state_t station_visit_t reservation_t tdoa_cycle_t)
set(RAIL_PLANNER_LCM_TYPE_FILES "")
foreach(type ${RAIL_PLANNER_LCM_TYPES})
  list(APPEND RAIL_PLANNER_LCM_TYPE_FILES ${PROJECT_SOURCE_DIR}/lcmtypes/${type}.lcm)
endforeach()
# test/lcm generates the Java classes of the same files.
set(RAIL_PLANNER_LCM_TYPES ${RAIL_PLANNER_LCM_TYPES} PARENT_SCOPE)
set(RAIL_PLANNER_LCM_TYPE_FILES ${RAIL_PLANNER_LCM_TYPE_FILES} PARENT_SCOPE)

set(lcm_cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmtypes_cpp)
set(lcm_headers "")
foreach(type ${RAIL_PLANNER_LCM_TYPES})
  list(APPEND lcm_headers ${lcm_cpp_dir}/rail_planner_lcm/${type}.hpp)
endforeach()
add_custom_command(OUTPUT ${lcm_headers}
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${lcm_cpp_dir} ${RAIL_PLANNER_LCM_TYPE_FILES}
  DEPENDS ${RAIL_PLANNER_LCM_TYPE_FILES}
  COMMENT "lcm-gen --cpp lcmtypes/*.lcm")
add_custom_target(rail_planner_lcmtypes_cpp DEPENDS ${lcm_headers})

add_library(rail_planner_lcmtypes INTERFACE)
add_library(rail_planner::lcmtypes ALIAS rail_planner_lcmtypes)
target_include_directories(rail_planner_lcmtypes SYSTEM INTERFACE ${lcm_cpp_dir})
target_link_libraries(rail_planner_lcmtypes INTERFACE PkgConfig::LCM)

add_library(rail_planner_lcm_bridge STATIC
  lcm_conversions.cpp)
add_library(rail_planner::lcm_bridge ALIAS rail_planner_lcm_bridge)
set_target_properties(rail_planner_lcm_bridge PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(rail_planner_lcm_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rail_planner_lcm_bridge PUBLIC rail_planner::adapters rail_planner::lcmtypes)
add_dependencies(rail_planner_lcm_bridge rail_planner_lcmtypes_cpp)
rail_planner_set_warnings(rail_planner_lcm_bridge)

# The robot agent: a simulated robot as its own process (rail_planner_robot).
find_package(CLI11 REQUIRED)
add_library(rail_planner_robot_agent STATIC robot_agent.cpp)
target_include_directories(rail_planner_robot_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rail_planner_robot_agent PUBLIC rail_planner::core rail_planner::lcm_bridge)
rail_planner_set_warnings(rail_planner_robot_agent)
add_executable(rail_planner_robot robot_agent_main.cpp)
target_link_libraries(rail_planner_robot PRIVATE rail_planner_robot_agent CLI11::CLI11)
rail_planner_set_warnings(rail_planner_robot)
install(TARGETS rail_planner_robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The bridge (rail_planner_lcm_bridge): a ROS node and an LCM peer, built when
# the ROS side is (its conversions are rail_planner::ros and rail_planner::lcm_bridge).
if(TARGET rail_planner_ros)
  add_library(rail_planner_lcm_ros_bridge STATIC bridge_conversions.cpp lcm_bridge.cpp)
  target_include_directories(rail_planner_lcm_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(rail_planner_lcm_ros_bridge PUBLIC rail_planner::ros rail_planner::lcm_bridge)
  rail_planner_set_warnings(rail_planner_lcm_ros_bridge)
  # (the target rail_planner_lcm_bridge is the conversions library)
  add_executable(rail_planner_lcm_bridge_node lcm_bridge_main.cpp)
  set_target_properties(rail_planner_lcm_bridge_node PROPERTIES OUTPUT_NAME rail_planner_lcm_bridge)
  target_link_libraries(rail_planner_lcm_bridge_node PRIVATE rail_planner_lcm_ros_bridge rail_planner::core)
  rail_planner_set_warnings(rail_planner_lcm_bridge_node)
endif()

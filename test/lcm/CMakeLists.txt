# The LCM side (lcm/), built when lcm and lcm-gen are found. Everything here is
# labelled `lcm` (ctest -L lcm); the multicast test also `netns`, the Java one
# also `java`.
if(NOT TARGET rail_planner_lcm_bridge)
  return()
endif()
set_property(DIRECTORY APPEND PROPERTY LABELS lcm)

# Conversions and memq:// round trips: real LCM, in process, no sockets.
rail_planner_add_test(lcm_test SOURCES
  lcm_conversions_test.cpp
  memq_test.cpp
  robot_agent_test.cpp
  LIBS rail_planner::lcm_bridge rail_planner_robot_agent)

# The network-namespace harness (test/netns_run.sh), checked on its own.
add_test(NAME netns_harness COMMAND ${PROJECT_SOURCE_DIR}/test/netns_selftest.sh)
set_tests_properties(netns_harness PROPERTIES LABELS "netns" TIMEOUT 60)

# udpm:// between two processes, inside a namespace the test makes.
add_executable(lcm_udpm_peer lcm_udpm_peer.cpp)
target_link_libraries(lcm_udpm_peer PRIVATE rail_planner::lcm_bridge)
add_dependencies(lcm_udpm_peer rail_planner_lcmtypes_cpp)
rail_planner_set_warnings(lcm_udpm_peer)
add_test(NAME lcm_udpm_round_trip
  COMMAND ${PROJECT_SOURCE_DIR}/test/netns_run.sh --timeout 40 --
          ${CMAKE_CURRENT_SOURCE_DIR}/udpm_round_trip.sh $<TARGET_FILE:lcm_udpm_peer>)
set_tests_properties(lcm_udpm_round_trip PROPERTIES LABELS "netns" TIMEOUT 60)

# LCM's Java implementation decodes our messages (the wire format is standard).
find_package(Java 1.8 COMPONENTS Development QUIET)
find_file(RAIL_PLANNER_LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
add_executable(lcm_java_interop lcm_java_interop.cpp)
target_link_libraries(lcm_java_interop PRIVATE rail_planner::lcmtypes)
add_dependencies(lcm_java_interop rail_planner_lcmtypes_cpp)
rail_planner_set_warnings(lcm_java_interop)
if(Java_JAVAC_EXECUTABLE AND Java_JAVA_EXECUTABLE AND RAIL_PLANNER_LCM_JAR)
  set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(java_sources ${CMAKE_CURRENT_SOURCE_DIR}/java/LcmInterop.java)
  foreach(type ${RAIL_PLANNER_LCM_TYPES})
    list(APPEND java_sources ${java_dir}/src/rail_planner_lcm/${type}.java)
  endforeach()
  add_custom_command(OUTPUT ${java_dir}/classes.stamp
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${java_dir}/src ${java_dir}/classes
    COMMAND ${LCM_GEN} --java --jpath ${java_dir}/src ${RAIL_PLANNER_LCM_TYPE_FILES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -d ${java_dir}/classes -cp ${RAIL_PLANNER_LCM_JAR} ${java_sources}
    COMMAND ${CMAKE_COMMAND} -E touch ${java_dir}/classes.stamp
    DEPENDS ${RAIL_PLANNER_LCM_TYPE_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/java/LcmInterop.java
    COMMENT "lcm-gen --java and javac: the Java side of the interop test")
  add_custom_target(lcm_java_classes ALL DEPENDS ${java_dir}/classes.stamp)
  add_test(NAME lcm_java_interop
    COMMAND ${CMAKE_COMMAND} -DCPP=$<TARGET_FILE:lcm_java_interop> -DJAVA=${Java_JAVA_EXECUTABLE}
            -DCLASSPATH=${RAIL_PLANNER_LCM_JAR}:${java_dir}/classes -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/java_interop
            -P ${CMAKE_CURRENT_SOURCE_DIR}/java_interop.cmake)
else()
  # Visible in every ctest run, never silently absent: install default-jdk-headless and liblcm-java.
  add_test(NAME lcm_java_interop COMMAND ${CMAKE_COMMAND} -E echo
           "lcm_java_interop skipped: javac, java or /usr/share/java/lcm.jar missing at configure time")
  set_tests_properties(lcm_java_interop PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
set_tests_properties(lcm_java_interop PROPERTIES LABELS "java" TIMEOUT 60)

# ---------------------------------------------------------------------------
# The robot agent and the bridge as processes.
if(TARGET rail_planner_lcm_ros_bridge)
  # The bridge's translations, without a master.
  rail_planner_add_test(lcm_bridge_test SOURCES bridge_conversions_test.cpp
    LIBS rail_planner_lcm_ros_bridge)
endif()

if(TARGET rail_planner_lcm_bridge_node)
  # The bridge between a real master and udpm://, inside a namespace the test makes.
  add_executable(lcm_bridge_peer lcm_bridge_peer.cpp)
  target_link_libraries(lcm_bridge_peer PRIVATE rail_planner_lcm_ros_bridge rail_planner::core GTest::gtest)
  target_include_directories(lcm_bridge_peer PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_definitions(lcm_bridge_peer PRIVATE
    TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/config" SHARED_DATA_DIR="${RAIL_PLANNER_SHARED_DATA_DIR}")
  rail_planner_set_warnings(lcm_bridge_peer)
  add_test(NAME lcm_bridge_round_trip
    COMMAND ${PROJECT_SOURCE_DIR}/test/netns_run.sh --timeout 90 --
            ${CMAKE_CURRENT_SOURCE_DIR}/bridge_round_trip.sh $<TARGET_FILE:rail_planner_lcm_bridge_node>
            $<TARGET_FILE:lcm_bridge_peer> ${PROJECT_SOURCE_DIR}/config/workshop_demo.yaml)
  set_tests_properties(lcm_bridge_round_trip PROPERTIES LABELS "netns;ros" TIMEOUT 120)
endif()

# Robot agents as processes on udpm://, a planner stand-in judging their reports.
add_executable(lcm_fleet_check lcm_fleet_check.cpp)
target_link_libraries(lcm_fleet_check PRIVATE rail_planner::lcm_bridge rail_planner::core GTest::gtest)
rail_planner_set_warnings(lcm_fleet_check)
add_test(NAME lcm_fleet_run
  COMMAND ${PROJECT_SOURCE_DIR}/test/netns_run.sh --timeout 110 --
          ${CMAKE_CURRENT_SOURCE_DIR}/fleet_run.sh $<TARGET_FILE:rail_planner_robot> $<TARGET_FILE:lcm_fleet_check>
          ${PROJECT_SOURCE_DIR}/config/workshop_demo.yaml ${CMAKE_CURRENT_SOURCE_DIR}/fleet_requests.yaml)
set_tests_properties(lcm_fleet_run PROPERTIES LABELS "netns" TIMEOUT 150)
# The same robots, robot 2 made late instead: its followers wait for it by the pass order, with no re-plan.
add_test(NAME lcm_pass_order_run
  COMMAND ${PROJECT_SOURCE_DIR}/test/netns_run.sh --timeout 110 --
          ${CMAKE_CURRENT_SOURCE_DIR}/fleet_run.sh $<TARGET_FILE:rail_planner_robot> $<TARGET_FILE:lcm_fleet_check>
          ${PROJECT_SOURCE_DIR}/config/workshop_demo.yaml ${CMAKE_CURRENT_SOURCE_DIR}/fleet_requests.yaml late)
set_tests_properties(lcm_pass_order_run PROPERTIES LABELS "netns" TIMEOUT 150)

# The real node, the bridge and robot agents as processes under a real master
# on udpm://, one robot breaking down between two stations; a listener on LCM
# judges the agents' reports (test/lcm/node_fleet_run.sh).
if(TARGET rail_planner_lcm_bridge_node AND TARGET rail_planner_node)
  add_executable(lcm_node_fleet_check lcm_node_fleet_check.cpp)
  target_link_libraries(lcm_node_fleet_check PRIVATE rail_planner::lcm_bridge rail_planner::core GTest::gtest)
  rail_planner_set_warnings(lcm_node_fleet_check)
  add_test(NAME ros_node_fleet_run
    COMMAND ${PROJECT_SOURCE_DIR}/test/netns_run.sh --timeout 330 --
            ${CMAKE_CURRENT_SOURCE_DIR}/node_fleet_run.sh ${CATKIN_DEVEL_PREFIX}
            $<TARGET_FILE:lcm_node_fleet_check> ${PROJECT_SOURCE_DIR}/config/workshop_demo.yaml)
  set_tests_properties(ros_node_fleet_run PROPERTIES LABELS "netns;ros" TIMEOUT 360)
endif()

# The ROS side (ros/), built when catkin is found. Everything here is labelled
# `ros` (ctest -L ros).
if(NOT TARGET rail_planner_ros)
  return()
endif()
set_property(DIRECTORY APPEND PROPERTY LABELS ros)

# Conversions, markers and time: plain gtest, no master.
rail_planner_add_test(ros_test SOURCES
  conversions_test.cpp
  markers_test.cpp
  node_parameters_test.cpp
  session_conversions_test.cpp
  time_conversions_test.cpp
  LIBS rail_planner::ros rail_planner_ros_node)

# The devel space: rospack, rosmsg, rossrv and the Python messages work from it.
add_test(NAME ros_devel_space
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/devel_space_test.sh ${CATKIN_DEVEL_PREFIX} ${PROJECT_SOURCE_DIR})
set_tests_properties(ros_devel_space PROPERTIES ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home" TIMEOUT 60)

# rostest: a real master (rostest starts one on a free port), our messages
# through a real topic and a Python relay (the plumbing phase 2's node tests
# use). catkin registers it with ctest as _ctest_rail_planner_rostest_...
# with --return-code, so ctest gates on it (catkin_make run_tests would not);
# its executable is built with everything else (catkin makes it
# EXCLUDE_FROM_ALL).
find_package(rostest REQUIRED)
# The relay runs from the devel space, where rosrun/roslaunch find nodes (an
# executable copy; the source stays non-executable so that it is not found twice).
file(COPY relay_reserved_paths.py DESTINATION ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS relay_reserved_paths.py)
add_rostest_gtest(ros_topic_round_trip_test topic_round_trip.test topic_round_trip_test.cpp)
set_target_properties(ros_topic_round_trip_test PROPERTIES EXCLUDE_FROM_ALL FALSE)
target_link_libraries(ros_topic_round_trip_test rail_planner::ros)
target_include_directories(ros_topic_round_trip_test PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(ros_topic_round_trip_test PRIVATE
  TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/config" SHARED_DATA_DIR="${RAIL_PLANNER_SHARED_DATA_DIR}")
rail_planner_set_warnings(ros_topic_round_trip_test)
# Logs into the build tree, not ~/.ros; loopback only.
set_tests_properties(_ctest_rail_planner_rostest_test_ros_topic_round_trip.test PROPERTIES
  ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;ROS_IP=127.0.0.1"
  LABELS "ros;rostest" TIMEOUT 120)

# The node against a real master: C++ test nodes (add_rostest_gtest), each
# .test file a fresh node. Same environment as the round trip.
function(rail_planner_node_rostest name test_file)
  add_rostest_gtest(${name} ${test_file} ${ARGN})
  set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL FALSE)
  target_link_libraries(${name} rail_planner_ros_node)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_definitions(${name} PRIVATE
    TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/config" SHARED_DATA_DIR="${RAIL_PLANNER_SHARED_DATA_DIR}")
  rail_planner_set_warnings(${name})
  # RAIL_PLANNER_SHARED_DATA_DIR: .test files find ../shared/data through $(env ...).
  set_tests_properties(_ctest_rail_planner_rostest_test_ros_${test_file} PROPERTIES
    ENVIRONMENT "ROS_HOME=${CMAKE_BINARY_DIR}/ros_home;ROS_IP=127.0.0.1;RAIL_PLANNER_SHARED_DATA_DIR=${RAIL_PLANNER_SHARED_DATA_DIR}"
    LABELS "ros;rostest" TIMEOUT 120)
endfunction()
rail_planner_node_rostest(ros_node_tasks_test node_tasks.test node_tasks_test.cpp)
rail_planner_node_rostest(ros_node_pose_test node_pose.test node_pose_test.cpp)
rail_planner_node_rostest(ros_node_faults_test node_faults.test node_faults_test.cpp)
rail_planner_node_rostest(ros_node_bad_input_test node_bad_input.test node_bad_input_test.cpp)
rail_planner_node_rostest(ros_node_rail_pose_test node_rail_pose.test node_rail_pose_test.cpp)

# The node from the shell: rosrun, rostopic pub / echo, rosservice call,
# inside a network namespace of its own (test/netns_run.sh).
add_test(NAME ros_node_smoke
  COMMAND ${PROJECT_SOURCE_DIR}/test/netns_run.sh --timeout 100 --
          ${CMAKE_CURRENT_SOURCE_DIR}/node_smoke_test.sh ${CATKIN_DEVEL_PREFIX})
set_tests_properties(ros_node_smoke PROPERTIES LABELS "ros;netns" TIMEOUT 120)

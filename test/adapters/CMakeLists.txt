# What the ROS and LCM adapters share (adapters/), built when either is on;
# labelled `adapters` (ctest -L adapters).
if(NOT TARGET rail_planner_adapters)
  return()
endif()
set_property(DIRECTORY APPEND PROPERTY LABELS adapters)
rail_planner_add_test(adapters_test SOURCES
  delivery_order_test.cpp
  rail_position_test.cpp
  reserved_plan_test.cpp
  robot_report_test.cpp
  tdoa_cycle_test.cpp
  LIBS rail_planner::adapters)

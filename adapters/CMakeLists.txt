# rail_planner::adapters: what the ROS and LCM adapters share, with neither
# ROS nor LCM in it: the core-side structs of the messages (a robot's report,
# a TDOA cycle, a reservation, a delivery task), their checks and the wire
# codes, so each check exists once. Built when ROS or LCM is.
add_library(rail_planner_adapters STATIC
  src/delivery_order.cpp
  src/rail_position.cpp
  src/reserved_plan.cpp
  src/robot_report.cpp
  src/tdoa_cycle.cpp)
add_library(rail_planner::adapters ALIAS rail_planner_adapters)
set_target_properties(rail_planner_adapters PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(rail_planner_adapters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rail_planner_adapters PUBLIC rail_planner::core)
rail_planner_set_warnings(rail_planner_adapters)

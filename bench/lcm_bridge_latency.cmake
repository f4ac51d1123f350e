# A measured program, not a Google Benchmark: run with bench/lcm_bridge_latency.sh
# inside test/netns_run.sh (it needs a roscore and the bridge).
if(TARGET rail_planner_lcm_ros_bridge)
  add_executable(lcm_bridge_latency ${CMAKE_CURRENT_SOURCE_DIR}/lcm_bridge_latency.cpp)
  target_link_libraries(lcm_bridge_latency PRIVATE rail_planner_lcm_ros_bridge rail_planner::core)
  rail_planner_set_warnings(lcm_bridge_latency)
endif()

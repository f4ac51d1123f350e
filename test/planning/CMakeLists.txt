rail_planner_add_test(planning_test SOURCES
  time_window_planner_test.cpp
  fleet_planner_test.cpp
  mapf_mode_test.cpp
  request_loader_test.cpp
  config_space_solver_test.cpp
  config_space_timing_test.cpp
  plan_improver_test.cpp
  priority_order_test.cpp
  one_way_planner_test.cpp
  one_way_config_space_test.cpp)

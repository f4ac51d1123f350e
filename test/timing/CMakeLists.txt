rail_planner_add_test(timing_test SOURCES
  window_model_test.cpp
  route_timing_test.cpp
  pass_order_test.cpp
  order_retiming_test.cpp)

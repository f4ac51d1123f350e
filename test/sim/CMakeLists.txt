rail_planner_add_test(sim_test SOURCES
  motion_model_test.cpp
  uwb_tag_test.cpp
  pass_order_delay_test.cpp)

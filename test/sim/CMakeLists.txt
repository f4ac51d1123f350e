rail_planner_add_test(sim_test SOURCES
  depot_queue_test.cpp
  motion_model_test.cpp
  pass_order_delay_test.cpp
  pass_order_sim_test.cpp
  safety_checker_test.cpp
  sim_parts_test.cpp
  segment_fault_test.cpp
  simulator_test.cpp
  uwb_tag_test.cpp)

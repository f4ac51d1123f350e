rail_planner_add_test(session_test SOURCES
  plan_epoch_test.cpp
  session_options_test.cpp
  execution_monitor_test.cpp
  fleet_session_test.cpp
  session_horizon_test.cpp
  seed_test.cpp
  scenario_run_test.cpp
  robot_choice_test.cpp
  fault_position_test.cpp)

rail_planner_add_test(coordination_test SOURCES
  conflict_detector_test.cpp
  delay_waiting_test.cpp
  coordinator_test.cpp
  scenario_test.cpp
  events_test.cpp)

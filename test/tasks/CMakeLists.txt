rail_planner_add_test(tasks_test SOURCES
  task_loader_test.cpp
  dispatcher_test.cpp
  leg_requests_test.cpp)

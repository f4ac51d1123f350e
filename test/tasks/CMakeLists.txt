rail_planner_add_test(tasks_test SOURCES
  task_loader_test.cpp)

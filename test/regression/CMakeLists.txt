rail_planner_add_test(regression_test SOURCES
  loader_regression_test.cpp)

rail_planner_add_test(config_test SOURCES
  shipped_configs_test.cpp
  config_reader_test.cpp)

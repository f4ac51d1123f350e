rail_planner_add_test(track_test SOURCES
  track_map_test.cpp)

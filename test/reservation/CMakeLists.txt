rail_planner_add_test(reservation_test SOURCES
  reservation_table_test.cpp)

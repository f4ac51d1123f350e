rail_planner_add_test(localization_test SOURCES
  rail_localizer_test.cpp)

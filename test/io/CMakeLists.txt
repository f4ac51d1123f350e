find_package(nlohmann_json 3 REQUIRED)
rail_planner_add_test(io_test SOURCES
  plan_json_test.cpp
  svg_plot_test.cpp
  track_svg_test.cpp
  LIBS nlohmann_json::nlohmann_json)

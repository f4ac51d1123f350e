find_package(nlohmann_json 3 REQUIRED)
rail_planner_add_test(uwb_test SOURCES
  crlb_test.cpp
  degenerate_input_test.cpp
  efficiency_test.cpp
  monte_carlo_test.cpp
  outlier_filter_test.cpp
  real_data_test.cpp
  solvers_test.cpp
  synthetic_vectors_test.cpp
  tdoa_measurement_test.cpp
  LIBS nlohmann_json::nlohmann_json)

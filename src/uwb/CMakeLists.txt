target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/anchor_geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/chan_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/crlb.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cycle_locator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/monte_carlo.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/noise_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/outlier_filter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/position_prior.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robust_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/solver_result.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/taylor_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tdoa_csv.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tdoa_measurement.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tdoa_solver.cpp)

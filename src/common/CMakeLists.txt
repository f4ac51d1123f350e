target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/config_error.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry.cpp)

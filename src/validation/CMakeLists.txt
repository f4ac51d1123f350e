target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/validator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/violation.cpp)
# src/validation/internal/ helpers are included as "validation/internal/...", never installed.
target_include_directories(rail_planner_core PRIVATE ${PROJECT_SOURCE_DIR}/src)

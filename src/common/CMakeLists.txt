target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/config_error.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/text_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/yaml_reader.cpp)
# The loaders' shared helpers (problem_collector, text_file, yaml_reader) are
# included as "common/...", never installed: yaml-cpp stays out of the public headers.
target_include_directories(rail_planner_core PRIVATE ${PROJECT_SOURCE_DIR}/src)

target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/task_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/yaml_reader.cpp)

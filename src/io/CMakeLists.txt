find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(rail_planner_core PRIVATE nlohmann_json::nlohmann_json)
target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/svg_document.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spacetime_svg.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/svg_plot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/track_svg.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_status.cpp)

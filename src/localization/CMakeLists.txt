target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/planned_route.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/rail_localizer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/track_snapper.cpp)

target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/arc_bounds.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/goal_bounds.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/search_graph.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/time_window_planner.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fleet_planner.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mapf_mode.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/request_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/config_space_pibt.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/config_space_search.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/config_space_refine.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/config_space_timing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/config_space_fleet.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_improver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/priority_order.cpp)

target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/classic_dijkstra.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/goal_distance_table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/occupancy_weights.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/track_graph.cpp)

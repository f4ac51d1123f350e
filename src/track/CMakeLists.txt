target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/kinematics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/station.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/track_map.cpp)

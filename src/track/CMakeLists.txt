target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/connectivity.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kinematics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/station.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/track_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/workshop_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/raster_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/moving_ai_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/oht_layout.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/workshop_writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/grid_builder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/raster_grid.cpp)
# src/track/internal/ helpers are included as "track/internal/...", never installed.
target_include_directories(rail_planner_core PRIVATE ${PROJECT_SOURCE_DIR}/src)

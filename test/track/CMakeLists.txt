rail_planner_add_test(track_test SOURCES
  track_map_test.cpp
  workshop_loader_test.cpp
  raster_loader_test.cpp
  moving_ai_loader_test.cpp
  oht_layout_test.cpp
  workshop_session_test.cpp)

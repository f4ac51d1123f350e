target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/motion_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/uwb_tag.cpp)

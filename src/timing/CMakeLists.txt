target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/window_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/route_timing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/conflict.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pass_order.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/order_retiming.cpp)

rail_planner_add_bench(corridor_bound SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/corridor_bound.cpp)

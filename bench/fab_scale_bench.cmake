rail_planner_add_bench(fab_scale_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fab_scale_bench.cpp)

rail_planner_add_bench(dispatch_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_bench.cpp)

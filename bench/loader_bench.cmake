rail_planner_add_bench(loader_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/loader_bench.cpp)

rail_planner_add_bench(planning_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/planning_bench.cpp)

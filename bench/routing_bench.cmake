rail_planner_add_bench(routing_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/routing_bench.cpp)

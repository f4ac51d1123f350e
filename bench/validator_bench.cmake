rail_planner_add_bench(validator_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/validator_bench.cpp)

rail_planner_add_bench(uwb_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/uwb_bench.cpp)

rail_planner_add_bench(session_bench SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/session_bench.cpp)

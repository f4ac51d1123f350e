# An outside project that uses the installed rail_planner (OMPL tests/cmake_export).
cmake_minimum_required(VERSION 3.16)
project(rail_planner_consumer LANGUAGES CXX)
find_package(rail_planner 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE rail_planner::core)

target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/assignment.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dispatcher.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/leg_requests.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/leg_runner.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/task_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/travel_times.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/insertion.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/local_search.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/solution.cpp)
# src/tasks/internal/ helpers are included as "tasks/internal/...", never installed.
target_include_directories(rail_planner_core PRIVATE ${PROJECT_SOURCE_DIR}/src)

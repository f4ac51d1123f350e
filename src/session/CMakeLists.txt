target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_epoch.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/session_options.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/execution_monitor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fleet_session.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenario_run.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robot_choice.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/watchdog.cpp)
# src/session/internal/ helpers are included as "session/internal/...", never installed.
target_include_directories(rail_planner_core PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The per-call deadline runs a watchdog thread.
find_package(Threads REQUIRED)
target_link_libraries(rail_planner_core PUBLIC Threads::Threads)

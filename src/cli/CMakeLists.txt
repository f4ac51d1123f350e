find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(rail_planner_cli
  ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mapf_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fleet_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/uwb_commands.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/validate_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/map_commands.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/map_source.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/route_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_command.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/session_flags.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/simulate_command.cpp)
set_target_properties(rail_planner_cli PROPERTIES OUTPUT_NAME rail_planner)
target_include_directories(rail_planner_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rail_planner_cli PRIVATE rail_planner::core CLI11::CLI11 nlohmann_json::nlohmann_json)
rail_planner_set_warnings(rail_planner_cli)
install(TARGETS rail_planner_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

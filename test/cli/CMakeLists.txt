# The rail_planner command line end to end (exit codes and what it prints).
if(TARGET rail_planner_cli)
  set(demo ${PROJECT_SOURCE_DIR}/config/workshop_demo.yaml)
  function(rail_planner_cli_test name args expect_exit)
    add_test(NAME cli.${name}
      COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rail_planner_cli> "-DARGS=${args}"
        -DEXPECT_EXIT=${expect_exit} ${ARGN}
        -P ${PROJECT_SOURCE_DIR}/test/cmake/run_cli.cmake)
  endfunction()
  rail_planner_cli_test(map_info "map|info|${demo}" 0
    "-DEXPECT_STDOUT=^288 stations, 299 segments\n.*3 material stations, 36 workstations, 249 junctions.*v_s 1 m/s.*no warnings")
  rail_planner_cli_test(map_info_broken "map|info|${CMAKE_CURRENT_SOURCE_DIR}/data/broken.yaml" 2
    "-DEXPECT_STDERR=broken.yaml:2:[0-9]+: kinematics.v_s: .*broken.yaml:6:[0-9]+: track.stations\\[1\\].kind: .*broken.yaml:8:[0-9]+: track.segments\\[0\\].to: ")
  # 339 (M1) to 1127 (W34): 180 m at 1 m/s plus four turns of t_g − t_s = 5.2832 s.
  rail_planner_cli_test(route_table "route|--config|${demo}|--from|339|--to|1127" 0
    "-DEXPECT_STDOUT=339 -> 1127, 37 stations.*distance 180.00 m, time 201.13 s, 4 turns")
  rail_planner_cli_test(route_json "route|--config|${demo}|--from|339|--to|1127|--format|json" 0
    "-DEXPECT_STDOUT=\"distance\": 180.0.*\"turns\": 4")
  rail_planner_cli_test(route_unknown_station "route|--config|${demo}|--from|339|--to|2" 1
    "-DEXPECT_STDERR=--to: no station with id 2")
  rail_planner_cli_test(render "render|--config|${demo}|--out|${CMAKE_CURRENT_BINARY_DIR}/map.svg" 0
    "-DEXPECT_STDOUT=wrote .*map.svg")
endif()

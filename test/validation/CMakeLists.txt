rail_planner_add_test(validation_test SOURCES
  validator_test.cpp
  validator_property_test.cpp)

# `rail_planner validate` end to end: exit 0 when clean, 1 on a violation, 2 on
# a malformed file.
if(TARGET rail_planner_cli)
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  function(rail_planner_validate_cli_test name plan expect_exit)
    add_test(NAME validate_cli.${name}
      COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rail_planner_cli>
        "-DARGS=validate|--config|${data}/cross.yaml|${data}/${plan}"
        -DEXPECT_EXIT=${expect_exit} ${ARGN}
        -P ${PROJECT_SOURCE_DIR}/test/cmake/run_cli.cmake)
  endfunction()
  rail_planner_validate_cli_test(clean clean_plan.json 0
    "-DEXPECT_STDOUT=clean_plan.json: conflict-free: 2 robots, 6 visits")
  rail_planner_validate_cli_test(conflict conflict_plan.json 1
    "-DEXPECT_STDOUT=opposite_direction: robots 1, 2 on segment 1 \\(M1\\) -> 2 during \\[0, 10\\] s.*1 violation \\(1 opposite_direction\\)")
  rail_planner_validate_cli_test(malformed bad_plan.json 2
    "-DEXPECT_STDERR=robots\\[0\\]\\.visits\\[1\\]\\.station: unknown station id 42")
  rail_planner_validate_cli_test(kinematics_warning other_kinematics_plan.json 0
    "-DEXPECT_STDERR=warning: .*kinematics differ.*max_robots_per_segment 2 \\(config 4\\)")
endif()

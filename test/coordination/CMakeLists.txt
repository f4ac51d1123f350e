rail_planner_add_test(coordination_test SOURCES
  conflict_detector_test.cpp
  delay_waiting_test.cpp
  coordinator_test.cpp
  scenario_test.cpp
  events_test.cpp
  horizon_test.cpp
  coordinator_hooks_test.cpp
  fab_faults_test.cpp
  spacetime_svg_test.cpp
  event_messages_test.cpp
  horizon_policy_test.cpp
  coordination_rule_test.cpp
  fleet_state_test.cpp
  cascade_test.cpp
  rejected_input_test.cpp
  one_way_events_test.cpp
  fault_place_test.cpp
  joint_fallback_test.cpp
  follow_order_test.cpp
  late_pass_test.cpp)

# The main job end to end: `rail_planner plan` on each shipped scenario.
if(TARGET rail_planner_cli)
  set(demo ${PROJECT_SOURCE_DIR}/config/workshop_demo.yaml)
  foreach(scenario paper_three_robots head_on_corridor fault)
    add_test(NAME cli.plan_${scenario}
      COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rail_planner_cli>
        "-DARGS=plan|--config|${demo}|--scenario|${scenario}|--out|${CMAKE_CURRENT_BINARY_DIR}/plan_${scenario}"
        -DEXPECT_EXIT=0
        "-DEXPECT_STDOUT=conflicts: before [1-9][0-9]*, after 0\n.*conflict-free.*strategy comparison.*taken: .*wrote .*plan.json .*routes_before.svg .*routes_after.svg .*spacetime_before.svg .*spacetime_after.svg"
        -P ${PROJECT_SOURCE_DIR}/test/cmake/run_cli.cmake)
  endforeach()
  add_test(NAME cli.plan_unknown_scenario
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rail_planner_cli>
      "-DARGS=plan|--config|${demo}|--scenario|no_such_scenario"
      -DEXPECT_EXIT=2 "-DEXPECT_STDERR=no scenario 'no_such_scenario'"
      -P ${PROJECT_SOURCE_DIR}/test/cmake/run_cli.cmake)
endif()

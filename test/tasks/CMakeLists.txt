rail_planner_add_test(tasks_test SOURCES
  task_loader_test.cpp
  dispatcher_test.cpp
  leg_requests_test.cpp
  travel_times_test.cpp)

# `rail_planner dispatch` end to end (exit codes and what it prints). A budget
# that cannot bind (the 100 rounds end the search first) keeps the output the
# same on a loaded machine.
if(TARGET rail_planner_cli)
  set(demo ${PROJECT_SOURCE_DIR}/config/workshop_demo.yaml)
  set(demo_tasks ${PROJECT_SOURCE_DIR}/config/tasks/demo_tasks.yaml)
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  function(rail_planner_dispatch_test name args expect_exit)
    add_test(NAME cli.dispatch_${name}
      COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:rail_planner_cli> "-DARGS=${args}"
        -DEXPECT_EXIT=${expect_exit} ${ARGN}
        -P ${PROJECT_SOURCE_DIR}/test/cmake/run_cli.cmake)
  endfunction()
  rail_planner_dispatch_test(demo "dispatch|--config|${demo}|--tasks|${demo_tasks}|--budget|60" 0
    "-DEXPECT_STDOUT=objective sum, regret insertion.*\nr1 +1 .*\nr6 .*totals: 15 deliveries, sum of completions [0-9.]+ s.*0 unassigned\nsearch: .*\ngreedy baseline: 15 deliveries")
  rail_planner_dispatch_test(makespan "dispatch|--config|${demo}|--tasks|${demo_tasks}|--objective|makespan|--exact-times" 0
    "-DEXPECT_STDOUT=objective makespan, .*exact \\(turns included\\).*the dispatcher's makespan is")
  rail_planner_dispatch_test(coordinate "dispatch|--config|${demo}|--tasks|${demo_tasks}|--coordinate|--budget|60" 0
    "-DEXPECT_STDOUT=coordinated: [0-9]+/[0-9]+ legs driven, sum of completions [0-9.]+ s \\(\\+[0-9.]+ % on the estimate\\).*\nvalidator on the coordinated legs: conflict-free: 6 robots")
  rail_planner_dispatch_test(greedy "dispatch|--config|${demo}|--tasks|${demo_tasks}|--baseline|greedy" 0
    "-DEXPECT_STDOUT=greedy nearest-idle baseline.*totals: 15 deliveries")
  rail_planner_dispatch_test(unassigned "dispatch|--config|${demo}|--tasks|${data}/heavy_tasks.yaml" 3
    "-DEXPECT_STDOUT=unassigned: notification 1 \\(1 engine to 57\\): no active robot carries 50 kg")
  rail_planner_dispatch_test(bad_tasks "dispatch|--config|${demo}|--tasks|${data}/bad_tasks.yaml" 2
    "-DEXPECT_STDERR=bad_tasks.yaml:2:[0-9]+: depots\\[0\\].station: station 57 is a workstation.*bad_tasks.yaml:4:[0-9]+: dwell.extra: unknown key")
  rail_planner_dispatch_test(bad_objective "dispatch|--config|${demo}|--tasks|${demo_tasks}|--objective|fastest" 105
    "-DEXPECT_STDERR=--objective")
endif()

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

  # map generate --kind oht: a one-way OHT fab the loader reads and render draws with arrows.
  set(oht ${CMAKE_CURRENT_BINARY_DIR}/oht_fab.yaml)
  rail_planner_cli_test(map_generate_oht "map|generate|--kind|oht|--bays|8|--tools-per-bay|40|--seed|3|--robots|50|--out|${oht}" 0
    "-DEXPECT_STDOUT=wrote .*oht_fab.yaml: 1064 stations, [0-9]+ segments \\(all one-way\\), 320 tool ports, 8 stockers, 50 robots"
    "-DOUT_FILE=${oht}" "-DEXPECT_FILE=direction: forward")
  set_tests_properties(cli.map_generate_oht PROPERTIES FIXTURES_SETUP oht_map)
  rail_planner_cli_test(map_generate_info "map|info|${oht}" 0
    "-DEXPECT_STDOUT=^1064 stations, .*8 material stations, 320 workstations, 736 junctions.*fleet: 50 robots.*no warnings")
  rail_planner_cli_test(map_generate_render "render|--config|${oht}|--out|${CMAKE_CURRENT_BINARY_DIR}/oht_fab.svg" 0
    "-DOUT_FILE=${CMAKE_CURRENT_BINARY_DIR}/oht_fab.svg" "-DEXPECT_FILE=<g class=\"one-way\">[^<]*<polygon")
  set_tests_properties(cli.map_generate_info cli.map_generate_render PROPERTIES FIXTURES_REQUIRED oht_map)
  rail_planner_cli_test(map_generate_bad_bays "map|generate|--kind|oht|--bays|0|--tools-per-bay|4|--out|${out}/bad.yaml" 2
    "-DEXPECT_STDERR=error: map generate: --bays must be an integer in \\[1, ")
  rail_planner_cli_test(map_generate_bad_number "map|generate|--kind|oht|--bays|4|--tools-per-bay|4x|--out|${out}/bad.yaml" 2
    "-DEXPECT_STDERR=error: map generate: --tools-per-bay must be an integer .*got '4x'")
  rail_planner_cli_test(map_generate_bad_kind "map|generate|--kind|grid|--bays|4|--tools-per-bay|4" 2
    "-DEXPECT_STDERR=--kind must be oht, got 'grid'.*--out FILE.yaml is required")
  rail_planner_cli_test(map_generate_too_many_robots "map|generate|--kind|oht|--bays|2|--tools-per-bay|4|--robots|9|--out|${out}/bad.yaml" 2
    "-DEXPECT_STDERR=--robots must be between 0 and the 8 tool ports, got 9")

  # Tests whose output names "SKIPPED:" (run_cli.cmake, REQUIRE absent) are skipped.
  function(rail_planner_cli_skippable name)
    set_tests_properties(cli.${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endfunction()
  set(out ${CMAKE_CURRENT_BINARY_DIR})
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)

  # fleet: plan, write plan.json through the session, validate it independently.
  set(requests ${PROJECT_SOURCE_DIR}/config/requests/demo_requests.yaml)
  rail_planner_cli_test(fleet_demo "fleet|--config|${demo}|--requests|${requests}|--out|${out}/fleet_plan.json" 0
    "-DEXPECT_STDOUT=robot 1 \\(P1\\): 339 -> 1065, arrives .*robot 6 \\(P6\\): 915 -> 613.*6/6 planned, sum of arrivals"
    "-DOUT_FILE=${out}/fleet_plan.json"
    "-DEXPECT_FILE=\"config\": \"[^\"]*workshop_demo.yaml\".*\"id\": 6,.*\"status\": \"success\"")
  set_tests_properties(cli.fleet_demo PROPERTIES FIXTURES_SETUP fleet_plan)
  rail_planner_cli_test(fleet_plan_validates "validate|--config|${demo}|${out}/fleet_plan.json" 0
    "-DEXPECT_STDOUT=fleet_plan.json: conflict-free: 6 robots")
  set_tests_properties(cli.fleet_plan_validates PROPERTIES FIXTURES_REQUIRED fleet_plan)
  rail_planner_cli_test(fleet_horizon "fleet|--config|${demo}|--requests|${requests}|--quiet|--horizon|40" 0
    "-DEXPECT_STDOUT=^6/6 planned.*\nsession: planning window 40 s \\(to 40 s\\), rolled every 20 s")
  rail_planner_cli_test(fleet_bad_horizon "fleet|--config|${demo}|--requests|${requests}|--horizon|-5" 105
    "-DEXPECT_STDERR=--horizon")
  # A robot whose goal is held for good: held, with the planner's reason and its goal; exit 3.
  rail_planner_cli_test(fleet_held "fleet|--config|${demo}|--requests|${data}/blocked_requests.yaml|--out|${out}/fleet_held.json" 3
    "-DEXPECT_STDOUT=robot 1 \\(P1\\): goal_blocked at 339 .*1/2 planned"
    "-DOUT_FILE=${out}/fleet_held.json"
    "-DEXPECT_FILE=\"id\": 1,[^}]*\"status\": \"held\",[^}]*\"reason\": \"goal_blocked\",[^}]*\"goal\": 819,")
  rail_planner_cli_test(fleet_bad_requests "fleet|--config|${demo}|--requests|${data}/bad_requests.yaml|--out|${out}/fleet_bad.json" 2
    "-DEXPECT_STDERR=bad_requests.yaml:2:[0-9]+: requests\\[0\\].goal: no station 99999.*bad_requests.yaml:3:[0-9]+: requests\\[1\\].robot: duplicate robot 1")
  # Robots standing in a single lane in each other's way (issue 15): prioritized
  # planning leaves some standing; auto (the default) falls back to lacam.
  set(lane ${data}/lane_workshop.yaml)
  rail_planner_cli_test(fleet_lane_prioritized "fleet|--config|${lane}|--requests|${data}/lane_requests.yaml|--solver|prioritized|--quiet" 3
    "-DEXPECT_STDOUT=^[0-2]/3 planned")
  rail_planner_cli_test(fleet_lane_auto "fleet|--config|${lane}|--requests|${data}/lane_requests.yaml|--out|${out}/fleet_lane.json" 0
    "-DEXPECT_STDOUT=robot 3 \\(P2\\): 17 -> 13, arrives .*3/3 planned")
  set_tests_properties(cli.fleet_lane_auto PROPERTIES FIXTURES_SETUP fleet_lane)
  rail_planner_cli_test(fleet_lane_validates "validate|--config|${lane}|${out}/fleet_lane.json" 0
    "-DEXPECT_STDOUT=fleet_lane.json: conflict-free: 3 robots")
  set_tests_properties(cli.fleet_lane_validates PROPERTIES FIXTURES_REQUIRED fleet_lane)
  # One-way segments: every solver plans the long way round (1, 4, 3, 2), validated.
  set(ring ${data}/one_way_ring.yaml)
  foreach(solver lacam pibt)
    rail_planner_cli_test(fleet_one_way_${solver} "fleet|--config|${ring}|--requests|${data}/one_way_ring_requests.yaml|--solver|${solver}|--out|${out}/fleet_ring_${solver}.json" 0
      "-DEXPECT_STDOUT=robot 1 \\(P1\\): 1 -> 2, arrives .*1/1 planned"
      "-DOUT_FILE=${out}/fleet_ring_${solver}.json")
    set_tests_properties(cli.fleet_one_way_${solver} PROPERTIES FIXTURES_SETUP fleet_ring_${solver})
    rail_planner_cli_test(fleet_one_way_${solver}_validates "validate|--config|${ring}|${out}/fleet_ring_${solver}.json" 0
      "-DEXPECT_STDOUT=fleet_ring_${solver}.json: conflict-free: 1 robots")
    set_tests_properties(cli.fleet_one_way_${solver}_validates PROPERTIES FIXTURES_REQUIRED fleet_ring_${solver})
  endforeach()
  rail_planner_cli_test(fleet_one_way_auto "fleet|--config|${ring}|--requests|${data}/one_way_ring_requests.yaml|--out|${out}/fleet_ring.json" 0
    "-DOUT_FILE=${out}/fleet_ring.json")
  set_tests_properties(cli.fleet_one_way_auto PROPERTIES FIXTURES_SETUP fleet_ring)
  rail_planner_cli_test(fleet_one_way_validates "validate|--config|${ring}|${out}/fleet_ring.json" 0
    "-DEXPECT_STDOUT=fleet_ring.json: conflict-free: 1 robots")
  set_tests_properties(cli.fleet_one_way_validates PROPERTIES FIXTURES_REQUIRED fleet_ring)
  rail_planner_cli_test(fleet_bad_solver "fleet|--config|${lane}|--requests|${data}/lane_requests.yaml|--solver|cbs" 105
    "-DEXPECT_STDERR=--solver")
  rail_planner_cli_test(fleet_bad_config "fleet|--config|${data}/broken.yaml|--requests|${requests}" 2
    "-DEXPECT_STDERR=broken.yaml:2:[0-9]+: kinematics.v_s: ")

  # The workshop's session: section, read by fleet and plan; the flags override it.
  # The workshops are the demo with a section appended (lines 1 and 2 after the demo's).
  file(READ ${demo} demo_text)
  string(REGEX MATCHALL "\n" demo_newlines "${demo_text}")
  list(LENGTH demo_newlines demo_line_count)
  math(EXPR session_line "${demo_line_count} + 2")
  math(EXPR session_line_2 "${demo_line_count} + 3")
  file(WRITE ${out}/session_workshop.yaml
    "${demo_text}session:\n  horizon_s: 40\n  late_tolerance_s: 3\n  call_deadline_s: 30\n")
  file(WRITE ${out}/session_bad_workshop.yaml "${demo_text}session:\n  horizon_s: -5\n  ahead_tolerance_s: fast\n")
  file(WRITE ${out}/session_roll_workshop.yaml "${demo_text}session:\n  horizon_s: 60\n  roll_period_s: 30\n")
  rail_planner_cli_test(fleet_session_from_file
    "fleet|--config|${out}/session_workshop.yaml|--requests|${requests}|--quiet" 0
    "-DEXPECT_STDOUT=^6/6 planned.*\nsession: planning window 40 s \\(to 40 s\\), rolled every 20 s.*\nsession: late tolerance 3 s, ahead tolerance 2 s, call deadline 30 s\n")
  rail_planner_cli_test(fleet_session_flags_override_the_file
    "fleet|--config|${out}/session_workshop.yaml|--requests|${requests}|--quiet|--horizon|30|--late-tolerance|1.5|--ahead-tolerance|4|--call-deadline|0.5" 0
    "-DEXPECT_STDOUT=\nsession: planning window 30 s \\(to 30 s\\), rolled every 15 s.*\nsession: late tolerance 1.5 s, ahead tolerance 4 s, call deadline 0.5 s\n")
  rail_planner_cli_test(fleet_session_bad_values
    "fleet|--config|${out}/session_bad_workshop.yaml|--requests|${requests}" 2
    "-DEXPECT_STDERR=session_bad_workshop.yaml:${session_line}:[0-9]+: session.horizon_s: must be > 0, got -5.*session_bad_workshop.yaml:[0-9]+:[0-9]+: session.ahead_tolerance_s: expected a number, got \"fast\"")
  rail_planner_cli_test(fleet_session_bad_late_tolerance
    "fleet|--config|${demo}|--requests|${requests}|--late-tolerance|0" 105
    "-DEXPECT_STDERR=--late-tolerance")
  rail_planner_cli_test(plan_session_roll_against_the_command_line
    "plan|--config|${out}/session_roll_workshop.yaml|--scenario|${PROJECT_SOURCE_DIR}/config/scenarios/fault.yaml|--horizon|20|--out|${out}/plan_roll" 2
    "-DEXPECT_STDERR=session_roll_workshop.yaml:${session_line_2}: session.roll_period_s: must be below horizon_s \\(20\\)")
  rail_planner_cli_test(plan_session_from_file
    "plan|--config|${out}/session_workshop.yaml|--scenario|${PROJECT_SOURCE_DIR}/config/scenarios/fault.yaml|--late-tolerance|2.5|--out|${out}/plan_session" 0
    "-DEXPECT_STDOUT=validator on the final plan: conflict-free.*\nrolling horizon: 40.0 s, rolled [1-9][0-9]* times every 20.0 s\nsession: late tolerance 2.5 s, ahead tolerance 2 s, call deadline 30 s\n")
  # --improve: the anytime improver after the first solution (issue 13), on a
  # small grid of the test data (the shared maps are not needed).
  set(grid ${data}/grid10.map)
  set(grid_scen ${data}/grid10.scen)
  rail_planner_cli_test(mapf_improve "mapf|--map|${grid}|--scen|${grid_scen}|--agents|30|--improve|0.5|--out|${out}/mapf_improve.json" 0
    "-DEXPECT_STDOUT=^solved: yes, agents: 30 \\(0 failed\\).*\nimprove: first soc [0-9]+ \\(0 failed, [0-9.]+ s\\), final soc [0-9]+ \\(0 failed\\), [1-9][0-9]* improvements in [1-9][0-9]* neighbourhoods, last at [0-9.]+ s"
    "-DOUT_FILE=${out}/mapf_improve.json"
    "-DEXPECT_FILE=\"first_solution\": {\"order\":\"shortest_first\",\"soc\":[0-9]+,\"failures\":0,\"runtime_s\":[0-9.e-]+},\n  \"improvement\": {\"budget_s\":0.5,\"iterations\":[1-9][0-9]*,\"improvements\":[1-9]")
  rail_planner_cli_test(mapf_improve_off "mapf|--map|${grid}|--scen|${grid_scen}|--agents|30|--improve|0" 0
    "-DEXPECT_STDOUT=\nimprove: first soc [0-9]+ \\(0 failed, [0-9.]+ s\\), final soc [0-9]+ \\(0 failed\\), 0 improvements in 0 neighbourhoods, last at -")
  rail_planner_cli_test(mapf_improve_negative "mapf|--map|${grid}|--scen|${grid_scen}|--agents|30|--improve|-1" 105
    "-DEXPECT_STDERR=--improve")
  rail_planner_cli_test(mapf_bad_order "mapf|--map|${grid}|--scen|${grid_scen}|--agents|30|--order|tallest_first" 105
    "-DEXPECT_STDERR=--order: tallest_first not in")
  rail_planner_cli_test(fleet_improve "fleet|--config|${demo}|--requests|${requests}|--quiet|--improve|0.5|--out|${out}/fleet_improve.json" 0
    "-DEXPECT_STDOUT=^6/6 planned.*\nimprove: first sum of arrivals [0-9.]+ s \\(0 failed, [0-9.]+ s\\), final [0-9.]+ s \\(0 failed\\), [0-9]+ improvements in [1-9][0-9]* neighbourhoods"
    "-DOUT_FILE=${out}/fleet_improve.json"
    "-DEXPECT_FILE=\"robots\": \\[.*\"first_solution\": {\"sum_of_arrivals\":[0-9.]+,\"failures\":0,.*\"improvement\": {\"budget_s\":0.5,")
  set_tests_properties(cli.fleet_improve PROPERTIES FIXTURES_SETUP fleet_improve_plan)
  rail_planner_cli_test(fleet_improve_validates "validate|--config|${demo}|${out}/fleet_improve.json" 0
    "-DEXPECT_STDOUT=fleet_improve.json: conflict-free: 6 robots")
  set_tests_properties(cli.fleet_improve_validates PROPERTIES FIXTURES_REQUIRED fleet_improve_plan)

  # plan on a rolling horizon: rolled, still conflict-free.
  rail_planner_cli_test(plan_horizon "plan|--config|${demo}|--scenario|fault|--horizon|30|--out|${out}/plan_fault_horizon" 0
    "-DEXPECT_STDOUT=conflicts: before 3, after 0\nvalidator on the final plan: conflict-free.*\nrolling horizon: 30.0 s, rolled [1-9][0-9]* times every 15.0 s"
    "-DOUT_FILE=${out}/plan_fault_horizon/plan.json")

  # plan with a remove event: the tables and pictures from before still show
  # the removed robot (its decision too), the final plan and plan.json not.
  rail_planner_cli_test(plan_remove "plan|--config|${demo}|--scenario|${data}/remove_scenario.yaml|--out|${out}/plan_remove" 0
    "-DEXPECT_STDOUT=\nbefore coordination[^\n]*\n[^\n]*\n[^\n]*\n  r1 [^\n]*\n  r2     P2        551    819 .*strategy comparison.*\n  r2 \\(P2\\): .*\nevent 1: robot 2 removed at 10.0 s: conflicts before 0, after 0\n  r2: removed - [^\n]*\n  unchanged: 2 robots keep their itineraries\n\nfinal plan after the events:\n[^\n]*\n[^\n]*\n  r1 [^\n]*\n  r3 [^\n]*\n  removed from the fleet: r2\n\nwrote .*spacetime_event1.svg"
    "-DOUT_FILE=${out}/plan_remove/spacetime_before.svg"
    "-DEXPECT_FILE=r2 \\(P2\\)")
  set_tests_properties(cli.plan_remove PROPERTIES FIXTURES_SETUP plan_remove)
  rail_planner_cli_test(plan_remove_validates "validate|--config|${demo}|${out}/plan_remove/plan.json" 0
    "-DEXPECT_STDOUT=plan.json: conflict-free: 2 robots")
  set_tests_properties(cli.plan_remove_validates PROPERTIES FIXTURES_REQUIRED plan_remove)

  # mapf on the shared Moving AI data.
  set(mapf ${RAIL_PLANNER_SHARED_DATA_DIR}/mapf)
  rail_planner_cli_test(mapf_rail_ring
    "mapf|--map|${mapf}/synthetic/rail_ring.map|--scen|${mapf}/synthetic/rail_ring-k10.scen|--agents|10|--out|${out}/mapf_ring.json" 0
    "-DREQUIRE=${mapf}/synthetic/rail_ring.map|${mapf}/synthetic/rail_ring-k10.scen"
    "-DEXPECT_STDOUT=^solved: yes, agents: 10 \\(0 failed\\), soc: [0-9]+, makespan: [0-9]+, soc/sum_shortest: 1\\.[0-9]+"
    "-DOUT_FILE=${out}/mapf_ring.json"
    "-DEXPECT_FILE=\"solved\": true.*\"time_convention\".*\"status\":\"success\",\"path\":\\[\\[")
  rail_planner_cli_skippable(mapf_rail_ring)
  rail_planner_cli_test(mapf_rail_ring_lacam
    "mapf|--map|${mapf}/synthetic/rail_ring.map|--scen|${mapf}/synthetic/rail_ring-k30.scen|--agents|30|--solver|lacam" 0
    "-DREQUIRE=${mapf}/synthetic/rail_ring.map|${mapf}/synthetic/rail_ring-k30.scen"
    "-DEXPECT_STDOUT=^solved: yes, agents: 30 \\(0 failed\\)")
  rail_planner_cli_skippable(mapf_rail_ring_lacam)
  rail_planner_cli_test(mapf_unsolvable_lacam
    "mapf|--map|${mapf}/toy/2x1.map|--scen|${mapf}/toy/2x1.scen|--agents|2|--solver|lacam" 3
    "-DREQUIRE=${mapf}/toy/2x1.map|${mapf}/toy/2x1.scen"
    "-DEXPECT_STDOUT=^solved: no, agents: 2 \\(2 failed\\)")
  rail_planner_cli_skippable(mapf_unsolvable_lacam)
  rail_planner_cli_test(mapf_random_grid
    "mapf|--map|${mapf}/dev/random-32-32-10.map|--scen|${mapf}/dev/random-32-32-10-random-1.scen|--agents|50|--time-limit|20" 0
    "-DREQUIRE=${mapf}/dev/random-32-32-10.map|${mapf}/dev/random-32-32-10-random-1.scen"
    "-DEXPECT_STDOUT=^solved: yes, agents: 50 \\(0 failed\\)")
  rail_planner_cli_skippable(mapf_random_grid)
  # Two agents swapping on two cells: no solution; both held at their starts, exit 3.
  rail_planner_cli_test(mapf_unsolvable
    "mapf|--map|${mapf}/toy/2x1.map|--scen|${mapf}/toy/2x1.scen|--agents|2|--time-limit|2|--out|${out}/mapf_2x1.json" 3
    "-DREQUIRE=${mapf}/toy/2x1.map|${mapf}/toy/2x1.scen"
    "-DEXPECT_STDOUT=^solved: no, agents: 2 \\(2 failed\\)"
    "-DOUT_FILE=${out}/mapf_2x1.json"
    "-DEXPECT_FILE=\"solved\": false.*\"status\":\"held\",\"reason\":\"goal_blocked\"")
  rail_planner_cli_skippable(mapf_unsolvable)
  rail_planner_cli_test(mapf_more_agents_than_the_scenario
    "mapf|--map|${mapf}/toy/2x1.map|--scen|${mapf}/toy/2x1.scen|--agents|5|--time-limit|2|--restarts|0" 3
    "-DREQUIRE=${mapf}/toy/2x1.map|${mapf}/toy/2x1.scen"
    "-DEXPECT_STDERR=warning: .*2x1.scen has only 2 agents")
  rail_planner_cli_skippable(mapf_more_agents_than_the_scenario)
  rail_planner_cli_test(mapf_broken_map
    "mapf|--map|${data}/broken.map|--scen|${mapf}/toy/2x1.scen|--agents|1" 2
    "-DREQUIRE=${mapf}/toy/2x1.scen"
    "-DEXPECT_STDERR=broken.map:6:1: map: grid row 1 has 2 cells, the header says width 3.*broken.map:6:2: map: unknown map character 'Q'")
  rail_planner_cli_skippable(mapf_broken_map)

  # locate on the shared UTIL slice (real UWB TDOA measurements with ground truth).
  set(uwb ${RAIL_PLANNER_SHARED_DATA_DIR}/uwb)
  set(anchors ${uwb}/util_anchors_const1.csv)
  set(tdoa ${uwb}/util_const1-trial1-tdoa2_t30-60_tdoa.csv)
  rail_planner_cli_test(locate_util "locate|--anchors|${anchors}|--measurements|${tdoa}|--out|${out}/fixes.csv" 0
    "-DREQUIRE=${anchors}|${tdoa}"
    "-DEXPECT_STDOUT=^14334 measurements, 1443 cycles \\(window 0.02 s\\), 1443 fixes \\(robust\\).*RMSE against ground truth \\(1443 fixes\\): xy 0\\.0[0-9]+ m"
    "-DOUT_FILE=${out}/fixes.csv"
    "-DEXPECT_FILE=^t,x,y,z,status,branch,iterations,residual,measurements,rejected,consistent,sigma_x,sigma_y,sigma_z,gt_x,gt_y,gt_z,error_xy,error_3d\n30\\.0[0-9]*,[-0-9.e]+,[-0-9.e]+,[-0-9.e]+,success,")
  rail_planner_cli_skippable(locate_util)
  rail_planner_cli_test(locate_known_height
    "locate|--anchors|${anchors}|--measurements|${tdoa}|--known-z|1.59|--method|taylor|--out|${out}/fixes_z.csv" 0
    "-DREQUIRE=${anchors}|${tdoa}"
    "-DEXPECT_STDOUT=1443 fixes \\(taylor, known z\\).*RMSE against ground truth \\(1443 fixes\\): xy 0\\.0[0-9]+ m"
    "-DOUT_FILE=${out}/fixes_z.csv")
  rail_planner_cli_skippable(locate_known_height)
  rail_planner_cli_test(locate_bad_anchors
    "locate|--anchors|${data}/short_row_anchors.csv|--measurements|${tdoa}|--out|${out}/fixes_bad.csv" 2
    "-DREQUIRE=${tdoa}"
    "-DEXPECT_STDERR=short_row_anchors.csv:2: z: row has too few columns")
  rail_planner_cli_skippable(locate_bad_anchors)
  rail_planner_cli_test(locate_missing_file
    "locate|--anchors|${data}/no_such_anchors.csv|--measurements|${data}/no_such.csv|--out|${out}/x.csv" 105
    "-DEXPECT_STDERR=--anchors: File does not exist")

  # simulate: the demo day with faults; a Poisson stream; bad input leaves no output directory.
  set(demo_tasks ${PROJECT_SOURCE_DIR}/config/tasks/demo_tasks.yaml)
  rail_planner_cli_test(simulate_demo
    "simulate|--config|${demo}|--tasks|${demo_tasks}|--robots|6|--hours|1|--faults|1800,60|--delays|6|--validate|--seed|2|--out|${out}/sim_demo" 0
    "-DEXPECT_STDOUT=deliveries released +15\n  deliveries done +15\n.*deliveries lost +0\n.*safety violations +0 \\([1-9][0-9]* checks\\)\n  plans validated +[1-9][0-9]* \\(0 invalid\\).*wrote [^\n]*throughput.svg"
    "-DEXPECT_STDERR=simulate: 1.00 of 1.00 h simulated \\(100 %\\)"
    "-DOUT_FILE=${out}/sim_demo/trace.jsonl"
    "-DEXPECT_FILE=^{\"t\":0.000,\"type\":\"plan\".*\"type\":\"notification\".*\"type\":\"delivered\".*\"type\":\"end\"")
  rail_planner_cli_test(simulate_rate_greedy
    "simulate|--config|${demo}|--rate|40|--robots|4|--hours|0.25|--dispatcher|greedy|--validate|--seed|2|--out|${out}/sim_rate" 0
    "-DEXPECT_STDOUT=simulate: workshop_demo, 4 robots, 0.25 h, seed 2, dispatcher greedy, Poisson.*deliveries done +[1-9]"
    "-DOUT_FILE=${out}/sim_rate/spacetime.svg"
    "-DEXPECT_FILE=<svg")
  rail_planner_cli_test(simulate_bad_tasks
    "simulate|--config|${demo}|--tasks|${PROJECT_SOURCE_DIR}/test/tasks/data/bad_tasks.yaml|--robots|2|--hours|1|--seed|1|--out|${out}/sim_bad" 2
    "-DEXPECT_STDERR=bad_tasks.yaml:[0-9]+:[0-9]+: "
    "-DEXPECT_ABSENT=${out}/sim_bad")
  rail_planner_cli_test(simulate_bad_faults
    "simulate|--config|${demo}|--rate|10|--robots|2|--hours|1|--faults|1800|--seed|1|--out|${out}/sim_bad_faults" 105
    "-DEXPECT_STDERR=--faults: expected MTBF,MTTR"
    "-DEXPECT_ABSENT=${out}/sim_bad_faults")
  rail_planner_cli_test(simulate_needs_work
    "simulate|--config|${demo}|--robots|2|--hours|1|--seed|1|--out|${out}/sim_no_work" 106
    "-DEXPECT_ABSENT=${out}/sim_no_work")
endif()

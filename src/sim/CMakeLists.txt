target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/event_queue.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fault_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/motion_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/safety_checker.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim_metrics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim_random.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim_scenario.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/simulator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/trace_writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/uwb_tag.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/sim_run.cpp)

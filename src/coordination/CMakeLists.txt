target_sources(rail_planner_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/conflict_detector.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/coordinator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/delay_waiting.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scenario_loader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/types.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/cascade.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/cascade_events.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/coordination_rule.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/event_messages.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/fleet_state.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/follow_order.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/itinerary_spans.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/knots.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/internal/cascade_joint.cpp)
# src/coordination/internal/ helpers are included as "coordination/internal/...", never installed.
target_include_directories(rail_planner_core PRIVATE ${PROJECT_SOURCE_DIR}/src)

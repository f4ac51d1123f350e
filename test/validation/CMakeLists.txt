rail_planner_add_test(validation_test SOURCES
  validator_test.cpp
  validator_property_test.cpp
  plan_json_test.cpp
  LIBS nlohmann_json::nlohmann_json)

#pragma once

// The demo day the simulator tests run: the demo workshop
// (config/workshop_demo.yaml) and its tasks file
// (config/tasks/demo_tasks.yaml: 14 notifications, 15 deliveries in the
// first 300 s, 6 robots).
#include <string>

#include "rail_planner/sim/fault_model.hpp"
#include "rail_planner/sim/sim_scenario.hpp"
#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::sim::test {

inline SimScenario demoDay() {
  SimScenario s;
  s.workshop = track::loadWorkshopConfig(std::string(TEST_DATA_DIR) + "/workshop_demo.yaml");
  const tasks::TaskConfig tasks =
      tasks::loadTaskConfig(std::string(TEST_DATA_DIR) + "/tasks/demo_tasks.yaml", s.workshop);
  s.delivery = tasks.setup;
  s.notifications = tasks.notifications;
  return s;
}

/// The faulty day the tests run (`--faults 1200,60 --delays 10`): a
/// breakdown every 20 min per robot, repaired in a minute, and 10 random
/// station delays per robot and hour.
inline void withDemoFaults(FaultOptions& faults) {
  faults.mtbf_s = 1200.0;
  faults.mttr_s = 60.0;
  faults.delays_per_hour = 10.0;
}

}  // namespace rail_planner::sim::test

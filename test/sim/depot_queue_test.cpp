// Legs into a busy station are served first come, first served
// (SimRun::issueLeg). Before, a leg that had waited lock_patience_s went
// anyway while another robot was still driving to, or held short of, the
// same depot, and took the depot from it whenever it outranked it: with
// faults and delays a low-ranked robot could stand held short of depot 579
// for the rest of the hour, and the demo day ended with deliveries pending.
#include <gtest/gtest.h>

#include <string>

#include "rail_planner/sim/simulator.hpp"
#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "sim/demo_day.hpp"

namespace rail_planner::sim {
namespace {

using test::demoDay;

// As `rail_planner simulate --config config/workshop_demo.yaml --tasks
// config/tasks/demo_tasks.yaml --robots 6 --hours 1 --faults 1200,60
// --delays 10 --seed S --validate`: seeds 1 and 16 ended with 3 and 1
// deliveries pending at e1b2a65 (seed 11 with 5 once breakdowns happened
// between stations too), each a robot queued behind depot 579. Faults and
// delays come in the first half hour; once they clear, the fleet finishes
// the day (with breakdowns all hour long, a robot that is repaired with its
// load lost can end the hour still on its way: pending, not lost).
TEST(SimulatorDepotQueueTest, WithFaultsAndDelaysTheDemoDayDeliversEverything) {
  for (const std::uint64_t seed : {1u, 11u, 16u}) {
    SCOPED_TRACE(seed);
    SimulatorOptions o;
    o.hours = 1.0;
    o.seed = seed;
    o.validate_plans = true;
    test::withDemoFaults(o.faults);
    o.faults.random_until_s = 1800.0;
    const SimResult r = Simulator(demoDay(), o).run();
    EXPECT_GT(r.metrics.faults, 0u);
    EXPECT_EQ(r.metrics.safety_violations, 0u);
    for (const SafetyViolation& v : r.violations) ADD_FAILURE() << toString(v.kind) << " at " << v.first_seen;
    EXPECT_EQ(r.metrics.invalid_plans, 0u);
    EXPECT_EQ(r.metrics.deliveries_released, 15u);
    EXPECT_EQ(r.metrics.deliveries_done, 15u);
    EXPECT_EQ(r.metrics.deliveries_pending, 0u);
    EXPECT_EQ(r.metrics.deliveries_lost, 0u);
  }
}

}  // namespace
}  // namespace rail_planner::sim

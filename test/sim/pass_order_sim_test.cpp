// The simulator's robots keep the station pass order of the session's plan
// (SimulatorOptions::pass_order, as the LCM robot agent does): under speed
// noise a slow robot's lag grows after its window's exit, and the robot
// planned after it holds at the zone's edge instead of meeting it there.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "rail_planner/sim/simulator.hpp"
#include "sim/demo_day.hpp"

namespace rail_planner::sim {
namespace {

using test::demoDay;

SimulatorOptions noisyDay(std::uint64_t seed, double hours, bool pass_order) {
  SimulatorOptions o;
  o.hours = hours;
  o.seed = seed;
  o.speed_noise = 0.2;
  o.pass_order = pass_order;
  return o;
}

TEST(SimulatorPassOrderTest, SpeedNoiseOnTheDemoDayGivesNoViolationAndEveryDelivery) {
  std::size_t holds = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    SimulatorOptions o = noisyDay(seed, 1.0, true);
    o.validate_plans = true;
    const SimResult r = Simulator(demoDay(), o).run();
    EXPECT_EQ(r.metrics.safety_violations, 0u);
    for (const SafetyViolation& v : r.violations) ADD_FAILURE() << toString(v.kind) << " at " << v.first_seen;
    EXPECT_EQ(r.metrics.invalid_plans, 0u);
    EXPECT_GT(r.metrics.plans_validated, 0u);
    EXPECT_EQ(r.metrics.deliveries_released, 15u);
    EXPECT_EQ(r.metrics.deliveries_done, r.metrics.deliveries_released);
    EXPECT_EQ(r.metrics.deliveries_pending, 0u);
    EXPECT_EQ(r.metrics.deliveries_lost, 0u);
    holds += r.metrics.pass_order_holds;
  }
  EXPECT_GT(holds, 0u) << "no robot ever held: the days do not test the rule";
}

// Seed 4 of the noisy demo day (`rail_planner simulate ... --speed-noise 0.2
// --seed 4`): driving blind, robot 3 drives into station 581's zone at
// 226 s while robot 2, planned there before it, is still in it; keeping the
// pass order, robot 3 holds at the zone's edge behind robot 2.
TEST(SimulatorPassOrderTest, BlindRobotsMeetInAZoneWhereTheSecondHoldsKeepingTheOrder) {
  const SimScenario day = demoDay();
  std::ostringstream blind_trace;
  SimulatorOptions blind = noisyDay(4, 0.1, false);
  blind.trace = &blind_trace;
  const SimResult met = Simulator(day, blind).run();
  const auto at581 = [&](const SafetyViolation& v) {
    return v.kind == SafetyKind::Zone && v.station != common::kNoStation && day.workshop.track.station(v.station).id == 581 &&
           v.robots == std::vector<common::RobotId>{2, 3} && v.first_seen == 226.0;
  };
  EXPECT_TRUE(std::any_of(met.violations.begin(), met.violations.end(), at581))
      << "the blind day no longer meets at 581: pick another case";
  EXPECT_EQ(met.metrics.pass_order_holds, 0u);
  EXPECT_EQ(blind_trace.str().find("\"type\":\"pass_hold\""), std::string::npos);

  std::ostringstream kept_trace;
  SimulatorOptions kept = noisyDay(4, 0.1, true);
  kept.trace = &kept_trace;
  const SimResult held = Simulator(day, kept).run();
  EXPECT_EQ(held.metrics.safety_violations, 0u);
  for (const SafetyViolation& v : held.violations) ADD_FAILURE() << v.describe(day.workshop.track);
  EXPECT_NE(kept_trace.str().find("{\"t\":226.000,\"type\":\"pass_hold\",\"robot\":3,\"station\":581,\"behind\":2,"),
            std::string::npos);
  EXPECT_NE(kept_trace.str().find("\"type\":\"pass_go\",\"robot\":3,"), std::string::npos);
  EXPECT_GT(held.metrics.pass_order_holds, 0u);
  // The hold makes it late, and it says so.
  EXPECT_GT(held.metrics.lag_events, 0u);
}

TEST(SimulatorPassOrderTest, TheSameSeedGivesTheSameTraceWithHolds) {
  std::ostringstream a;
  std::ostringstream b;
  SimulatorOptions o = noisyDay(4, 0.1, true);
  o.trace = &a;
  const SimResult first = Simulator(demoDay(), o).run();
  o.trace = &b;
  const SimResult second = Simulator(demoDay(), o).run();
  EXPECT_GT(first.metrics.pass_order_holds, 0u);
  EXPECT_EQ(first.metrics.pass_order_holds, second.metrics.pass_order_holds);
  EXPECT_EQ(a.str(), b.str());
  EXPECT_NE(metricsTable(first.metrics).find("pass-order holds"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner::sim

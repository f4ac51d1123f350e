// sim::Simulator end to end on the demo workshop (config/workshop_demo.yaml)
// and its tasks file (config/tasks/demo_tasks.yaml: 14 notifications, 15
// deliveries in the first 300 s, 6 robots). Every plan the session produces
// goes through the validator (SimulatorOptions::validate_plans), and the
// safety checker watches the true positions throughout.
#include "rail_planner/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>

#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "sim/demo_day.hpp"

namespace rail_planner::sim {
namespace {

using test::demoDay;

SimulatorOptions checked(double hours, std::uint64_t seed) {
  SimulatorOptions o;
  o.hours = hours;
  o.seed = seed;
  o.validate_plans = true;
  return o;
}

void expectSafeAndValid(const SimResult& r) {
  EXPECT_EQ(r.metrics.safety_violations, 0u);
  for (const SafetyViolation& v : r.violations) ADD_FAILURE() << toString(v.kind) << " at " << v.first_seen;
  EXPECT_GT(r.metrics.safety_checks, 0u);
  EXPECT_GT(r.metrics.plans_validated, 0u);
  EXPECT_EQ(r.metrics.invalid_plans, 0u);
  for (const std::string& p : r.invalid_plans) ADD_FAILURE() << p;
  EXPECT_EQ(r.metrics.deliveries_lost, 0u);
}

std::string traceOf(const SimScenario& scenario, SimulatorOptions options) {
  std::ostringstream out;
  options.trace = &out;
  Simulator(scenario, options).run();
  return out.str();
}

TEST(SimulatorTest, TheSameSeedGivesTheSameTraceByteForByte) {
  SimScenario s = demoDay();
  s.rate_per_hour = 30.0;
  SimulatorOptions o = checked(0.5, 11);
  o.speed_noise = 0.05;
  o.faults.mtbf_s = 900.0;
  o.faults.mttr_s = 60.0;
  o.faults.delays_per_hour = 6.0;
  const std::string first = traceOf(s, o);
  EXPECT_EQ(first, traceOf(s, o));
  EXPECT_GT(std::count(first.begin(), first.end(), '\n'), 100);
  EXPECT_NE(first.find("\"type\":\"fault\""), std::string::npos);
  EXPECT_NE(first.find("\"type\":\"delivered\""), std::string::npos);
  o.seed = 12;  // and it is the seed that fixes it
  EXPECT_NE(first, traceOf(s, o));
  // Every plan of those runs went through the validator.
  o.seed = 11;
  const SimResult r = Simulator(s, o).run();
  EXPECT_GT(r.metrics.plans_validated, 0u);
  EXPECT_EQ(r.metrics.invalid_plans, 0u);
}

TEST(SimulatorTest, WithFaultsAndDelaysEveryDeliveryIsDoneSafely) {
  // Faults and delays in the first half hour, then they clear and the fleet
  // finishes the day (an hour and a half in all: with the demo's one-lane
  // depot line a repaired robot can take the best part of an hour to get its
  // turn; docs/simulator.md, known limits).
  SimulatorOptions o = checked(1.5, 6);
  test::withDemoFaults(o.faults);
  o.faults.random_until_s = 1800.0;  // then the faults clear and the fleet finishes the day
  const SimResult r = Simulator(demoDay(), o).run();
  expectSafeAndValid(r);
  EXPECT_GT(r.metrics.faults, 0u);
  EXPECT_GT(r.metrics.delays, 0u);
  EXPECT_EQ(r.metrics.deliveries_released, 15u);
  EXPECT_EQ(r.metrics.deliveries_done, 15u);
  EXPECT_EQ(r.metrics.deliveries_pending, 0u);
  EXPECT_GT(r.metrics.distance_m, 0.0);
  EXPECT_EQ(r.completions.size(), 15u);
}

// A delay is announced as the lag it leaves the robot with at the exit of
// the zone it is held in (MotionModel::lag(stand)): a stop the plan's wait
// there absorbs (loading, unloading, its turn at a depot) is no late event,
// and the robot still leaves in its window.
TEST(SimulatorTest, ADelayThePlansWaitAbsorbsIsNoLateEventAndStaysSafe) {
  SimulatorOptions o = checked(1.0, 3);
  o.faults.delays_per_hour = 30.0;
  std::ostringstream trace;
  o.trace = &trace;
  const SimResult r = Simulator(demoDay(), o).run();
  expectSafeAndValid(r);
  EXPECT_EQ(r.metrics.deliveries_done, 15u);
  std::istringstream lines(trace.str());
  std::string line;
  int delays = 0;
  int absorbed = 0;
  while (std::getline(lines, line)) {
    if (line.find("\"type\":\"delay\"") == std::string::npos) continue;
    ++delays;
    if (line.find("\"announced_s\":0.000") != std::string::npos) ++absorbed;
  }
  EXPECT_EQ(static_cast<std::size_t>(delays), r.metrics.delays);
  EXPECT_GT(absorbed, 0);
  EXPECT_LT(absorbed, delays);
}

TEST(SimulatorTest, ARobotBrokenDownForGoodIsRoutedAroundAndItsDeliveriesGoToOthers) {
  SimulatorOptions o = checked(1.0, 5);
  o.faults.scripted.push_back({2, 60.0, common::kInfiniteTime});
  std::ostringstream trace;
  o.trace = &trace;
  const SimResult r = Simulator(demoDay(), o).run();
  expectSafeAndValid(r);
  EXPECT_EQ(r.metrics.faults, 1u);
  EXPECT_EQ(r.metrics.repairs, 0u);
  EXPECT_GT(r.metrics.reassigned, 0u);
  EXPECT_EQ(r.metrics.deliveries_done, 15u);
  EXPECT_EQ(r.metrics.deliveries_pending, 0u);
  // Nothing is delivered by robot 2 after its breakdown.
  std::istringstream lines(trace.str());
  std::string line;
  bool broken = false;
  while (std::getline(lines, line)) {
    if (line.find("\"type\":\"fault\",\"robot\":2") != std::string::npos) broken = true;
    if (broken) {
      EXPECT_EQ(line.find("\"type\":\"delivered\",\"robot\":2,"), std::string::npos) << line;
    }
  }
  EXPECT_TRUE(broken);
}

// Seeds 9, 11 and 12 with the faults and delays above each had a zone
// episode in the first 150 s: a robot on a segment, re-planned jointly from
// the station it was driving into, drove up to be centred there at the
// window's start, its front 1.5 s early in a zone whose previous holder's
// window ended then (the plans were valid). Now it touches the zone when
// the window opens.
TEST(SimulatorTest, ARobotPlannedFromTheStationAheadEntersItsZoneOnlyInItsWindow) {
  for (const std::uint64_t seed : {9u, 11u, 12u}) {
    SCOPED_TRACE(seed);
    SimulatorOptions o = checked(0.1, seed);
    test::withDemoFaults(o.faults);
    const SimResult r = Simulator(demoDay(), o).run();
    expectSafeAndValid(r);
    EXPECT_GT(r.metrics.delays, 0u);
  }
}

// Seed 10 with the faults and delays above had a zone episode at 549 s:
// robot 4, delayed 51.5 s half a second into a straight pass of station
// 125, was sent by the coordinator into the spur there (a turn at 125)
// with its exit kept at the straight pass's, the slower part of the turn
// still ahead; its rear left 4 s after the window and robot 1 came in.
// Now the coordinator adds what the slower pass takes (LatePassTest).
TEST(SimulatorTest, ARobotLateInAZoneAndRoutedToTurnThereLeavesInItsWindow) {
  SimulatorOptions o = checked(0.16, 10);
  test::withDemoFaults(o.faults);
  const SimResult r = Simulator(demoDay(), o).run();
  expectSafeAndValid(r);
  EXPECT_GT(r.metrics.delays, 0u);
}

// As `rail_planner simulate --config config/workshop_demo.yaml --rate 10
// --robots 2 --hours 8 --faults 3600,120 --seed 23` (with 2 s samples).
TEST(SimulatorTest, EightHoursOnTheDemoWorkshopWithFaultsLoseNothing) {
  SimScenario s = demoDay();
  s.notifications.clear();
  s.delivery = withFleet(s.workshop, workshopDeliverySetup(s.workshop), 2);
  s.rate_per_hour = 10.0;
  SimulatorOptions o = checked(8.0, 23);
  o.sample_period_s = 2.0;
  o.stream_until_s = 7.5 * 3600.0;  // the last half hour drains what is left
  o.faults.mtbf_s = 3600.0;
  o.faults.mttr_s = 120.0;
  const SimResult r = Simulator(s, o).run();
  expectSafeAndValid(r);
  EXPECT_GT(r.metrics.faults, 0u);
  EXPECT_GT(r.metrics.deliveries_released, 50u);
  EXPECT_EQ(r.metrics.deliveries_done, r.metrics.deliveries_released);
  EXPECT_EQ(r.metrics.deliveries_pending, 0u);
}

TEST(SimulatorTest, RefusesUnusableOptions) {
  SimulatorOptions o;
  o.hours = 0.0;
  EXPECT_THROW(Simulator(demoDay(), o), std::invalid_argument);
  o = SimulatorOptions();
  o.faults.mttr_s = -1.0;
  EXPECT_THROW(Simulator(demoDay(), o), std::invalid_argument);
  SimScenario s = demoDay();
  s.delivery.robots.clear();
  EXPECT_THROW(Simulator(s, SimulatorOptions()), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::sim

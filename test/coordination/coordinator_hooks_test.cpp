// The facade hooks the fleet session needs: CoordinatorOptions::interrupt_flag
// (cut every planner search of a call short). Every plan goes through the
// independent validator.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <random>
#include <string>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::RobotId;
using test::demoKinematics;
using test::randomGrid;
using test::randomRequests;
using test::snapshot;

void expectValid(const Coordinator& c, const std::string& where) {
  const auto report = validation::validate(c.map(), c.kinematics(), c.itineraries(), c.closures());
  ASSERT_TRUE(report.ok()) << where << ": " << report.summary() << "\n"
                           << report.violations[0].describe(c.map());
}

TEST(CoordinatorInterruptTest, ARaisedFlagDegradesToWaitsAndHoldsNeverToConflicts) {
  // The planner polls the flag every 128 expansions: short searches still
  // finish, longer ones end Interrupted and their robots wait or hold.
  std::mt19937 rng(47);
  std::atomic<bool> interrupt{true};
  CoordinatorOptions options;
  options.interrupt_flag = &interrupt;
  options.bound_replanning_by_delay_waiting = false;  // full searches: more of them are cut
  std::size_t interrupted = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const auto map = randomGrid(rng, 16, 12, 0.12);
    Coordinator c(map, demoKinematics(), options);
    const auto report = c.coordinate(randomRequests(rng, map, 16));
    const std::string where = "trial " + std::to_string(trial);
    EXPECT_TRUE(report.conflicts_after.empty()) << where;
    expectValid(c, where);
    for (const auto& d : report.decisions) {
      if (d.replanning.reason.find("interrupted") != std::string::npos) ++interrupted;
    }
    const auto id = test::randomRobot(rng, c, {RobotStatus::Planned});
    if (!id || c.itinerary(*id).visits.size() < 3) continue;
    const auto before = snapshot(c);
    const auto result = c.robotFault(*id, c.itinerary(*id).visits[1].t_in);
    EXPECT_TRUE(result.conflicts_after.empty()) << where;
    test::expectUntouched(c, before, result, where);
    for (const auto& change : result.changes) {
      if (change.decision && change.decision->replanning.reason.find("interrupted") != std::string::npos) {
        ++interrupted;
      }
    }
    expectValid(c, where + " after a fault");
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(interrupted, 5u);  // the flag did cut searches
}

}  // namespace
}  // namespace rail_planner::coordination

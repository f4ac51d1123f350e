// The two facade hooks the fleet session needs: Coordinator::adopt() (take a
// given plan as the fleet's state) and CoordinatorOptions::interrupt_flag (cut
// every planner search of a call short). Every plan goes through the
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

using common::kInfiniteTime;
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

/// What adopt() takes to reproduce a coordinated fleet (robots in one piece).
std::vector<AdoptedRobot> adoptable(const Coordinator& c) {
  std::vector<AdoptedRobot> out;
  for (const RobotId id : c.robots()) {
    out.push_back({c.request(id), c.itinerary(id), c.status(id)});
  }
  return out;
}

void expectSamePlans(const std::map<RobotId, timing::Itinerary>& a,
                     const std::map<RobotId, timing::Itinerary>& b, const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (const auto& [id, x] : a) {
    const auto& y = b.at(id);
    ASSERT_EQ(x.visits.size(), y.visits.size()) << where << ": robot " << id;
    for (std::size_t i = 0; i < x.visits.size(); ++i) {
      EXPECT_EQ(x.visits[i].station, y.visits[i].station) << where << ": robot " << id;
      EXPECT_EQ(x.visits[i].t_in, y.visits[i].t_in) << where << ": robot " << id;
      EXPECT_EQ(x.visits[i].t_out, y.visits[i].t_out) << where << ": robot " << id;
    }
    EXPECT_EQ(x.arrival, y.arrival) << where;
    EXPECT_EQ(x.distance_m, y.distance_m) << where;
    EXPECT_EQ(x.weighted_distance, y.weighted_distance) << where;
  }
}

TEST(CoordinatorAdoptTest, AdoptedPlansAreKeptBitForBitAndTakeEvents) {
  std::mt19937 rng(41);
  int faults = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto map = randomGrid(rng, 9, 7, 0.15);
    Coordinator source(map, demoKinematics());
    source.coordinate(randomRequests(rng, map, 8));
    Coordinator c(map, demoKinematics());
    c.adopt(adoptable(source), 0.0);
    const std::string where = "trial " + std::to_string(trial);
    expectSamePlans(snapshot(source), snapshot(c), where);
    EXPECT_EQ(c.now(), 0.0);
    for (const RobotId id : c.robots()) {
      EXPECT_EQ(c.status(id), source.status(id)) << where;
      EXPECT_EQ(c.priority(id), source.priority(id)) << where;
    }
    expectValid(c, where);
    // Events apply to the adopted fleet as to a coordinated one.
    const auto id = test::randomRobot(rng, c, {RobotStatus::Planned});
    if (!id || c.itinerary(*id).visits.size() < 3) continue;
    const auto before = snapshot(c);
    const double at = c.itinerary(*id).visits[1].t_in;
    const auto result = c.robotFault(*id, at);
    ++faults;
    EXPECT_EQ(c.status(*id), RobotStatus::Faulted) << where;
    EXPECT_TRUE(result.conflicts_after.empty()) << where;
    test::expectUntouched(c, before, result, where);
    expectValid(c, where + " after the fault");
    c.faultCleared(*id, at + 30.0);
    expectValid(c, where + " after the clear");
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(faults, 10);
}

TEST(CoordinatorAdoptTest, AdoptingWithAHorizonOpensTheWindowAtNow) {
  std::mt19937 rng(43);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  Coordinator source(map, demoKinematics());
  source.coordinate(randomRequests(rng, map, 6));
  CoordinatorOptions options;
  options.horizon_s = 20.0;
  Coordinator c(map, demoKinematics(), options);
  c.adopt(adoptable(source), 5.0);
  EXPECT_EQ(c.horizonEnd(), 25.0);
  test::expectValidInWindow(c, "adopted");
  const auto rolled = c.advanceHorizon(15.0);
  EXPECT_EQ(c.horizonEnd(), 35.0);
  EXPECT_TRUE(rolled.conflicts_after.empty());
  test::expectValidInWindow(c, "rolled");
  // An empty fleet opens its window too, so robots added later plan windowed.
  Coordinator empty(map, demoKinematics(), options);
  empty.adopt({}, 0.0);
  EXPECT_EQ(empty.horizonEnd(), 20.0);
}

TEST(CoordinatorAdoptTest, ConflictingOrMalformedPlansAreRefusedAndChangeNothing) {
  const auto map = test::gridMap(4, 1);  // 0 - 1 - 2 - 3
  const auto k = demoKinematics();
  Coordinator c(map, k);
  c.coordinate({test::request(7, 1, 3, 2)});
  const auto kept = snapshot(c);
  const auto check_unchanged = [&](const std::string& where) {
    expectSamePlans(kept, snapshot(c), where);
    EXPECT_EQ(c.robots(), std::vector<RobotId>{7}) << where;
  };

  // Head-on on one lane.
  const AdoptedRobot east{test::request(1, 1, 0, 3), test::timed(map, k, 1, {0, 1, 2, 3}, 0.0),
                          RobotStatus::Planned};
  const AdoptedRobot west{test::request(2, 2, 3, 0), test::timed(map, k, 2, {3, 2, 1, 0}, 0.0),
                          RobotStatus::Planned};
  EXPECT_THROW(c.adopt({east, west}, 0.0), std::invalid_argument);
  check_unchanged("conflict");

  AdoptedRobot wrong_start = east;
  wrong_start.request.start = 1;
  EXPECT_THROW(c.adopt({wrong_start}, 0.0), std::invalid_argument);
  AdoptedRobot wrong_goal = east;
  wrong_goal.request.goal = 2;
  EXPECT_THROW(c.adopt({wrong_goal}, 0.0), std::invalid_argument);
  AdoptedRobot not_parked = east;
  not_parked.itinerary.visits.back().t_out = 50.0;
  EXPECT_THROW(c.adopt({not_parked}, 0.0), std::invalid_argument);
  AdoptedRobot faulted = east;
  faulted.status = RobotStatus::Faulted;
  EXPECT_THROW(c.adopt({faulted}, 0.0), std::invalid_argument);
  AdoptedRobot priority_zero = east;
  priority_zero.request.priority = 0;
  EXPECT_THROW(c.adopt({priority_zero}, 0.0), std::invalid_argument);
  AdoptedRobot empty = east;
  empty.itinerary.visits.clear();
  EXPECT_THROW(c.adopt({empty}, 0.0), std::invalid_argument);
  EXPECT_THROW(c.adopt({east, east}, 0.0), std::invalid_argument);
  EXPECT_THROW(c.adopt({east}, kInfiniteTime), std::invalid_argument);
  AdoptedRobot outside = east;
  outside.request.goal = 99;
  EXPECT_THROW(c.adopt({outside}, 0.0), std::out_of_range);
  check_unchanged("malformed");

  // A held robot stands where it is and is retried at the next event.
  AdoptedRobot held{test::request(2, 2, 3, 0), {}, RobotStatus::Held};
  held.itinerary.robot = 2;
  held.itinerary.priority = 2;
  held.itinerary.visits = {{3, 0.0, kInfiniteTime}};
  AdoptedRobot first = east;
  first.itinerary = test::timed(map, k, 1, {0, 1, 2}, 0.0);
  first.request.goal = 2;
  c.adopt({first, held}, 0.0);
  EXPECT_EQ(c.status(2), RobotStatus::Held);
  expectValid(c, "held");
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

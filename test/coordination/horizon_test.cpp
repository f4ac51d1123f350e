// Rolling-horizon coordination (CoordinatorOptions::horizon_s). After every
// call the plans are conflict-free for what they reach by horizonEnd(), by the
// independent validator on the plans cut there; robots a call does not report
// keep their itineraries bit for bit; what is already driven is never
// rewritten; and rolling the window on gets the fleet to its goals.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <string>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using common::Time;
using test::demoKinematics;
using test::expectUntouched;
using test::expectValidInWindow;
using test::randomGrid;
using test::randomRequests;
using test::snapshot;
using test::staggered;

/// Nothing driven before `t` changes: the visits a robot had left by then are
/// the same (robots split in pieces by a stop on a segment are skipped).
void expectPastKept(const Coordinator& c, const std::map<RobotId, timing::Itinerary>& before, Time t,
                    const std::string& where) {
  std::map<RobotId, int> pieces;
  for (const auto& it : c.itineraries()) ++pieces[it.robot];
  for (const auto& [id, old] : before) {
    if (pieces[id] != 1) continue;
    const auto& now = c.itinerary(id);
    for (std::size_t i = 0; i < old.visits.size() && old.visits[i].t_out < t; ++i) {
      ASSERT_LT(i, now.visits.size()) << where << ": robot " << id << " lost its past";
      ASSERT_EQ(now.visits[i].station, old.visits[i].station) << where << ": robot " << id << " visit " << i;
      ASSERT_EQ(now.visits[i].t_in, old.visits[i].t_in) << where << ": robot " << id << " visit " << i;
      ASSERT_EQ(now.visits[i].t_out, old.visits[i].t_out) << where << ": robot " << id << " visit " << i;
    }
  }
}

TEST(CoordinatorHorizonTest, WithoutAHorizonAdvanceHorizonOnlyRecordsTheTime) {
  std::mt19937 rng(3);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  Coordinator c(map, demoKinematics());
  c.coordinate(randomRequests(rng, map, 8));
  EXPECT_EQ(c.horizonEnd(), kInfiniteTime);
  const auto before = snapshot(c);
  const auto result = c.advanceHorizon(10.0);
  EXPECT_TRUE(result.changes.empty());
  EXPECT_EQ(c.now(), 10.0);
  expectUntouched(c, before, result, "advanceHorizon without a horizon");
}

TEST(CoordinatorHorizonTest, AHorizonMustBePositive) {
  const auto map = test::gridMap(3, 3);
  for (const double bad : {0.0, -5.0, std::nan("")}) {
    CoordinatorOptions options;
    options.horizon_s = bad;
    EXPECT_THROW(Coordinator(map, demoKinematics(), options), std::invalid_argument) << bad;
  }
}

TEST(CoordinatorHorizonTest, CoordinateResolvesTheFirstWindowOnly) {
  std::mt19937 rng(5);
  CoordinatorOptions options;
  options.horizon_s = 15.0;
  int beyond = 0;  // fleets whose whole plans still conflict beyond the window
  for (int trial = 0; trial < 40; ++trial) {
    const auto map = randomGrid(rng, 9, 7, 0.15);
    Coordinator c(map, demoKinematics(), options);
    const auto report = c.coordinate(staggered(rng, map, 8, 2.0));
    const std::string where = "trial " + std::to_string(trial);
    EXPECT_EQ(c.horizonEnd(), 15.0) << where;  // the earliest release (0 s) + 15 s
    EXPECT_TRUE(report.conflicts_after.empty()) << where;
    expectValidInWindow(c, where);
    if (::testing::Test::HasFatalFailure()) return;
    if (!validation::validate(map, c.kinematics(), c.itineraries(), c.closures()).ok()) ++beyond;
  }
  // The window is real: without rolling it on, whole plans are not resolved.
  EXPECT_GT(beyond, 5);
}

TEST(CoordinatorHorizonTest, RollingTheWindowKeepsTheFleetConflictFreeAndGetsItThere) {
  std::mt19937 rng(17);
  CoordinatorOptions options;
  options.horizon_s = 20.0;
  std::size_t robots = 0;
  std::size_t arrived = 0;
  std::size_t replanned = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto map = randomGrid(rng, 10, 7, 0.12);
    Coordinator c(map, demoKinematics(), options);
    const auto requests = staggered(rng, map, 10, 3.0);
    c.coordinate(requests);
    Time t = 0.0;
    for (; t <= 600.0; t += 0.5 * options.horizon_s) {
      const auto before = snapshot(c);
      const auto result = c.advanceHorizon(t);
      const std::string where = "trial " + std::to_string(trial) + " roll at " + std::to_string(t) + " s";
      EXPECT_EQ(c.horizonEnd(), t + options.horizon_s) << where;
      EXPECT_TRUE(result.conflicts_after.empty()) << where;
      expectValidInWindow(c, where);
      expectUntouched(c, before, result, where);
      expectPastKept(c, before, t, where);
      if (::testing::Test::HasFatalFailure()) return;
      replanned += result.replanned().size();
    }
    // Once the window covers every arrival, the whole plans are conflict-free.
    const auto whole = validation::validate(map, c.kinematics(), c.itineraries(), c.closures());
    for (const auto& q : requests) {
      ++robots;
      const auto& it = c.itinerary(q.robot);
      if (c.status(q.robot) == RobotStatus::Planned && it.goal() == q.goal && it.arrival < t) {
        ++arrived;
      }
    }
    if (arrived == robots) {
      EXPECT_TRUE(whole.ok()) << "trial " << trial << ": " << whole.summary();
    }
  }
  std::cout << "[ rolling horizon ] " << replanned << " robots re-coordinated by the rolls, " << arrived
            << " of " << robots << " robots home\n";
  EXPECT_GT(replanned, 50u);  // the windows did meet conflicts
  // Liveness, measured: 10 robots on ~60 stations is dense; 383 of the 400
  // arrive (whole plans on the same fleets: 395). The rest stand (Held) in a
  // knot that no roll unties, each retried at every roll; a later event (a
  // removed robot, a new task) can free them. Windowed planning is not
  // deadlock-free, and neither is the prioritized rule with whole plans.
  EXPECT_GE(arrived * 100, robots * 95) << arrived << " of " << robots << " robots arrived";
}

// The gap the random events below met (seeds 24, 28-32, 35, 36 and 38 of
// 23-40 at f71a809), distilled: robot 2 is released at 10 s, but it is at
// its start, station 2, all along. Robot 1 (released at 0 s, higher priority)
// used to be planned through station 2 at 3.5-6.5 s, through robot 2; a
// fault of robot 1 there at 5 s then left both at station 2. Robot 2 holds
// its start from the plan's start until it leaves, so robot 1 waits for it.
TEST(CoordinatorHorizonTest, ARobotReleasedLaterStandsAtItsStartFromThePlansStart) {
  track::TrackMap map;  // 1 - 2 - 3 with a spur 2 - 4
  map.addStation({1, track::StationKind::Junction, {0.0, 0.0}, ""});
  map.addStation({2, track::StationKind::Junction, {5.0, 0.0}, ""});
  map.addStation({3, track::StationKind::Junction, {10.0, 0.0}, ""});
  map.addStation({4, track::StationKind::Junction, {5.0, 5.0}, ""});
  map.addSegment(0, 1);
  map.addSegment(1, 2);
  map.addSegment(1, 3);
  for (const double horizon_s : {20.0, kInfiniteTime}) {
    const std::string where = "horizon " + std::to_string(horizon_s) + " s";
    CoordinatorOptions options;
    options.horizon_s = horizon_s;
    Coordinator c(map, demoKinematics(), options);
    const auto report = c.coordinate({test::request(1, 1, 0, 2, "passes", 0.0),
                                      test::request(2, 2, 1, 3, "released later", 10.0)});
    EXPECT_TRUE(report.conflicts_after.empty()) << where;
    const auto& later = c.itinerary(2);
    const auto& passes = c.itinerary(1);
    // It stands at its start from the plan's start (the earliest release) ...
    ASSERT_EQ(later.visits.front().station, 1u) << where;
    EXPECT_EQ(later.visits.front().t_in, 0.0) << where;
    // ... it still leaves only after its release, and that is no waiting.
    EXPECT_GE(later.visits.front().t_out, 10.0 + timing::WindowModel(c.kinematics()).startExit()) << where;
    EXPECT_EQ(later.waiting, 0.0) << where;
    EXPECT_EQ(later.travel_time, later.arrival - 10.0) << where;
    // Nobody drives through it meanwhile.
    for (const auto& v : passes.visits) {
      if (v.station == 1u) EXPECT_GE(v.t_in, later.visits.front().t_out) << where;
    }
    if (horizon_s == kInfiniteTime) {
      EXPECT_TRUE(validation::validate(map, c.kinematics(), c.itineraries(), c.closures()).ok()) << where;
      continue;
    }
    expectValidInWindow(c, where);
    // The fault that left two robots at station 2: robot 1 breaks down where it is at 5 s.
    const auto fault = c.robotFault(1, 5.0);
    EXPECT_TRUE(fault.conflicts_after.empty()) << where << "\n" << test::explain(fault, map);
    EXPECT_EQ(c.status(2), RobotStatus::Planned) << where;
    expectValidInWindow(c, where + " after the fault");
  }
}

// The gap seed 23 of the random events below met once the test above held
// (Cascade::brake()): robot 1 breaks down on the segment into station 2 and,
// cleared, waits there while robot 2 passes station 2; robot 2 is then late
// there. Robot 1, still on the segment, must stay there until station 2 is
// free. It used to brake as if it were in station 2's zone, held there on
// top of robot 2, which then braked in turn: robot 2's plan kept leaving at
// the old time, its delay lost (in the random events, two robots held at
// one station).
TEST(CoordinatorHorizonTest, ARobotWaitingOnASegmentToDriveInBrakesOnTheSegment) {
  track::TrackMap map;  // 1 - 2 - 3 across 4 - 2 - 5
  map.addStation({1, track::StationKind::Junction, {0.0, 0.0}, ""});
  map.addStation({2, track::StationKind::Junction, {5.0, 0.0}, ""});
  map.addStation({3, track::StationKind::Junction, {10.0, 0.0}, ""});
  map.addStation({4, track::StationKind::Junction, {5.0, 5.0}, ""});
  map.addStation({5, track::StationKind::Junction, {5.0, -5.0}, ""});
  const auto into_2 = map.addSegment(0, 1);
  map.addSegment(1, 2);
  map.addSegment(1, 3);
  map.addSegment(1, 4);
  for (const double horizon_s : {30.0, kInfiniteTime}) {
    const std::string where = "horizon " + std::to_string(horizon_s) + " s";
    CoordinatorOptions options;
    options.horizon_s = horizon_s;
    options.follow_pass_order_on_late = false;  // the rule: whoever meets the late robot re-coordinates
    Coordinator c(map, demoKinematics(), options);
    c.coordinate({test::request(1, 1, 0, 2, "stops on the segment", 0.0),
                  test::request(2, 2, 3, 4, "crosses station 2", 10.0)});
    const auto check = [&](const EventResult& result, const std::string& what) {
      EXPECT_TRUE(result.conflicts_after.empty()) << where << " " << what << "\n" << test::explain(result, map);
      if (horizon_s == kInfiniteTime) {
        const auto report = validation::validate(map, c.kinematics(), c.itineraries(), c.closures());
        EXPECT_TRUE(report.ok()) << where << " " << what << ": " << report.summary();
      } else {
        expectValidInWindow(c, where + " " + what);
      }
    };
    check(c.robotFault(1, 2.5, StopPlace::onSegment(into_2, 1, 2.5)), "fault");
    check(c.faultCleared(1, 11.5), "clear");
    // It waits on the segment: its plan from station 2 begins after robot 2's pass.
    ASSERT_EQ(c.itinerary(1).visits.front().station, 1u) << where;
    ASSERT_GT(c.itinerary(1).visits.front().t_in, 14.0) << where;
    check(c.robotLate(2, 1, 10.0, 14.0), "late");
    // Robot 2 leaves station 2 10 s later, as it said; robot 1 drives in after.
    ASSERT_EQ(c.itinerary(2).visits[1].station, 1u) << where;
    EXPECT_GE(c.itinerary(2).visits[1].t_out, 16.5 + 10.0) << where;
    ASSERT_EQ(c.itinerary(1).visits.front().station, 1u) << where;
    EXPECT_GE(c.itinerary(1).visits.front().t_in, c.itinerary(2).visits[1].t_out) << where;
    EXPECT_EQ(c.status(1), RobotStatus::Planned) << where;
  }
}

/// 60 random fleets, each with 24 random events (late, fault, clear, new
/// request, the dispatcher's roll) from `seed`: after every event no conflict
/// is left, the validator passes the window, robots not reported are
/// untouched and nothing driven is rewritten.
void playRandomEvents(unsigned seed) {
  std::mt19937 rng(seed);
  CoordinatorOptions options;
  options.horizon_s = 20.0;
  std::map<std::string, int> played;
  for (int trial = 0; trial < 60; ++trial) {
    const auto map = randomGrid(rng, 10, 7, 0.12);
    Coordinator c(map, demoKinematics(), options);
    c.coordinate(staggered(rng, map, 8, 2.0));
    RobotId next_id = 100;
    Time t = 0.0;
    for (int step = 0; step < 24; ++step) {
      const auto before = snapshot(c);
      std::optional<EventResult> result;
      std::string what;
      const auto robots = c.robots();
      std::uniform_int_distribution<int> kind(0, 4);
      switch (kind(rng)) {
        case 0: {  // late at the next station ahead
          std::vector<std::pair<RobotId, StationIndex>> options_late;
          for (const RobotId id : robots) {
            if (c.status(id) != RobotStatus::Planned) continue;
            const auto& visits = c.itinerary(id).visits;
            for (std::size_t i = 1; i + 1 < visits.size(); ++i) {
              // Reported on arrival, well inside the window (the dispatcher
              // rolls it on before it runs out).
              if (visits[i].t_in >= c.now() && visits[i].t_in <= c.horizonEnd() - 5.0) {
                options_late.emplace_back(id, visits[i].station);
                break;
              }
            }
          }
          if (options_late.empty()) break;
          const auto [id, where] =
              options_late[std::uniform_int_distribution<std::size_t>(0, options_late.size() - 1)(rng)];
          what = "late " + std::to_string(id);
          result = c.robotLate(id, where, std::uniform_real_distribution<double>(2.0, 20.0)(rng));
          break;
        }
        case 1: {  // fault
          const auto id = test::randomRobot(rng, c, {RobotStatus::Planned, RobotStatus::Held});
          if (!id) break;
          what = "fault " + std::to_string(*id);
          result = c.robotFault(*id, std::max(c.now(), t));
          break;
        }
        case 2: {  // clear
          const auto id = test::randomRobot(rng, c, {RobotStatus::Faulted});
          if (!id) break;
          what = "clear " + std::to_string(*id);
          result = c.faultCleared(*id, std::max(c.now(), t));
          break;
        }
        case 3: {  // a new request from a station nobody holds from now on
          const Time now = std::max(c.now(), t);
          const auto r = test::newRequestAt(rng, c, now, next_id);
          if (!r) break;
          ++next_id;
          what = "request " + std::to_string(r->robot);
          result = c.addRequest(*r, now);
          break;
        }
        case 4: {  // the dispatcher's tick
          // Every half horizon, and always before the window runs out.
          t = std::max(c.now(), std::min(t + 0.5 * options.horizon_s, c.horizonEnd() - 2.0));
          what = "roll";
          result = c.advanceHorizon(t);
          break;
        }
      }
      if (!result) continue;
      ++played[what.substr(0, what.find(' '))];
      std::string where = "seed " + std::to_string(seed) + " trial " + std::to_string(trial) + " step " +
                          std::to_string(step) + " (" + what + " at " + std::to_string(c.now()) + " s)";
      for (const auto& change : result->changes) {
        where += "\n  " + std::to_string(change.robot) + " " + toString(change.what) + " " +
                 toString(change.strategy) + ": " + change.why;
      }
      EXPECT_TRUE(result->conflicts_after.empty()) << where;
      expectValidInWindow(c, where);
      expectUntouched(c, before, *result, where);
      expectPastKept(c, before, c.now(), where);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  for (const char* kind : {"late", "fault", "clear", "request", "roll"}) {
    EXPECT_GT(played[kind], 5) << "seed " << seed << ": " << kind;
  }
}

class CoordinatorHorizonSeedTest : public ::testing::TestWithParam<unsigned> {};

TEST_P(CoordinatorHorizonSeedTest, RandomEventsBetweenRollsKeepTheWindowConflictFree) {
  playRandomEvents(GetParam());
}

// Seeds 23-40. At f71a809, 9 of them failed, each on the gap of the test
// above; with only that closed, seed 23 met a robot waiting on a segment to
// drive into its first station that braked as if it were in that zone
// (Cascade::brake()). Of seeds 1-100, 41 failed at f71a809 and 1 does now
// (58: a joint plan of the config-space fallback into a station where
// another robot parks for good, at the window's end).
INSTANTIATE_TEST_SUITE_P(Seeds23To40, CoordinatorHorizonSeedTest, ::testing::Range(23u, 41u));

}  // namespace
}  // namespace rail_planner::coordination

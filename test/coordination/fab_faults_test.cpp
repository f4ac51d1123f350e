// Faults on the fab layout (../shared/data/fab/fab_small.map): an interbay
// loop with bay loops and load-port spurs, every segment a two-way single lane.
// There a robot pushed off its plan often has no way out around the robots
// above it (they come through where it stands) and must stand, sending others
// around it, sometimes more than once per event. After every event:
// conflict-free by the validator, robots not reported as changed keep their
// itineraries bit for bit. Kinematics: the track::Kinematics defaults (1 m
// cells fit L_a 0.4 m + L_n 0.5 m), as in the fab benchmarks.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/validation/validator.hpp"
#include "test_helpers.hpp"

namespace rail_planner::coordination {
namespace {

using common::RobotId;
using common::StationIndex;
using test::expectUntouched;
using test::expectValidInWindow;
using test::snapshot;

/// Requests between distinct load ports (the spur cells), one released per second.
std::vector<Request> portRequests(std::mt19937& rng, const track::TrackMap& map, std::size_t robots) {
  std::vector<StationIndex> ports;
  for (StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.neighbours(s).size() == 1) ports.push_back(s);
  }
  std::shuffle(ports.begin(), ports.end(), rng);
  std::vector<Request> requests;
  for (std::size_t i = 0; i < robots && 2 * i + 1 < ports.size(); ++i) {
    Request r;
    r.robot = static_cast<RobotId>(i + 1);
    r.priority = static_cast<int>(i % 5) + 1;
    r.start = ports[2 * i];
    r.goal = ports[2 * i + 1];
    r.release_time = static_cast<double>(i);
    requests.push_back(r);
  }
  return requests;
}

/// The robots that may fault at `now` (on their way) and those that may be cleared.
std::pair<std::vector<RobotId>, std::vector<RobotId>> underwayAndFaulted(const Coordinator& c, double now) {
  std::vector<RobotId> underway;
  std::vector<RobotId> faulted;
  for (const RobotId id : c.robots()) {
    const auto& it = c.itinerary(id);
    if (c.status(id) == RobotStatus::Faulted) faulted.push_back(id);
    if (c.status(id) == RobotStatus::Planned && it.visits.front().t_out < now && it.arrival > now) {
      underway.push_back(id);
    }
  }
  return {underway, faulted};
}

std::string validate(const Coordinator& c) {
  const auto report = validation::validate(c.map(), c.kinematics(), c.itineraries(), c.closures());
  if (report.ok()) return "";
  return report.summary() + ": " + report.violations[0].describe(c.map());
}

TEST(CoordinatorFabFaultsTest, FaultsAndClearsOnSingleLaneBaysStayConflictFree) {
  RAIL_PLANNER_REQUIRE_SHARED(path, "fab/fab_small.map");
  const auto grid = track::loadMovingAiMap(path, 1.0);
  const auto& map = grid.track;
  std::mt19937 rng(20261212);
  std::size_t events = 0;
  std::size_t replanned = 0;
  std::size_t held = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Coordinator c(map, track::Kinematics{});
    const auto report = c.coordinate(portRequests(rng, map, 80));
    ASSERT_TRUE(report.conflicts_after.empty()) << "trial " << trial;
    ASSERT_EQ(validate(c), "") << "trial " << trial;
    double now = 10.0;
    for (int step = 0; step < 8; ++step) {
      now += std::uniform_real_distribution<double>(5.0, 30.0)(rng);
      const auto [underway, faulted] = underwayAndFaulted(c, now);
      const auto before = snapshot(c);
      const bool clear = !faulted.empty() && (underway.empty() || step % 3 == 2);
      if (!clear && underway.empty()) continue;
      const RobotId robot = clear ? faulted.front()
                                  : underway[std::uniform_int_distribution<std::size_t>(0, underway.size() - 1)(rng)];
      const auto result = clear ? c.faultCleared(robot, now) : c.robotFault(robot, now);
      ++events;
      std::string where = "trial " + std::to_string(trial) + " step " + std::to_string(step) +
                          (clear ? " clear " : " fault ") + std::to_string(robot);
      ASSERT_TRUE(result.conflicts_after.empty()) << where;
      ASSERT_EQ(validate(c), "") << where;
      for (const auto& change : result.changes) {
        if (change.decision) ++replanned;
        if (change.what == RobotChange::What::Held) ++held;
      }
      expectUntouched(c, before, result, where);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  std::cout << "[ fab faults ] " << events << " events, " << replanned << " robots re-coordinated, "
            << held << " made to stand\n";
  EXPECT_GT(events, 60u);
  EXPECT_GT(replanned, 0u);
  EXPECT_GT(held, 0u);  // the fallback this layout needs was exercised
}

// The same layout run the way a dispatcher runs a rolling horizon
// (CoordinatorOptions::horizon_s = 60 s, advanceHorizon() every 30 s) with a
// fault or a clear after each roll. After every call, by the validator on the
// plans cut at the window's end: the only conflicts are the one case the
// window cannot rule out (coordinator.hpp: a robot already driving in, on the
// strength of an earlier window, to where a robot that lost its plan now
// stands; one of them is Held), each reported by the call that made it;
// unreported robots keep their itineraries; and the robots get home.
TEST(CoordinatorFabFaultsTest, WithARollingHorizonTheWindowStaysConflictFree) {
  RAIL_PLANNER_REQUIRE_SHARED(path, "fab/fab_small.map");
  const auto grid = track::loadMovingAiMap(path, 1.0);
  const auto& map = grid.track;
  std::mt19937 rng(20261213);
  CoordinatorOptions options;
  options.horizon_s = 60.0;
  std::size_t calls = 0;
  std::size_t trapped = 0;  // calls that left such a conflict
  std::size_t rolls_replanned = 0;
  std::size_t robots = 0;
  std::size_t arrived = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Coordinator c(map, track::Kinematics{}, options);
    const auto requests = portRequests(rng, map, 80);
    c.coordinate(requests);
    expectValidInWindow(c, "trial " + std::to_string(trial));
    std::size_t known = 0;  // conflicts in the window so far
    const auto check = [&](const EventResult& result, const std::string& where) {
      ++calls;
      const auto report = test::validateWindow(c);
      for (const auto& v : report.violations) {
        bool held = false;
        for (const RobotId id : v.robots) {
          const auto ids = c.robots();
          if (std::find(ids.begin(), ids.end(), id) != ids.end() && c.status(id) == RobotStatus::Held) held = true;
        }
        ASSERT_TRUE(held) << where << ": " << v.describe(map) << "\n" << test::explain(result, map);
      }
      if (report.violations.size() > known) {
        ++trapped;
        ASSERT_FALSE(result.conflicts_after.empty()) << where << " left a conflict unreported: "
                                                     << report.violations.back().describe(map);
      }
      known = report.violations.size();
    };
    for (int step = 0; step < 30; ++step) {
      const double now = 30.0 * step;
      const std::string at = "trial " + std::to_string(trial) + " step " + std::to_string(step);
      auto before = snapshot(c);
      const auto roll = c.advanceHorizon(now);
      check(roll, at + " roll");
      expectUntouched(c, before, roll, at + " roll");
      if (::testing::Test::HasFatalFailure()) return;
      rolls_replanned += roll.replanned().size();
      if (step >= 20) continue;  // the last rolls only let the fleet get home
      const auto [underway, faulted] = underwayAndFaulted(c, now);
      const bool clear = !faulted.empty() && (underway.empty() || step % 2 == 1 || step >= 16);
      if (!clear && underway.empty()) continue;
      const RobotId robot = clear ? faulted.front()
                                  : underway[std::uniform_int_distribution<std::size_t>(0, underway.size() - 1)(rng)];
      before = snapshot(c);
      const auto result = clear ? c.faultCleared(robot, now) : c.robotFault(robot, now);
      const std::string where = at + (clear ? " clear " : " fault ") + std::to_string(robot);
      check(result, where);
      expectUntouched(c, before, result, where);
      if (::testing::Test::HasFatalFailure()) return;
    }
    for (const auto& q : requests) {
      ++robots;
      if (c.status(q.robot) == RobotStatus::Planned && c.itinerary(q.robot).goal() == q.goal) ++arrived;
    }
  }
  std::cout << "[ fab rolling horizon ] " << calls << " calls, " << rolls_replanned
            << " robots re-coordinated by the rolls, " << trapped << " calls left a trapped stand, "
            << arrived << " of " << robots << " robots home\n";
  EXPECT_GT(calls, 800u);
  EXPECT_GT(rolls_replanned, 0u);
  EXPECT_LE(trapped * 100, calls);  // rare: at most 1 % of the calls
  EXPECT_GE(arrived * 100, robots * 95);
}

}  // namespace
}  // namespace rail_planner::coordination

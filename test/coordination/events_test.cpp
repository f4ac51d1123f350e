// Randomized fleets and event sequences: conflict-free after every event (by
// the independent validator), and robots an event does not touch keep their
// itineraries bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using test::demoKinematics;
using test::randomGrid;
using test::randomRequests;
using test::snapshot;
using test::expectUntouched;

void expectValid(const Coordinator& c, const std::string& where) {
  const auto plans = c.itineraries();
  const auto report = validation::validate(c.map(), c.kinematics(), plans, c.closures());
  ASSERT_TRUE(report.ok()) << where << ": " << report.summary() << "\n"
                           << report.violations[0].describe(c.map()) << " (" << report.violations[0].detail << ")";
  ASSERT_TRUE(ConflictDetector(c.map(), c.kinematics()).detect(plans, c.closures()).empty()) << where;
}

TEST(CoordinatorEventsTest, RandomFleetsAreConflictFreeAndTerminate) {
  std::mt19937 rng(7);
  const auto k = demoKinematics();
  std::size_t decisions = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const auto map = randomGrid(rng, 9, 7, 0.15);
    const int n = 6 + trial % 6;
    Coordinator c(map, k);
    const auto report = c.coordinate(randomRequests(rng, map, n));
    decisions += report.decisions.size();
    // Termination bound of the fallback: at most n(n+1) re-coordinations.
    EXPECT_LE(report.decisions.size(), static_cast<std::size_t>(n * (n + 1)));
    EXPECT_TRUE(report.conflicts_after.empty()) << "trial " << trial;
    expectValid(c, "trial " + std::to_string(trial));
  }
  EXPECT_GT(decisions, 20u);  // the fleets did conflict
}

TEST(CoordinatorEventsTest, RandomEventSequencesKeepTheFleetConflictFree) {
  std::mt19937 rng(11);
  const auto k = demoKinematics();
  std::map<std::string, int> played;
  for (int trial = 0; trial < 150; ++trial) {
    const auto map = randomGrid(rng, 10, 7, 0.12);
    Coordinator c(map, k);
    c.coordinate(randomRequests(rng, map, 8));
    expectValid(c, "initial");
    RobotId next_id = 100;
    for (int step = 0; step < 16; ++step) {
      const auto robots = c.robots();
      const double base = std::max(0.0, c.now());
      std::uniform_int_distribution<int> kind(0, 4);
      const auto before = snapshot(c);
      std::optional<EventResult> result;
      std::string what;
      switch (kind(rng)) {
        case 0: {  // late at a station still ahead
          std::vector<std::pair<RobotId, std::size_t>> options;
          for (const RobotId id : robots) {
            if (c.status(id) != RobotStatus::Planned) continue;
            const auto& visits = c.itinerary(id).visits;
            for (std::size_t i = 1; i + 1 < visits.size(); ++i) {
              if (visits[i].t_in >= base) options.emplace_back(id, i);
            }
          }
          if (options.empty()) break;
          const auto [id, i] = options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)];
          const double delay = std::uniform_real_distribution<double>(2.0, 30.0)(rng);
          what = "late " + std::to_string(id);
          result = c.robotLate(id, c.itinerary(id).visits[i].station, delay);
          break;
        }
        case 1: {  // fault
          const auto id = test::randomRobot(rng, c, {RobotStatus::Planned, RobotStatus::Held});
          if (!id) break;
          what = "fault " + std::to_string(*id);
          result = c.robotFault(*id, base + std::uniform_real_distribution<double>(0.0, 25.0)(rng));
          break;
        }
        case 2: {  // clear
          const auto id = test::randomRobot(rng, c, {RobotStatus::Faulted});
          if (!id) break;
          what = "clear " + std::to_string(*id);
          result = c.faultCleared(*id, base + std::uniform_real_distribution<double>(5.0, 40.0)(rng));
          break;
        }
        case 3: {  // a new request from a station nobody holds from now on
          const double now = base + std::uniform_real_distribution<double>(0.0, 10.0)(rng);
          const auto r = test::newRequestAt(rng, c, now, next_id);
          if (!r) break;
          ++next_id;
          what = "request " + std::to_string(r->robot);
          result = c.addRequest(*r, now);
          break;
        }
        case 4: {  // remove
          if (robots.size() < 3) break;
          const RobotId id = robots[std::uniform_int_distribution<std::size_t>(0, robots.size() - 1)(rng)];
          what = "remove " + std::to_string(id);
          result = c.removeRobot(id, base + 1.0);
          break;
        }
      }
      if (!result) continue;
      ++played[what.substr(0, what.find(' '))];
      std::string where = "trial " + std::to_string(trial) + " step " + std::to_string(step) + " (" + what + ")";
      for (const auto& change : result->changes) {
        where += "\n  " + std::to_string(change.robot) + " " + toString(change.what) + " " +
                 toString(change.strategy) + ": " + change.why;
      }
      expectValid(c, where);
      expectUntouched(c, before, *result, where);
      EXPECT_TRUE(result->conflicts_after.empty()) << where;
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  for (const char* kind : {"late", "fault", "clear", "request", "remove"}) {
    EXPECT_GT(played[kind], 5) << kind;
  }
}

/// 0 - 1 - 2 - 3 - 4, a spur 5 at station 1 and (optionally) a spur 6 at 3.
track::TrackMap lineWithSpurs(bool spur_at_3) {
  track::TrackMap map;
  for (int i = 0; i < 5; ++i) map.addStation({i + 1, track::StationKind::Junction, {i * 5.0, 0.0}, ""});
  map.addStation({6, track::StationKind::Workstation, {5.0, 5.0}, ""});
  for (StationIndex i = 0; i + 1 < 5; ++i) map.addSegment(i, i + 1);
  map.addSegment(1, 5);
  if (spur_at_3) {
    map.addStation({7, track::StationKind::Workstation, {15.0, 5.0}, ""});
    map.addSegment(3, 6);
  }
  return map;
}

// Robot 1 (P1) drives 0 → 4 and passes station 2, where robot 2 (P2) stands,
// at 8.5 s; robot 2's target 3 lies on robot 1's way.
TEST(CoordinatorEventsTest, TheLowerRobotDodgesIntoASpurToLetTheHigherPass) {
  const auto map = lineWithSpurs(true);
  Coordinator c(map, demoKinematics());
  const auto report = c.coordinate({test::request(1, 1, 0, 4, "r1"), test::request(2, 2, 2, 3, "r2")});
  EXPECT_FALSE(report.conflicts_before.empty());
  expectValid(c, "dodge");
  EXPECT_EQ(c.strategy(1), Strategy::Initial);
  EXPECT_EQ(c.strategy(2), Strategy::Replanning);
  const auto route = c.itinerary(2).route();
  EXPECT_NE(std::find(route.begin(), route.end(), 6u), route.end());  // the spur at 3
  EXPECT_EQ(c.itinerary(2).goal(), 3u);
}

// Without the spur at 3, robot 2 can neither wait at its start (robot 1 would
// drive through it) nor get out of the way in time: no feasible plan. The
// fallback lets it stand and makes robot 1 plan around it; nothing conflicts.
// (Prioritized coordination alone: the config-space fallback off. With it,
// robot 2 steps into the spur at 1 and both get home, see below.)
TEST(CoordinatorEventsTest, NoFeasiblePlanFallsBackToStandingInsteadOfAConflict) {
  const auto map = lineWithSpurs(false);
  CoordinatorOptions prioritized_only;
  prioritized_only.joint_fallback = false;
  Coordinator c(map, demoKinematics(), prioritized_only);
  const auto report = c.coordinate({test::request(1, 1, 0, 4, "r1"), test::request(2, 2, 2, 3, "r2")});
  EXPECT_FALSE(report.conflicts_before.empty());
  EXPECT_TRUE(report.conflicts_after.empty());
  expectValid(c, "fallback");
  const bool held = std::any_of(report.decisions.begin(), report.decisions.end(),
                                [](const Decision& d) { return d.chosen == Strategy::Hold; });
  EXPECT_TRUE(held);
  // Robot 2 was planned after robot 1 stood aside; the line is then blocked
  // by robot 2 parked at 3, so robot 1 is the one left standing (reported, not a conflict).
  EXPECT_EQ(c.status(2), RobotStatus::Planned);
  EXPECT_EQ(c.itinerary(2).goal(), 3u);
  EXPECT_EQ(c.status(1), RobotStatus::Held);
  EXPECT_EQ(c.itinerary(1).goal(), 0u);
  EXPECT_LE(report.decisions.size(), 2u * 3u);

  // The config-space fallback (the default) plans the two jointly: robot 2
  // waits in the spur at 1 while robot 1 passes.
  Coordinator joint(map, demoKinematics());
  const auto planned = joint.coordinate({test::request(1, 1, 0, 4, "r1"), test::request(2, 2, 2, 3, "r2")});
  EXPECT_TRUE(planned.conflicts_after.empty());
  expectValid(joint, "joint fallback");
  EXPECT_EQ(joint.status(1), RobotStatus::Planned);
  EXPECT_EQ(joint.itinerary(1).goal(), 4u);
  EXPECT_EQ(joint.status(2), RobotStatus::Planned);
  EXPECT_EQ(joint.itinerary(2).goal(), 3u);
  EXPECT_EQ(planned.fallback.solved, 1u);
  EXPECT_GE(planned.fallback.planned, 1u);
}

TEST(CoordinatorEventsTest, CopiesAreIndependentSnapshots) {
  std::mt19937 rng(3);
  const auto map = randomGrid(rng, 8, 6, 0.1);
  Coordinator c(map, demoKinematics());
  c.coordinate(randomRequests(rng, map, 6));
  const auto before = snapshot(c);
  Coordinator copy = c;
  copy.robotFault(c.robots().front(), 5.0);
  EXPECT_EQ(c.status(c.robots().front()), RobotStatus::Planned);
  const auto after = snapshot(c);
  for (const auto& [id, it] : before) EXPECT_EQ(after.at(id).visits.size(), it.visits.size());
  expectValid(copy, "copy");
  expectValid(c, "original");
}

}  // namespace
}  // namespace rail_planner::coordination

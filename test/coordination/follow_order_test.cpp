// robotLate()'s third candidate (issue 15 item 4): follow the pass order.
// Crafted: a planned wait absorbs the delay, so the order beats wait and
// replan; a robot behind the late one has a detour, so replanning beats the
// order. Random late events on random rail maps, whole plans and the rolling
// horizon: validator-clean after every event, the untouched robots bit for
// bit, and when the order is followed, the same routes and pass orders.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using common::Time;
using test::demoKinematics;
using test::timed;

AdoptedRobot adopted(RobotId id, int priority, const timing::Itinerary& plan) {
  AdoptedRobot a;
  a.request = test::request(id, priority, plan.start(), plan.goal());
  a.itinerary = plan;
  a.itinerary.priority = priority;
  return a;
}

void expectValid(const Coordinator& c, const std::string& where) {
  const auto plans = c.itineraries();
  const auto report = validation::validate(c.map(), c.kinematics(), plans, c.closures());
  ASSERT_TRUE(report.ok()) << where << ": " << report.summary() << "\n" << report.violations[0].describe(c.map());
  ASSERT_TRUE(ConflictDetector(c.map(), c.kinematics()).detect(plans, c.closures()).empty()) << where;
}

// 0 - 1 - 2 - 3 - 4 along y = 0; 5 above and 6 below station 3 (a crossing).
track::TrackMap crossing() {
  track::TrackMap map;
  for (int i = 0; i < 5; ++i) map.addStation({i + 1, track::StationKind::Junction, {i * 5.0, 0.0}, ""});
  map.addStation({6, track::StationKind::Junction, {15.0, 5.0}, ""});
  map.addStation({7, track::StationKind::Junction, {15.0, -5.0}, ""});
  for (StationIndex i = 0; i < 4; ++i) map.addSegment(i, i + 1);
  map.addSegment(5, 3);
  map.addSegment(3, 6);
  return map;
}

TEST(FollowOrderTest, APlannedWaitAbsorbsTheDelaySoTheOrderBeatsWaitAndReplan) {
  const auto map = crossing();
  const auto k = demoKinematics();
  // Robot 2 crosses station 3 during [17.5, 20.5]; robot 1 waits for it at station 2 (8 s).
  const auto one = timed(map, k, 1, {0, 1, 2, 3, 4}, 0.0, {0, 0, 8.0, 0, 0});
  const auto two = timed(map, k, 2, {5, 3, 6}, 14.0);
  for (const bool follow : {true, false}) {
    SCOPED_TRACE(follow);
    CoordinatorOptions options;
    options.follow_pass_order_on_late = follow;
    Coordinator c(map, k, options);
    c.adopt({adopted(1, 2, one), adopted(2, 1, two)}, 0.0);
    expectValid(c, "adopted");
    // Robot 1 is 5 s late at station 1.
    const auto result = c.robotLate(1, 1, 5.0);
    expectValid(c, "after the late event");
    EXPECT_TRUE(result.conflicts_after.empty());
    EXPECT_EQ(c.itinerary(2).visits[1].t_in, two.visits[1].t_in);  // robot 2 is not behind robot 1
    EXPECT_EQ(c.itinerary(1).route(), one.route());
    EXPECT_EQ(result.late.compared, follow);
    EXPECT_EQ(result.late.followed_order, follow);
    if (follow) {
      // It comes to station 2 five seconds later and waits 5 s less: at its goal on time.
      EXPECT_DOUBLE_EQ(c.itinerary(1).arrival, one.arrival);
      EXPECT_TRUE(result.late.order_feasible);
      EXPECT_EQ(result.late.robots, 1u);
      EXPECT_LT(result.late.order_arrivals, result.late.rule_arrivals - 4.9);
      EXPECT_EQ(c.lateTotals().followed_order, 1u);
    } else {
      // The rule carries the delay to its goal (its plan meets nobody, so nobody yields).
      EXPECT_DOUBLE_EQ(c.itinerary(1).arrival, one.arrival + 5.0);
      EXPECT_EQ(c.lateTotals().rule, 1u);
    }
    EXPECT_EQ(c.lateTotals().events, 1u);
  }
}

// A ladder: the top lane 0 - 1 - 2 - 3, a spur 8 below 2, and a detour
// 0 - 4 - 5 - 6 - 7 - 3 along y = 5.
track::TrackMap ladder() {
  track::TrackMap map;
  for (int i = 0; i < 4; ++i) map.addStation({i + 1, track::StationKind::Junction, {i * 5.0, 0.0}, ""});
  for (int i = 0; i < 4; ++i) map.addStation({i + 5, track::StationKind::Junction, {i * 5.0, 5.0}, ""});
  map.addStation({9, track::StationKind::Workstation, {10.0, -5.0}, ""});
  for (StationIndex i = 0; i < 3; ++i) map.addSegment(i, i + 1);
  for (StationIndex i = 4; i < 7; ++i) map.addSegment(i, i + 1);
  map.addSegment(0, 4);
  map.addSegment(3, 7);
  map.addSegment(2, 8);
  return map;
}

TEST(FollowOrderTest, ADetourBeatsWaitingBehindTheLateRobot) {
  const auto map = ladder();
  const auto k = demoKinematics();
  // Robot 1 leaves station 1 for the spur at 2; robot 2 follows it from 0 to 3 (waiting 4 s at 1).
  const auto one = timed(map, k, 1, {1, 2, 8}, 0.0);
  const auto two = timed(map, k, 2, {0, 1, 2, 3}, 0.0, {0, 4.0, 0, 0});
  Coordinator c(map, k);
  c.adopt({adopted(1, 1, one), adopted(2, 2, two)}, 0.0);
  expectValid(c, "adopted");
  // Robot 1 is 60 s late at its start: following the order, robot 2 would wait a minute.
  const auto result = c.robotLate(1, 1, 60.0);
  expectValid(c, "after the late event");
  EXPECT_TRUE(result.late.compared);
  EXPECT_TRUE(result.late.order_feasible) << result.late.order_reason;
  EXPECT_FALSE(result.late.followed_order);
  EXPECT_EQ(result.late.robots, 2u);
  EXPECT_LT(result.late.rule_arrivals, result.late.order_arrivals - 20.0);
  EXPECT_EQ(c.strategy(2), Strategy::Replanning);
  EXPECT_NE(c.itinerary(2).route(), two.route());  // the detour
  EXPECT_LT(c.itinerary(2).arrival, one.arrival + 60.0);
  EXPECT_EQ(c.lateTotals().rule, 1u);
  EXPECT_EQ(c.lateTotals().order_feasible, 1u);
}

/// Per station, who passes it in which order: (robot, its visit) by t_in, robots in `skip` left out.
std::map<StationIndex, std::vector<std::pair<RobotId, std::size_t>>> stationOrders(
    const std::map<RobotId, timing::Itinerary>& plans, const std::set<RobotId>& skip) {
  std::map<StationIndex, std::vector<std::tuple<Time, RobotId, std::size_t>>> by_time;
  for (const auto& [id, plan] : plans) {
    if (skip.count(id)) continue;
    const auto& visits = plan.visits;
    for (std::size_t k = 0; k < visits.size(); ++k) {
      by_time[visits[k].station].emplace_back(visits[k].t_in, id, k);
    }
  }
  std::map<StationIndex, std::vector<std::pair<RobotId, std::size_t>>> out;
  for (auto& [s, v] : by_time) {
    std::sort(v.begin(), v.end());
    for (const auto& [t, id, k] : v) out[s].emplace_back(id, k);
  }
  return out;
}

void randomLateEvents(double horizon_s, std::uint32_t seed, int trials) {
  std::mt19937 rng(seed);
  const auto k = demoKinematics();
  std::size_t followed = 0;
  std::size_t by_rule = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const auto map = test::randomGrid(rng, 10, 7, 0.15);
    CoordinatorOptions options;
    options.horizon_s = horizon_s;
    Coordinator c(map, k, options);
    const bool windowed = horizon_s < kInfiniteTime;
    c.coordinate(windowed ? test::staggered(rng, map, 10, 2.0) : test::randomRequests(rng, map, 10));
    Time t = 0.0;
    for (int step = 0; step < 12; ++step) {
      std::string where = "trial " + std::to_string(trial) + " step " + std::to_string(step);
      if (windowed) {
        t += horizon_s / 2.0;
        c.advanceHorizon(std::max(t, c.now()));
        test::expectValidInWindow(c, where + " (roll)");
        if (::testing::Test::HasFatalFailure()) return;
      }
      // Late on arrival at a station ahead (within the window).
      std::vector<std::pair<RobotId, std::size_t>> options_late;
      for (const RobotId id : c.robots()) {
        if (c.status(id) != RobotStatus::Planned) continue;
        const auto& visits = c.itinerary(id).visits;
        for (std::size_t i = 0; i + 1 < visits.size(); ++i) {
          if (visits[i].t_in >= std::max(c.now(), t) && visits[i].t_in <= c.horizonEnd() - 5.0) {
            options_late.emplace_back(id, i);
          }
        }
      }
      if (options_late.empty()) continue;
      const auto [id, i] = options_late[std::uniform_int_distribution<std::size_t>(0, options_late.size() - 1)(rng)];
      const auto before = test::snapshot(c);
      const double delay = std::uniform_real_distribution<double>(2.0, 30.0)(rng);
      const auto result = c.robotLate(id, c.itinerary(id).visits[i].station, delay);
      where += " (late " + std::to_string(id) + " by " + std::to_string(delay) + " s)" + test::explain(result, map);
      if (windowed) {
        test::expectValidInWindow(c, where);
      } else {
        expectValid(c, where);
      }
      test::expectUntouched(c, before, result, where);
      EXPECT_TRUE(result.conflicts_after.empty()) << where;
      ASSERT_TRUE(result.late.compared) << where;
      if (::testing::Test::HasFatalFailure()) return;
      if (!result.late.followed_order) {
        ++by_rule;
        continue;
      }
      ++followed;
      // Nobody replanned: the same routes, every station passed in the same order.
      EXPECT_LE(result.late.order_arrivals, result.late.rule_arrivals + 1e-6) << where;
      for (const auto& change : result.changes) {
        if (!before.count(change.robot) || c.status(change.robot) != RobotStatus::Planned) continue;
        if (change.strategy != Strategy::FollowOrder && change.strategy != Strategy::Forced) continue;
        ASSERT_EQ(c.itinerary(change.robot).route(), before.at(change.robot).route()) << where;
      }
      if (!windowed) {
        // (held robots the event retried afterwards have new routes: left out)
        std::set<RobotId> replanned;
        for (const auto& change : result.changes) {
          if (change.strategy != Strategy::FollowOrder && change.strategy != Strategy::Forced) {
            replanned.insert(change.robot);
          }
        }
        ASSERT_EQ(stationOrders(test::snapshot(c), replanned), stationOrders(before, replanned)) << where;
      }
    }
  }
  EXPECT_GT(followed, 10u);
  EXPECT_GT(by_rule, 3u);
}

TEST(FollowOrderTest, RandomLateEventsWholePlansKeepTheOrderAndTheValidatorClean) {
  randomLateEvents(kInfiniteTime, 21, 60);
}

TEST(FollowOrderTest, RandomLateEventsRollingHorizonPromiseNothingBeyondTheWindow) {
  randomLateEvents(40.0, 22, 40);
}

}  // namespace
}  // namespace rail_planner::coordination

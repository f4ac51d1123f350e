// The coordination rule alone (internal::decide()), on hand-built tables: no
// coordinator, no fleet, only a table, an anchor and a route. Every plan it
// chooses is checked by the independent validator against what the table
// holds.
#include <gtest/gtest.h>

#include <memory>

#include "coordination/fixtures.hpp"
#include "coordination/internal/coordination_rule.hpp"
#include "coordination/internal/event_messages.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using internal::RuleQuery;
using test::demoKinematics;
using test::gridMap;

/// A 3 × 2 grid (indices 0 1 2 over 3 4 5), the rule's context on it, and an empty table.
struct Bench {
  track::TrackMap map = gridMap(3, 2);
  track::Kinematics kinematics = demoKinematics();
  timing::WindowModel model{kinematics};
  planning::TimeWindowPlanner planner{planning::TimeWindowPlanner::Configuration(map, kinematics)};
  internal::EventMessages text{map};
  CoordinatorOptions options;
  reservation::ReservationTable table{map, kinematics};

  internal::RuleContext context() { return {map, model, planner, nullptr, options, text}; }

  /// Robot 1 (P2) standing at `start` from 0 s, driving `route`.
  RuleQuery query(const std::vector<StationIndex>& route) const {
    RuleQuery q;
    q.robot = 1;
    q.priority = 2;
    q.request_priority = 2;
    q.goal = route.back();
    q.anchor.station = route.front();
    q.anchor.t_in = 0.0;
    q.anchor.earliest_departure = 0.0;
    q.anchor.release = 0.0;
    q.route = route;
    q.initial = test::timed(map, kinematics, 1, route, 0.0);
    q.why = "test";
    return q;
  }

  /// Robot 2 standing at `station` during [0, until].
  timing::Itinerary standing(StationIndex station, double until) const {
    timing::Itinerary it;
    it.robot = 2;
    it.priority = 1;
    it.visits = {{station, 0.0, until}};
    return it;
  }

  void expectValid(const timing::Itinerary& plan, const std::vector<timing::Itinerary>& others) const {
    std::vector<timing::Itinerary> all = others;
    all.push_back(plan);
    const auto report = validation::validate(map, kinematics, all, table.closures());
    EXPECT_TRUE(report.ok()) << report.summary();
  }
};

TEST(CoordinationRuleTest, OnFreeTrackDelayWaitingKeepsTheRouteAndReplanningIsNotRun) {
  Bench b;
  const auto q = b.query({0, 1, 2});
  const auto out = internal::decide(b.context(), b.table, q);
  EXPECT_EQ(out.decision.chosen, Strategy::DelayWaiting);
  EXPECT_TRUE(out.decision.delay_waiting.feasible);
  EXPECT_DOUBLE_EQ(out.decision.delay_waiting.waiting, 0.0);
  EXPECT_NEAR(out.plan.arrival, q.initial.arrival, 1e-9);
  EXPECT_EQ(out.plan.route(), q.route);
  EXPECT_EQ(out.decision.replanning.reason, internal::EventMessages::replanNotNeeded());
  EXPECT_EQ(out.decision.robot, 1);
  EXPECT_EQ(out.decision.priority, 2);
  b.expectValid(out.plan, {});
}

TEST(CoordinationRuleTest, ARobotStandingLongOnTheRouteMakesReplanningWin) {
  Bench b;
  b.options.bound_replanning_by_delay_waiting = false;  // both figures
  const auto blocker = b.standing(1, 200.0);
  b.table.reserve(blocker);
  const auto out = internal::decide(b.context(), b.table, b.query({0, 1, 2}));
  ASSERT_TRUE(out.decision.delay_waiting.feasible);
  ASSERT_TRUE(out.decision.replanning.feasible);
  EXPECT_GT(out.decision.delay_waiting.arrival, 200.0);  // it waits for robot 2 to go
  EXPECT_LT(out.decision.replanning.arrival, out.decision.delay_waiting.arrival);
  EXPECT_EQ(out.decision.chosen, Strategy::Replanning);
  EXPECT_EQ(out.plan.goal(), 2u);
  for (const auto& v : out.plan.visits) EXPECT_NE(v.station, 1u);  // around it, over 3 4 5
  EXPECT_NEAR(out.plan.arrival, out.decision.replanning.arrival, 1e-9);
  b.expectValid(out.plan, {blocker});
}

TEST(CoordinationRuleTest, AShortStandIsWaitedOut) {
  Bench b;
  b.options.bound_replanning_by_delay_waiting = false;
  const auto blocker = b.standing(1, 4.0);
  b.table.reserve(blocker);
  const auto out = internal::decide(b.context(), b.table, b.query({0, 1, 2}));
  ASSERT_TRUE(out.decision.delay_waiting.feasible);
  EXPECT_GT(out.decision.delay_waiting.waiting, 0.0);
  EXPECT_EQ(out.decision.chosen, Strategy::DelayWaiting);
  EXPECT_EQ(out.plan.route(), (std::vector<StationIndex>{0, 1, 2}));
  b.expectValid(out.plan, {blocker});
}

TEST(CoordinationRuleTest, WithoutReplanningItCanOnlyWait) {
  Bench b;
  const auto blocker = b.standing(1, 200.0);
  b.table.reserve(blocker);
  auto q = b.query({0, 1, 2});
  q.may_replan = false;
  const auto out = internal::decide(b.context(), b.table, q);
  EXPECT_EQ(out.decision.chosen, Strategy::DelayWaiting);
  EXPECT_EQ(out.decision.replanning.reason, internal::EventMessages::onlyWait());
  EXPECT_GT(out.plan.arrival, 200.0);
  b.expectValid(out.plan, {blocker});
}

TEST(CoordinationRuleTest, AGoalClosedForGoodIsAHoldWithoutASearch) {
  Bench b;
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Station;
  closure.index = 2;
  closure.from = 0.0;
  closure.cause = 7;
  b.table.addClosure(closure);
  EXPECT_FALSE(internal::reachableForGood(b.map, b.table, 0, 2));
  EXPECT_TRUE(internal::reachableForGood(b.map, b.table, 0, 5));
  const auto out = internal::decide(b.context(), b.table, b.query({0, 1, 2}));
  EXPECT_EQ(out.decision.chosen, Strategy::Hold);
  EXPECT_TRUE(out.plan.empty());
  EXPECT_EQ(out.decision.delay_waiting.reason, "station 3 cannot be reached while the track stays closed");
  EXPECT_EQ(out.decision.replanning.reason, out.decision.delay_waiting.reason);
  EXPECT_EQ(out.decision.delay_waiting.route, (std::vector<StationIndex>{0, 1, 2}));
}

TEST(CoordinationRuleTest, AClosureWithAnEndCutsNothingOffForGood) {
  Bench b;
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Station;
  closure.index = 2;
  closure.from = 0.0;
  closure.until = 50.0;
  b.table.addClosure(closure);
  EXPECT_TRUE(internal::reachableForGood(b.map, b.table, 0, 2));
  const auto out = internal::decide(b.context(), b.table, b.query({0, 1, 2}));
  ASSERT_EQ(out.decision.chosen, Strategy::DelayWaiting);
  EXPECT_GE(out.plan.visits.back().t_in, 50.0);  // it comes in once the closure ends
  b.expectValid(out.plan, {});
}

TEST(CoordinationRuleTest, TheEarlierArrivalWinsTiesTheShorterDistanceThenWaiting) {
  StrategyFigures wait;
  StrategyFigures replan;
  wait.feasible = replan.feasible = true;
  wait.arrival = 100.0;
  replan.arrival = 90.0;
  wait.distance_m = 10.0;
  replan.distance_m = 30.0;
  EXPECT_EQ(internal::choose(wait, replan), Strategy::Replanning);
  replan.arrival = 110.0;
  EXPECT_EQ(internal::choose(wait, replan), Strategy::DelayWaiting);
  replan.arrival = 100.0 + 5e-7;  // a tie: the shorter distance
  EXPECT_EQ(internal::choose(wait, replan), Strategy::DelayWaiting);
  replan.distance_m = 5.0;
  EXPECT_EQ(internal::choose(wait, replan), Strategy::Replanning);
  replan.distance_m = 10.0;  // same distance: delay waiting, which keeps the route
  EXPECT_EQ(internal::choose(wait, replan), Strategy::DelayWaiting);
}

TEST(CoordinationRuleTest, ThePlannerStartsAMidRouteRobotAfterTheLongestPass) {
  const track::Kinematics kinematics = demoKinematics();
  const timing::WindowModel model(kinematics);
  Anchor at_start;
  at_start.station = 4;
  at_start.t_in = 10.0;
  at_start.earliest_departure = 20.0;
  const auto standing = internal::plannerRequest(model, 3, 2, at_start, 5);
  EXPECT_EQ(standing.robot, 3);
  EXPECT_EQ(standing.priority, 2);
  EXPECT_EQ(standing.start, 4u);
  EXPECT_EQ(standing.goal, 5u);
  ASSERT_TRUE(standing.standing_since.has_value());
  EXPECT_DOUBLE_EQ(*standing.standing_since, 10.0);
  EXPECT_DOUBLE_EQ(standing.release_time, 20.0 - model.startExit());
  Anchor passing = at_start;
  passing.prefix = {{1, 0.0, 10.5}};
  passing.earliest_departure = 10.0;
  const auto mid = internal::plannerRequest(model, 3, 2, passing, 5);
  EXPECT_DOUBLE_EQ(mid.release_time,
                   10.0 + std::max(model.straightPass(), model.turnPass()) - model.startExit());
}

}  // namespace
}  // namespace rail_planner::coordination

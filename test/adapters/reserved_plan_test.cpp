// ReservedPlan: a real coordinated plan through the messages' fields and
// back, still conflict-free, and every way a reservation can be malformed.
#include <cmath>

#include <gtest/gtest.h>

#include "adapter_fixtures.hpp"
#include "rail_planner_adapters/reserved_plan.hpp"

namespace rail_planner_adapters {
namespace {

namespace rp = rail_planner;
using rp::coordination::RobotStatus;
using rp::coordination::Strategy;

TEST(ReservedPlanTest, CodesMapEveryStatusAndStrategyBothWays) {
  for (const auto status : {RobotStatus::Planned, RobotStatus::Held, RobotStatus::Faulted, RobotStatus::Stranded,
                            RobotStatus::NoRoute}) {
    EXPECT_EQ(statusFromCode(statusCode(status)), status);
  }
  for (const auto strategy : {Strategy::Initial, Strategy::DelayWaiting, Strategy::Replanning, Strategy::Forced,
                              Strategy::Hold, Strategy::Joint, Strategy::FollowOrder}) {
    EXPECT_EQ(strategyFromCode(strategyCode(strategy)), strategy);
  }
  EXPECT_EQ(statusCode(RobotStatus::NoRoute), wire::kStatusNoRoute);
  EXPECT_EQ(strategyCode(Strategy::DelayWaiting), wire::kStrategyDelayWaiting);
  EXPECT_FALSE(statusFromCode(5));
  EXPECT_FALSE(strategyFromCode(-1));
  EXPECT_FALSE(strategyFromCode(7));
}

TEST(ReservedPlanTest, ACoordinatedFleetRoundTripsExactlyAndStaysConflictFree) {
  const auto& workshop = test::demoWorkshop();
  const auto fleet = test::demoFleet();
  ASSERT_EQ(fleet.plans.size(), 6u);
  bool saw_faulted = false;
  bool saw_open_ended = false;
  std::vector<ReservedPlan> back;
  for (const auto& plan : fleet.plans) {
    saw_faulted = saw_faulted || plan.status == RobotStatus::Faulted;
    saw_open_ended = saw_open_ended || plan.itinerary.visits.back().t_out == rp::common::kInfiniteTime;
    const auto fields = toFields(plan, workshop.track);
    ASSERT_TRUE(fields) << fields.error();
    EXPECT_EQ(fields->visits.front().station, workshop.track.station(plan.itinerary.visits.front().station).id);
    auto again = toReservedPlan(*fields, workshop.track);
    ASSERT_TRUE(again) << again.error();
    test::expectSamePlan(plan, *again, 0.0);
    back.push_back(std::move(again).value());
  }
  EXPECT_TRUE(saw_faulted);
  EXPECT_TRUE(saw_open_ended);
  const auto report =
      rp::validation::validate(workshop.track, workshop.kinematics, test::itinerariesOf(back), fleet.closures);
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(ReservedPlanTest, PassOrderTravelsPerVisit) {
  const auto& workshop = test::demoWorkshop();
  ReservedPlan plan = test::demoFleet().plans.front();
  plan.pass_after.assign(plan.itinerary.visits.size(), {});
  plan.pass_after[1] = {4, 2};
  const auto fields = toFields(plan, workshop.track);
  ASSERT_TRUE(fields) << fields.error();
  EXPECT_EQ(fields->visits[1].after_robots, (std::vector<rp::common::RobotId>{4, 2}));
  EXPECT_EQ(toReservedPlan(*fields, workshop.track).value().pass_after, plan.pass_after);
  plan.pass_after.pop_back();
  EXPECT_NE(toFields(plan, workshop.track).error().find("pass_after has"), std::string::npos);
}

TEST(ReservedPlanTest, RejectsMalformedReservations) {
  const auto map = test::smallWorkshop().track;
  ReservedPlanFields good;
  good.robot = 7;
  good.visits = {{10, 0.0, 1.5, {}}, {20, 9.5, 12.5, {}}, {30, 20.5, rp::common::kInfiniteTime, {}}};
  good.distance_m = 20.0;
  good.arrival = 22.0;
  ASSERT_TRUE(toReservedPlan(good, map)) << toReservedPlan(good, map).error();
  EXPECT_DOUBLE_EQ(toReservedPlan(good, map)->itinerary.departure, 1.5);
  const auto with = [&](auto change) {
    ReservedPlanFields fields = good;
    change(fields);
    return fields;
  };
  const std::vector<std::pair<ReservedPlanFields, std::string>> cases = {
      {with([](auto& f) { f.status = 9; }), "status 9 is not a status code"},
      {with([](auto& f) { f.strategy = 7; }), "strategy 7 is not a strategy code"},
      {with([](auto& f) { f.priority = -1; }), "priority -1 < 0"},
      {with([](auto& f) { f.visits.clear(); }), "no visits"},
      {with([](auto& f) { f.visits[1].station = 99; }), "visit 1: station 99 is not a station"},
      {with([](auto& f) { f.visits[1].station = 40; }), "visits 0 and 1: no segment joins stations 10 and 40"},
      {with([](auto& f) { f.visits[1].station = 10; }), "no segment joins stations 10 and 10"},
      {with([](auto& f) { f.visits[0].t_in = -1.0; }), "visit 0 (station 10): t_in is 1 s before the plan epoch"},
      {with([](auto& f) { f.visits[1].t_in = std::nan(""); }), "t_in is not finite"},
      {with([](auto& f) { f.visits[1].t_out = 9.0; }), "t_out 9 is before t_in 9.5"},
      {with([](auto& f) { f.visits[1].t_out = rp::common::kInfiniteTime; }), "open-ended, but it is not the last visit"},
      {with([](auto& f) { f.visits[1].t_in = 1.0; }), "t_in 1 is before the previous visit's t_out 1.5"},
      {with([](auto& f) { f.arrival = std::nan(""); }), "arrival or valid_until is NaN"},
      {with([](auto& f) { f.distance_m = -2.0; }), "distance_m -2"},
  };
  for (const auto& [fields, expected] : cases) {
    const auto plan = toReservedPlan(fields, map);
    ASSERT_FALSE(plan) << expected;
    EXPECT_EQ(plan.error().rfind("reservation of robot 7: ", 0), 0u) << plan.error();
    EXPECT_NE(plan.error().find(expected), std::string::npos) << plan.error();
  }
  ReservedPlan outside;
  outside.itinerary.robot = 7;
  outside.itinerary.visits = {{9, 0.0, 1.0}};
  EXPECT_NE(toFields(outside, map).error().find("visit 0: station index 9 is outside the track"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner_adapters

#include "rail_planner/timing/route_timing.hpp"
#include "fixtures/track_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rail_planner::timing {
namespace {

using common::kInfiniteTime;

track::Kinematics demoKinematics() { return test::kinematics(1.0, 0.5, 2.0, 1.0); }

// 0 —5m— 1 —5m— 2
//               |5m
//               3
track::TrackMap makeMap() {
  track::TrackMap map = test::lineMap({0, 5, 10}, 10, "M");
  map.addStation({13, track::StationKind::Workstation, {10, 5}, ""});
  map.addSegment(2, 3);
  return map;
}

TEST(RouteTimingTest, StraightRouteTakesLengthOverSpeed) {
  const auto map = makeMap();
  const WindowModel model(demoKinematics());
  const auto timing = computeRouteTiming(map, model, {0, 1, 2}, 100.0);
  ASSERT_EQ(timing.stations.size(), 3u);
  // Start [100, 101.5]; gap 2 s; straight pass [103.5, 106.5]; gap 2 s; goal from 108.5.
  EXPECT_DOUBLE_EQ(timing.stations[0].t_in, 100.0);
  EXPECT_DOUBLE_EQ(timing.stations[0].t_out, 101.5);
  EXPECT_EQ(timing.stations[0].pass, PassKind::Start);
  EXPECT_DOUBLE_EQ(timing.stations[1].t_in, 103.5);
  EXPECT_DOUBLE_EQ(timing.stations[1].t_out, 106.5);
  EXPECT_EQ(timing.stations[1].pass, PassKind::Straight);
  EXPECT_DOUBLE_EQ(timing.stations[2].t_in, 108.5);
  EXPECT_EQ(timing.stations[2].t_out, kInfiniteTime);
  EXPECT_DOUBLE_EQ(timing.arrival, 110.0);
  EXPECT_DOUBLE_EQ(timing.travel_time, 10.0);  // 10 m at 1 m/s
  EXPECT_DOUBLE_EQ(timing.distance_m, 10.0);
  EXPECT_EQ(timing.turns, 0);
  // Segment 0→1 held from the front leaving zone 0 to the rear entering zone 1.
  ASSERT_EQ(timing.segments.size(), 2u);
  EXPECT_DOUBLE_EQ(timing.segments[0].t_enter, 100.5);
  EXPECT_DOUBLE_EQ(timing.segments[0].t_exit, 104.5);
  EXPECT_EQ(timing.segments[0].from, 0u);
  EXPECT_EQ(timing.segments[0].to, 1u);
}

TEST(RouteTimingTest, TurnPassUsesTurnWindowAndTurnSpeedLag) {
  const auto map = makeMap();
  const WindowModel model(demoKinematics());
  const auto timing = computeRouteTiming(map, model, {1, 2, 3}, 0.0);
  const double t_g = (1.0 + M_PI) / 0.5;
  EXPECT_EQ(timing.stations[1].pass, PassKind::Turn);
  EXPECT_DOUBLE_EQ(timing.stations[1].t_in, 3.5);
  EXPECT_NEAR(timing.stations[1].t_out, 3.5 + t_g, 1e-12);
  EXPECT_EQ(timing.turns, 1);
  // Leaving the turn the front crosses the zone edge at turn speed: lag L_a / v_g.
  EXPECT_NEAR(timing.segments[1].t_enter, 3.5 + t_g - 2.0, 1e-12);
  // Entering the turn station the rear trails the front by L_a / v_g too.
  EXPECT_NEAR(timing.segments[0].t_exit, 3.5 + 2.0, 1e-12);
  EXPECT_NEAR(timing.arrival, 3.5 + t_g + 2.0 + 1.5, 1e-12);
}

TEST(RouteTimingTest, WaitsExtendTheStationWindow) {
  const auto map = makeMap();
  const WindowModel model(demoKinematics());
  const auto timing = computeRouteTiming(map, model, {0, 1, 2}, 0.0, {4.0, 2.5, 0.0});
  EXPECT_DOUBLE_EQ(timing.stations[0].t_out, 5.5);   // 4 s wait + t_0
  EXPECT_DOUBLE_EQ(timing.stations[1].t_in, 7.5);
  EXPECT_DOUBLE_EQ(timing.stations[1].t_out, 13.0);  // 2.5 s wait + t_s
  EXPECT_DOUBLE_EQ(timing.waiting, 6.5);
  EXPECT_DOUBLE_EQ(timing.travel_time, 16.5);
}

TEST(RouteTimingTest, SingleStationRouteParks) {
  const auto map = makeMap();
  const WindowModel model(demoKinematics());
  const auto timing = computeRouteTiming(map, model, {2}, 7.0);
  ASSERT_EQ(timing.stations.size(), 1u);
  EXPECT_EQ(timing.stations[0].pass, PassKind::Only);
  EXPECT_EQ(timing.stations[0].t_out, kInfiniteTime);
  EXPECT_DOUBLE_EQ(timing.travel_time, 0.0);
}

TEST(RouteTimingTest, GoalWindowClosesWhenNotParking) {
  const auto map = makeMap();
  const WindowModel model(demoKinematics());
  const auto timing = computeRouteTiming(map, model, {0, 1}, 0.0, {}, false);
  EXPECT_DOUBLE_EQ(timing.stations.back().t_out, timing.arrival);
}

TEST(RouteTimingTest, RejectsBadRoutes) {
  const auto map = makeMap();
  const WindowModel model(demoKinematics());
  EXPECT_THROW(computeRouteTiming(map, model, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(computeRouteTiming(map, model, {0, 2}, 0.0), std::invalid_argument);
  EXPECT_THROW(computeRouteTiming(map, model, {0, 1}, 0.0, {-1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(computeRouteTiming(map, model, {0, 1}, 0.0, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::timing

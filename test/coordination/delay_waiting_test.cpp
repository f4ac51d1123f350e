#include "rail_planner/coordination/delay_waiting.hpp"

#include <gtest/gtest.h>

#include <random>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/conflict_detector.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using test::demoKinematics;
using test::gridMap;
using test::timed;

Anchor startAnchor(StationIndex station, common::Time release) {
  Anchor anchor;
  anchor.station = station;
  anchor.t_in = release;
  anchor.earliest_departure = release;
  anchor.release = release;
  return anchor;
}

// 0 - 1 - 2 - 3 - 4     a line, with a one-station spur 5 below station 2
//         |
//         5
track::TrackMap teeMap() {
  track::TrackMap map;
  for (int i = 0; i < 5; ++i) map.addStation({i + 1, track::StationKind::Junction, {i * 5.0, 0.0}, ""});
  map.addStation({6, track::StationKind::Workstation, {10.0, 5.0}, ""});
  for (StationIndex i = 0; i + 1 < 5; ++i) map.addSegment(i, i + 1);
  map.addSegment(2, 5);
  return map;
}

TEST(DelayWaitingTest, WithoutReservationsItIsTheTable1Timing) {
  const auto map = gridMap(4, 4);
  const auto k = demoKinematics();
  const timing::WindowModel model(k);
  const reservation::ReservationTable table(map, k);
  const std::vector<StationIndex> route{0, 1, 2, 6, 10, 11};
  const auto schedule = scheduleFixedRoute(map, model, table, startAnchor(0, 7.0), route, 3, 2);
  ASSERT_TRUE(schedule) << schedule.reason;
  const auto expected = timed(map, k, 3, route, 7.0);
  ASSERT_EQ(schedule.itinerary.visits.size(), expected.visits.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    EXPECT_NEAR(schedule.itinerary.visits[i].t_in, expected.visits[i].t_in, 1e-9);
    if (i + 1 < route.size()) {
      EXPECT_NEAR(schedule.itinerary.visits[i].t_out, expected.visits[i].t_out, 1e-9);
    } else {
      EXPECT_EQ(schedule.itinerary.visits[i].t_out, kInfiniteTime);
    }
  }
  EXPECT_NEAR(schedule.itinerary.arrival, expected.arrival, 1e-9);
  EXPECT_NEAR(schedule.itinerary.travel_time, expected.travel_time, 1e-9);
  EXPECT_NEAR(schedule.itinerary.waiting, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(schedule.itinerary.distance_m, 25.0);
  EXPECT_EQ(schedule.itinerary.turns, 2);
  EXPECT_EQ(schedule.itinerary.robot, 3);
  EXPECT_EQ(schedule.itinerary.priority, 2);
}

TEST(DelayWaitingTest, WaitsOnTheSpurUntilTheCrossingRobotHasPassed) {
  const auto map = teeMap();
  const auto k = demoKinematics();
  const timing::WindowModel model(k);
  // The higher robot drives 0 → 4 and holds station 2 during [8.5, 11.5].
  const auto higher = timed(map, k, 1, {0, 1, 2, 3, 4}, 0.0);
  reservation::ReservationTable table(map, k);
  table.reserve(higher);
  // The lower one wants 5 → 2 → 1 → 0, against it.
  const std::vector<StationIndex> route{5, 2, 1, 0};
  const auto schedule = scheduleFixedRoute(map, model, table, startAnchor(5, 0.0), route, 2, 2);
  ASSERT_TRUE(schedule) << schedule.reason;
  const auto& visits = schedule.itinerary.visits;
  // Unhindered it would be at 2 from 3.5 s; it waits at its start (the last
  // station before the conflict) until the higher robot's window at 2 ends.
  EXPECT_NEAR(visits[1].t_in, 11.5, 1e-9);
  EXPECT_NEAR(schedule.itinerary.waiting, 8.0, 1e-9);
  EXPECT_NEAR(visits[0].t_out - visits[0].t_in, model.startExit() + 8.0, 1e-9);
  const std::vector<timing::Itinerary> plans{higher, schedule.itinerary};
  EXPECT_TRUE(validation::validate(map, k, plans).ok())
      << validation::validate(map, k, plans).summary();
  // Least waiting: leaving 0.01 s earlier is a conflict.
  auto earlier = schedule.itinerary;
  for (auto& visit : earlier.visits) {
    if (&visit != &earlier.visits.front()) visit.t_in -= 0.01;
    if (visit.t_out != kInfiniteTime) visit.t_out -= 0.01;
  }
  EXPECT_FALSE(ConflictDetector(map, k).detect({higher, earlier}).empty());
}

TEST(DelayWaitingTest, WaitsBehindAFollowerRatherThanOnOpenTrack) {
  const auto map = gridMap(6, 1);
  const auto k = demoKinematics();
  const timing::WindowModel model(k);
  // The higher robot sets off from 1 at 0 s and waits 20 s at 3 on its way to 5.
  const auto higher = timed(map, k, 1, {1, 2, 3, 4, 5}, 0.0, {0, 0, 20, 0, 0});
  reservation::ReservationTable table(map, k);
  table.reserve(higher);
  const auto schedule = scheduleFixedRoute(map, model, table, startAnchor(0, 0.0), {0, 1, 2, 3, 4}, 2, 2);
  ASSERT_TRUE(schedule) << schedule.reason;
  // Unhindered at 3 from 13.5 s; the higher robot holds 3 until 31.5 s.
  EXPECT_NEAR(schedule.itinerary.waiting, 18.0, 1e-9);
  EXPECT_NEAR(schedule.itinerary.visits[3].t_in, 31.5, 1e-9);
  EXPECT_TRUE(validation::validate(map, k, {higher, schedule.itinerary}).ok());
}

TEST(DelayWaitingTest, GoalHeldForEverIsInfeasible) {
  const auto map = gridMap(4, 1);
  const auto k = demoKinematics();
  const timing::WindowModel model(k);
  reservation::ReservationTable table(map, k);
  table.reserve(timed(map, k, 1, {3, 2}, 0.0));  // parks at 2 for good
  const auto schedule = scheduleFixedRoute(map, model, table, startAnchor(0, 0.0), {0, 1, 2}, 2, 2);
  EXPECT_FALSE(schedule);
  EXPECT_NE(schedule.reason.find("held for ever"), std::string::npos) << schedule.reason;
}

TEST(DelayWaitingTest, ContinuesFromAnAnchorMidRoute) {
  const auto map = gridMap(5, 1);
  const auto k = demoKinematics();
  const timing::WindowModel model(k);
  const auto plan = timed(map, k, 2, {0, 1, 2, 3, 4}, 0.0);
  // It is at station 2 since t_in and must stay there 15 s longer than planned.
  Anchor anchor;
  anchor.prefix = {plan.visits[0], plan.visits[1]};
  anchor.station = 2;
  anchor.t_in = plan.visits[2].t_in;
  anchor.earliest_departure = plan.visits[2].t_out + 15.0;
  anchor.release = 0.0;
  const reservation::ReservationTable table(map, k);
  const auto schedule = scheduleFixedRoute(map, model, table, anchor, {2, 3, 4}, 2, 2);
  ASSERT_TRUE(schedule) << schedule.reason;
  EXPECT_EQ(schedule.itinerary.visits.size(), 5u);
  EXPECT_DOUBLE_EQ(schedule.itinerary.visits[1].t_out, plan.visits[1].t_out);
  EXPECT_NEAR(schedule.itinerary.visits[2].t_out, plan.visits[2].t_out + 15.0, 1e-9);
  EXPECT_NEAR(schedule.itinerary.arrival, plan.arrival + 15.0, 1e-9);
  EXPECT_NEAR(schedule.itinerary.waiting, 15.0, 1e-9);
  EXPECT_TRUE(validation::validate(map, k, {schedule.itinerary}).ok());
}

// Prioritized delay waiting on random grids: whatever is scheduled is
// conflict-free by the independent validator.
TEST(DelayWaitingTest, RandomFleetsScheduledInTurnAreConflictFree) {
  const auto k = demoKinematics();
  const timing::WindowModel model(k);
  std::mt19937 rng(20240611);
  int scheduled = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto map = gridMap(6, 5);
    const routing::ClassicDijkstra dijkstra(map, k);
    std::vector<StationIndex> cells(map.stationCount());
    for (StationIndex s = 0; s < cells.size(); ++s) cells[s] = s;
    std::shuffle(cells.begin(), cells.end(), rng);
    const int robots = 6;
    reservation::ReservationTable table(map, k);
    for (int r = 0; r < robots; ++r) table.holdStation(r + 1, cells[r], 0.0);
    std::vector<timing::Itinerary> plans;
    for (int r = 0; r < robots; ++r) {
      table.release(r + 1);
      const auto route = dijkstra.fastest(cells[r], cells[robots + r]);
      ASSERT_TRUE(route);
      const auto schedule = scheduleFixedRoute(map, model, table, startAnchor(cells[r], 0.0),
                                               route.stations, r + 1, r + 1);
      timing::Itinerary itinerary = schedule.itinerary;
      if (!schedule) {  // it stays where it is
        itinerary = timing::Itinerary{};
        itinerary.robot = r + 1;
        itinerary.visits = {{cells[r], 0.0, kInfiniteTime}};
      } else {
        ++scheduled;
      }
      table.reserve(itinerary);
      plans.push_back(itinerary);
    }
    const auto report = validation::validate(map, k, plans);
    ASSERT_TRUE(report.ok()) << "trial " << trial << ": " << report.summary() << "\n"
                             << (report.violations.empty() ? "" : report.violations[0].describe(map));
    EXPECT_TRUE(ConflictDetector(map, k).detect(plans).empty());
  }
  EXPECT_GT(scheduled, 150);
}

}  // namespace
}  // namespace rail_planner::coordination

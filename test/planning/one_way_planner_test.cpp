// One-way segments in the time-window planner and all built on it (fleet
// planner, improver): never against the direction (the validator after every
// plan, and a direct check of every step), the long way round when the short
// one is against it, and no_path when the direction cuts the goal off.
#include <gtest/gtest.h>

#include <random>

#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/plan_improver.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "fixtures/one_way_fixtures.hpp"
#include "planning/planning_test_support.hpp"

namespace rail_planner::planning {
namespace {

using common::StationIndex;
using reservation::ReservationTable;
using track::SegmentDirection;

Request request(common::RobotId robot, StationIndex start, StationIndex goal, double release = 0.0) {
  Request r;
  r.robot = robot;
  r.start = start;
  r.goal = goal;
  r.release_time = release;
  return r;
}

void expectWithTheDirection(const track::TrackMap& map, const timing::Itinerary& itinerary,
                            const std::string& where) {
  const auto route = itinerary.route();
  EXPECT_EQ(rail_planner::test::firstWrongWayStep(map, route), route.size())
      << where << ": robot " << itinerary.robot << " drives against a one-way segment";
}

// A square ring 1 (0,0) - 2 (10,0) - 3 (10,10) - 4 (0,10) - 1, 1 - 2 one-way
// from 2 to 1 when `one_way`.
track::TrackMap ringMap(bool one_way) {
  track::TrackMap map;
  const double xy[4][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  for (int i = 0; i < 4; ++i) test::addStation(map, i + 1, xy[i][0], xy[i][1]);
  map.addSegment(1, 0, std::nullopt, one_way ? SegmentDirection::Forward : SegmentDirection::Both);
  map.addSegment(1, 2);
  map.addSegment(2, 3);
  map.addSegment(3, 0);
  return map;
}

class OneWayHeuristicTest : public ::testing::TestWithParam<TimeWindowPlanner::Heuristic> {};

INSTANTIATE_TEST_SUITE_P(BothBounds, OneWayHeuristicTest,
                         ::testing::Values(TimeWindowPlanner::Heuristic::Stations,
                                           TimeWindowPlanner::Heuristic::Arcs));

TEST_P(OneWayHeuristicTest, AShorterRouteAgainstTheDirectionIsNotTaken) {
  const auto kinematics = test::railKinematics();
  const auto two_way = ringMap(false);
  const auto one_way = ringMap(true);
  TimeWindowPlanner free(TimeWindowPlanner::Configuration(two_way, kinematics, {}, GetParam()));
  TimeWindowPlanner directed(TimeWindowPlanner::Configuration(one_way, kinematics, {}, GetParam()));
  const auto short_way = free.plan(request(1, 0, 1), ReservationTable(two_way, kinematics));
  ASSERT_TRUE(short_way) << short_way.message;
  EXPECT_EQ(short_way.itinerary.route(), (std::vector<StationIndex>{0, 1}));
  const auto long_way = directed.plan(request(1, 0, 1), ReservationTable(one_way, kinematics));
  ASSERT_TRUE(long_way) << long_way.message;
  EXPECT_EQ(long_way.itinerary.route(), (std::vector<StationIndex>{0, 3, 2, 1}));
  test::expectConflictFree(one_way, kinematics, {long_way.itinerary});
  EXPECT_GT(long_way.itinerary.arrival, short_way.itinerary.arrival);
  // With the direction: the short way.
  const auto back = directed.plan(request(1, 1, 0), ReservationTable(one_way, kinematics));
  ASSERT_TRUE(back) << back.message;
  EXPECT_EQ(back.itinerary.route(), (std::vector<StationIndex>{1, 0}));
}

TEST_P(OneWayHeuristicTest, UnreachableBecauseOfTheDirectionIsNoPath) {
  const auto kinematics = test::railKinematics();
  track::TrackMap map;
  for (int i = 0; i < 3; ++i) test::addStation(map, i + 1, 5.0 * i, 0.0);
  map.addSegment(0, 1, std::nullopt, SegmentDirection::Forward);
  map.addSegment(1, 2, std::nullopt, SegmentDirection::Forward);
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics, {}, GetParam()));
  const ReservationTable empty(map, kinematics);
  const auto against = planner.plan(request(1, 2, 0), empty);
  EXPECT_EQ(against.status, PlanStatus::NoPath);
  EXPECT_EQ(against.message, "the track joins no route from the start to the goal");
  EXPECT_EQ(planner.plan(request(1, 1, 0), empty).status, PlanStatus::NoPath);
  EXPECT_EQ(planner.lowerBound(2, 0), common::kInfiniteTime);
  const auto with = planner.plan(request(1, 0, 2), empty);
  ASSERT_TRUE(with) << with.message;
  EXPECT_EQ(with.itinerary.route(), (std::vector<StationIndex>{0, 1, 2}));
  // The fleet planner reports the cut-off robot and stands it at its start.
  FleetPlanner fleet(TimeWindowPlanner::Configuration(map, kinematics, {}, GetParam()));
  const FleetPlan plan = fleet.plan({request(1, 2, 0), request(2, 0, 1)});
  ASSERT_EQ(plan.robots.size(), 2u);
  EXPECT_EQ(plan.robots[0].status, PlanStatus::NoPath);
  EXPECT_EQ(plan.robots[1].status, PlanStatus::Success);
  test::expectConflictFree(map, kinematics, plan.itineraries());
}

TEST_P(OneWayHeuristicTest, AloneItsTimeEqualsClassicDijkstraOnRandomOneWayTracks) {
  const auto kinematics = test::railKinematics();
  std::size_t planned = 0;
  std::size_t no_path = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    std::mt19937 random(seed);
    const auto base = rail_planner::test::randomLatticeTrack(seed, 7, 8, 0.4);
    const auto map = rail_planner::test::withRandomOneWays(base, random, 0.5);
    TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics, {}, GetParam()));
    const routing::ClassicDijkstra classic(map, kinematics);
    const ReservationTable empty(map, kinematics);
    std::uniform_int_distribution<StationIndex> pick(0, static_cast<StationIndex>(map.stationCount() - 1));
    for (int trial = 0; trial < 30; ++trial) {
      const StationIndex from = pick(random);
      const StationIndex to = pick(random);
      if (from == to) continue;
      const auto result = planner.plan(request(1, from, to), empty);
      const bool reachable = rail_planner::test::reachableOneWay(map, from, to);
      if (!reachable) {
        EXPECT_EQ(result.status, PlanStatus::NoPath) << "seed " << seed;
        ++no_path;
        continue;
      }
      ASSERT_TRUE(result) << "seed " << seed << ": " << result.message;
      ++planned;
      expectWithTheDirection(map, result.itinerary, "seed " + std::to_string(seed));
      test::expectConflictFree(map, kinematics, {result.itinerary});
      const auto fastest = classic.fastest(from, to);
      ASSERT_TRUE(fastest.found);
      // Alone on the track the planner is as fast as directed Dijkstra.
      EXPECT_NEAR(result.itinerary.travel_time, fastest.travel_time_s, 1e-6) << "seed " << seed;
      EXPECT_NEAR(result.itinerary.waiting, 0.0, 1e-9);
    }
  }
  EXPECT_GT(planned, 80u);
  EXPECT_GT(no_path, 5u);
}

TEST(OneWayFleetTest, RandomFleetsOnRandomOneWayTracksNeverDriveAgainstTheDirection) {
  std::size_t planned = 0;
  std::size_t robots = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    for (const int max_per_segment : {1, 4}) {
      const auto kinematics = test::railKinematics(max_per_segment);
      std::mt19937 random(seed * 11 + static_cast<std::uint32_t>(max_per_segment));
      const auto base = rail_planner::test::randomLatticeTrack(seed, 8, 10, 0.5);
      const auto map = rail_planner::test::withRandomOneWays(base, random, seed % 2 == 0 ? 0.3 : 0.6);
      FleetPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
      const std::size_t count = 8 + seed % 10;
      const auto starts = test::distinctStations(random, count, map.stationCount());
      const auto goals = test::distinctStations(random, count, map.stationCount());
      std::uniform_real_distribution<double> release(0.0, 10.0);
      std::vector<Request> requests;
      for (std::size_t i = 0; i < count; ++i) {
        requests.push_back(request(static_cast<common::RobotId>(100 + i), starts[i], goals[i], release(random)));
      }
      FleetOptions options;
      options.unplanned_starts = seed % 3 == 0 ? UnplannedStarts::Held : UnplannedStarts::Lazy;
      FleetPlan plan = planner.plan(requests, options);
      ASSERT_EQ(plan.robots.size(), count);
      const std::string where = "seed " + std::to_string(seed);
      test::expectConflictFree(map, kinematics, plan.itineraries());
      for (const auto& itinerary : plan.itineraries()) expectWithTheDirection(map, itinerary, where);
      for (std::size_t i = 0; i < count; ++i) {
        ++robots;
        if (plan.robots[i].status == PlanStatus::Success) ++planned;
        if (!rail_planner::test::reachableOneWay(map, starts[i], goals[i])) {
          EXPECT_EQ(plan.robots[i].status, PlanStatus::NoPath) << where;
        }
      }
      // The improver re-plans neighbourhoods with the same planner: still with the direction.
      ImproverOptions improve;
      improve.max_iterations = 20;
      improve.time_limit_s = 30.0;
      improve.seed = seed;
      PlanImprover(planner.planner()).improve(requests, plan, improve);
      test::expectConflictFree(map, kinematics, plan.itineraries());
      for (const auto& itinerary : plan.itineraries()) expectWithTheDirection(map, itinerary, where + " improved");
    }
  }
  EXPECT_GT(planned, robots / 3);
}

}  // namespace
}  // namespace rail_planner::planning

// One-way segments in the routing layer: classic Dijkstra never drives against
// the direction, finds a route exactly when one exists the allowed way, and the
// goal-distance tables search backwards along the direction reversed.
#include <gtest/gtest.h>

#include <random>

#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/routing/goal_distance_table.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "fixtures/one_way_fixtures.hpp"
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::routing {
namespace {

using common::StationIndex;
using track::SegmentDirection;

track::Kinematics railKinematics() { return test::kinematics(1.0, 0.5, 0.5, 0.4); }

// A square ring 1 (0,0) - 2 (10,0) - 3 (10,10) - 4 (0,10) - 1; 1 → 2 only
// from 2 to 1 when `one_way`, the rest two-way.
track::TrackMap ringMap(bool one_way) {
  track::TrackMap map;
  const double xy[4][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  for (int i = 0; i < 4; ++i) test::addJunction(map, i + 1, xy[i][0], xy[i][1]);
  map.addSegment(1, 0, std::nullopt, one_way ? SegmentDirection::Forward : SegmentDirection::Both);
  map.addSegment(1, 2);
  map.addSegment(2, 3);
  map.addSegment(3, 0);
  return map;
}

TEST(OneWayRoutingTest, AShorterRouteAgainstTheDirectionIsNotTaken) {
  const auto kinematics = railKinematics();
  const auto two_way = ringMap(false);
  const auto one_way = ringMap(true);
  const ClassicDijkstra free(two_way, kinematics);
  const ClassicDijkstra directed(one_way, kinematics);
  EXPECT_EQ(free.shortestByLength(0, 1).stations, (std::vector<StationIndex>{0, 1}));
  EXPECT_EQ(free.fastest(0, 1).stations, (std::vector<StationIndex>{0, 1}));
  const std::vector<StationIndex> around{0, 3, 2, 1};
  EXPECT_EQ(directed.shortestByLength(0, 1).stations, around);
  EXPECT_EQ(directed.fastest(0, 1).stations, around);
  EXPECT_EQ(directed.shortestByWeights(0, 1, [](const ArcView& arc) { return arc.length_m; }).stations,
            around);
  EXPECT_DOUBLE_EQ(directed.shortestByLength(0, 1).length_m, 30.0);
  // With the direction: the short way.
  EXPECT_EQ(directed.fastest(1, 0).stations, (std::vector<StationIndex>{1, 0}));
}

TEST(OneWayRoutingTest, UnreachableBecauseOfTheDirectionIsNotFound) {
  // 1 → 2 → 3, both one-way: 3 reaches nothing, 1 everything.
  track::TrackMap map = test::lineMap({0.0, 5.0, 10.0});
  track::TrackMap directed;
  for (const auto& station : map.stations()) directed.addStation(station);
  directed.addSegment(0, 1, std::nullopt, SegmentDirection::Forward);
  directed.addSegment(1, 2, std::nullopt, SegmentDirection::Forward);
  const ClassicDijkstra dijkstra(directed, railKinematics());
  EXPECT_TRUE(dijkstra.fastest(0, 2).found);
  EXPECT_FALSE(dijkstra.fastest(2, 0).found);
  EXPECT_FALSE(dijkstra.shortestByLength(2, 0).found);
  EXPECT_FALSE(dijkstra.shortestByLength(1, 0).found);
  GoalDistanceBuilder builder(directed, railKinematics());
  const GoalDistanceTable to_first = builder.build(0);
  EXPECT_TRUE(to_first.reachable(0));
  EXPECT_FALSE(to_first.reachable(1));
  EXPECT_FALSE(to_first.reachable(2));
  const GoalDistanceTable to_last = builder.build(2);
  EXPECT_TRUE(to_last.reachable(0));
  EXPECT_TRUE(to_last.reachable(1));
}

TEST(OneWayRoutingTest, RandomOneWayMapsAreRoutedOnlyTheAllowedWay) {
  const auto kinematics = railKinematics();
  const timing::WindowModel model(kinematics);
  std::size_t found = 0;
  std::size_t cut_off = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const auto base = test::randomLatticeTrack(seed, 6, 7, 0.4);
    const auto map = test::withRandomOneWays(base, rng, 0.5);
    ASSERT_GT(map.oneWayCount(), 0u);
    const ClassicDijkstra dijkstra(map, kinematics);
    const ClassicDijkstra two_way(base, kinematics);
    GoalDistanceBuilder builder(map, kinematics);
    std::uniform_int_distribution<StationIndex> pick(0, static_cast<StationIndex>(map.stationCount() - 1));
    for (int query = 0; query < 30; ++query) {
      const StationIndex from = pick(rng);
      const StationIndex to = pick(rng);
      const bool reachable = test::reachableOneWay(map, from, to);
      const GoalDistanceTable table = builder.build(to);
      EXPECT_EQ(table.reachable(from), reachable) << "seed " << seed;
      for (const Route& route : {dijkstra.fastest(from, to), dijkstra.shortestByLength(from, to)}) {
        ASSERT_EQ(route.found, reachable) << "seed " << seed << " " << from << " -> " << to;
        if (!route.found) continue;
        EXPECT_EQ(route.stations.front(), from);
        EXPECT_EQ(route.stations.back(), to);
        EXPECT_EQ(test::firstWrongWayStep(map, route.stations), route.stations.size())
            << "seed " << seed << ": drives against a one-way segment";
      }
      if (!reachable) {
        ++cut_off;
        continue;
      }
      ++found;
      const Route fastest = dijkstra.fastest(from, to);
      // The table is a lower bound of the directed travel time, and the
      // direction can only make a route longer.
      EXPECT_LE(table.at(from), fastest.travel_time_s + 1e-9) << "seed " << seed;
      EXPECT_GE(fastest.travel_time_s, two_way.fastest(from, to).travel_time_s - 1e-9) << "seed " << seed;
      EXPECT_GE(dijkstra.shortestByLength(from, to).length_m,
                two_way.shortestByLength(from, to).length_m - 1e-9);
    }
  }
  // Both cases occur, so neither branch is vacuous.
  EXPECT_GT(found, 100u);
  EXPECT_GT(cut_off, 10u);
}

}  // namespace
}  // namespace rail_planner::routing

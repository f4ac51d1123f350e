#include "rail_planner/routing/occupancy_weights.hpp"

#include <gtest/gtest.h>

#include "rail_planner/routing/classic_dijkstra.hpp"
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::routing {
namespace {

using common::StationIndex;

/// 0 - 1 - 2 - 3 on a line, 2 m segments, and 4 hanging off 1 (3 m).
track::TrackMap lineMap() {
  track::TrackMap map = test::lineMap({0.0, 2.0, 4.0, 6.0});
  track::Station spur;
  spur.id = 5;
  spur.position_m = common::Point2(2.0, 3.0);
  map.addStation(spur);
  map.addSegment(1, 4);
  return map;
}

TEST(NodeOccupancyTest, CountsRoutesPerStationAsEquationSeven) {
  // K = [1, 2, 3, 1, 0], Σ K = 7.
  const NodeOccupancy occupancy =
      NodeOccupancy::fromRoutes(5, {{0, 1, 2}, {1, 2, 3}, {2}});
  EXPECT_EQ(occupancy.routeCount(), 3u);
  EXPECT_EQ(occupancy.total(), 7u);
  EXPECT_EQ(occupancy.count(0), 1u);
  EXPECT_EQ(occupancy.count(1), 2u);
  EXPECT_EQ(occupancy.count(2), 3u);
  EXPECT_EQ(occupancy.count(3), 1u);
  EXPECT_EQ(occupancy.count(4), 0u);
  EXPECT_DOUBLE_EQ(occupancy.occupancy(0), 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(occupancy.occupancy(1), 2.0 / 7.0);
  EXPECT_DOUBLE_EQ(occupancy.occupancy(2), 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(occupancy.occupancy(3), 1.0 / 7.0);
  EXPECT_EQ(occupancy.occupancy(4), 0.0);
  const std::vector<double> f = occupancy.occupancies();
  ASSERT_EQ(f.size(), 5u);
  EXPECT_DOUBLE_EQ(f[2], 3.0 / 7.0);
  double sum = 0.0;
  for (const double value : f) sum += value;
  EXPECT_DOUBLE_EQ(sum, 1.0);
}

TEST(NodeOccupancyTest, ARouteCountsOncePerStation) {
  NodeOccupancy occupancy(3);
  occupancy.addRoute({0, 1, 0, 1, 2});
  EXPECT_EQ(occupancy.count(0), 1u);
  EXPECT_EQ(occupancy.count(1), 1u);
  EXPECT_EQ(occupancy.total(), 3u);
  EXPECT_DOUBLE_EQ(occupancy.occupancy(1), 1.0 / 3.0);
}

TEST(NodeOccupancyTest, NoRoutesMeansZeroEverywhere) {
  const NodeOccupancy occupancy(4);
  EXPECT_EQ(occupancy.total(), 0u);
  for (StationIndex s = 0; s < 4; ++s) EXPECT_EQ(occupancy.occupancy(s), 0.0);
}

TEST(NodeOccupancyTest, RemoveRouteUndoesAddRoute) {
  NodeOccupancy occupancy(5);
  occupancy.addRoute({0, 1, 2});
  occupancy.addRoute({1, 4});
  occupancy.removeRoute({0, 1, 2});
  EXPECT_EQ(occupancy.routeCount(), 1u);
  EXPECT_EQ(occupancy.total(), 2u);
  EXPECT_EQ(occupancy.count(0), 0u);
  EXPECT_DOUBLE_EQ(occupancy.occupancy(1), 0.5);
  EXPECT_DOUBLE_EQ(occupancy.occupancy(4), 0.5);
  // A route never added: rejected, and nothing changes.
  EXPECT_THROW(occupancy.removeRoute({1, 3}), std::invalid_argument);
  EXPECT_EQ(occupancy.count(1), 1u);
  EXPECT_EQ(occupancy.total(), 2u);
}

TEST(NodeOccupancyTest, RejectsBadStations) {
  NodeOccupancy occupancy(3);
  EXPECT_THROW(occupancy.addRoute({0, 3}), std::out_of_range);
  EXPECT_EQ(occupancy.total(), 0u);  // nothing counted
  EXPECT_EQ(occupancy.routeCount(), 0u);
  EXPECT_THROW(occupancy.count(3), std::out_of_range);
  EXPECT_THROW(occupancy.occupancy(7), std::out_of_range);
  EXPECT_THROW(NodeOccupancy::fromRoutes(2, {{0, 1}, {2}}), std::out_of_range);
}

TEST(OccupancyWeightsTest, EdgeWeightChargesTheStationEntered) {
  const NodeOccupancy occupancy = NodeOccupancy::fromRoutes(5, {{0, 1, 2}, {1, 2, 3}, {2}});
  // (1 + f(V_k)) · l_jk
  EXPECT_DOUBLE_EQ(occupancyEdgeWeight(occupancy, 1, 2.0), (1.0 + 2.0 / 7.0) * 2.0);
  EXPECT_DOUBLE_EQ(occupancyEdgeWeight(occupancy, 4, 3.0), 3.0);
  const OccupancyWeighting weighting(occupancy);
  // Direction matters: 1 -> 2 charges f(2), 2 -> 1 charges f(1).
  EXPECT_DOUBLE_EQ(weighting(ArcView{1, 1, 2, 2.0}), (1.0 + 3.0 / 7.0) * 2.0);
  EXPECT_DOUBLE_EQ(weighting(ArcView{1, 2, 1, 2.0}), (1.0 + 2.0 / 7.0) * 2.0);
  EXPECT_THROW(weighting(ArcView{0, 0, 5, 1.0}), std::out_of_range);
}

TEST(OccupancyWeightsTest, WeightedLengthSumsPerSegment) {
  const track::TrackMap map = lineMap();
  const NodeOccupancy occupancy = NodeOccupancy::fromRoutes(5, {{0, 1, 2}, {1, 2, 3}, {2}});
  // 0->1->2->3: 2(1 + 2/7) + 2(1 + 3/7) + 2(1 + 1/7) = 6 + 12/7
  EXPECT_DOUBLE_EQ(weightedLength(map, {0, 1, 2, 3}, occupancy), 6.0 + 12.0 / 7.0);
  // 3->2->1->4: 2(1 + 3/7) + 2(1 + 2/7) + 3(1 + 0)
  EXPECT_DOUBLE_EQ(weightedLength(map, {3, 2, 1, 4}, occupancy), 7.0 + 10.0 / 7.0);
  EXPECT_EQ(weightedLength(map, {2}, occupancy), 0.0);
  EXPECT_EQ(weightedLength(map, {}, occupancy), 0.0);
  // With no routes the weighted length is the length.
  EXPECT_DOUBLE_EQ(weightedLength(map, {0, 1, 4}, NodeOccupancy(5)), 5.0);
  EXPECT_THROW(weightedLength(map, {0, 2}, occupancy), std::invalid_argument);
  EXPECT_THROW(weightedLength(map, {0, 9}, occupancy), std::out_of_range);
  EXPECT_THROW(weightedLength(map, {9}, occupancy), std::out_of_range);
  EXPECT_THROW(weightedLength(map, {0, 1}, NodeOccupancy(4)), std::invalid_argument);
}

TEST(OccupancyWeightsTest, WeightedSearchAvoidsBusyStations) {
  // A square 0-1-2-3-0 with 1 m sides: from 0 to 2 both ways are 2 m long.
  track::TrackMap map;
  const double corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    track::Station station;
    station.id = i + 1;
    station.position_m = common::Point2(corners[i][0], corners[i][1]);
    map.addStation(station);
  }
  for (StationIndex i = 0; i < 4; ++i) map.addSegment(i, (i + 1) % 4);
  const ClassicDijkstra dijkstra(map, track::Kinematics{});
  for (const StationIndex busy : {StationIndex{1}, StationIndex{3}}) {
    // One route stands on `busy`: K = 1 there, f = 1 (it is the only count).
    const NodeOccupancy occupancy = NodeOccupancy::fromRoutes(4, {{busy}});
    const Route route = dijkstra.shortestByWeights(0, 2, OccupancyWeighting(occupancy));
    ASSERT_TRUE(route.found);
    const StationIndex free_corner = busy == 1 ? 3 : 1;
    EXPECT_EQ(route.stations, (std::vector<StationIndex>{0, free_corner, 2}));
    EXPECT_DOUBLE_EQ(route.cost, 2.0);
    EXPECT_DOUBLE_EQ(route.length_m, 2.0);
  }
  // Busy goal: every route pays for it, the cost includes (1 + f(2)) · 1.
  const NodeOccupancy at_goal = NodeOccupancy::fromRoutes(4, {{2, 1}});
  const Route route = dijkstra.shortestByWeights(0, 2, OccupancyWeighting(at_goal));
  EXPECT_EQ(route.stations, (std::vector<StationIndex>{0, 3, 2}));
  EXPECT_DOUBLE_EQ(route.cost, 1.0 + 1.5);
}

}  // namespace
}  // namespace rail_planner::routing

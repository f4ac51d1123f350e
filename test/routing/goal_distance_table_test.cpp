#include "rail_planner/routing/goal_distance_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "rail_planner/routing/classic_dijkstra.hpp"
#include "routing/random_track.hpp"

namespace rail_planner::routing {
namespace {

using common::StationIndex;

constexpr double kTolerance = 1e-9;

TEST(GoalDistanceTableTest, IsALowerBoundOnTheFastestTimeFromEveryStation) {
  std::mt19937 rng(31337);
  std::uniform_int_distribution<int> size(6, 9);
  std::uniform_real_distribution<double> turn_speed(0.1, 2.0);  // t_g above and below t_s
  int strictly_below = 0;
  for (int trial = 0; trial < 200; ++trial) {
    track::Kinematics kinematics;
    kinematics.turn_speed_mps = turn_speed(rng);
    const track::TrackMap map = test::randomTreeTrack(rng, size(rng), kinematics, trial % 5 == 0);
    const ClassicDijkstra dijkstra(map, kinematics);
    GoalDistanceBuilder builder(map, kinematics);
    GoalDistanceTable table;
    for (StationIndex goal = 0; goal < map.stationCount(); ++goal) {
      builder.build(goal, table);  // one table object refilled for every goal
      ASSERT_EQ(table.goal(), goal);
      ASSERT_EQ(table.size(), map.stationCount());
      EXPECT_EQ(table[goal], 0.0);
      for (StationIndex from = 0; from < map.stationCount(); ++from) {
        const Route fastest = dijkstra.fastest(from, goal);
        EXPECT_EQ(table.reachable(from), fastest.found);
        if (!fastest.found) {
          EXPECT_EQ(table.at(from), common::kInfiniteTime);
          continue;
        }
        EXPECT_LE(table[from], fastest.travel_time_s + kTolerance);
        if (table[from] < fastest.travel_time_s - kTolerance) ++strictly_below;
        // With v_g <= v_s (t_g > t_s) the bound is the shortest length over v_s.
        if (kinematics.turn_speed_mps <= kinematics.straight_speed_mps) {
          EXPECT_NEAR(table[from],
                      dijkstra.shortestByLength(from, goal).length_m /
                          kinematics.straight_speed_mps,
                      kTolerance);
        }
      }
      // Consistency over every arc: h(u) <= L / v_s + δ + h(v).
      for (StationIndex u = 0; u < map.stationCount(); ++u) {
        for (const track::Adjacent& adjacent : map.neighbours(u)) {
          const double move = map.segment(adjacent.segment).length_m /
                                  kinematics.straight_speed_mps +
                              builder.turnAllowance();
          EXPECT_LE(table[u], move + table[adjacent.station] + kTolerance);
        }
      }
    }
  }
  EXPECT_GT(strictly_below, 0);  // turns made the bound loose somewhere
}

TEST(GoalDistanceTableTest, IsExactOnAStraightLine) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> gap(0.9, 4.0);
  const track::Kinematics kinematics;
  track::TrackMap map;
  double x = 0.0;
  for (int i = 0; i < 12; ++i) {
    track::Station station;
    station.id = i + 1;
    station.position_m = common::Point2(x, 0.5 * x);  // a straight, slanted line
    map.addStation(station);
    x += gap(rng);
    if (i > 0) map.addSegment(i - 1, i, gap(rng));  // lengths from the "file"
  }
  const ClassicDijkstra dijkstra(map, kinematics);
  GoalDistanceBuilder builder(map, kinematics);
  for (StationIndex goal = 0; goal < map.stationCount(); ++goal) {
    const GoalDistanceTable table = builder.build(goal);
    for (StationIndex from = 0; from < map.stationCount(); ++from) {
      const Route fastest = dijkstra.fastest(from, goal);
      ASSERT_TRUE(fastest.found);
      EXPECT_EQ(fastest.turns, 0);
      EXPECT_NEAR(table.at(from), fastest.travel_time_s, kTolerance);
    }
  }
}

TEST(GoalDistanceTableTest, RejectsBadInput) {
  track::TrackMap map;
  track::Station station;
  station.id = 1;
  map.addStation(station);
  const track::Kinematics kinematics;
  GoalDistanceBuilder builder(map, kinematics);
  EXPECT_THROW(builder.build(1), std::out_of_range);
  const GoalDistanceTable table = builder.build(0);
  EXPECT_EQ(table.at(0), 0.0);
  EXPECT_THROW(table.at(1), std::out_of_range);
  EXPECT_THROW(table.reachable(1), std::out_of_range);
  track::Kinematics bad;
  bad.turn_speed_mps = 0.0;
  EXPECT_THROW(GoalDistanceBuilder(map, bad), std::invalid_argument);
  EXPECT_THROW(GoalDistanceCache(map, kinematics, 0), std::invalid_argument);
}

TEST(GoalDistanceCacheTest, ReusesTablesAndEvictsTheLeastRecentlyUsed) {
  std::mt19937 rng(12);
  const track::Kinematics kinematics;
  const track::TrackMap map = test::randomTreeTrack(rng, 9, kinematics, false);
  GoalDistanceBuilder builder(map, kinematics);
  GoalDistanceCache cache(map, kinematics, 2);
  EXPECT_EQ(cache.capacity(), 2u);

  const auto a = cache.get(0);
  const auto b = cache.get(1);
  EXPECT_EQ(cache.misses(), 2u);
  EXPECT_EQ(cache.get(0).get(), a.get());  // hit: the same table, 0 now most recent
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(a->values(), builder.build(0).values());
  EXPECT_EQ(b->values(), builder.build(1).values());

  const auto c = cache.get(2);  // evicts 1, the least recently used
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_TRUE(cache.contains(0));
  EXPECT_FALSE(cache.contains(1));
  EXPECT_TRUE(cache.contains(2));
  // The evicted table stays valid for whoever holds it.
  EXPECT_EQ(b->goal(), 1u);
  EXPECT_EQ(b->values(), builder.build(1).values());
  EXPECT_EQ(c->values(), builder.build(2).values());

  const auto again = cache.get(1);  // a miss again, rebuilt correctly
  EXPECT_EQ(cache.misses(), 4u);
  EXPECT_EQ(again->goal(), 1u);
  EXPECT_EQ(again->values(), builder.build(1).values());
  EXPECT_FALSE(cache.contains(0));

  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_THROW(cache.get(9), std::out_of_range);
}

TEST(GoalDistanceCacheTest, RecyclesUnheldStorageOnEviction) {
  std::mt19937 rng(3);
  const track::Kinematics kinematics;
  const track::TrackMap map = test::randomTreeTrack(rng, 8, kinematics, false);
  GoalDistanceBuilder builder(map, kinematics);
  GoalDistanceCache cache(map, kinematics, 1);
  const GoalDistanceTable* first = cache.get(0).get();  // not held
  const auto second = cache.get(5);
  EXPECT_EQ(second.get(), first);  // the evicted object was refilled
  EXPECT_EQ(second->goal(), 5u);
  EXPECT_EQ(second->values(), builder.build(5).values());
}

}  // namespace
}  // namespace rail_planner::routing

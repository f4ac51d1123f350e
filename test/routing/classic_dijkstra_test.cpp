#include "rail_planner/routing/classic_dijkstra.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "rail_planner/routing/occupancy_weights.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "routing/random_track.hpp"

namespace rail_planner::routing {
namespace {

using common::StationIndex;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTolerance = 1e-9;

track::Station makeStation(common::StationId id, double x, double y) {
  track::Station station;
  station.id = id;
  station.position_m = common::Point2(x, y);
  return station;
}

/// Random kinematics: turn speed below and above the value where t_g < t_s,
/// and several turn thresholds.
track::Kinematics randomKinematics(std::mt19937& rng) {
  track::Kinematics kinematics;
  std::uniform_real_distribution<double> turn_speed(0.1, 2.0);
  std::uniform_int_distribution<int> angle(0, 3);
  kinematics.turn_speed_mps = turn_speed(rng);
  kinematics.turn_angle_deg = std::array<double, 4>{10.0, 30.0, 60.0, 100.0}[angle(rng)];
  return kinematics;
}

double travelTime(const track::TrackMap& map, const timing::WindowModel& model,
                  const std::vector<StationIndex>& route) {
  return timing::computeRouteTiming(map, model, route, 0.0).travel_time;
}

/// Checks the fields of a found route against its own stations.
void expectConsistent(const track::TrackMap& map, const timing::WindowModel& model,
                      const Route& route, StationIndex from, StationIndex to) {
  ASSERT_TRUE(route.found);
  ASSERT_FALSE(route.stations.empty());
  EXPECT_EQ(route.stations.front(), from);
  EXPECT_EQ(route.stations.back(), to);
  const auto timing = timing::computeRouteTiming(map, model, route.stations, 0.0);
  EXPECT_DOUBLE_EQ(route.length_m, map.routeLength(route.stations));
  EXPECT_DOUBLE_EQ(route.travel_time_s, timing.travel_time);
  EXPECT_EQ(route.turns, timing.turns);
  EXPECT_EQ(route.turns, map.countTurns(route.stations, model.kinematics().turn_angle_deg));
}

TEST(ClassicDijkstraTest, ShortestByLengthMatchesBruteForceOnRandomGraphs) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> size(6, 9);
  int found_pairs = 0;
  int unreachable_pairs = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const track::Kinematics kinematics = randomKinematics(rng);
    const track::TrackMap map = test::randomTreeTrack(rng, size(rng), kinematics, trial % 5 == 0);
    const ClassicDijkstra dijkstra(map, kinematics);
    for (StationIndex from = 0; from < map.stationCount(); ++from) {
      for (StationIndex to = 0; to < map.stationCount(); ++to) {
        double best = kInf;
        test::forEachSimplePath(map, from, to, [&](const std::vector<StationIndex>& path) {
          best = std::min(best, map.routeLength(path));
        });
        const Route route = dijkstra.shortestByLength(from, to);
        SCOPED_TRACE("trial " + std::to_string(trial) + " from " + std::to_string(from) +
                     " to " + std::to_string(to));
        if (best == kInf) {
          EXPECT_FALSE(route.found);
          EXPECT_TRUE(route.stations.empty());
          ++unreachable_pairs;
          continue;
        }
        expectConsistent(map, dijkstra.windowModel(), route, from, to);
        EXPECT_NEAR(route.length_m, best, kTolerance);
        EXPECT_NEAR(route.cost, best, kTolerance);
        ++found_pairs;
      }
    }
  }
  // The generator must have exercised both outcomes.
  EXPECT_GT(found_pairs, 5000);
  EXPECT_GT(unreachable_pairs, 500);
}

TEST(ClassicDijkstraTest, FastestMatchesBruteForceTravelTimeOnRandomGraphs) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> size(6, 9);
  int revisiting_optima = 0;
  int with_turns = 0;
  int faster_than_shortest = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const track::Kinematics kinematics = randomKinematics(rng);
    const track::TrackMap map = test::randomTreeTrack(rng, size(rng), kinematics, trial % 5 == 0);
    const ClassicDijkstra dijkstra(map, kinematics);
    const timing::WindowModel& model = dijkstra.windowModel();
    for (StationIndex from = 0; from < map.stationCount(); ++from) {
      for (StationIndex to = 0; to < map.stationCount(); ++to) {
        SCOPED_TRACE("trial " + std::to_string(trial) + " from " + std::to_string(from) +
                     " to " + std::to_string(to));
        const double best_walk = test::bruteForceFastestWalk(map, model, from, to);
        double best_simple = kInf;
        test::forEachSimplePath(map, from, to, [&](const std::vector<StationIndex>& path) {
          best_simple = std::min(best_simple, travelTime(map, model, path));
        });
        const Route route = dijkstra.fastest(from, to);
        if (best_walk == kInf) {
          EXPECT_EQ(best_simple, kInf);
          EXPECT_FALSE(route.found);
          continue;
        }
        expectConsistent(map, model, route, from, to);
        EXPECT_NEAR(route.travel_time_s, best_walk, kTolerance);
        EXPECT_NEAR(route.cost, route.travel_time_s, kTolerance);
        EXPECT_LE(route.travel_time_s, best_simple + kTolerance);
        const Route shortest = dijkstra.shortestByLength(from, to);
        EXPECT_LE(route.travel_time_s, shortest.travel_time_s + kTolerance);
        if (route.travel_time_s < best_simple - kTolerance) ++revisiting_optima;
        if (route.turns > 0) ++with_turns;
        if (route.travel_time_s < shortest.travel_time_s - kTolerance) ++faster_than_shortest;
      }
    }
  }
  // Turn costs must have mattered, or the test proves little.
  EXPECT_GT(with_turns, 1000);
  EXPECT_GT(faster_than_shortest, 100);
  RecordProperty("revisiting_optima", revisiting_optima);
}

TEST(ClassicDijkstraTest, ShortestByWeightsMatchesBruteForceWithOccupancyWeights) {
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> size(6, 9);
  for (int trial = 0; trial < 200; ++trial) {
    const track::Kinematics kinematics;
    const track::TrackMap map = test::randomTreeTrack(rng, size(rng), kinematics, trial % 5 == 0);
    const ClassicDijkstra dijkstra(map, kinematics);
    // Occupancy from the plain shortest routes of a few random pairs (ERRATA 2).
    std::uniform_int_distribution<StationIndex> pick(0, map.stationCount() - 1);
    NodeOccupancy occupancy(map.stationCount());
    for (int k = 0; k < 4; ++k) {
      const Route route = dijkstra.shortestByLength(pick(rng), pick(rng));
      if (route.found) occupancy.addRoute(route.stations);
    }
    const OccupancyWeighting weighting(occupancy);
    for (StationIndex from = 0; from < map.stationCount(); ++from) {
      for (StationIndex to = 0; to < map.stationCount(); ++to) {
        double best = kInf;
        test::forEachSimplePath(map, from, to, [&](const std::vector<StationIndex>& path) {
          best = std::min(best, weightedLength(map, path, occupancy));
        });
        const Route route = dijkstra.shortestByWeights(from, to, weighting);
        if (best == kInf) {
          EXPECT_FALSE(route.found);
          continue;
        }
        expectConsistent(map, dijkstra.windowModel(), route, from, to);
        EXPECT_NEAR(route.cost, best, kTolerance);
        EXPECT_NEAR(weightedLength(map, route.stations, occupancy), best, kTolerance);
      }
    }
  }
}

/// S(0,0) - Y(5,0) - G(10,0) is straight, 10 m; S - X(5,4) - G is 9.6 m with
/// one 77° turn at X.
track::TrackMap detourMap() {
  track::TrackMap map;
  map.addStation(makeStation(1, 0.0, 0.0));   // 0 S
  map.addStation(makeStation(2, 5.0, 0.0));   // 1 Y
  map.addStation(makeStation(3, 10.0, 0.0));  // 2 G
  map.addStation(makeStation(4, 5.0, 4.0));   // 3 X
  map.addSegment(0, 1, 5.0);
  map.addSegment(1, 2, 5.0);
  map.addSegment(0, 3, 4.8);
  map.addSegment(3, 2, 4.8);
  return map;
}

TEST(ClassicDijkstraTest, FastestTakesTheLongerStraightRouteOverATurn) {
  const track::TrackMap map = detourMap();
  const track::Kinematics kinematics;  // v_s 1, v_g 0.5, L_n 0.5, L_a 0.4, 30°
  const ClassicDijkstra dijkstra(map, kinematics);
  const Route shortest = dijkstra.shortestByLength(0, 2);
  const Route fastest = dijkstra.fastest(0, 2);
  EXPECT_EQ(shortest.stations, (std::vector<StationIndex>{0, 3, 2}));
  EXPECT_NEAR(shortest.length_m, 9.6, kTolerance);
  EXPECT_EQ(shortest.turns, 1);
  // t_0 + t_jk + t_g + t_jk + t_e = 0.45 + 3.9 + (0.4 + 0.25π)/0.5 + 3.9 + 0.45
  EXPECT_NEAR(shortest.travel_time_s, 8.7 + (0.4 + 0.25 * M_PI) / 0.5, kTolerance);
  EXPECT_EQ(fastest.stations, (std::vector<StationIndex>{0, 1, 2}));
  EXPECT_EQ(fastest.turns, 0);
  EXPECT_NEAR(fastest.travel_time_s, 10.0, kTolerance);
  EXPECT_NEAR(fastest.cost, 10.0, kTolerance);

  // With a fast turn the shorter route is also the faster one.
  track::Kinematics quick_turns = kinematics;
  quick_turns.turn_speed_mps = 2.0;
  const Route quick = ClassicDijkstra(map, quick_turns).fastest(0, 2);
  EXPECT_EQ(quick.stations, (std::vector<StationIndex>{0, 3, 2}));
}

TEST(ClassicDijkstraTest, FastestLoopsThroughAStationToAvoidASlowTurn) {
  // S -> J -> T turns 90° at J. A loop J, P1..P9, J whose legs turn 30° each
  // (below the 45° threshold) lets the robot pass J twice, straight both times.
  track::TrackMap map;
  map.addStation(makeStation(1, -1.0, 0.0));  // 0 S
  map.addStation(makeStation(2, 0.0, 0.0));   // 1 J
  map.addStation(makeStation(3, 0.0, -1.0));  // 2 T
  common::Point2 p(0.0, 0.0);
  std::vector<StationIndex> loop;
  for (int k = 0; k < 9; ++k) {
    const double heading = k * M_PI / 6.0;  // legs at 0°, 30°, ..., 240°; the last leg 270°
    const double leg = k == 0 ? 1.0 + std::sqrt(3.0) / 2.0 + 0.5 : 1.0;
    p += leg * common::Point2(std::cos(heading), std::sin(heading));
    loop.push_back(map.addStation(makeStation(10 + k, p.x(), p.y())));
  }
  map.addSegment(0, 1, 1.0);
  map.addSegment(1, 2, 1.0);
  map.addSegment(1, loop.front(), 1.0);
  for (std::size_t k = 1; k < loop.size(); ++k) map.addSegment(loop[k - 1], loop[k], 1.0);
  map.addSegment(loop.back(), 1, 1.0);
  // The loop closes onto J heading south only if the last leg points down.
  ASSERT_NEAR(map.station(loop.back()).position_m.x(), 0.0, 1e-12);
  ASSERT_GT(map.station(loop.back()).position_m.y(), 0.0);

  track::Kinematics kinematics;
  kinematics.turn_speed_mps = 0.05;  // t_g = 23.7 s
  kinematics.turn_angle_deg = 45.0;
  const ClassicDijkstra dijkstra(map, kinematics);
  const Route fastest = dijkstra.fastest(0, 2);
  std::vector<StationIndex> expected{0, 1};
  expected.insert(expected.end(), loop.begin(), loop.end());
  expected.push_back(1);
  expected.push_back(2);
  EXPECT_EQ(fastest.stations, expected);
  EXPECT_EQ(fastest.turns, 0);
  EXPECT_NEAR(fastest.travel_time_s, 12.0, kTolerance);
  const Route direct = dijkstra.shortestByLength(0, 2);
  EXPECT_EQ(direct.stations, (std::vector<StationIndex>{0, 1, 2}));
  EXPECT_EQ(direct.turns, 1);
  EXPECT_GT(direct.travel_time_s, fastest.travel_time_s);
}

TEST(ClassicDijkstraTest, NoPathIsAnOutcomeNotAnError) {
  track::TrackMap map;
  map.addStation(makeStation(1, 0.0, 0.0));
  map.addStation(makeStation(2, 1.0, 0.0));
  map.addStation(makeStation(3, 5.0, 0.0));
  map.addStation(makeStation(4, 6.0, 0.0));
  map.addSegment(0, 1);
  map.addSegment(2, 3);
  const ClassicDijkstra dijkstra(map, track::Kinematics{});
  for (const Route& route :
       {dijkstra.shortestByLength(0, 3), dijkstra.fastest(0, 3), dijkstra.fastest(3, 1),
        dijkstra.shortestByWeights(1, 2, [](const ArcView& arc) { return arc.length_m; })}) {
    EXPECT_FALSE(route.found);
    EXPECT_FALSE(static_cast<bool>(route));
    EXPECT_TRUE(route.stations.empty());
  }
  EXPECT_TRUE(dijkstra.fastest(2, 3).found);
}

TEST(ClassicDijkstraTest, InfiniteWeightClosesAnArc) {
  const track::TrackMap map = detourMap();
  const ClassicDijkstra dijkstra(map, track::Kinematics{});
  // Close S -> X in that direction only: the search must use Y.
  const auto closed = [](const ArcView& arc) {
    return (arc.from == 0 && arc.to == 3) ? kInf : arc.length_m;
  };
  EXPECT_EQ(dijkstra.shortestByWeights(0, 2, closed).stations,
            (std::vector<StationIndex>{0, 1, 2}));
  EXPECT_EQ(dijkstra.shortestByWeights(2, 0, closed).stations,
            (std::vector<StationIndex>{2, 3, 0}));
  const auto all_closed = [](const ArcView&) { return kInf; };
  EXPECT_FALSE(dijkstra.shortestByWeights(0, 2, all_closed).found);
}

TEST(ClassicDijkstraTest, RouteToItselfIsOneStation) {
  const track::TrackMap map = detourMap();
  const ClassicDijkstra dijkstra(map, track::Kinematics{});
  for (const Route& route : {dijkstra.shortestByLength(1, 1), dijkstra.fastest(1, 1)}) {
    EXPECT_TRUE(route.found);
    EXPECT_EQ(route.stations, (std::vector<StationIndex>{1}));
    EXPECT_EQ(route.length_m, 0.0);
    EXPECT_EQ(route.travel_time_s, 0.0);
    EXPECT_EQ(route.cost, 0.0);
  }
}

TEST(ClassicDijkstraTest, RejectsBadInput) {
  const track::TrackMap map = detourMap();
  const ClassicDijkstra dijkstra(map, track::Kinematics{});
  EXPECT_THROW(dijkstra.shortestByLength(0, 4), std::out_of_range);
  EXPECT_THROW(dijkstra.fastest(4, 0), std::out_of_range);
  EXPECT_THROW(dijkstra.shortestByWeights(0, 99, [](const ArcView&) { return 1.0; }),
               std::out_of_range);
  EXPECT_THROW(dijkstra.shortestByWeights(0, 2, [](const ArcView&) { return -1.0; }),
               std::invalid_argument);
  EXPECT_THROW(dijkstra.shortestByWeights(0, 2, [](const ArcView&) { return std::nan(""); }),
               std::invalid_argument);
  EXPECT_THROW(dijkstra.shortestByWeights(0, 2, EdgeWeightFunction{}), std::invalid_argument);

  track::Kinematics bad;
  bad.straight_speed_mps = -1.0;
  EXPECT_THROW(ClassicDijkstra(map, bad), std::invalid_argument);
  track::TrackMap short_segment;
  short_segment.addStation(makeStation(1, 0.0, 0.0));
  short_segment.addStation(makeStation(2, 0.5, 0.0));
  short_segment.addSegment(0, 1);  // 0.5 m < L_a + L_n = 0.9 m
  try {
    ClassicDijkstra rejected(short_segment, track::Kinematics{});
    ADD_FAILURE() << "a segment shorter than L_a + L_n was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("segment 1-2"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace rail_planner::routing

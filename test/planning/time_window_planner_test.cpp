#include "rail_planner/planning/time_window_planner.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <random>

#include "planning/internal/goal_bounds.hpp"
#include "planning/internal/search_graph.hpp"
#include "planning_test_support.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/routing/goal_distance_table.hpp"
#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::planning {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using reservation::ReservationTable;
using test::addStation;
using test::expectConflictFree;
using test::expectMatchesRouteTiming;
using test::railKinematics;

Request request(common::RobotId robot, StationIndex start, StationIndex goal, double release = 0.0) {
  Request r;
  r.robot = robot;
  r.start = start;
  r.goal = goal;
  r.release_time = release;
  return r;
}

// ------------------------------------------------------------ free network --

class HeuristicTest : public ::testing::TestWithParam<TimeWindowPlanner::Heuristic> {};

INSTANTIATE_TEST_SUITE_P(BothBounds, HeuristicTest,
                         ::testing::Values(TimeWindowPlanner::Heuristic::Stations,
                                           TimeWindowPlanner::Heuristic::Arcs));

TEST_P(HeuristicTest, AloneItsTimeEqualsClassicDijkstraOnRandomTracks) {
  const auto kinematics = railKinematics();
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const auto map = rail_planner::test::randomLatticeTrack(seed, 9, 11, 0.35);
    const TimeWindowPlanner::Configuration config(map, kinematics, {}, GetParam());
    TimeWindowPlanner planner(config);
    const routing::ClassicDijkstra classic(map, kinematics);
    const ReservationTable empty(map, kinematics);
    std::mt19937 random(seed);
    std::uniform_int_distribution<StationIndex> pick(0, static_cast<StationIndex>(map.stationCount() - 1));
    for (int trial = 0; trial < 40; ++trial) {
      const StationIndex from = pick(random);
      const StationIndex to = pick(random);
      const auto result = planner.plan(request(1, from, to, 3.0), empty);
      ASSERT_TRUE(result) << result.toString() << ": " << result.message;
      const auto fastest = classic.fastest(from, to);
      ASSERT_TRUE(fastest.found);
      EXPECT_NEAR(result.itinerary.travel_time, fastest.travel_time_s, 1e-6)
          << "seed " << seed << " from " << from << " to " << to;
      EXPECT_NEAR(result.itinerary.waiting, 0.0, 1e-9);
      EXPECT_DOUBLE_EQ(result.itinerary.visits.front().t_in, 3.0);
      expectMatchesRouteTiming(map, config.windowModel(), result.itinerary);
    }
  }
}

TEST(TimeWindowPlannerTest, ItsGoalBoundsAreTheRoutingGoalDistanceTables) {
  // Uniform segments (breadth-first) and random ones (Dijkstra); v_g both
  // below and above v_s (δ = 0 and δ < 0).
  for (const double v_g : {0.5, 3.0}) {
    auto kinematics = railKinematics();
    kinematics.turn_speed_mps = v_g;
    const timing::WindowModel model(kinematics);
    const double delta = std::min(0.0, model.turnPass() - model.straightPass());
    for (const bool uniform : {true, false}) {
      track::TrackMap map;
      if (uniform) {
        for (int i = 0; i < 30; ++i) addStation(map, i + 1, 1.0 * (i % 6), 1.0 * (i / 6));
        for (StationIndex i = 0; i < 30; ++i) {
          if (i % 6 != 5) map.addSegment(i, i + 1);
          if (i + 6 < 30 && i % 4 != 1) map.addSegment(i, i + 6);
        }
      } else {
        map = rail_planner::test::randomLatticeTrack(8, 6, 7, 0.4);
      }
      const auto graph = internal::buildSearchGraph(map, model, {});
      internal::GoalBoundCache cache(graph, kinematics.straight_speed_mps, delta, 4);
      EXPECT_EQ(cache.uniform(), uniform);
      routing::GoalDistanceBuilder reference(map, kinematics);
      for (StationIndex goal = 0; goal < map.stationCount(); goal += 5) {
        const auto table = reference.build(goal);
        const auto bounds = cache.get(goal);
        for (StationIndex s = 0; s < map.stationCount(); ++s) {
          EXPECT_NEAR(bounds[s], table[s], 1e-9) << "goal " << goal << " station " << s;
        }
      }
      EXPECT_LE(cache.size(), 4u);
    }
  }
}

// Brute force over every simple path of a small track (independent of routing/).
double bruteForceFastest(const track::TrackMap& map, const timing::WindowModel& model,
                         StationIndex from, StationIndex to) {
  double best = kInfiniteTime;
  std::vector<StationIndex> path{from};
  std::vector<char> on_path(map.stationCount(), 0);
  on_path[from] = 1;
  std::function<void()> extend = [&]() {
    const StationIndex here = path.back();
    if (here == to) {
      best = std::min(best, timing::computeRouteTiming(map, model, path, 0.0).travel_time);
      return;
    }
    for (const auto& next : map.neighbours(here)) {
      if (on_path[next.station]) continue;
      on_path[next.station] = 1;
      path.push_back(next.station);
      extend();
      path.pop_back();
      on_path[next.station] = 0;
    }
  };
  extend();
  return best;
}

TEST_P(HeuristicTest, AloneItIsNoSlowerThanAnySimplePath) {
  const auto kinematics = railKinematics();
  for (std::uint32_t seed = 11; seed <= 14; ++seed) {
    const auto map = rail_planner::test::randomLatticeTrack(seed, 3, 4, 0.6);
    const TimeWindowPlanner::Configuration config(map, kinematics, {}, GetParam());
    TimeWindowPlanner planner(config);
    const ReservationTable empty(map, kinematics);
    for (StationIndex from = 0; from < map.stationCount(); ++from) {
      for (StationIndex to = 0; to < map.stationCount(); to += 3) {
        if (from == to) continue;
        const auto result = planner.plan(request(1, from, to), empty);
        ASSERT_TRUE(result);
        const double brute = bruteForceFastest(map, config.windowModel(), from, to);
        EXPECT_LE(result.itinerary.travel_time, brute + 1e-9);
        // A walk can only beat every simple path by avoiding a turn with a loop;
        // on these small tracks it is never more than a few turn surcharges better.
        EXPECT_GE(result.itinerary.travel_time, 0.5 * brute);
      }
    }
  }
}

TEST_P(HeuristicTest, LowerBoundsAreAdmissibleAndTheArcBoundIsExactAlone) {
  const auto kinematics = railKinematics();
  const auto map = rail_planner::test::randomLatticeTrack(31, 8, 8, 0.5);
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics, {}, GetParam()));
  const routing::ClassicDijkstra classic(map, kinematics);
  const ReservationTable empty(map, kinematics);
  const timing::WindowModel model(kinematics);
  for (StationIndex goal = 0; goal < map.stationCount(); goal += 7) {
    for (StationIndex s = 0; s < map.stationCount(); s += 3) {
      if (s == goal) continue;
      const auto fastest = classic.fastest(s, goal);
      ASSERT_TRUE(fastest.found);
      // From the front entering zone s by the best arc to the arrival: never
      // more than the free-track time (which starts with t_0, not a full pass).
      const double bound = planner.lowerBound(s, goal);
      EXPECT_LE(bound, fastest.travel_time_s + model.straightPass() - model.startExit() +
                           (model.turnPass() - model.straightPass()) + 1e-9);
    }
  }
  EXPECT_DOUBLE_EQ(planner.lowerBound(5, 5), model.goalEntry());
}

TEST(TimeWindowPlannerTest, BothBoundsFindTheSameArrivalsAmongOthers) {
  const auto kinematics = railKinematics();
  const auto map = rail_planner::test::randomLatticeTrack(41, 10, 10, 0.4);
  TimeWindowPlanner stations(TimeWindowPlanner::Configuration(map, kinematics));
  TimeWindowPlanner arcs(TimeWindowPlanner::Configuration(map, kinematics, {},
                                                         TimeWindowPlanner::Heuristic::Arcs));
  ReservationTable table(map, kinematics);
  std::mt19937 random(41);
  const auto ends = test::distinctStations(random, 40, map.stationCount());
  std::vector<timing::Itinerary> all;
  std::size_t fewer = 0;
  for (std::size_t i = 0; i + 1 < ends.size(); i += 2) {
    const auto r = request(static_cast<common::RobotId>(i), ends[i], ends[i + 1]);
    const auto a = stations.plan(r, table);
    const auto b = arcs.plan(r, table);
    ASSERT_EQ(a.status, b.status);
    if (!a) continue;
    EXPECT_NEAR(a.itinerary.arrival, b.itinerary.arrival, 1e-9) << "robot " << i;
    fewer += b.expansions <= a.expansions ? 1 : 0;
    table.reserve(b.itinerary);
    all.push_back(b.itinerary);
  }
  EXPECT_GT(fewer, all.size() / 2);  // the turn-aware bound rarely searches more
  expectConflictFree(map, kinematics, all);
}

TEST(TimeWindowPlannerTest, StartEqualsGoalParksAtOnce) {
  const auto map = rail_planner::test::randomLatticeTrack(3, 3, 3, 0.0);
  const auto kinematics = railKinematics();
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  const ReservationTable empty(map, kinematics);
  const auto result = planner.plan(request(4, 2, 2, 7.0), empty);
  ASSERT_TRUE(result);
  ASSERT_EQ(result.itinerary.visits.size(), 1u);
  EXPECT_EQ(result.itinerary.visits[0].t_out, kInfiniteTime);
  EXPECT_DOUBLE_EQ(result.itinerary.arrival, 7.0);
  EXPECT_DOUBLE_EQ(result.itinerary.travel_time, 0.0);
}

// ------------------------------------------------------ hand-made scenarios --

// Corridor 0..10 along x (2 m apart), end spurs: 12 (A's start) and 14 (B's
// goal) off station 0, 13 (A's goal) and 15 (B's start) off station 10, and a
// one-station siding 11 off station 7.
track::TrackMap corridorWithSiding() {
  track::TrackMap map;
  for (int i = 0; i <= 10; ++i) addStation(map, 100 + i, 2.0 * i, 0.0);
  addStation(map, 111, 14.0, 2.0);   // siding
  addStation(map, 112, -2.0, 0.0);   // A start
  addStation(map, 113, 22.0, 0.0);   // A goal
  addStation(map, 114, 0.0, 2.0);    // B goal
  addStation(map, 115, 20.0, 2.0);   // B start
  for (StationIndex i = 0; i < 10; ++i) map.addSegment(i, i + 1);
  map.addSegment(7, 11);
  map.addSegment(0, 12);
  map.addSegment(10, 13);
  map.addSegment(0, 14);
  map.addSegment(10, 15);
  return map;
}

TEST(TimeWindowPlannerTest, HeadOnCorridorMakesTheLowerRobotWaitInTheSiding) {
  const auto map = corridorWithSiding();
  const auto kinematics = railKinematics();
  const TimeWindowPlanner::Configuration config(map, kinematics);
  TimeWindowPlanner planner(config);
  ReservationTable table(map, kinematics);
  table.holdStation(2, 15, 0.0);  // B stands at its start while A is planned
  const auto a = planner.plan(request(1, 12, 13), table);
  ASSERT_TRUE(a) << a.message;
  EXPECT_NEAR(a.itinerary.waiting, 0.0, 1e-9);
  for (const auto& visit : a.itinerary.visits) EXPECT_NE(visit.station, 11u);
  table.reserve(a.itinerary);
  table.release(2);
  const auto b = planner.plan(request(2, 15, 14), table);
  ASSERT_TRUE(b) << b.message;
  // B goes into the siding and waits there while A passes station 7: it is at
  // 7 once before A and once after A.
  std::vector<std::size_t> at_7;
  bool used_siding = false;
  for (std::size_t i = 0; i < b.itinerary.visits.size(); ++i) {
    if (b.itinerary.visits[i].station == 7) at_7.push_back(i);
    if (b.itinerary.visits[i].station == 11) {
      used_siding = true;
      const auto& wait = b.itinerary.visits[i];
      EXPECT_GT(wait.t_out - wait.t_in, config.windowModel().turnPass());  // waits beyond reversing
    }
  }
  ASSERT_TRUE(used_siding) << "B never used the siding";
  ASSERT_EQ(at_7.size(), 2u);
  timing::Visit a_at_7{};
  for (const auto& visit : a.itinerary.visits) {
    if (visit.station == 7) a_at_7 = visit;
  }
  EXPECT_LE(b.itinerary.visits[at_7[0]].t_out, a_at_7.t_in);
  EXPECT_GE(b.itinerary.visits[at_7[1]].t_in, a_at_7.t_out);
  EXPECT_GT(b.itinerary.waiting, 0.1);
  // Waiting in the siding beats waiting at the start until A has gone by.
  ReservationTable after_a(map, kinematics);
  after_a.reserve(a.itinerary);
  timing::Closure no_siding;
  no_siding.resource = timing::Closure::Resource::Station;
  no_siding.index = 11;
  after_a.addClosure(no_siding);
  const auto b_without_siding = planner.plan(request(2, 15, 14), after_a);
  ASSERT_TRUE(b_without_siding);
  EXPECT_GT(b_without_siding.itinerary.arrival, b.itinerary.arrival + 1.0);
  expectConflictFree(map, kinematics, {a.itinerary, b.itinerary});
}

TEST(TimeWindowPlannerTest, ParkedAndStandingRobotsAreNeverDrivenThrough) {
  // A 7 × 7 lattice; robot P parks in the middle, robot S stands beside it.
  track::TrackMap map;
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) addStation(map, r * 7 + c + 1, 1.0 * c, 1.0 * r);
  }
  for (int r = 0; r < 7; ++r) {
    for (int c = 0; c < 7; ++c) {
      const auto s = static_cast<StationIndex>(r * 7 + c);
      if (c + 1 < 7) map.addSegment(s, s + 1);
      if (r + 1 < 7) map.addSegment(s, s + 7);
    }
  }
  const auto kinematics = railKinematics();
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  ReservationTable table(map, kinematics);
  const auto parked = planner.plan(request(1, 21, 24), table);  // west edge to the centre
  ASSERT_TRUE(parked);
  table.reserve(parked.itinerary);
  table.holdStation(2, 25, 0.0);  // standing east of the centre
  // Across the middle row: the straight line runs through both.
  const auto q = planner.plan(request(3, 22, 27), table);
  ASSERT_TRUE(q) << q.message;
  for (const auto& visit : q.itinerary.visits) {
    if (visit.station == 24) {
      EXPECT_LE(visit.t_out, parked.itinerary.visits.back().t_in);
    }
    EXPECT_NE(visit.station, 25u);
  }
  timing::Itinerary standing;
  standing.robot = 2;
  standing.visits = {{25, 0.0, kInfiniteTime}};
  expectConflictFree(map, kinematics, {parked.itinerary, standing, q.itinerary});
}

// Two parallel ways from 0 to 3: the short one 0-1-3 has a segment 1-3 that
// gets closed, the long one 0-2-4-3 does not.
track::TrackMap twoWays() {
  track::TrackMap map;
  addStation(map, 1, 0.0, 0.0);
  addStation(map, 2, 4.0, 0.0);
  addStation(map, 3, 0.0, 3.0);
  addStation(map, 4, 8.0, 0.0);
  addStation(map, 5, 4.0, 3.0);
  map.addSegment(0, 1);
  map.addSegment(1, 3);
  map.addSegment(0, 2);
  map.addSegment(2, 4);
  map.addSegment(4, 3);
  return map;
}

TEST(TimeWindowPlannerTest, ClosedSegmentIsAvoidedOrWaitedOut) {
  const auto map = twoWays();
  const auto kinematics = railKinematics();
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  ReservationTable table(map, kinematics);
  const auto free_run = planner.plan(request(1, 0, 3), table);
  ASSERT_TRUE(free_run);
  EXPECT_EQ(free_run.itinerary.route(), (std::vector<StationIndex>{0, 1, 3}));

  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Segment;
  closure.index = *map.findSegment(1, 3);
  closure.from = 0.0;
  closure.until = 1000.0;
  closure.cause = 9;
  table.addClosure(closure);
  const auto detour = planner.plan(request(1, 0, 3), table);
  ASSERT_TRUE(detour) << detour.message;
  EXPECT_EQ(detour.itinerary.route(), (std::vector<StationIndex>{0, 2, 4, 3}));
  expectConflictFree(map, kinematics, {detour.itinerary}, table.closures());

  // A short closure is cheaper to wait out than the detour.
  ReservationTable short_table(map, kinematics);
  closure.until = 6.0;
  short_table.addClosure(closure);
  const auto waited = planner.plan(request(1, 0, 3), short_table);
  ASSERT_TRUE(waited) << waited.message;
  EXPECT_EQ(waited.itinerary.route(), (std::vector<StationIndex>{0, 1, 3}));
  EXPECT_GT(waited.itinerary.waiting, 0.5);
  // It enters the closed segment (front leaving zone 1, a straight pass) once the closure ends.
  EXPECT_GE(waited.itinerary.visits[1].t_out - kinematics.robot_length_m / kinematics.straight_speed_mps,
            6.0 - 1e-9);
  expectConflictFree(map, kinematics, {waited.itinerary}, short_table.closures());

  // A closed station for ever on the only way: no conflict-free windows.
  ReservationTable blocked(map, kinematics);
  timing::Closure station_closure;
  station_closure.resource = timing::Closure::Resource::Station;
  station_closure.index = 1;
  blocked.addClosure(station_closure);
  station_closure.index = 4;
  blocked.addClosure(station_closure);
  const auto none = planner.plan(request(1, 0, 3), blocked);
  EXPECT_EQ(none.status, PlanStatus::WindowInfeasible);
}

TEST(TimeWindowPlannerTest, StatusesSayWhyThereIsNoPlan) {
  auto map = twoWays();
  addStation(map, 6, 20.0, 20.0);  // isolated
  const auto kinematics = railKinematics();
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  ReservationTable table(map, kinematics);
  EXPECT_EQ(planner.plan(request(1, 0, 5), table).status, PlanStatus::NoPath);

  table.holdStation(7, 3, 0.0);
  const auto blocked = planner.plan(request(1, 0, 3), table);
  EXPECT_EQ(blocked.status, PlanStatus::GoalBlocked);
  EXPECT_FALSE(blocked);
  EXPECT_STREQ(blocked.toString(), "goal_blocked");

  timing::Itinerary passing;
  passing.robot = 8;
  passing.visits = {{0, 4.0, 6.0}, {1, 9.6, kInfiniteTime}};
  table.reserve(passing);
  EXPECT_EQ(planner.plan(request(1, 0, 2, 5.0), table).status, PlanStatus::StartBlocked);
  // Released just before robot 8 comes in, it cannot leave in time either.
  EXPECT_EQ(planner.plan(request(1, 0, 2, 3.8), table).status, PlanStatus::StartBlocked);
  EXPECT_TRUE(planner.plan(request(1, 0, 2, 1.0), table));

  ReservationTable empty(map, kinematics);
  Request late = request(1, 0, 4);
  late.deadline = 5.0;
  EXPECT_EQ(planner.plan(late, empty).status, PlanStatus::WindowInfeasible);
  late.deadline = 100.0;
  EXPECT_TRUE(planner.plan(late, empty));

  std::atomic<bool> stop{true};
  TimeWindowPlanner::Options options;
  options.interrupt_flag = &stop;
  const auto big = rail_planner::test::randomLatticeTrack(5, 30, 30, 0.3);
  TimeWindowPlanner big_planner(TimeWindowPlanner::Configuration(big, kinematics));
  const ReservationTable big_table(big, kinematics);
  EXPECT_EQ(big_planner.plan(request(1, 0, 899), big_table, options).status, PlanStatus::Interrupted);
  options.interrupt_flag = nullptr;
  options.max_expansions = 5;
  EXPECT_EQ(big_planner.plan(request(1, 0, 899), big_table, options).status, PlanStatus::Timeout);

  EXPECT_THROW(planner.plan(request(1, 0, 99), empty), std::out_of_range);
  Request bad = request(1, 0, 3, 2.0);
  bad.standing_since = 3.0;
  EXPECT_THROW(planner.plan(bad, empty), std::invalid_argument);
  const ReservationTable other(big, kinematics);
  EXPECT_THROW(planner.plan(request(1, 0, 3), other), std::invalid_argument);
}

TEST(TimeWindowPlannerTest, HeuristicTouchesFewStatesOnALargeTrack) {
  // A 40 × 40 lattice, corner to centre: a Dijkstra from the start settles at
  // least every station that is closer (by the lower bound) than the goal.
  track::TrackMap map;
  for (int r = 0; r < 40; ++r) {
    for (int c = 0; c < 40; ++c) addStation(map, r * 40 + c + 1, 1.0 * c, 1.0 * r);
  }
  for (int r = 0; r < 40; ++r) {
    for (int c = 0; c < 40; ++c) {
      const auto s = static_cast<StationIndex>(r * 40 + c);
      if (c + 1 < 40) map.addSegment(s, s + 1);
      if (r + 1 < 40) map.addSegment(s, s + 40);
    }
  }
  const auto kinematics = railKinematics();
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  const ReservationTable empty(map, kinematics);
  const auto result = planner.plan(request(1, 0, 20 * 40 + 20), empty);
  ASSERT_TRUE(result);
  std::size_t closer = 0;
  for (StationIndex s = 0; s < map.stationCount(); ++s) {
    if (planner.lowerBound(s, 0) <= result.itinerary.travel_time) ++closer;
  }
  EXPECT_LT(result.expansions, closer / 4);
  EXPECT_GT(planner.lowerBound(0, 20 * 40 + 20), 0.9 * result.itinerary.travel_time);
  EXPECT_LE(planner.lowerBound(0, 20 * 40 + 20), result.itinerary.travel_time);
}

TEST(TimeWindowPlannerTest, OccupancyWeightsPickTheLessBusyOfTwoEqualRoutes) {
  // A diamond 0 → {1, 2} → 3 with straight passes only (no turn at 1 or 2 matters:
  // both ways turn the same), equal lengths.
  track::TrackMap map;
  addStation(map, 1, 0.0, 0.0);
  addStation(map, 2, 2.0, 2.0);
  addStation(map, 3, 2.0, -2.0);
  addStation(map, 4, 4.0, 0.0);
  map.addSegment(0, 1);
  map.addSegment(0, 2);
  map.addSegment(1, 3);
  map.addSegment(2, 3);
  const auto kinematics = railKinematics();
  const ReservationTable empty(map, kinematics);
  for (const StationIndex busy : {StationIndex{1}, StationIndex{2}}) {
    PlannerWeights weights;
    weights.occupancy = {0.0, 0.0, 0.0, 0.0};
    weights.occupancy[busy] = 0.5;
    TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, kinematics, weights));
    const auto result = planner.plan(request(1, 0, 3), empty);
    ASSERT_TRUE(result);
    ASSERT_EQ(result.itinerary.visits.size(), 3u);
    EXPECT_NE(result.itinerary.visits[1].station, busy);
    EXPECT_NEAR(result.itinerary.weighted_distance, result.itinerary.distance_m, 1e-9);
  }
  PlannerWeights bad;
  bad.occupancy = {0.0, -1.0, 0.0, 0.0};
  EXPECT_THROW(TimeWindowPlanner::Configuration(map, kinematics, bad), std::invalid_argument);
  bad.occupancy = {0.0};
  EXPECT_THROW(TimeWindowPlanner::Configuration(map, kinematics, bad), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::planning

#include "rail_planner/planning/fleet_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "planning_test_support.hpp"
#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::planning {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using test::addStation;
using test::expectConflictFree;
using test::railKinematics;

Request fleetRequest(common::RobotId robot, int priority, StationIndex start, StationIndex goal,
                          double release = 0.0) {
  Request r;
  r.robot = robot;
  r.priority = priority;
  r.start = start;
  r.goal = goal;
  r.release_time = release;
  return r;
}

TEST(FleetPlannerTest, RandomFleetsOnRandomTracksAreConflictFree) {
  std::size_t planned = 0;
  std::size_t robots = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    for (const int max_per_segment : {1, 4}) {
      const auto kinematics = railKinematics(max_per_segment);
      const auto map = rail_planner::test::randomLatticeTrack(seed, 8, 10, seed % 3 == 0 ? 0.1 : 0.5);
      const TimeWindowPlanner::Configuration config(map, kinematics);
      FleetPlanner planner(config);
      std::mt19937 random(seed * 7 + static_cast<std::uint32_t>(max_per_segment));
      const std::size_t count = 8 + seed % 12;
      const auto starts = test::distinctStations(random, count, map.stationCount());
      const auto goals = test::distinctStations(random, count, map.stationCount());
      std::uniform_int_distribution<int> priority(1, 3);
      std::uniform_real_distribution<double> release(0.0, 10.0);
      std::vector<Request> requests;
      for (std::size_t i = 0; i < count; ++i) {
        requests.push_back(fleetRequest(static_cast<common::RobotId>(100 + i), priority(random), starts[i],
                                        goals[i], release(random)));
      }
      FleetOptions options;
      options.max_restarts = seed % 2;  // both failure policies
      // Both ways of treating robots not yet planned; Lazy repairs around failures.
      options.unplanned_starts = (seed / 2) % 2 == 0 ? UnplannedStarts::Held : UnplannedStarts::Lazy;
      const FleetPlan plan = planner.plan(requests, options);
      ASSERT_EQ(plan.robots.size(), count);
      expectConflictFree(map, kinematics, plan.itineraries());
      for (std::size_t i = 0; i < count; ++i) {
        const RobotPlan& robot = plan.robots[i];
        EXPECT_EQ(robot.robot, requests[i].robot);
        ++robots;
        if (robot.status != PlanStatus::Success) {
          // A robot without a route stands at its start for ever.
          ASSERT_EQ(robot.itinerary.visits.size(), 1u);
          EXPECT_EQ(robot.itinerary.visits[0].station, requests[i].start);
          EXPECT_EQ(robot.itinerary.visits[0].t_out, kInfiniteTime);
          continue;
        }
        ++planned;
        if (requests[i].start == requests[i].goal && robot.itinerary.visits.size() == 1) {
          EXPECT_DOUBLE_EQ(robot.itinerary.arrival, requests[i].release_time);
          continue;  // already there (otherwise it makes way and comes back)
        }
        EXPECT_EQ(robot.itinerary.visits.front().station, requests[i].start);
        EXPECT_EQ(robot.itinerary.visits.back().station, requests[i].goal);
        EXPECT_GE(robot.itinerary.departure, requests[i].release_time + config.windowModel().startExit() - 1e-9);
        test::expectMatchesRouteTiming(map, config.windowModel(), robot.itinerary);
      }
      EXPECT_EQ(plan.succeeded + plan.failures, count);
    }
  }
  // Dense fleets (up to a quarter of the stations), some on tree-like tracks
  // where parked robots cut the way: prioritized planning still routes most.
  EXPECT_GT(planned, robots * 2 / 3);
}

// Five start spurs around junction J, a 20 m segment J—K, five goal spurs around K.
struct FanMap {
  track::TrackMap map;
  std::vector<StationIndex> starts, goals;
  StationIndex j = 0, k = 0;
};

FanMap fanMap() {
  FanMap fan;
  addStation(fan.map, 1, 0.0, 0.0);   // J
  addStation(fan.map, 2, 20.0, 0.0);  // K
  fan.j = 0;
  fan.k = 1;
  fan.map.addSegment(0, 1);
  const double angles[5] = {90.0, 135.0, 180.0, 225.0, 270.0};
  for (int i = 0; i < 5; ++i) {
    const double a = angles[i] * M_PI / 180.0;
    const auto s = fan.map.addStation({10 + i, track::StationKind::MaterialStation, {std::cos(a), std::sin(a)}, ""});
    fan.map.addSegment(s, 0);
    fan.starts.push_back(s);
    const auto g = fan.map.addStation({20 + i, track::StationKind::Workstation, {20.0 - std::cos(a), std::sin(a)}, ""});
    fan.map.addSegment(1, g);
    fan.goals.push_back(g);
  }
  return fan;
}

TEST(FleetPlannerTest, CapacityAndFifoHoldOnALongSegment) {
  const FanMap fan = fanMap();
  const auto kinematics = railKinematics(2);  // two robots at most on J—K (floor(20/0.5) = 40)
  const TimeWindowPlanner::Configuration config(fan.map, kinematics);
  FleetPlanner planner(config);
  std::vector<Request> requests;
  for (int i = 0; i < 5; ++i) requests.push_back(fleetRequest(i + 1, 1, fan.starts[i], fan.goals[4 - i]));
  const FleetPlan plan = planner.plan(requests);
  ASSERT_TRUE(plan.complete()) << plan.summary();
  expectConflictFree(fan.map, kinematics, plan.itineraries());

  // Independent count from the route windows: occupancies of J → K.
  struct Interval { double enter, exit; };
  std::vector<Interval> on_segment;
  const auto segment = *fan.map.findSegment(fan.j, fan.k);
  for (const RobotPlan& robot : plan.robots) {
    const auto route = robot.itinerary.route();
    const auto timing = timing::computeRouteTiming(fan.map, config.windowModel(), route,
                                                   robot.itinerary.visits.front().t_in,
                                                   test::waitsOf(fan.map, config.windowModel(), robot.itinerary));
    for (const auto& occupancy : timing.segments) {
      if (occupancy.segment == segment) {
        EXPECT_EQ(occupancy.from, fan.j);
        on_segment.push_back({occupancy.t_enter, occupancy.t_exit});
      }
    }
  }
  ASSERT_EQ(on_segment.size(), 5u);
  std::sort(on_segment.begin(), on_segment.end(), [](const Interval& a, const Interval& b) { return a.enter < b.enter; });
  for (std::size_t i = 0; i + 1 < on_segment.size(); ++i) {
    EXPECT_LE(on_segment[i].exit, on_segment[i + 1].exit + 1e-9) << "FIFO";  // leave in entry order
  }
  for (std::size_t i = 0; i + 2 < on_segment.size(); ++i) {
    EXPECT_LE(on_segment[i].exit, on_segment[i + 2].enter + 1e-9) << "three on the segment at once";
  }
  // Robots follow closely: more than two were on their way at the same time
  // before the segment, so the capacity really was binding.
  EXPECT_LT(on_segment[2].enter, on_segment[0].exit + 5.0);
  EXPECT_GE(on_segment[2].enter, on_segment[0].exit - 1e-9);
}

TEST(FleetPlannerTest, PlansInPriorityOrderAndTheHigherPriorityKeepsItsRoute) {
  const FanMap fan = fanMap();
  const auto kinematics = railKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(fan.map, kinematics));
  // Robot 9 (priority 1) goes K-side → J-side while robots 1..2 (priority 2, 3) go the other way.
  std::vector<Request> requests{fleetRequest(1, 3, fan.starts[0], fan.goals[0]),
                                     fleetRequest(2, 2, fan.starts[1], fan.goals[1]),
                                     fleetRequest(9, 1, fan.goals[2], fan.starts[2])};
  const FleetPlan plan = planner.plan(requests);
  ASSERT_TRUE(plan.complete()) << plan.summary();
  EXPECT_EQ(plan.robots[2].rank, 0u);
  EXPECT_EQ(plan.robots[1].rank, 1u);
  EXPECT_EQ(plan.robots[0].rank, 2u);
  EXPECT_NEAR(plan.robots[2].itinerary.waiting, 0.0, 1e-9);
  EXPECT_GT(plan.robots[1].itinerary.waiting, 1.0);  // waits for the single lane to clear
  expectConflictFree(fan.map, kinematics, plan.itineraries());
  double sum = 0.0;
  double makespan = 0.0;
  for (const RobotPlan& robot : plan.robots) {
    sum += robot.itinerary.arrival;
    makespan = std::max(makespan, robot.itinerary.arrival);
  }
  EXPECT_DOUBLE_EQ(plan.sum_of_arrivals, sum);
  EXPECT_DOUBLE_EQ(plan.makespan, makespan);
  EXPECT_EQ(plan.attempts, 1u);
}

// A line 0 — 1 — ... — 6 (1 m apart).
track::TrackMap line(int n) {
  std::vector<double> xs;
  for (int i = 0; i < n; ++i) xs.push_back(1.0 * i);
  return rail_planner::test::lineMap(xs);
}

TEST(FleetPlannerTest, AGoalHolderIsPlannedFirst) {
  const auto map = line(7);
  const auto kinematics = railKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  // Robot 1 (priority 1) is to go where robot 2 stands; robot 2 moves away first.
  const std::vector<Request> requests{fleetRequest(1, 1, 0, 3), fleetRequest(2, 2, 3, 6)};
  const FleetPlan plan = planner.plan(requests);
  ASSERT_TRUE(plan.complete()) << plan.robots[0].message;
  EXPECT_EQ(plan.robots[1].rank, 0u);
  EXPECT_EQ(plan.robots[0].rank, 1u);
  expectConflictFree(map, kinematics, plan.itineraries());

  FleetOptions strict;
  strict.blockers_first = false;
  strict.retry_failed_last = false;
  const FleetPlan blocked = planner.plan(requests, strict);
  EXPECT_EQ(blocked.robots[0].status, PlanStatus::GoalBlocked);
  EXPECT_EQ(blocked.robots[1].status, PlanStatus::Success);
  EXPECT_EQ(blocked.failures, 1u);
  expectConflictFree(map, kinematics, blocked.itineraries());

  // Retried after everyone else, robot 1 finds its goal free.
  FleetOptions retry;
  retry.blockers_first = false;
  const FleetPlan retried = planner.plan(requests, retry);
  ASSERT_TRUE(retried.complete());
  EXPECT_EQ(retried.robots[0].rank, 1u);
  expectConflictFree(map, kinematics, retried.itineraries());
}

TEST(FleetPlannerTest, LazyStartsLetAnEarlierRobotPassAndRepairAroundFailures) {
  // A corridor 0 .. 9 with a spur 10 off station 6. Robot 1 (priority 1)
  // runs 0 → 9; robot 2 stands at 5 and must go to the spur. Held: robot 1
  // cannot pass robot 2 standing at 5, so robot 2 is planned first (blockers
  // first). Lazy: robot 1 plans straight through 5 and robot 2 has to be in
  // the spur before robot 1 comes by, which it can.
  track::TrackMap map = line(10);
  addStation(map, 11, 6.0, 1.0);
  map.addSegment(6, 10);
  const auto kinematics = railKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  const std::vector<Request> requests{fleetRequest(1, 1, 0, 9), fleetRequest(2, 2, 5, 10)};
  for (const auto mode : {UnplannedStarts::Held, UnplannedStarts::Lazy}) {
    FleetOptions options;
    options.unplanned_starts = mode;
    const FleetPlan plan = planner.plan(requests, options);
    ASSERT_TRUE(plan.complete()) << plan.summary();
    expectConflictFree(map, kinematics, plan.itineraries());
    if (mode == UnplannedStarts::Lazy) {
      EXPECT_EQ(plan.robots[0].rank, 0u);
      EXPECT_NEAR(plan.robots[0].itinerary.waiting, 0.0, 1e-9);
    } else {
      EXPECT_EQ(plan.robots[1].rank, 0u);  // the blocker went first
    }
  }
  // Lazy on a plain lane 0 .. 6: robot 2 (at 4, to 5) cannot get out of
  // robot 1's way, fails and stands at 4 for ever; robot 1, planned through
  // 4 before, is planned again around it and cannot reach 6 either. Both
  // fail, and the plan is still conflict-free (nobody drives through 4).
  const auto lane = line(7);
  FleetPlanner lane_planner(TimeWindowPlanner::Configuration(lane, kinematics));
  FleetOptions lazy;
  lazy.unplanned_starts = UnplannedStarts::Lazy;
  lazy.retry_failed_last = false;
  const FleetPlan repaired =
      lane_planner.plan({fleetRequest(1, 1, 0, 6), fleetRequest(2, 2, 4, 5)}, lazy);
  EXPECT_EQ(repaired.robots[1].status != PlanStatus::Success, true);
  EXPECT_EQ(repaired.robots[0].status, PlanStatus::WindowInfeasible);
  EXPECT_EQ(repaired.failures, 2u);
  expectConflictFree(lane, kinematics, repaired.itineraries());
}

TEST(FleetPlannerTest, TwoRobotsSwappingOnALaneFailAndStandStill) {
  const auto map = line(2);
  const auto kinematics = railKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  FleetOptions options;
  options.max_restarts = 10;
  const FleetPlan plan = planner.plan({fleetRequest(1, 1, 0, 1), fleetRequest(2, 1, 1, 0)}, options);
  EXPECT_EQ(plan.failures, 2u);
  EXPECT_FALSE(plan.complete());
  for (const RobotPlan& robot : plan.robots) {
    EXPECT_EQ(robot.status, PlanStatus::GoalBlocked);
    ASSERT_EQ(robot.itinerary.visits.size(), 1u);
  }
  expectConflictFree(map, kinematics, plan.itineraries());
}

TEST(FleetPlannerTest, RestartsMoveAFailedRobotEarlier) {
  // A dead-end lane 0 — 1 — 2 — 3 — 4 with two spurs 5, 6 at 0 where the
  // robots stand. Robot 1 (priority 1) parks at 2, robot 2 (priority 2) must
  // reach 4 past it: only the reverse order works.
  track::TrackMap map = line(5);
  addStation(map, 10, -1.0, 0.0);
  addStation(map, 11, 0.0, 1.0);
  map.addSegment(0, 5);
  map.addSegment(0, 6);
  const auto kinematics = railKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  const std::vector<Request> requests{fleetRequest(1, 1, 5, 2), fleetRequest(2, 2, 6, 4)};
  const FleetPlan strict = planner.plan(requests);
  EXPECT_EQ(strict.failures, 1u);
  EXPECT_EQ(strict.robots[1].status, PlanStatus::WindowInfeasible);
  EXPECT_EQ(strict.attempts, 1u);
  expectConflictFree(map, kinematics, strict.itineraries());

  FleetOptions options;
  options.max_restarts = 3;
  const FleetPlan restarted = planner.plan(requests, options);
  ASSERT_TRUE(restarted.complete()) << restarted.summary();
  EXPECT_EQ(restarted.attempts, 2u);
  EXPECT_EQ(restarted.robots[1].rank, 0u);
  expectConflictFree(map, kinematics, restarted.itineraries());
}

TEST(FleetPlannerTest, PlansAroundAnInitialTableAndItsClosures) {
  const auto map = rail_planner::test::randomLatticeTrack(4, 6, 6, 0.8);
  const auto kinematics = railKinematics();
  const TimeWindowPlanner::Configuration config(map, kinematics);
  FleetPlanner planner(config);
  reservation::ReservationTable initial(map, kinematics);
  // A closed station in the middle, and a robot already under way around it.
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Station;
  closure.index = 14;
  closure.cause = 51;
  initial.addClosure(closure);
  TimeWindowPlanner single(config);
  Request moving;
  moving.robot = 50;
  moving.start = 0;
  moving.goal = 35;
  const auto under_way = single.plan(moving, initial);
  ASSERT_TRUE(under_way);
  initial.reserve(under_way.itinerary);
  // Six robots standing off robot 50's route (a standing robot on it would be
  // an impossible input), going to stations off it as well.
  std::vector<char> on_route(map.stationCount(), 0);
  for (const auto& visit : under_way.itinerary.visits) on_route[visit.station] = 1;
  on_route[14] = 1;
  std::vector<StationIndex> free_stations;
  for (StationIndex s = 0; s < map.stationCount(); ++s) {
    if (!on_route[s]) free_stations.push_back(s);
  }
  ASSERT_GE(free_stations.size(), 12u);
  std::vector<Request> requests;
  for (std::size_t i = 0; i < 6; ++i) {
    requests.push_back(fleetRequest(static_cast<common::RobotId>(i + 1), 1, free_stations[i],
                                    free_stations[free_stations.size() - 1 - i]));
  }
  FleetOptions options;
  options.max_restarts = 5;
  const FleetPlan plan = planner.plan(requests, initial, options);
  EXPECT_TRUE(plan.complete()) << plan.summary();
  for (const RobotPlan& robot : plan.robots) EXPECT_TRUE(robot.status == PlanStatus::Success) << robot.robot << ": " << robot.message;
  auto all = plan.itineraries();
  all.push_back(under_way.itinerary);
  expectConflictFree(map, kinematics, all, initial.closures());
  EXPECT_TRUE(plan.reservations.hasReservations(50));
  EXPECT_EQ(plan.reservations.closures().size(), 1u);

  EXPECT_THROW(planner.plan({fleetRequest(1, 1, 0, 3), fleetRequest(1, 1, 2, 4)}), std::invalid_argument);
  EXPECT_THROW(planner.plan({fleetRequest(1, 1, 0, 3), fleetRequest(2, 1, 0, 4)}), std::invalid_argument);
  EXPECT_THROW(planner.plan({fleetRequest(50, 1, 5, 3)}, initial), std::invalid_argument);
  EXPECT_THROW(planner.plan({fleetRequest(1, 1, 0, 999)}), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::planning

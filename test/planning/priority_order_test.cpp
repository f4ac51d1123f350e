#include "rail_planner/planning/priority_order.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planning_test_support.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

namespace rail_planner::planning {
namespace {

using common::StationIndex;

Request request(common::RobotId robot, int priority, StationIndex start, StationIndex goal) {
  Request r;
  r.robot = robot;
  r.priority = priority;
  r.start = start;
  r.goal = goal;
  return r;
}

// A 1×9 corridor: station x is cell x.
track::MovingAiMap corridor() {
  return track::parseMovingAiMap("type octile\nheight 1\nwidth 9\nmap\n.........\n", "corridor.map");
}

TEST(PriorityOrderTest, NamesRoundTrip) {
  for (const OrderRule rule : {OrderRule::RobotId, OrderRule::LongestFirst, OrderRule::ShortestFirst,
                               OrderRule::Blocking}) {
    EXPECT_EQ(parseOrderRule(toString(rule)), rule);
  }
  EXPECT_FALSE(parseOrderRule("tallest_first").has_value());
}

TEST(PriorityOrderTest, PriorityFirstThenTheRuleThenRobotId) {
  const auto map = corridor();
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map.track, mapfKinematics()));
  // Lengths: robot 5: 1, robot 3: 4, robot 9: 2, robot 7 (priority 2): 8, robot 1: 2.
  const std::vector<Request> requests{request(5, 1, 0, 1), request(3, 1, 8, 4), request(9, 1, 5, 7),
                                      request(7, 2, 2, 3), request(1, 1, 6, 8)};
  EXPECT_EQ(priorityOrder(planner, requests, OrderRule::RobotId),
            (std::vector<std::size_t>{4, 1, 0, 2, 3}));
  EXPECT_EQ(priorityOrder(planner, requests, OrderRule::ShortestFirst),
            (std::vector<std::size_t>{0, 4, 2, 1, 3}));  // 1, then 2 (ids 1 < 9), 4; priority 2 last
  EXPECT_EQ(priorityOrder(planner, requests, OrderRule::LongestFirst),
            (std::vector<std::size_t>{1, 4, 2, 0, 3}));
}

TEST(PriorityOrderTest, BlockingPutsStartsOnRoutesFirstAndGoalsOnRoutesLast) {
  const auto map = corridor();
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map.track, mapfKinematics()));
  // Robot 1 drives 0 → 8 and starts where robot 5 parks (robot 5's route
  // 1 → 0 passes robot 1's start: −1). Along robot 1's route: robot 5's goal 0
  // (+1) and start 1 (−1), robot 2's goal 2 (+1) and start 3 (−1), robot 3's
  // start and goal 5 (0), robot 4's start 6 (−1) and goal 7 (+1): all 0.
  const std::vector<Request> requests{request(1, 1, 0, 8), request(2, 1, 3, 2), request(3, 1, 5, 5),
                                      request(4, 1, 6, 7), request(5, 1, 1, 0)};
  // Robot 1 (−1) first, then shortest first: robot 3 (0 moves), robots 2, 4, 5 (1 move each).
  EXPECT_EQ(priorityOrder(planner, requests, OrderRule::Blocking),
            (std::vector<std::size_t>{0, 2, 1, 3, 4}));

  // A goal on another's route: robot 7 parks at (6, 0), which robot 6 passes,
  // so robot 7 goes after it although its trip is shorter.
  const auto spur = track::parseMovingAiMap(
      "type octile\nheight 2\nwidth 9\nmap\n.........\n@@@@.@@@@\n", "spur.map");
  TimeWindowPlanner spur_planner(TimeWindowPlanner::Configuration(spur.track, mapfKinematics()));
  const std::vector<Request> two{request(6, 1, *spur.stationAt(0, 0), *spur.stationAt(8, 0)),
                                 request(7, 1, *spur.stationAt(4, 1), *spur.stationAt(6, 0))};
  EXPECT_EQ(priorityOrder(spur_planner, two, OrderRule::Blocking), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(priorityOrder(spur_planner, two, OrderRule::ShortestFirst), (std::vector<std::size_t>{1, 0}));
}

TEST(PriorityOrderTest, FreeRouteIsAShortestChainOfNeighbours) {
  const auto map = rail_planner::test::randomLatticeTrack(3, 8, 8, 0.4);
  TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map, test::railKinematics()));
  std::mt19937 random(3);
  for (int trial = 0; trial < 30; ++trial) {
    const auto start = static_cast<StationIndex>(random() % map.stationCount());
    const auto goal = static_cast<StationIndex>(random() % map.stationCount());
    const auto route = freeRoute(planner, start, goal);
    ASSERT_FALSE(route.empty());
    EXPECT_EQ(route.front(), start);
    EXPECT_EQ(route.back(), goal);  // the random tracks are connected
    for (std::size_t i = 0; i + 1 < route.size(); ++i) {
      EXPECT_TRUE(map.findSegment(route[i], route[i + 1]).has_value());
      EXPECT_LT(planner.lowerBound(route[i + 1], goal), planner.lowerBound(route[i], goal));
    }
  }
}

TEST(PriorityOrderTest, TheFleetPlannerPlansInTheRulesOrder) {
  const auto map = corridor();
  FleetPlanner planner(TimeWindowPlanner::Configuration(map.track, mapfKinematics()));
  // Three robots that do not meet: the ranks follow the rule exactly.
  const std::vector<Request> requests{request(1, 1, 0, 2), request(2, 1, 4, 5), request(3, 1, 8, 6)};
  FleetOptions options;
  options.order_rule = OrderRule::ShortestFirst;
  const FleetPlan plan = planner.plan(requests, options);
  ASSERT_TRUE(plan.complete());
  EXPECT_EQ(plan.robots[1].rank, 0u);  // length 1
  EXPECT_EQ(plan.robots[0].rank, 1u);  // length 2, id 1
  EXPECT_EQ(plan.robots[2].rank, 2u);  // length 2, id 3
  test::expectConflictFree(map.track, mapfKinematics(), plan.itineraries(), {},
                           validation::ValidatorOptions::mapf());
}

}  // namespace
}  // namespace rail_planner::planning

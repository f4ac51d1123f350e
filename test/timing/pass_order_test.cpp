#include "rail_planner/timing/pass_order.hpp"

#include <gtest/gtest.h>

namespace rail_planner::timing {
namespace {

using common::kInfiniteTime;

Itinerary itinerary(common::RobotId robot, std::vector<Visit> visits) {
  Itinerary it;
  it.robot = robot;
  it.visits = std::move(visits);
  return it;
}

TEST(StationPassOrderTest, EachVisitFollowsTheLastHolderOfItsStation) {
  // Robot 7 passes 1 then 2; robot 8 follows it through 1 and 2; robot 9
  // passes 2 before both and parks at 3.
  const std::vector<Itinerary> plan{
      itinerary(7, {{0, 0.0, 2.0}, {1, 4.0, 6.0}, {2, 8.0, kInfiniteTime}}),
      itinerary(8, {{5, 0.0, 4.0}, {1, 6.0, 8.0}, {4, 10.0, kInfiniteTime}}),
      itinerary(9, {{2, 0.0, 1.0}, {3, 3.0, kInfiniteTime}}),
  };
  const auto order = stationPassOrder(plan);
  ASSERT_EQ(order.size(), 3u);
  ASSERT_EQ(order[0].size(), 3u);
  EXPECT_FALSE(order[0][0].has_value());
  EXPECT_FALSE(order[0][1].has_value());
  ASSERT_TRUE(order[0][2].has_value());  // 7 enters 2 after 9 left it
  EXPECT_EQ(order[0][2]->itinerary, 2u);
  EXPECT_EQ(order[0][2]->visit, 0u);
  ASSERT_TRUE(order[1][1].has_value());  // 8 enters 1 after 7 left it
  EXPECT_EQ(order[1][1]->itinerary, 0u);
  EXPECT_EQ(order[1][1]->visit, 1u);
  EXPECT_FALSE(order[1][0].has_value());
  EXPECT_FALSE(order[1][2].has_value());
  EXPECT_FALSE(order[2][0].has_value());
  EXPECT_FALSE(order[2][1].has_value());
}

TEST(StationPassOrderTest, ARevisitFollowsWhoeverCameInBetween) {
  // Robot 1 passes 0, robot 2 passes 0, robot 1 comes back to 0: a chain,
  // each visit after the one just before it, not after the first.
  const std::vector<Itinerary> plan{
      itinerary(1, {{0, 0.0, 1.0}, {1, 2.0, 3.0}, {0, 9.0, kInfiniteTime}}),
      itinerary(2, {{1, 0.0, 1.5}, {0, 4.0, 5.0}, {2, 6.0, kInfiniteTime}}),
  };
  const auto order = stationPassOrder(plan);
  ASSERT_TRUE(order[1][1].has_value());
  EXPECT_EQ(order[1][1]->itinerary, 0u);
  EXPECT_EQ(order[1][1]->visit, 0u);
  ASSERT_TRUE(order[0][2].has_value());
  EXPECT_EQ(order[0][2]->itinerary, 1u);
  EXPECT_EQ(order[0][2]->visit, 1u);
  ASSERT_TRUE(order[0][1].has_value());  // 1 enters station 1 after 2 stood there
  EXPECT_EQ(order[0][1]->itinerary, 1u);
  EXPECT_EQ(order[0][1]->visit, 0u);
}

TEST(StationPassOrderTest, EqualEntryTimesAreOrderedByExitThenListOrder) {
  const std::vector<Itinerary> plan{
      itinerary(1, {{0, 2.0, 5.0}}),
      itinerary(2, {{0, 2.0, 3.0}}),
      itinerary(3, {{0, 2.0, 3.0}}),
  };
  const auto order = stationPassOrder(plan);
  EXPECT_FALSE(order[1][0].has_value());
  ASSERT_TRUE(order[2][0].has_value());
  EXPECT_EQ(order[2][0]->itinerary, 1u);
  ASSERT_TRUE(order[0][0].has_value());
  EXPECT_EQ(order[0][0]->itinerary, 2u);
}

TEST(StationPassOrderTest, EmptyItinerariesKeepTheirPlace) {
  const std::vector<Itinerary> plan{itinerary(1, {}), itinerary(2, {{3, 0.0, 1.0}}), itinerary(3, {{3, 1.0, 2.0}})};
  const auto order = stationPassOrder(plan);
  ASSERT_EQ(order.size(), 3u);
  EXPECT_TRUE(order[0].empty());
  ASSERT_TRUE(order[2][0].has_value());
  EXPECT_EQ(order[2][0]->itinerary, 1u);
  EXPECT_TRUE(stationPassOrder({}).empty());
}

}  // namespace
}  // namespace rail_planner::timing

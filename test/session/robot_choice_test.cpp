// Which robot drives a task, and the legs it drives: the nearest idle robot
// by the routing tables' travel time; a robot parked at the pickup drives
// the loaded leg at once, any other first drives to the pickup. Bad input
// changes nothing for any robot. Every plan goes through the validator.
#include "rail_planner/session/robot_choice.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "session/session_fixtures.hpp"

namespace rail_planner::session {
namespace {

using common::RobotId;
using common::StationIndex;
using common::Time;
using coordination::RobotStatus;
using coordination::test::gridMap;
using coordination::test::request;
using test::expectUnchanged;
using test::expectValid;
using test::state;
using test::workshop;

/// A straight line of n stations 5 m apart (index i at x = 5 i), plus two
/// stations joined to each other only (indices n, n + 1).
track::TrackMap lineWithIsland(int n) {
  track::TrackMap map;
  for (int i = 0; i < n; ++i) map.addStation({i + 1, track::StationKind::Junction, {5.0 * i, 0.0}, ""});
  for (int i = 0; i + 1 < n; ++i) map.addSegment(static_cast<StationIndex>(i), static_cast<StationIndex>(i + 1));
  map.addStation({100, track::StationKind::Junction, {0.0, 50.0}, ""});
  map.addStation({101, track::StationKind::Junction, {5.0, 50.0}, ""});
  map.addSegment(static_cast<StationIndex>(n), static_cast<StationIndex>(n + 1));
  return map;
}

TEST(RobotChoiceTest, NearestByTravelTimeTiesToTheSmallerIdAndSkipsTheUnreachable) {
  const auto map = lineWithIsland(9);
  const auto kinematics = coordination::test::demoKinematics();
  // Pickup 4: robot 7 at 1 (15 m), robot 3 at 8 (20 m), robot 1 on the island (no route).
  std::vector<IdleRobot> candidates{{1, 9}, {3, 8}, {7, 1}};
  auto choice = nearestRobot(map, kinematics, candidates, 4);
  ASSERT_TRUE(choice);
  EXPECT_EQ(choice->robot, 7);
  EXPECT_EQ(choice->from, 1u);
  EXPECT_GT(choice->travel_s, 0.0);
  // Robot 3 moved to 7 (15 m, as robot 7): the tie goes to the smaller id.
  candidates[1].station = 7;
  choice = nearestRobot(map, kinematics, candidates, 4);
  ASSERT_TRUE(choice);
  EXPECT_EQ(choice->robot, 3);
  // A robot at the pickup itself travels 0.
  candidates.push_back({9, 4});
  choice = nearestRobot(map, kinematics, candidates, 4);
  ASSERT_TRUE(choice);
  EXPECT_EQ(choice->robot, 9);
  EXPECT_EQ(choice->travel_s, 0.0);
  // Only the island robot: nobody can reach the pickup.
  EXPECT_FALSE(nearestRobot(map, kinematics, {{1, 9}}, 4));
  EXPECT_FALSE(nearestRobot(map, kinematics, {}, 4));
  EXPECT_THROW(nearestRobot(map, kinematics, candidates, 99), std::out_of_range);
}

/// A session on a 6 × 4 grid with three robots parked at their homes.
FleetSession parkedFleet() {
  FleetSession session(workshop(gridMap(6, 4)));
  const auto started = session.start({request(1, 1, 0, 0), request(2, 2, 5, 5), request(3, 3, 23, 23)});
  EXPECT_TRUE(started) << started.message;
  return session;
}

TEST(RobotChoiceTest, IdleRobotsAreThoseParkedAndArrived) {
  FleetSession session = parkedFleet();
  auto idle = idleRobots(session.coordinator(), 0.0);
  ASSERT_EQ(idle.size(), 3u);
  EXPECT_EQ(idle[0].robot, 1);
  EXPECT_EQ(idle[0].station, 0u);
  EXPECT_EQ(idle[2].station, 23u);
  ASSERT_TRUE(session.addRequest(request(2, 2, 5, 18), 1.0));
  idle = idleRobots(session.coordinator(), 2.0);
  ASSERT_EQ(idle.size(), 2u);
  EXPECT_EQ(idle[1].robot, 3);
  ASSERT_TRUE(session.robotFault(3, 3.0));
  idle = idleRobots(session.coordinator(), session.coordinator().itinerary(2).arrival);
  ASSERT_EQ(idle.size(), 2u);  // 1, and 2 now it has arrived; 3 is faulted
  EXPECT_EQ(idle[1].robot, 2);
  EXPECT_EQ(idle[1].station, 18u);
}

TEST(RobotChoiceTest, ARobotAtThePickupDrivesTheLoadedLegAtOnce) {
  FleetSession session = parkedFleet();
  DeliveryDispatcher dispatcher;
  const auto result = dispatcher.dispatch(session, {41, RobotId{2}, 5, 12, std::nullopt, 0.0}, 1.0);
  ASSERT_TRUE(result.session) << result.session.message;
  EXPECT_TRUE(result.loaded_leg);
  ASSERT_TRUE(result.robot);
  EXPECT_EQ(*result.robot, 2);
  EXPECT_EQ(session.coordinator().itinerary(2).goal(), 12u);
  EXPECT_EQ(session.coordinator().request(2).priority, 2);  // the robot's own
  EXPECT_FALSE(dispatcher.pending(2));
  expectValid(session, "after the task");
  const auto before = state(session);
  const auto busy = dispatcher.dispatch(session, {42, RobotId{2}, 12, 5, std::nullopt, 0.0}, 2.0);
  EXPECT_EQ(busy.session.status, SessionStatus::Rejected);
  EXPECT_NE(busy.session.message.find("task 42: robot 2 is still underway"), std::string::npos)
      << busy.session.message;
  expectUnchanged(session, before, "robot underway");
}

TEST(RobotChoiceTest, TheNearestRobotDrivesToThePickupThenTheLoadedLeg) {
  FleetSession session = parkedFleet();
  DeliveryDispatcher dispatcher;
  // Pickup 17 (x 5, y 2): robot 3 at 23 is 5 m away, robot 2 at 5 10 m, robot 1 at 0 35 m.
  const auto result = dispatcher.dispatch(session, {7, std::nullopt, 17, 12, 4, 0.0}, 1.0);
  ASSERT_TRUE(result.session) << result.session.message;
  ASSERT_TRUE(result.robot);
  EXPECT_EQ(*result.robot, 3);
  EXPECT_FALSE(result.loaded_leg);
  EXPECT_EQ(session.coordinator().itinerary(3).goal(), 17u);
  ASSERT_TRUE(dispatcher.pending(3));
  EXPECT_EQ(dispatcher.pending(3)->task, 7u);
  expectValid(session, "on the way to the pickup");

  // A second task without a robot goes to the nearest robot that carries none.
  const auto second = dispatcher.dispatch(session, {8, std::nullopt, 22, 1, std::nullopt, 0.0}, 1.0);
  ASSERT_TRUE(second.session) << second.session.message;
  ASSERT_TRUE(second.robot);
  EXPECT_EQ(*second.robot, 2);  // 3 is busy; 2 at 5 is 20 m from 22, 1 at 0 is 35 m

  // Before robot 3 arrives nothing starts; once it is parked at 17 the loaded leg does.
  const Time arrival = session.coordinator().itinerary(3).arrival;
  EXPECT_TRUE(dispatcher.advance(session, arrival - 0.5).empty());
  EXPECT_TRUE(dispatcher.pending(3));
  const auto started = dispatcher.advance(session, arrival + 0.5);
  ASSERT_EQ(started.size(), 1u);
  ASSERT_TRUE(started[0].session) << started[0].session.message;
  EXPECT_TRUE(started[0].loaded_leg);
  EXPECT_EQ(started[0].task, 7u);
  EXPECT_FALSE(dispatcher.pending(3));
  EXPECT_EQ(session.coordinator().itinerary(3).goal(), 12u);
  EXPECT_EQ(session.coordinator().request(3).priority, 4);  // the task's
  expectValid(session, "after the loaded leg started");
}

TEST(RobotChoiceTest, BadTasksAreRejectedAndChangeNothing) {
  FleetSession session = parkedFleet();
  DeliveryDispatcher dispatcher;
  ASSERT_TRUE(dispatcher.dispatch(session, {1, RobotId{1}, 6, 7, std::nullopt, 0.0}, 1.0).session);  // 1 busy now
  ASSERT_TRUE(session.robotFault(3, 2.0));
  const auto before = state(session);
  const std::vector<std::pair<Delivery, const char*>> bad{
      {{2, RobotId{9}, 1, 2, std::nullopt, 0.0}, "robot 9 is not in the fleet"},
      {{3, RobotId{3}, 1, 2, std::nullopt, 0.0}, "robot 3 is faulted"},
      {{4, RobotId{1}, 1, 2, std::nullopt, 0.0}, "robot 1 is carrying task 1"},
      {{5, RobotId{2}, 4, 4, std::nullopt, 0.0}, "pickup and drop-off are both station 5"},
      {{6, RobotId{2}, 4, 99, std::nullopt, 0.0}, "a station outside the map"},
      {{7, RobotId{2}, 4, 3, 0, 0.0}, "priority must be >= 1"},
  };
  for (const auto& [delivery, why] : bad) {
    const auto result = dispatcher.dispatch(session, delivery, 2.0);
    EXPECT_EQ(result.session.status, SessionStatus::Rejected) << why;
    EXPECT_NE(result.session.message.find(why), std::string::npos) << result.session.message;
    EXPECT_FALSE(result.robot);
    expectUnchanged(session, before, why);
  }
  // Robot 2 is the only idle one; give it a task, then no one is left.
  ASSERT_TRUE(dispatcher.dispatch(session, {8, std::nullopt, 4, 3, std::nullopt, 0.0}, 2.0).session);
  const auto after = state(session);
  const auto none = dispatcher.dispatch(session, {9, std::nullopt, 4, 3, std::nullopt, 0.0}, 2.0);
  EXPECT_EQ(none.session.status, SessionStatus::Rejected);
  EXPECT_NE(none.session.message.find("no idle robot can reach station 5"), std::string::npos)
      << none.session.message;
  expectUnchanged(session, after, "no idle robot");
  const auto carrying = dispatcher.dispatch(session, {10, RobotId{2}, 4, 3, std::nullopt, 0.0}, 2.0);
  EXPECT_NE(carrying.session.message.find("robot 2 is carrying task 8"), std::string::npos)
      << carrying.session.message;
  expectUnchanged(session, after, "robot carrying a task");
}

}  // namespace
}  // namespace rail_planner::session

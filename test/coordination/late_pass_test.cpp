// Coordinator::robotLate() when the re-plan changes how the late robot passes
// the station it is late at. "Leaves `where` d later" was reckoned for the
// pass its plan had there; a robot that stopped in a zone it meant to pass
// straight, re-routed to turn there instead, has the slower part of the turn
// still ahead: it leaves that much later again. (The simulator saw the robot's
// rear leave 4 s after its window on the demo workshop, a zone violation with
// the next robot there: faults 1200,60, 10 delays/h, seed 10, at 549 s.)
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::StationIndex;

/// 0 - 1 - 2 - 3 - 4 along x (ids 1-5, 5 m apart), spur 5 (id 6) at 2, spur 6 (id 7) at 3.
track::TrackMap lineWithTwoSpurs() {
  track::TrackMap map;
  for (int i = 0; i < 5; ++i) map.addStation({i + 1, track::StationKind::Junction, {i * 5.0, 0.0}, ""});
  map.addStation({6, track::StationKind::Workstation, {10.0, 5.0}, ""});
  map.addStation({7, track::StationKind::Workstation, {15.0, 5.0}, ""});
  for (StationIndex i = 0; i + 1 < 5; ++i) map.addSegment(i, i + 1);
  map.addSegment(2, 5);
  map.addSegment(3, 6);
  return map;
}

/// The visit index of the first visit of `station` in c's plan for `robot`.
std::size_t visitOf(const Coordinator& c, common::RobotId robot, StationIndex station) {
  const auto& visits = c.itinerary(robot).visits;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    if (visits[i].station == station) return i;
  }
  ADD_FAILURE() << "robot " << robot << " does not visit station index " << station;
  return 0;
}

// Robot 2 (P2) drives 0 → spur 6, straight through 2 and 3; robot 1 (P1)
// comes the other way from 4 to 0 at 25 s. Robot 2, half a second into its
// straight pass of 2, stops there for 10 s: the coordinator sends it into
// the spur at 2 to let robot 1 by (a turn at 2 where it went straight).
TEST(LatePassTest, ALateRobotRoutedToTurnWhereItWentStraightLeavesLaterByTheSlowerPass) {
  const auto map = lineWithTwoSpurs();
  const auto kinematics = test::demoKinematics();
  const timing::WindowModel model(kinematics);
  ASSERT_GT(model.turnPass(), model.straightPass());
  // The paper's rule alone: following the pass order would keep robot 2 on
  // its straight route and have robot 1 wait (FollowOrderTest covers that).
  CoordinatorOptions options;
  options.follow_pass_order_on_late = false;
  Coordinator c(map, kinematics, options);
  c.coordinate({test::request(2, 2, 0, 6, "a"), test::request(1, 1, 4, 0, "b", 25.0)});
  const std::size_t w = visitOf(c, 2, 2);
  const auto before = c.itinerary(2);
  ASSERT_EQ(timing::passKindAt(map, kinematics, before.route(), w), timing::PassKind::Straight);
  const common::Duration late = 10.0;
  const common::Time now = before.visits[w].t_in + 0.5;
  const auto result = c.robotLate(2, 2, late, now);
  EXPECT_TRUE(result.conflicts_after.empty());
  const auto report = validation::validate(map, kinematics, c.itineraries(), c.closures());
  ASSERT_TRUE(report.ok()) << report.summary();

  const auto after = c.itinerary(2);
  ASSERT_EQ(visitOf(c, 2, 2), w);
  // The re-plan turns into the spur at 2 (what this test is about).
  ASSERT_EQ(timing::passKindAt(map, kinematics, after.route(), w), timing::PassKind::Turn);
  // Planned to leave 2 at before.t_out + late going straight; turning, the
  // rest of its pass takes turnPass − straightPass longer.
  EXPECT_GE(after.visits[w].t_out + 1e-9,
            before.visits[w].t_out + late + model.turnPass() - model.straightPass());
}

// Late where the re-plan keeps the pass: nothing more than the delay.
TEST(LatePassTest, ALateRobotThatKeepsItsPassLeavesJustTheDelayLater) {
  const auto map = lineWithTwoSpurs();
  const auto kinematics = test::demoKinematics();
  Coordinator c(map, kinematics);
  c.coordinate({test::request(2, 2, 0, 6, "a"), test::request(1, 1, 4, 0, "b", 30.0)});
  const std::size_t w = visitOf(c, 2, 2);
  const auto before = c.itinerary(2);
  const common::Duration late = 10.0;
  c.robotLate(2, 2, late, before.visits[w].t_in + 0.5);
  const auto report = validation::validate(map, kinematics, c.itineraries(), c.closures());
  ASSERT_TRUE(report.ok()) << report.summary();
  const auto after = c.itinerary(2);
  ASSERT_EQ(visitOf(c, 2, 2), w);
  ASSERT_EQ(timing::passKindAt(map, kinematics, after.route(), w), timing::PassKind::Straight);
  EXPECT_NEAR(after.visits[w].t_out, before.visits[w].t_out + late, 1e-9);
}

}  // namespace
}  // namespace rail_planner::coordination

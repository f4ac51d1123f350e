// The adapters' structs <-> the session's types, without a master.
#include <gtest/gtest.h>

#include "adapters/adapter_fixtures.hpp"
#include "conversions.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "session_conversions.hpp"

namespace rail_planner_ros {
namespace {

namespace rp = rail_planner;
using rail_planner_adapters::test::smallWorkshop;

TEST(SessionConversionsTest, DeliveryCarriesEveryField) {
  DeliveryOrder order;
  order.task_id = 17;
  order.pickup = 0;
  order.dropoff = 3;
  order.robot = 8;
  order.priority = 4;
  order.release_time = 30.5;
  const auto delivery = toDelivery(order);
  EXPECT_EQ(delivery.task, 17u);
  EXPECT_EQ(delivery.pickup, 0u);
  EXPECT_EQ(delivery.dropoff, 3u);
  EXPECT_EQ(delivery.robot, std::optional<rp::common::RobotId>(8));
  EXPECT_EQ(delivery.priority, std::optional<int>(4));
  EXPECT_EQ(delivery.release, 30.5);
  order.robot.reset();
  order.priority.reset();
  EXPECT_FALSE(toDelivery(order).robot);
  EXPECT_FALSE(toDelivery(order).priority);
}

TEST(SessionConversionsTest, PositionsAtStationsAndOnSegmentsFromEitherEnd) {
  const auto map = smallWorkshop().track;
  rail_planner_adapters::RailPosition at;
  at.kind = rail_planner_adapters::RailPosition::Kind::AtStation;
  at.station = 2;
  const auto station = toSessionPosition(at, map);
  ASSERT_TRUE(station) << station.error();
  EXPECT_EQ(station->station, 2u);
  EXPECT_EQ(station->segment, rp::common::kNoSegment);

  // Segment 1 joins 20 (index 1) and 30 (index 2), 10 m: 3 m past 30 is 7 m from a = 20.
  rail_planner_adapters::RailPosition on;
  on.kind = rail_planner_adapters::RailPosition::Kind::OnSegment;
  on.segment = 1;
  on.from = 2;
  on.to = 1;
  on.offset_m = 3.0;
  const auto segment = toSessionPosition(on, map);
  ASSERT_TRUE(segment) << segment.error();
  EXPECT_EQ(segment->segment, 1u);
  EXPECT_NEAR(segment->offset_m, 7.0, 1e-12);
  on.from = 1;
  on.to = 2;
  EXPECT_NEAR(toSessionPosition(on, map)->offset_m, 3.0, 1e-12);

  on.from = 0;  // not an end of segment 1
  EXPECT_FALSE(toSessionPosition(on, map));
  on.segment = 9;
  EXPECT_FALSE(toSessionPosition(on, map));
  at.station = 9;
  EXPECT_FALSE(toSessionPosition(at, map));
  EXPECT_NE(toSessionPosition(rail_planner_adapters::RailPosition{}, map).error().find("not stated"),
            std::string::npos);
}

TEST(SessionConversionsTest, TheFleetParkedAtHomeAndItsReservations) {
  auto workshop = smallWorkshop();
  const auto requests = parkedAtHome(workshop, 5.0);
  ASSERT_TRUE(requests) << requests.error();
  ASSERT_EQ(requests->size(), 2u);
  EXPECT_EQ((*requests)[0].robot, 7);
  EXPECT_EQ((*requests)[0].start, 0u);
  EXPECT_EQ((*requests)[0].goal, 0u);
  EXPECT_EQ((*requests)[0].priority, 2);
  EXPECT_EQ((*requests)[1].start, 2u);
  EXPECT_EQ((*requests)[1].release_time, 5.0);

  workshop.kinematics.straight_speed_mps = 1.0;
  workshop.kinematics.turn_speed_mps = 0.5;
  workshop.kinematics.station_zone_m = 2.0;
  workshop.kinematics.robot_length_m = 1.0;
  rp::session::SessionOptions options;
  options.horizon_s = 40.0;
  rp::session::FleetSession session(workshop, options);
  ASSERT_TRUE(session.start(*requests));
  auto plan = reservedPlan(session, 8, 3);
  EXPECT_EQ(plan.plan_id, 3u);
  EXPECT_EQ(plan.itinerary.robot, 8);
  EXPECT_EQ(plan.itinerary.priority, 1);
  EXPECT_EQ(plan.status, rp::coordination::RobotStatus::Planned);
  EXPECT_EQ(plan.valid_until, session.horizonEnd());
  ASSERT_EQ(plan.itinerary.visits.size(), 1u);
  EXPECT_EQ(plan.itinerary.visits[0].t_out, rp::common::kInfiniteTime);
  EXPECT_THROW(reservedPlan(session, 99, 0), std::invalid_argument);

  // samePlan ignores plan_id and valid_until, not the visits nor the pass order.
  auto other = plan;
  other.plan_id = 9;
  other.valid_until = 1e3;
  EXPECT_TRUE(samePlan(plan, other));
  other.pass_after = {{7}};
  EXPECT_FALSE(samePlan(plan, other));
  other.pass_after.clear();
  other.itinerary.visits[0].t_in += 1e-9;
  EXPECT_FALSE(samePlan(plan, other));
  ASSERT_TRUE(session.robotFault(8, 6.0));
  EXPECT_FALSE(samePlan(plan, reservedPlan(session, 8, 3)));  // faulted: status and priority 0

  workshop.fleet[1].home = 99;
  EXPECT_NE(parkedAtHome(workshop, 0.0).error().find("robot 8: home 99 is not a station"), std::string::npos);
}

TEST(SessionConversionsTest, APoseOffTheRailIsTheFixAsItIs) {
  rp::uwb::SolverResult fix;
  fix.status = rp::uwb::SolverStatus::Success;
  fix.position_m = Eigen::Vector3d(1.5, -2.0, 0.75);
  fix.covariance = Eigen::Matrix3d::Identity() * 0.01;
  fix.covariance(0, 1) = fix.covariance(1, 0) = 0.002;
  const auto pose = poseOfFix(fix, 12.5, 1700000000.0, "uwb");
  ASSERT_TRUE(pose) << pose.error();
  EXPECT_EQ(pose->header.frame_id, "uwb");
  EXPECT_EQ(pose->header.stamp, ros::Time(1700000012, 500000000));
  EXPECT_EQ(pose->pose.pose.position.x, 1.5);
  EXPECT_EQ(pose->pose.pose.position.y, -2.0);
  EXPECT_EQ(pose->pose.pose.position.z, 0.75);
  EXPECT_EQ(pose->pose.covariance[1], 0.002);
  EXPECT_EQ(pose->pose.covariance[2 * 6 + 2], 0.01);
  fix.status = rp::uwb::SolverStatus::DegenerateGeometry;
  EXPECT_FALSE(poseOfFix(fix, 12.5, 1700000000.0, "uwb"));
}

}  // namespace
}  // namespace rail_planner_ros

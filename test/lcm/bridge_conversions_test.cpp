// The bridge's translations (no master, no sockets): the demo fleet's
// ReservedPaths become one reservation_t per robot with the same plans, robot
// states and TDOA cycles become the node's messages with the same content,
// and a bad message gives its reason without stopping the others.
#include "bridge_conversions.hpp"

#include <gtest/gtest.h>

#include "adapters/adapter_fixtures.hpp"
#include "conversions.hpp"
#include "lcm_conversions.hpp"
#include "rail_planner/sim/uwb_tag.hpp"

namespace rail_planner_lcm {
namespace {

namespace rp = rail_planner;

constexpr double kEpoch = 1700000000.25;

TEST(BridgeConversions, TheMessageEpochIsItsEarliestWholeSecond) {
  EXPECT_EQ(messageEpoch(1700000041.75), 1700000041.0);
  EXPECT_EQ(messageEpoch(-3.0), 0.0);
  EXPECT_EQ(messageEpoch(std::nan("")), 0.0);
}

TEST(BridgeConversions, ReservedPathsBecomeOneReservationPerRobot) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  auto fleet = rail_planner_adapters::test::demoFleet();
  rail_planner_adapters::setPassOrder(fleet.plans);  // as the node publishes them: carried to the robots
  std::size_t ordered = 0;
  for (const auto& plan : fleet.plans) ordered += plan.pass_after.empty() ? 0 : 1;
  ASSERT_GE(ordered, 3u);
  auto paths = rail_planner_ros::toRos(fleet.plans, workshop.track, kEpoch, ros::Time(kEpoch + 41.0), "map");
  ASSERT_TRUE(paths) << paths.error();
  auto msg = *paths;
  auto bad = msg.paths[0];
  bad.robot_id = 99;
  bad.visits[1].station = 77;  // no such station
  msg.paths.insert(msg.paths.begin() + 1, bad);

  const auto out = reservationsOf(msg, workshop.track);
  ASSERT_EQ(out.size(), fleet.plans.size() + 1);
  ASSERT_FALSE(out[1]);
  EXPECT_NE(out[1].error().find("77"), std::string::npos) << out[1].error();
  std::vector<rail_planner_adapters::ReservedPlan> plans;
  for (std::size_t i = 0, k = 0; i < out.size(); ++i) {
    if (i == 1) continue;
    ASSERT_TRUE(out[i]) << out[i].error();
    EXPECT_EQ(out[i]->utime, 1700000041250000);
    const auto back = fromLcm(*out[i], workshop.track, kEpoch);
    ASSERT_TRUE(back) << back.error();
    rail_planner_adapters::test::expectSamePlan(fleet.plans[k++], *back, 1e-6);
    plans.push_back(*back);
  }
  rp::validation::ValidatorOptions options;
  options.kinematic_tolerance = 2e-6;  // microsecond times
  const auto report = rp::validation::validate(workshop.track, workshop.kinematics,
                                               rail_planner_adapters::test::itinerariesOf(plans), fleet.closures,
                                               options);
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(BridgeConversions, StatesAndCyclesBecomeTheNodesMessages) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto& map = workshop.track;
  rail_planner_adapters::RobotReport report;
  report.robot = 2;
  report.condition = rail_planner_adapters::RobotCondition::Late;
  report.position.kind = rail_planner_adapters::RailPosition::Kind::OnSegment;
  report.position.from = map.indexOf(579);
  report.position.to = map.indexOf(580);
  report.position.segment = *map.findSegment(report.position.from, report.position.to);
  report.position.offset_m = 1.25;
  report.speed_mps = 0.5;
  report.delay_s = 3.5;
  report.time = 61.5;
  const auto state = toLcm(report, map, kEpoch).value();
  const auto status = robotStatusOf(state, map);
  ASSERT_TRUE(status) << status.error();
  auto back = rail_planner_ros::fromRos(*status, map, kEpoch).value();
  EXPECT_NEAR(back.time, report.time, 1e-6);
  back.time = report.time;
  EXPECT_EQ(back, report);

  auto unknown = state;
  unknown.segment_to = 77;
  const auto dropped = robotStatusOf(unknown, map);
  ASSERT_FALSE(dropped);
  EXPECT_NE(dropped.error().find("77"), std::string::npos) << dropped.error();

  const auto anchors = rp::sim::anchorsAroundTrack(map);
  rp::sim::UwbTag tag(anchors, 0.1, 0.3, 1);
  rail_planner_adapters::RobotTdoaCycle cycle;
  cycle.robot = 2;
  cycle.time = 61.5;
  cycle.measurement = tag.measure({12.0, 40.0});
  const auto cycle_msg = toLcm(cycle, anchors, kEpoch).value();
  const auto ros_cycle = tdoaCycleOf(cycle_msg, anchors, "map");
  ASSERT_TRUE(ros_cycle) << ros_cycle.error();
  EXPECT_EQ(ros_cycle->header.frame_id, "map");
  const auto cycle_back = rail_planner_ros::fromRos(*ros_cycle, anchors, kEpoch).value();
  EXPECT_EQ(cycle_back.robot, 2);
  EXPECT_NEAR(cycle_back.time, 61.5, 1e-6);
  EXPECT_EQ(cycle_back.measurement.range_diff_m, cycle.measurement.range_diff_m);
  EXPECT_EQ(cycle_back.measurement.covariance, cycle.measurement.covariance);

  auto foreign = cycle_msg;
  foreign.anchor_b[0] = 42;  // not in the table
  EXPECT_FALSE(tdoaCycleOf(foreign, anchors, "map"));
}

}  // namespace
}  // namespace rail_planner_lcm

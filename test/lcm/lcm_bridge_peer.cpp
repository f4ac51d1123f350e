// The other side of rail_planner_lcm_bridge, for bridge_round_trip.sh (inside
// test/netns_run.sh, with a real roscore and the bridge running): a ROS node
// and an LCM peer at once. It publishes the demo fleet's ReservedPaths (and a
// bad path) on ROS and expects one reservation_t per robot on LCM; it
// publishes robot states and TDOA cycles (and bad ones) on LCM and expects
// them on the node's ROS topics. The bad ones must never come through and
// must not stop the good ones.
//   lcm_bridge_peer URL [gtest flags]
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <ros/ros.h>

#include "adapters/adapter_fixtures.hpp"
#include "conversions.hpp"
#include "lcm_channels.hpp"
#include "lcm_conversions.hpp"
#include "node_constants.hpp"
#include "rail_planner/RobotStatus.h"
#include "rail_planner/TdoaCycle.h"
#include "rail_planner/sim/uwb_tag.hpp"

namespace rail_planner_lcm {
namespace {

namespace rp = rail_planner;

std::string g_url;
constexpr double kEpoch = 1700000000.25;

struct LcmSide {
  void onReservation(const lcm::ReceiveBuffer*, const std::string&, const reservation_t* msg) {
    reservations[msg->robot_id] = *msg;
  }
  std::map<rp::common::RobotId, reservation_t> reservations;
};

TEST(BridgeRoundTrip, EachDirectionIsForwardedAndBadMessagesAreDropped) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto& map = workshop.track;
  const auto fleet = rail_planner_adapters::test::demoFleet();
  const auto anchors = rp::sim::anchorsAroundTrack(map);  // the bridge's default table

  lcm::LCM lcm(g_url);
  ASSERT_TRUE(lcm.good());
  LcmSide lcm_side;
  lcm.subscribe(kReservationChannelPattern, &LcmSide::onReservation, &lcm_side);

  ros::NodeHandle node;
  std::vector<rail_planner::RobotStatus> statuses;
  std::vector<rail_planner::TdoaCycle> cycles;
  const auto status_sub = node.subscribe<rail_planner::RobotStatus>(
      rail_planner_ros::kRobotStatusTopic, 100,
      [&](const rail_planner::RobotStatus::ConstPtr& msg) { statuses.push_back(*msg); });
  const auto tdoa_sub = node.subscribe<rail_planner::TdoaCycle>(
      rail_planner_ros::kTdoaTopic, 100, [&](const rail_planner::TdoaCycle::ConstPtr& msg) { cycles.push_back(*msg); });
  const auto paths_pub = node.advertise<rail_planner::ReservedPaths>(rail_planner_ros::kReservedPathsTopic, 1, true);

  // ROS → LCM: the fleet and one path of robot 99 that names no station.
  auto paths = rail_planner_ros::toRos(fleet.plans, map, kEpoch, ros::Time(kEpoch + 41.0), "map").value();
  auto bad_path = paths.paths[0];
  bad_path.robot_id = 99;
  bad_path.visits[1].station = 77;
  paths.paths.push_back(bad_path);
  paths_pub.publish(paths);

  // LCM → ROS: robot 2's state and cycle, each after a bad one.
  rail_planner_adapters::RobotReport report;
  report.robot = 2;
  report.position.kind = rail_planner_adapters::RailPosition::Kind::AtStation;
  report.position.station = map.indexOf(580);
  report.time = 61.5;
  const auto state = toLcm(report, map, kEpoch).value();
  auto bad_state = state;
  bad_state.station = 77;
  rail_planner_adapters::RobotTdoaCycle cycle;
  cycle.robot = 2;
  cycle.time = 61.5;
  rp::sim::UwbTag tag(anchors, 0.1, 0.3, 5);
  cycle.measurement = tag.measure(map.station(map.indexOf(580)).position_m);
  const auto tdoa = toLcm(cycle, anchors, kEpoch).value();
  auto bad_tdoa = tdoa;
  bad_tdoa.anchor_a[0] = 42;

  const auto done = [&] {
    return lcm_side.reservations.size() >= fleet.plans.size() && !statuses.empty() && !cycles.empty();
  };
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(20.0);
  ros::WallTime next_send = ros::WallTime::now();
  while (!done() && ros::ok() && ros::WallTime::now() < end) {
    if (ros::WallTime::now() >= next_send) {  // again until the subscriptions are up
      lcm.publish(kRobotStateChannel, &bad_state);
      lcm.publish(kRobotStateChannel, &state);
      lcm.publish(kTdoaChannel, &bad_tdoa);
      lcm.publish(kTdoaChannel, &tdoa);
      next_send = ros::WallTime::now() + ros::WallDuration(0.2);
    }
    lcm.handleTimeout(10);
    ros::spinOnce();
  }
  ASSERT_TRUE(done()) << lcm_side.reservations.size() << " reservations, " << statuses.size() << " states, "
                      << cycles.size() << " cycles";

  // Every robot's own plan, the same as sent, conflict-free; nothing for robot 99.
  EXPECT_EQ(lcm_side.reservations.count(99), 0u);
  std::vector<rail_planner_adapters::ReservedPlan> plans;
  for (const auto& plan : fleet.plans) {
    ASSERT_EQ(lcm_side.reservations.count(plan.itinerary.robot), 1u) << plan.itinerary.robot;
    const auto back = fromLcm(lcm_side.reservations[plan.itinerary.robot], map, kEpoch);
    ASSERT_TRUE(back) << back.error();
    rail_planner_adapters::test::expectSamePlan(plan, *back, 1e-6);
    plans.push_back(*back);
  }
  rp::validation::ValidatorOptions options;
  options.kinematic_tolerance = 2e-6;
  const auto validation = rp::validation::validate(map, workshop.kinematics,
                                                   rail_planner_adapters::test::itinerariesOf(plans), fleet.closures,
                                                   options);
  EXPECT_TRUE(validation.ok()) << validation.summary();

  // Only the good state and cycle, with their content.
  for (const auto& status : statuses) {
    auto back = rail_planner_ros::fromRos(status, map, kEpoch);
    ASSERT_TRUE(back) << back.error();
    EXPECT_NEAR(back->time, 61.5, 1e-6);
    EXPECT_EQ(back->robot, 2);
    EXPECT_EQ(back->position, report.position);
  }
  for (const auto& msg : cycles) {
    const auto back = rail_planner_ros::fromRos(msg, anchors, kEpoch);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->measurement.range_diff_m, cycle.measurement.range_diff_m);
  }
}

}  // namespace
}  // namespace rail_planner_lcm

int main(int argc, char** argv) {
  ros::init(argc, argv, "lcm_bridge_peer", ros::init_options::AnonymousName);
  testing::InitGoogleTest(&argc, argv);
  if (argc < 2) {
    std::cerr << "usage: lcm_bridge_peer URL [gtest flags]\n";
    return 2;
  }
  rail_planner_lcm::g_url = argv[1];
  return RUN_ALL_TESTS();
}

// rostest: our messages through a real master and a real topic. The demo
// fleet's reservations go out on reserved_paths, through a relay in another
// process and language (relay_reserved_paths.py), and must come back byte for
// byte (but for the header's sequence number, which rospy sets), convert back to the same plans, and pass the validator.
#include <cstring>
#include <optional>

#include <gtest/gtest.h>

#include <rail_planner/ReservedPaths.h>
#include <ros/ros.h>
#include <ros/serialization.h>

#include "adapters/adapter_fixtures.hpp"
#include "conversions.hpp"
#include "node_constants.hpp"

namespace rail_planner_ros {
namespace {

namespace rp = rail_planner;

constexpr double kEpoch = 1700000000.25;
constexpr const char* kRelayedTopic = "reserved_paths_relayed";

/// Spins until `done()` or `seconds` of wall time have passed.
template <typename Done>
bool spinUntil(Done done, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (!done() && ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

TEST(TopicRoundTripTest, ReservedPathsComeBackThroughARelayUnchanged) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto fleet = rail_planner_adapters::test::demoFleet();
  const auto sent = toRos(fleet.plans, workshop.track, kEpoch, ros::Time(kEpoch + 41.0), "map");
  ASSERT_TRUE(sent) << sent.error();

  ros::NodeHandle node;
  std::optional<rail_planner::ReservedPaths> received;
  const ros::Subscriber subscriber = node.subscribe<rail_planner::ReservedPaths>(
      kRelayedTopic, 1, [&](const rail_planner::ReservedPaths::ConstPtr& msg) { received = *msg; });
  const ros::Publisher publisher = node.advertise<rail_planner::ReservedPaths>(kReservedPathsTopic, 1, true);
  ASSERT_TRUE(spinUntil([&] { return publisher.getNumSubscribers() > 0 && subscriber.getNumPublishers() > 0; }, 30.0))
      << "the relay did not connect";
  publisher.publish(*sent);
  ASSERT_TRUE(spinUntil([&] { return received.has_value(); }, 30.0)) << "nothing came back";

  // rospy numbers the headers it publishes; everything else must be untouched.
  received->header.seq = sent->header.seq;
  const auto a = ros::serialization::serializeMessage(*sent);
  const auto b = ros::serialization::serializeMessage(*received);
  ASSERT_EQ(a.num_bytes, b.num_bytes);
  EXPECT_EQ(0, std::memcmp(a.buf.get(), b.buf.get(), a.num_bytes));

  const auto plans = fromRos(*received, workshop.track, kEpoch);
  ASSERT_TRUE(plans) << plans.error();
  ASSERT_EQ(plans->size(), fleet.plans.size());
  for (std::size_t r = 0; r < plans->size(); ++r) {
    rail_planner_adapters::test::expectSamePlan(fleet.plans[r], (*plans)[r], 1e-9);
  }
  const auto report = rp::validation::validate(workshop.track, workshop.kinematics,
                                               rail_planner_adapters::test::itinerariesOf(*plans), fleet.closures);
  EXPECT_TRUE(report.ok()) << report.summary();
}

}  // namespace
}  // namespace rail_planner_ros

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "topic_round_trip_test");
  return RUN_ALL_TESTS();
}

// Real LCM in one process (memq://: no sockets): every type published on its
// channel and received intact, and a coordinated fleet's reservations sent
// per robot and read back by a robot-side subscriber.
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "adapters/adapter_fixtures.hpp"
#include "lcm_channels.hpp"
#include "lcm_conversions.hpp"
#include "lcm_samples.hpp"

namespace rail_planner_lcm {
namespace {

namespace rp = rail_planner;

constexpr double kEpoch = 1700000000.25;

/// Keeps what arrives, per channel, decoded by LCM.
template <typename Message>
class Inbox {
 public:
  void onMessage(const lcm::ReceiveBuffer*, const std::string& channel, const Message* msg) {
    received[channel].push_back(*msg);
  }
  std::map<std::string, std::vector<Message>> received;
};

/// Handles queued messages until none is left (memq delivers on handle()).
void drain(lcm::LCM& lcm) {
  while (lcm.handleTimeout(0) > 0) {
  }
}

TEST(MemqTest, EveryTypeArrivesIntact) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  Inbox<robot_state_t> states;
  Inbox<reservation_t> reservations;
  Inbox<tdoa_cycle_t> cycles;
  lcm.subscribe(kRobotStateChannel, &Inbox<robot_state_t>::onMessage, &states);
  lcm.subscribe(kReservationChannelPattern, &Inbox<reservation_t>::onMessage, &reservations);
  lcm.subscribe(kTdoaChannel, &Inbox<tdoa_cycle_t>::onMessage, &cycles);

  const auto state = test::sampleRobotState();
  const auto reservation = test::sampleReservation();
  const auto cycle = test::sampleTdoaCycle();
  ASSERT_EQ(lcm.publish(kRobotStateChannel, &state), 0);
  ASSERT_EQ(lcm.publish(reservationChannel(reservation.robot_id), &reservation), 0);
  ASSERT_EQ(lcm.publish(kTdoaChannel, &cycle), 0);
  drain(lcm);

  ASSERT_EQ(states.received[kRobotStateChannel].size(), 1u);
  EXPECT_EQ(test::encoded(states.received[kRobotStateChannel][0]), test::encoded(state));
  ASSERT_EQ(reservations.received["RAIL_PLANNER_RESERVATION_3"].size(), 1u);
  EXPECT_EQ(test::encoded(reservations.received["RAIL_PLANNER_RESERVATION_3"][0]), test::encoded(reservation));
  EXPECT_EQ(reservations.received["RAIL_PLANNER_RESERVATION_3"][0].visits[1].after_robots,
            (std::vector<std::int64_t>{5, -2}));
  ASSERT_EQ(cycles.received[kTdoaChannel].size(), 1u);
  EXPECT_EQ(test::dump(cycles.received[kTdoaChannel][0]), test::dump(cycle));
}

TEST(MemqTest, EachRobotReadsItsOwnReservation) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto fleet = rail_planner_adapters::test::demoFleet();
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  // Robot 2's side subscribes to its own channel only; the planner's monitor to all.
  Inbox<reservation_t> robot_2;
  Inbox<reservation_t> monitor;
  lcm.subscribe(reservationChannel(2), &Inbox<reservation_t>::onMessage, &robot_2);
  lcm.subscribe(kReservationChannelPattern, &Inbox<reservation_t>::onMessage, &monitor);
  for (const auto& plan : fleet.plans) {
    const auto msg = toLcm(plan, workshop.track, kEpoch, 1700000041000000);
    ASSERT_TRUE(msg) << msg.error();
    ASSERT_EQ(lcm.publish(reservationChannel(plan.itinerary.robot), &msg.value()), 0);
  }
  drain(lcm);

  ASSERT_EQ(robot_2.received.size(), 1u);
  ASSERT_EQ(robot_2.received[reservationChannel(2)].size(), 1u);
  const auto mine = fromLcm(robot_2.received[reservationChannel(2)][0], workshop.track, kEpoch);
  ASSERT_TRUE(mine) << mine.error();
  rail_planner_adapters::test::expectSamePlan(fleet.plans[1], *mine, 0.5e-6);

  ASSERT_EQ(monitor.received.size(), fleet.plans.size());
  std::vector<rail_planner_adapters::ReservedPlan> all;
  for (const auto& plan : fleet.plans) {
    const auto& inbox = monitor.received[reservationChannel(plan.itinerary.robot)];
    ASSERT_EQ(inbox.size(), 1u);
    auto back = fromLcm(inbox[0], workshop.track, kEpoch);
    ASSERT_TRUE(back) << back.error();
    all.push_back(std::move(back).value());
  }
  rp::validation::ValidatorOptions options;
  options.kinematic_tolerance = 2e-6;  // microsecond times (lcm_conversions_test)
  const auto report = rp::validation::validate(workshop.track, workshop.kinematics,
                                               rail_planner_adapters::test::itinerariesOf(all), fleet.closures, options);
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(MemqTest, RobotReportsAndCyclesConvertAfterTheTrip) {
  const auto map = rail_planner_adapters::test::smallWorkshop().track;
  const auto anchors = rail_planner_adapters::test::squareAnchors();
  rail_planner_adapters::RobotReport report;
  report.robot = 8;
  report.condition = rail_planner_adapters::RobotCondition::Fault;
  report.position.kind = rail_planner_adapters::RailPosition::Kind::AtStation;
  report.position.station = 2;
  report.time = 61.5;
  rail_planner_adapters::RobotTdoaCycle cycle;
  cycle.robot = 8;
  cycle.time = 61.5;
  cycle.measurement = rp::uwb::makeReferenceMeasurement(4, Eigen::Vector3d(1.0, 2.0, -0.5),
                                                        Eigen::Matrix3d::Identity() * 0.01 + Eigen::Matrix3d::Constant(0.01));

  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  Inbox<robot_state_t> states;
  Inbox<tdoa_cycle_t> cycles;
  lcm.subscribe(kRobotStateChannel, &Inbox<robot_state_t>::onMessage, &states);
  lcm.subscribe(kTdoaChannel, &Inbox<tdoa_cycle_t>::onMessage, &cycles);
  const auto state_msg = toLcm(report, map, kEpoch);
  const auto cycle_msg = toLcm(cycle, anchors, kEpoch);
  ASSERT_TRUE(state_msg) << state_msg.error();
  ASSERT_TRUE(cycle_msg) << cycle_msg.error();
  ASSERT_EQ(lcm.publish(kRobotStateChannel, &state_msg.value()), 0);
  ASSERT_EQ(lcm.publish(kTdoaChannel, &cycle_msg.value()), 0);
  drain(lcm);

  ASSERT_EQ(states.received[kRobotStateChannel].size(), 1u);
  EXPECT_EQ(fromLcm(states.received[kRobotStateChannel][0], map, kEpoch).value(), report);
  ASSERT_EQ(cycles.received[kTdoaChannel].size(), 1u);
  const auto back = fromLcm(cycles.received[kTdoaChannel][0], anchors, kEpoch);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(cycles.received[kTdoaChannel][0].num_covariance, 9);  // correlated: the full matrix
  rp::test::expectNear(back->measurement.covariance, cycle.measurement.covariance, 0.0);
  rp::test::expectNear(back->measurement.range_diff_m, cycle.measurement.range_diff_m, 0.0);
  EXPECT_DOUBLE_EQ(back->time, 61.5);
}

}  // namespace
}  // namespace rail_planner_lcm

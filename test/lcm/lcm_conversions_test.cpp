// The LCM types <-> the core's types, both directions (no sockets).
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "adapters/adapter_fixtures.hpp"
#include "lcm_conversions.hpp"
#include "lcm_samples.hpp"

namespace rail_planner_lcm {
namespace {

namespace rp = rail_planner;
using rail_planner_adapters::test::smallWorkshop;
using rail_planner_adapters::test::squareAnchors;

constexpr double kEpoch = 1700000000.25;
constexpr std::int64_t kEpochUtime = 1700000000250000;

TEST(LcmTimeTest, MicrosecondsSinceTheUnixEpoch) {
  EXPECT_EQ(toUtime(0.0, kEpoch).value(), kEpochUtime);
  EXPECT_EQ(toUtime(1.5000004, kEpoch).value(), kEpochUtime + 1500000);  // rounded to the microsecond
  EXPECT_DOUBLE_EQ(toPlanTime(kEpochUtime + 2500000, kEpoch), 2.5);
  EXPECT_DOUBLE_EQ(toPlanTime(kEpochUtime - 250000, kEpoch), -0.25);
  EXPECT_EQ(toUtime(rp::common::kInfiniteTime, kEpoch).value(), kNeverUtime);
  EXPECT_EQ(toPlanTime(kNeverUtime, kEpoch), rp::common::kInfiniteTime);
  EXPECT_EQ(toPlanTime(std::numeric_limits<std::int64_t>::min(), kEpoch), -rp::common::kInfiniteTime);
  EXPECT_NE(toUtime(std::nan(""), kEpoch).error().find("has no LCM utime"), std::string::npos);
  EXPECT_FALSE(toUtime(-rp::common::kInfiniteTime, kEpoch));
  EXPECT_FALSE(toUtime(1e13, kEpoch));
  EXPECT_THROW(toUtime(1.0, -5.0), std::invalid_argument);
  EXPECT_THROW(toPlanTime(0, std::nan("")), std::invalid_argument);
}

TEST(RobotStateConversionTest, BothDirections) {
  const auto map = smallWorkshop().track;
  robot_state_t msg;
  msg.utime = kEpochUtime + 99125000;
  msg.robot_id = 7;
  msg.status = robot_state_t::LATE;
  msg.location = robot_state_t::ON_SEGMENT;
  msg.station = 0;
  msg.segment_from = 20;
  msg.segment_to = 40;
  msg.offset_m = 11.5;
  msg.speed_mps = 0.75;
  msg.delay_s = 4.0;
  const auto report = fromLcm(msg, map, kEpoch);
  ASSERT_TRUE(report) << report.error();
  EXPECT_EQ(report->condition, rail_planner_adapters::RobotCondition::Late);
  EXPECT_EQ(report->position.segment, map.findSegment(1, 3).value());
  EXPECT_DOUBLE_EQ(report->time, 99.125);
  const auto back = toLcm(*report, map, kEpoch);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(test::encoded(*back), test::encoded(msg));

  msg.location = 5;
  EXPECT_EQ(fromLcm(msg, map, kEpoch).error().find("robot 7: location 5 is not a location code"), 0u);
  msg.location = robot_state_t::AT_STATION;
  msg.station = 12;
  EXPECT_EQ(fromLcm(msg, map, kEpoch).error(), "robot 7: station 12 is not a station of the track");
}

TEST(ReservationConversionTest, ACoordinatedFleetRoundTripsToTheMicrosecond) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto fleet = rail_planner_adapters::test::demoFleet();
  std::vector<rail_planner_adapters::ReservedPlan> back;
  for (const auto& plan : fleet.plans) {
    const auto msg = toLcm(plan, workshop.track, kEpoch, kEpochUtime + 41000000);
    ASSERT_TRUE(msg) << msg.error();
    EXPECT_EQ(msg->robot_id, plan.itinerary.robot);
    EXPECT_EQ(msg->num_visits, static_cast<std::int32_t>(plan.itinerary.visits.size()));
    EXPECT_EQ(msg->utime, kEpochUtime + 41000000);
    EXPECT_EQ(msg->valid_until_utime, kEpochUtime + 500000000);
    EXPECT_EQ(msg->visits.back().t_out_utime == station_visit_t::OPEN_ENDED,
              plan.itinerary.visits.back().t_out == rp::common::kInfiniteTime);
    auto again = fromLcm(*msg, workshop.track, kEpoch);
    ASSERT_TRUE(again) << again.error();
    rail_planner_adapters::test::expectSamePlan(plan, *again, 0.5e-6);
    back.push_back(std::move(again).value());
  }
  // Times travel rounded to the microsecond: the kinematic equalities hold to
  // within 1 µs, so the validator gets that much slack; overlaps are exact
  // (rounding keeps the order of times).
  rp::validation::ValidatorOptions options;
  options.kinematic_tolerance = 2e-6;
  const auto report = rp::validation::validate(workshop.track, workshop.kinematics,
                                               rail_planner_adapters::test::itinerariesOf(back), fleet.closures, options);
  EXPECT_TRUE(report.ok()) << report.summary();
}

// The fleet's messages carry the pass order: each visit names the robot that
// holds its station last before it (checked by brute force over the windows).
TEST(ReservationConversionTest, AFleetsReservationsCarryThePassOrder) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto fleet = rail_planner_adapters::test::demoFleet();
  for (const auto& plan : fleet.plans) ASSERT_TRUE(plan.pass_after.empty());
  const auto msgs = toLcm(fleet.plans, workshop.track, kEpoch, kEpochUtime + 41000000);
  ASSERT_EQ(msgs.size(), fleet.plans.size());
  int named = 0;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    ASSERT_TRUE(msgs[i]) << msgs[i].error();
    const auto& mine = fleet.plans[i].itinerary;
    ASSERT_EQ(msgs[i]->robot_id, mine.robot);
    for (std::size_t k = 0; k < mine.visits.size(); ++k) {
      const auto& visit = mine.visits[k];
      const auto& msg_visit = msgs[i]->visits[k];
      EXPECT_EQ(msg_visit.num_after, static_cast<std::int32_t>(msg_visit.after_robots.size()));
      // Who holds the station last before this visit, by t_in.
      std::optional<rp::common::RobotId> last;
      double last_t_in = -rp::common::kInfiniteTime;
      for (const auto& other : fleet.plans) {
        for (const auto& v : other.itinerary.visits) {
          if (v.station == visit.station && v.t_in < visit.t_in && v.t_in > last_t_in) {
            last = other.itinerary.robot;
            last_t_in = v.t_in;
          }
        }
      }
      if (last && *last != mine.robot) {
        EXPECT_EQ(msg_visit.after_robots, (std::vector<std::int64_t>{*last})) << "robot " << mine.robot << " visit " << k;
        ++named;
      } else {
        EXPECT_TRUE(msg_visit.after_robots.empty()) << "robot " << mine.robot << " visit " << k;
      }
    }
    // And back: the robot reads the same order.
    const auto back = fromLcm(*msgs[i], workshop.track, kEpoch);
    ASSERT_TRUE(back) << back.error();
    for (std::size_t k = 0; k < back->pass_after.size(); ++k) {
      EXPECT_EQ(back->pass_after[k], std::vector<rp::common::RobotId>(msgs[i]->visits[k].after_robots.begin(),
                                                                    msgs[i]->visits[k].after_robots.end()));
    }
  }
  EXPECT_GT(named, 5) << "the demo fleet shares stations: the order must name robots";
}

TEST(ReservationConversionTest, CountsMustMatchTheArrays) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  auto msg = toLcm(rail_planner_adapters::test::demoFleet().plans.front(), workshop.track, kEpoch, 0).value();
  auto bad = msg;
  bad.num_visits += 1;
  EXPECT_NE(fromLcm(bad, workshop.track, kEpoch).error().find("num_visits"), std::string::npos);
  bad = msg;
  bad.visits[0].num_after = 2;
  EXPECT_NE(fromLcm(bad, workshop.track, kEpoch).error().find("visit 0: num_after 2 but 0 robots"), std::string::npos);
  bad = msg;
  bad.plan_id = -1;
  EXPECT_NE(fromLcm(bad, workshop.track, kEpoch).error().find("plan_id -1 < 0"), std::string::npos);
  bad = msg;
  bad.visits[1].t_in_utime = kEpochUtime - 1000000;
  EXPECT_NE(fromLcm(bad, workshop.track, kEpoch).error().find("before"), std::string::npos);
}

TEST(TdoaCycleLcmConversionTest, BothDirections) {
  const auto anchors = squareAnchors();
  tdoa_cycle_t msg;
  msg.utime = kEpochUtime + 7250000;
  msg.robot_id = 4;
  msg.num_pairs = 3;
  msg.anchor_a = {101, 102, 103};
  msg.anchor_b = {102, 103, 104};
  msg.range_diff_m = {1.5, -0.25, 2.0};
  msg.num_covariance = 3;
  msg.covariance_m2 = {0.01, 0.02, 0.03};
  const auto cycle = fromLcm(msg, anchors, kEpoch);
  ASSERT_TRUE(cycle) << cycle.error();
  EXPECT_DOUBLE_EQ(cycle->time, 7.25);
  EXPECT_DOUBLE_EQ(cycle->measurement.covariance(2, 2), 0.03);
  EXPECT_EQ(cycle->measurement.pairs[2].b, 3);
  const auto back = toLcm(*cycle, anchors, kEpoch);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(test::encoded(*back), test::encoded(msg));

  auto bad = msg;
  bad.num_pairs = 2;
  EXPECT_NE(fromLcm(bad, anchors, kEpoch).error().find("disagree with the arrays"), std::string::npos);
  bad = msg;
  bad.anchor_a[1] = 103;
  EXPECT_NE(fromLcm(bad, anchors, kEpoch).error().find("pairs anchor 103 with itself"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner_lcm

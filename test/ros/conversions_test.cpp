// The ROS messages <-> the core's types, both directions, without a master.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include <ros/serialization.h>

#include "adapters/adapter_fixtures.hpp"
#include "conversions.hpp"
#include "rail_planner/localization/planned_route.hpp"
#include "rail_planner/uwb/cycle_locator.hpp"
#include "time_conversions.hpp"

namespace rail_planner_ros {
namespace {

namespace rp = rail_planner;
namespace wire = rail_planner_adapters::wire;
using rail_planner_adapters::test::smallWorkshop;
using rail_planner_adapters::test::squareAnchors;

constexpr double kEpoch = 1700000000.25;

ros::Time rosTime(double plan_time) { return toRosTime(plan_time, kEpoch).value(); }

// ------------------------------------------------------------ DeliveryTask --

TEST(DeliveryTaskConversionTest, BothDirections) {
  const auto workshop = smallWorkshop();
  rail_planner::DeliveryTask msg;
  msg.task_id = 17;
  msg.from_station = 10;
  msg.to_station = 40;
  msg.has_robot = true;
  msg.robot_id = 8;
  msg.priority = 4;
  msg.release_time = rosTime(30.5);
  const auto order = fromRos(msg, workshop, kEpoch, 2.0);
  ASSERT_TRUE(order) << order.error();
  EXPECT_EQ(order->pickup, 0u);
  EXPECT_EQ(order->dropoff, 3u);
  EXPECT_EQ(order->robot, 8);
  EXPECT_EQ(order->priority, 4);
  EXPECT_NEAR(order->release_time, 30.5, 1e-9);
  const auto back = toRos(*order, workshop.track, kEpoch);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(*back, msg);
}

TEST(DeliveryTaskConversionTest, DefaultsMeanAnyRobotNowAndItsPriority) {
  const auto workshop = smallWorkshop();
  rail_planner::DeliveryTask msg;  // what `rostopic pub` sends when only the stations are given
  msg.task_id = 3;
  msg.from_station = 30;
  msg.to_station = 10;
  const auto order = fromRos(msg, workshop, kEpoch, 12.0);
  ASSERT_TRUE(order) << order.error();
  EXPECT_FALSE(order->robot);
  EXPECT_FALSE(order->priority);
  EXPECT_DOUBLE_EQ(order->release_time, 12.0);
}

TEST(DeliveryTaskConversionTest, BadTasksAreErrors) {
  const auto workshop = smallWorkshop();
  rail_planner::DeliveryTask msg;
  msg.task_id = 5;
  msg.from_station = 10;
  msg.to_station = 77;
  EXPECT_EQ(fromRos(msg, workshop, kEpoch, 0.0).error(), "task 5: to_station 77 is not a station of the track");
  msg.to_station = 30;
  msg.release_time = ros::Time(1600000000, 0);  // long before the epoch
  EXPECT_NE(fromRos(msg, workshop, kEpoch, 0.0).error().find("before the plan epoch"), std::string::npos);
}

// --------------------------------------------------------------- TdoaCycle --

TEST(TdoaCycleConversionTest, BothDirections) {
  const auto anchors = squareAnchors();
  rail_planner::TdoaCycle msg;
  msg.header.stamp = rosTime(7.25);
  msg.header.frame_id = "uwb";
  msg.robot_id = 4;
  msg.anchor_a = {101, 102, 103};
  msg.anchor_b = {102, 103, 104};
  msg.range_diff_m = {1.5, -0.25, 2.0};
  msg.covariance_m2 = {0.02, -0.01, 0.0, -0.01, 0.02, -0.01, 0.0, -0.01, 0.02};
  const auto cycle = fromRos(msg, anchors, kEpoch);
  ASSERT_TRUE(cycle) << cycle.error();
  EXPECT_EQ(cycle->robot, 4);
  EXPECT_NEAR(cycle->time, 7.25, 1e-9);
  EXPECT_EQ(cycle->measurement.pairs[1].a, 1);
  EXPECT_EQ(cycle->measurement.pairs[1].b, 2);
  EXPECT_DOUBLE_EQ(cycle->measurement.covariance(1, 2), -0.01);
  const auto back = toRos(*cycle, anchors, kEpoch, "uwb");
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(*back, msg);

  msg.anchor_b[0] = 9;
  EXPECT_EQ(fromRos(msg, anchors, kEpoch).error().find("TDOA cycle of robot 4: pair 0 names anchor 9"), 0u);
}

/// The UTIL rows of one TDOA2 cycle as a message, the way a robot would send them.
TEST(TdoaCycleConversionTest, RealCyclesSolveAsTheCoreLocatesThem) {
  RAIL_PLANNER_REQUIRE_SHARED(anchors_path, "uwb/util_anchors_const1.csv");
  RAIL_PLANNER_REQUIRE_SHARED(tdoa_path, "uwb/util_const1-trial1-tdoa2_t30-60_tdoa.csv");
  const auto anchors = rp::uwb::loadAnchorsCsv(anchors_path);
  auto records = rp::uwb::loadTdoaCsv(tdoa_path);
  records.resize(400);  // about 1.2 s of flight
  rp::uwb::LocateOptions options;
  options.reject_outliers = false;
  options.track_last_fix = false;
  const auto fixes = rp::uwb::locateCycles(anchors, records, options);
  ASSERT_GT(fixes.size(), 30u);

  // Group as locateCycles does: every row within window_s of the cycle's first.
  std::size_t row = 0;
  std::size_t compared = 0;
  double squared_error = 0.0;
  for (const auto& fix : fixes) {
    rail_planner::TdoaCycle msg;
    msg.robot_id = 1;
    const double first_t = records[row].t_s;
    double sum_t = 0.0;
    for (; row < records.size() && records[row].t_s - first_t < options.window_s; ++row) {
      msg.anchor_a.push_back(records[row].id_a);
      msg.anchor_b.push_back(records[row].id_b);
      msg.range_diff_m.push_back(records[row].range_diff_m);
      msg.covariance_m2.push_back(options.sigma_pair_m * options.sigma_pair_m);
      sum_t += records[row].t_s;
    }
    msg.header.stamp = rosTime(sum_t / static_cast<double>(msg.range_diff_m.size()));
    const auto cycle = fromRos(msg, anchors, kEpoch);
    ASSERT_TRUE(cycle) << cycle.error();
    EXPECT_NEAR(cycle->time, fix.t_s, 1e-6);
    const auto solved = rp::uwb::solveTdoa(anchors.positions_m, cycle->measurement, options.solve);
    ASSERT_EQ(solved.status, fix.result.status);
    if (!solved) continue;
    rp::test::expectNear(solved.position_m, fix.result.position_m, 1e-12);
    rp::test::expectNear(solved.covariance, fix.result.covariance, 1e-12);
    ASSERT_TRUE(fix.truth_m);
    squared_error += (solved.position_m.head<2>() - fix.truth_m->head<2>()).squaredNorm();
    ++compared;
  }
  ASSERT_GT(compared, 30u);
  EXPECT_LT(std::sqrt(squared_error / static_cast<double>(compared)), 0.1);  // xy RMSE, metres
}

// ------------------------------------------------------------- RobotStatus --

TEST(RobotStatusConversionTest, BothDirections) {
  const auto map = smallWorkshop().track;
  rail_planner::RobotStatus msg;
  msg.robot_id = 7;
  msg.status = rail_planner::RobotStatus::LATE;
  msg.location = rail_planner::RobotStatus::ON_SEGMENT;
  msg.segment_from = 20;
  msg.segment_to = 40;
  msg.offset_m = 11.5;
  msg.speed_mps = 0.75;
  msg.delay_s = 4.0;
  msg.stamp = rosTime(99.125);
  const auto report = fromRos(msg, map, kEpoch);
  ASSERT_TRUE(report) << report.error();
  EXPECT_EQ(report->condition, rail_planner_adapters::RobotCondition::Late);
  EXPECT_EQ(report->position.from, 1u);
  EXPECT_EQ(report->position.to, 3u);
  EXPECT_NEAR(report->time, 99.125, 1e-9);
  const auto back = toRos(*report, map, kEpoch);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(*back, msg);

  msg.status = rail_planner::RobotStatus::FAULT;
  msg.location = rail_planner::RobotStatus::AT_STATION;
  msg.station = 30;
  msg.delay_s = 0.0;
  const auto fault = fromRos(msg, map, kEpoch);
  ASSERT_TRUE(fault) << fault.error();
  EXPECT_EQ(fault->position.kind, rail_planner_adapters::RailPosition::Kind::AtStation);
  EXPECT_EQ(fault->position.station, 2u);
  EXPECT_EQ(toRos(*fault, map, kEpoch).value().segment_from, 0);  // the unused fields stay 0

  msg.speed_mps = std::nan("");
  EXPECT_EQ(fromRos(msg, map, kEpoch).error(), "robot 7: speed_mps nan is not a finite speed >= 0");
  msg.speed_mps = 0.0;
  msg.stamp = ros::Time(1000, 0);
  EXPECT_NE(fromRos(msg, map, kEpoch).error().find("robot 7: stamp is"), std::string::npos);
}

// --------------------------------------------------------- ReservedPath(s) --

TEST(ReservedPathConversionTest, ACoordinatedFleetRoundTripsAndStaysConflictFree) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto fleet = rail_planner_adapters::test::demoFleet();
  const ros::Time issued = rosTime(41.0);
  const auto msg = toRos(fleet.plans, workshop.track, kEpoch, issued, "map");
  ASSERT_TRUE(msg) << msg.error();
  ASSERT_EQ(msg->paths.size(), fleet.plans.size());
  EXPECT_EQ(msg->header.stamp, issued);
  for (std::size_t r = 0; r < fleet.plans.size(); ++r) {
    const auto& plan = fleet.plans[r];
    const auto& path = msg->paths[r];
    EXPECT_EQ(path.robot_id, plan.itinerary.robot);
    EXPECT_EQ(path.header.frame_id, "map");
    EXPECT_EQ(path.status, rail_planner_adapters::statusCode(plan.status));
    EXPECT_EQ(path.plan_id, plan.plan_id);
    EXPECT_EQ(path.valid_until, rosTime(500.0));
    ASSERT_EQ(path.visits.size(), plan.itinerary.visits.size());
    EXPECT_EQ(path.visits.front().station, workshop.track.station(plan.itinerary.visits.front().station).id);
    const bool open_ended = plan.itinerary.visits.back().t_out == rp::common::kInfiniteTime;
    EXPECT_EQ(path.visits.back().open_ended, open_ended);
    EXPECT_EQ(path.visits.back().t_out == ros::TIME_MAX, open_ended);
    EXPECT_FALSE(path.visits.front().open_ended);
  }
  const auto back = fromRos(*msg, workshop.track, kEpoch);
  ASSERT_TRUE(back) << back.error();
  for (std::size_t r = 0; r < fleet.plans.size(); ++r) {
    rail_planner_adapters::test::expectSamePlan(fleet.plans[r], (*back)[r], 1e-9);
  }
  const auto report = rp::validation::validate(workshop.track, workshop.kinematics,
                                               rail_planner_adapters::test::itinerariesOf(*back), fleet.closures);
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(ReservedPathConversionTest, NoHorizonIsTheLargestRosTime) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  auto plan = rail_planner_adapters::test::demoFleet().plans.front();
  plan.valid_until = rp::common::kInfiniteTime;
  const auto msg = toRos(plan, workshop.track, kEpoch, ros::Time(), "map");
  ASSERT_TRUE(msg) << msg.error();
  EXPECT_EQ(msg->valid_until, ros::TIME_MAX);
  EXPECT_EQ(fromRos(*msg, workshop.track, kEpoch).value().valid_until, rp::common::kInfiniteTime);
}

TEST(ReservedPathConversionTest, OpenEndedMustAgreeWithTOut) {
  const auto map = smallWorkshop().track;
  rail_planner::ReservedPath msg;
  msg.robot_id = 7;
  msg.arrival = rosTime(12.0);
  msg.valid_until = ros::TIME_MAX;
  rail_planner::StationVisit visit;
  visit.station = 10;
  visit.t_in = rosTime(0.0);
  visit.t_out = rosTime(1.5);
  msg.visits.push_back(visit);
  visit.station = 20;
  visit.t_in = rosTime(9.5);
  visit.t_out = ros::TIME_MAX;
  visit.open_ended = true;
  msg.visits.push_back(visit);
  const auto plan = fromRos(msg, map, kEpoch);
  ASSERT_TRUE(plan) << plan.error();
  EXPECT_EQ(plan->itinerary.visits.back().t_out, rp::common::kInfiniteTime);

  msg.visits.back().open_ended = false;
  EXPECT_EQ(fromRos(msg, map, kEpoch).error(),
            "reservation of robot 7, visit 1: open_ended is false but t_out is the largest ROS time");
  msg.visits.back().open_ended = true;
  msg.visits.back().t_out = rosTime(20.0);
  EXPECT_EQ(fromRos(msg, map, kEpoch).error(),
            "reservation of robot 7, visit 1: open_ended is true but t_out is not the largest ROS time");
  msg.visits.back().open_ended = false;
  msg.visits.back().station = 40;  // 10 and 40 are not joined
  EXPECT_NE(fromRos(msg, map, kEpoch).error().find("no segment joins stations 10 and 40"), std::string::npos);
}

TEST(ReservedPathConversionTest, SerializesToTheSameBytesAfterARoundTrip) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto fleet = rail_planner_adapters::test::demoFleet();
  const auto msg = toRos(fleet.plans, workshop.track, kEpoch, rosTime(41.0), "map").value();
  const auto again = toRos(fromRos(msg, workshop.track, kEpoch).value(), workshop.track, kEpoch, rosTime(41.0), "map");
  ASSERT_TRUE(again) << again.error();
  const auto a = ros::serialization::serializeMessage(msg);
  const auto b = ros::serialization::serializeMessage(*again);
  ASSERT_EQ(a.num_bytes, b.num_bytes);
  EXPECT_EQ(0, std::memcmp(a.buf.get(), b.buf.get(), a.num_bytes));
}

// -------------------------------------------------------------------- pose --

TEST(PoseConversionTest, RailSnappedPositionWithTheSolversCovariance) {
  const auto map = smallWorkshop().track;
  // Planned 10 → 20 → 30 at 1 m/s from t = 0; the fix at t = 12 s lies 0.3 m off the rail.
  rp::localization::RailLocalizer localizer(
      map, rp::localization::PlannedRoute::fromStations(map, {0, 1, 2}, {0.0, 10.0, 20.0}));
  rp::uwb::SolverResult fix;
  fix.status = rp::uwb::SolverStatus::Success;
  fix.position_m = Eigen::Vector3d(12.0, 0.3, 1.0);
  fix.covariance.resize(3, 3);
  fix.covariance << 0.04, 0.01, 0.0, 0.01, 0.09, 0.0, 0.0, 0.0, 0.0;  // known height: z row and column 0
  const auto update = localizer.update(12.0, fix.position_m.head<2>(), fix.covariance.topLeftCorner<2, 2>());
  const auto msg = toRos(fix, update.estimate, kEpoch, "uwb");
  ASSERT_TRUE(msg) << msg.error();
  EXPECT_EQ(msg->header.frame_id, "uwb");
  EXPECT_EQ(msg->header.stamp, rosTime(12.0));
  EXPECT_NEAR(msg->pose.pose.position.x, update.estimate.position_m.x(), 1e-12);
  EXPECT_NEAR(msg->pose.pose.position.y, 0.0, 1e-12);  // on the rail
  EXPECT_DOUBLE_EQ(msg->pose.pose.position.z, 1.0);
  EXPECT_DOUBLE_EQ(msg->pose.pose.orientation.w, 1.0);
  const auto& c = msg->pose.covariance;
  EXPECT_DOUBLE_EQ(c[0], 0.04);
  EXPECT_DOUBLE_EQ(c[1], 0.01);
  EXPECT_DOUBLE_EQ(c[6], 0.01);
  EXPECT_DOUBLE_EQ(c[7], 0.09);
  EXPECT_DOUBLE_EQ(c[14], 0.0);
  for (const std::size_t k : {21u, 28u, 35u}) EXPECT_DOUBLE_EQ(c[k], kNotEstimatedVariance);
}

TEST(PoseConversionTest, TwoDimensionalFixesAndFailures) {
  rp::uwb::SolverResult fix;
  fix.status = rp::uwb::SolverStatus::Success;
  fix.position_m = Eigen::Vector2d(3.0, 4.0);
  fix.covariance = Eigen::Matrix2d::Identity() * 0.25;
  rp::localization::RailEstimate on_rail;
  on_rail.position_m = {3.0, 4.5};
  on_rail.time = 5.0;
  const auto msg = toRos(fix, on_rail, kEpoch, "uwb");
  ASSERT_TRUE(msg) << msg.error();
  EXPECT_DOUBLE_EQ(msg->pose.pose.position.y, 4.5);
  EXPECT_DOUBLE_EQ(msg->pose.pose.position.z, 0.0);
  EXPECT_DOUBLE_EQ(msg->pose.covariance[7], 0.25);
  EXPECT_DOUBLE_EQ(msg->pose.covariance[14], kNotEstimatedVariance);
  EXPECT_EQ(toRos(fix, on_rail, kEpoch, "").error(), "pose: empty frame id");
  fix.covariance(0, 0) = std::nan("");
  EXPECT_EQ(toRos(fix, on_rail, kEpoch, "uwb").error(), "pose: the fix is not finite");
  fix.status = rp::uwb::SolverStatus::DegenerateGeometry;
  EXPECT_EQ(toRos(fix, on_rail, kEpoch, "uwb").error(), "pose: the fix failed (degenerate_geometry)");
}

}  // namespace
}  // namespace rail_planner_ros

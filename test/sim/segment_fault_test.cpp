// Breakdowns between stations: the motion model stops at once where it is,
// the session is told that place (FleetSession::robotFault with a
// RailPosition on a segment), and after the repair the robot drives the plan
// the session makes from the station ahead. Every session plan goes through
// the validator.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>

#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/sim/motion_model.hpp"
#include "rail_planner/sim/simulator.hpp"
#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "sim/demo_day.hpp"
#include "session/session_fixtures.hpp"

namespace rail_planner::sim {
namespace {

using common::StationIndex;
using coordination::RobotStatus;
using coordination::test::gridMap;
using coordination::test::request;

// A line of six stations 5 m apart (0 .. 5), the demo kinematics of the
// session fixtures (v_s 1 m/s, L_n 2 m, L_a 1 m): robot 1 drives 0 → 5,
// its centre at 1 at 5 s and then 1 m/s on.
class SegmentFaultModelTest : public ::testing::Test {
 protected:
  SegmentFaultModelTest() : session(session::test::workshop(gridMap(6, 1))) {
    EXPECT_TRUE(session.start({request(1, 1, 0, 5)}));
    robot = std::make_unique<MotionModel>(session.map(), session.config().kinematics, 0, 0.0);
    EXPECT_FALSE(robot->setReservation(session.coordinator().itinerary(1), 0.0));
  }
  session::FleetSession session;
  std::unique_ptr<MotionModel> robot;
};

TEST_F(SegmentFaultModelTest, ItStopsAtOnceAndReportsTheSegmentItStandsOn) {
  robot->advanceTo(7.5);
  const MotionState driving = robot->state();
  ASSERT_EQ(driving.mode, MotionMode::Driving);
  ASSERT_EQ(driving.station, common::kNoStation);
  robot->fault(7.5);
  robot->advanceTo(40.0);
  const MotionState s = robot->state();
  EXPECT_EQ(s.mode, MotionMode::Faulted);
  EXPECT_EQ(s.speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(s.arc_length_m, driving.arc_length_m);  // no braking distance
  EXPECT_EQ(s.segment, *session.map().findSegment(1, 2));
  EXPECT_EQ(s.from, StationIndex{1});
  EXPECT_EQ(s.to, StationIndex{2});
  const session::RailPosition where = s.railPosition(session.map());
  EXPECT_EQ(where.station, common::kNoStation);
  EXPECT_EQ(where.segment, s.segment);
  EXPECT_EQ(where.toward, StationIndex{2});
  const track::Segment& segment = session.map().segment(s.segment);
  EXPECT_DOUBLE_EQ(where.offset_m, segment.a == 1 ? s.offset_m : segment.length_m - s.offset_m);
}

TEST_F(SegmentFaultModelTest, RepairedItDrivesThePlanFromTheStationAheadInItsWindows) {
  robot->advanceTo(7.5);
  robot->fault(7.5);
  const double stood_at = robot->state().arc_length_m;
  const auto fault = session.robotFault(1, 7.5, robot->state().railPosition(session.map()));
  ASSERT_TRUE(fault) << fault.message;
  session::test::expectValid(session, "faulted");
  // The session's plan while it is down ends behind it: the model cannot
  // take it from there (the simulator keeps the robot standing instead).
  EXPECT_TRUE(robot->setReservation(session.coordinator().itinerary(1), 7.5));
  const auto cleared = session.faultCleared(1, 30.0);
  ASSERT_TRUE(cleared) << cleared.message;
  ASSERT_EQ(session.coordinator().status(1), RobotStatus::Planned);
  session::test::expectValid(session, "cleared");
  const timing::Itinerary& plan = session.coordinator().itinerary(1);
  ASSERT_EQ(plan.visits.front().station, StationIndex{2});
  robot->repair(30.0);
  ASSERT_FALSE(robot->setReservation(plan, 30.0));
  EXPECT_FALSE(robot->state().on_route);  // short of 2, on the segment it stood on
  const track::Kinematics& k = session.config().kinematics;
  const double h = 0.5 * (k.station_zone_m + k.robot_length_m);
  EXPECT_DOUBLE_EQ(robot->state().arc_length_m, -(5.0 - (stood_at - 5.0)));
  for (int step = 301; step <= 800; ++step) {
    const double t = 0.1 * step;
    robot->advanceTo(t);
    const double s = robot->state().arc_length_m;
    // Its body enters the zone of each station of the plan only in its window.
    for (std::size_t i = 0; i < plan.visits.size(); ++i) {
      const double station_s = 5.0 * static_cast<double>(i);
      if (t < plan.visits[i].t_in - 1e-9) {
        EXPECT_LE(s, station_s - h + 1e-9) << "t " << t << ", visit " << i;
      }
    }
    EXPECT_NEAR(robot->lag(), 0.0, 1e-9) << t;
  }
  EXPECT_TRUE(robot->state().arrived);
  EXPECT_EQ(robot->state().station, StationIndex{5});
}

using test::demoDay;

// Robot 2 sets off home from depot 579 at 0 s; at 30.5 s it is 2.9 m into
// segment 147 (toward 585) on the single-lane aisle the depot's traffic
// uses: the session re-plans two other robots around it.
TEST(SimulatorSegmentFaultTest, ARobotBrokenDownOnASegmentIsRoutedAroundAndDrivesOnAfterTheRepair) {
  SimulatorOptions o;
  o.hours = 1.0;
  o.seed = 3;
  o.validate_plans = true;
  o.faults.scripted.push_back({2, 30.5, 90.0});
  std::ostringstream trace;
  o.trace = &trace;
  const SimResult r = Simulator(demoDay(), o).run();
  EXPECT_EQ(r.metrics.faults, 1u);
  EXPECT_EQ(r.metrics.faults_on_segments, 1u);
  EXPECT_EQ(r.metrics.repairs, 1u);
  EXPECT_EQ(r.metrics.safety_violations, 0u);
  for (const SafetyViolation& v : r.violations) ADD_FAILURE() << toString(v.kind) << " at " << v.first_seen;
  EXPECT_GT(r.metrics.plans_validated, 0u);
  EXPECT_EQ(r.metrics.invalid_plans, 0u);
  for (const std::string& p : r.invalid_plans) ADD_FAILURE() << p;
  EXPECT_EQ(r.metrics.refused_plans, 0u);
  EXPECT_EQ(r.metrics.rejected_calls, 0u);
  EXPECT_EQ(r.metrics.deliveries_done, 15u);
  EXPECT_EQ(r.metrics.deliveries_pending, 0u);
  EXPECT_EQ(r.metrics.deliveries_lost, 0u);
  // The fault names the segment; other robots' plans change at that instant;
  // robot 2 stands until the repair and then reaches the end of a leg.
  std::istringstream lines(trace.str());
  std::string line;
  bool fault = false;
  int others_replanned = 0;
  bool moved_while_down = false;
  bool arrived_after_repair = false;
  bool repaired = false;
  while (std::getline(lines, line)) {
    if (line.rfind("{\"t\":30.500,\"type\":\"fault\",\"robot\":2,", 0) == 0) {
      fault = true;
      EXPECT_NE(line.find("\"segment\":147,\"toward\":585,"), std::string::npos) << line;
    }
    if (line.rfind("{\"t\":30.500,\"type\":\"plan\",", 0) == 0 && line.find("\"robot\":2,") == std::string::npos) {
      ++others_replanned;
    }
    if (line.rfind("{\"t\":120.500,\"type\":\"repair\",\"robot\":2}", 0) == 0) repaired = true;
    if (fault && !repaired && line.find("\"type\":\"arrive\",\"robot\":2,") != std::string::npos) moved_while_down = true;
    if (repaired && line.find("\"type\":\"arrive\",\"robot\":2,") != std::string::npos) arrived_after_repair = true;
  }
  EXPECT_TRUE(fault);
  EXPECT_GE(others_replanned, 1) << "no other robot's route crossed the place robot 2 broke down";
  EXPECT_TRUE(repaired);
  EXPECT_FALSE(moved_while_down);
  EXPECT_TRUE(arrived_after_repair);
}

// Seed 18 of the demo day with faults and delays (as `rail_planner simulate
// ... --faults 1200,60 --delays 10 --seed 18`): robot 6 breaks down at
// 1,229 s in station 587's zone, 0.6 m past the station, leaving it. Repaired,
// its plan has its rear out of 587 at once: 0.87 s behind. The lag it
// announced went to the station after the first visit of 587 in its route's
// history (586, refused: not on its remaining route), so it drove on 0.87 s
// late unannounced and met robot 5 in station 1079's zone at 1,369 s. Now
// the station after its latest visit of 587 (588) takes the lag. The robots
// drive blind here (no pass order): keeping it, robot 5 holds at 579 at
// 25 s and the day takes another course, which no longer passes this case.
TEST(SimulatorSegmentFaultTest, ARobotRepairedInAZoneItWasLeavingAnnouncesItsLagAtTheStationAhead) {
  SimulatorOptions o;
  o.hours = 1.0;
  o.seed = 18;
  o.pass_order = false;
  o.validate_plans = true;
  test::withDemoFaults(o.faults);
  std::ostringstream trace;
  o.trace = &trace;
  const SimResult r = Simulator(demoDay(), o).run();
  EXPECT_GT(r.metrics.faults_on_segments, 0u);
  EXPECT_EQ(r.metrics.safety_violations, 0u);
  for (const SafetyViolation& v : r.violations) ADD_FAILURE() << toString(v.kind) << " at " << v.first_seen;
  EXPECT_EQ(r.metrics.invalid_plans, 0u);
  EXPECT_EQ(r.metrics.deliveries_lost, 0u);
  EXPECT_NE(trace.str().find("{\"t\":1229.277,\"type\":\"fault\",\"robot\":6,"), std::string::npos);
  EXPECT_EQ(trace.str().find("\"type\":\"lag_refused\",\"robot\":6,"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner::sim

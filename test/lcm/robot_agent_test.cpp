// The robot agent on real LCM in one process (memq://) with a test clock:
// it drives the reservation it is sent, reports where it is at its rate,
// publishes TDOA cycles, drops what it must drop, breaks down, is repaired
// and reports that it is late.
#include "robot_agent.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "adapters/adapter_fixtures.hpp"
#include "coordination/fixtures.hpp"
#include "lcm_channels.hpp"
#include "lcm_conversions.hpp"

namespace rail_planner_lcm {
namespace {

namespace rp = rail_planner;
using rail_planner_adapters::RobotCondition;
using rail_planner_adapters::RobotReport;

constexpr double kPlannerEpoch = 1990.0;  // the planner's plan time 0 (unix s)
constexpr double kStart = 2000.3;         // when the robot starts (its own epoch: 2000)

template <typename Message>
struct Inbox {
  void onMessage(const lcm::ReceiveBuffer*, const std::string&, const Message* msg) { received.push_back(*msg); }
  std::vector<Message> received;
};

void drain(lcm::LCM& lcm) {
  while (lcm.handleTimeout(0) > 0) {
  }
}

// Robot 7 at 10 of the small workshop (v_s 1 m/s, L_n 0.5 m, L_a 0.4 m),
// sent 10 → 20 leaving at plan time 15 (unix 2005): its centre drives the
// 10 m at 1 m/s and is at 20 from unix 2015 on.
class RobotAgentTest : public ::testing::Test {
 protected:
  RobotAgentTest() {
    lcm.subscribe(kRobotStateChannel, &Inbox<robot_state_t>::onMessage, &states);
    lcm.subscribe(kTdoaChannel, &Inbox<tdoa_cycle_t>::onMessage, &cycles);
    options.robot = 7;
    options.anchors = rp::sim::anchorsAroundTrack(workshop.track);
  }

  rail_planner_adapters::ReservedPlan plan(std::uint64_t plan_id, double departure) const {
    rail_planner_adapters::ReservedPlan p;
    p.itinerary = rp::coordination::test::timed(workshop.track, workshop.kinematics, 7, {0, 1}, departure);
    p.plan_id = plan_id;
    return p;
  }

  void send(const reservation_t& msg) {
    ASSERT_EQ(lcm.publish(reservationChannel(7), &msg), 0);
    drain(lcm);
  }
  void send(const rail_planner_adapters::ReservedPlan& p) {
    const auto msg = toLcm(p, workshop.track, kPlannerEpoch, 1999000000);
    ASSERT_TRUE(msg) << msg.error();
    send(*msg);
  }

  /// Runs the agent until `until` (unix s) in 50 ms steps.
  void runUntil(RobotAgent& agent, double until) {
    while (now < until - 1e-9) {
      now = kStart + 0.05 * ++steps;
      agent.step();
      drain(lcm);
    }
  }

  std::vector<RobotReport> reports() const {
    std::vector<RobotReport> out;
    for (const auto& msg : states.received) {
      const auto report = fromLcm(msg, workshop.track, kPlannerEpoch);
      EXPECT_TRUE(report) << report.error();
      if (report) out.push_back(*report);
    }
    return out;
  }

  rp::track::WorkshopConfig workshop = rail_planner_adapters::test::smallWorkshop();
  lcm::LCM lcm{"memq://"};
  Inbox<robot_state_t> states;
  Inbox<tdoa_cycle_t> cycles;
  RobotAgentOptions options;
  double now = kStart;
  int steps = 0;
  RobotAgent::Clock clock = [this] { return now; };
};

/// Where the plan has the centre at unix time t (metres past 10).
double planned(double unix_t) { return std::clamp(unix_t - 2005.0, 0.0, 10.0); }

/// Metres past 10 of a report of the small workshop's 10 — 20.
double along(const RobotReport& r) {
  if (r.position.kind == rail_planner_adapters::RailPosition::Kind::AtStation) {
    return r.position.station == 0 ? 0.0 : 10.0;
  }
  EXPECT_EQ(r.position.from, 0u);
  EXPECT_EQ(r.position.to, 1u);
  return r.position.offset_m;
}

TEST_F(RobotAgentTest, ItDrivesItsReservationAndReportsAtItsRate) {
  ASSERT_TRUE(lcm.good());
  options.motion.speed_noise = 0.0;
  RobotAgent agent(workshop, options, lcm, clock);
  send(plan(5, 15.0));
  EXPECT_EQ(agent.planId(), 5);
  runUntil(agent, 2020.0);

  const auto all = reports();
  // 10 per second for 19.7 s.
  EXPECT_NEAR(static_cast<double>(all.size()), 197.0, 2.0);
  for (const auto& r : all) {
    EXPECT_EQ(r.robot, 7);
    EXPECT_EQ(r.condition, RobotCondition::Ok);
    const double t = r.time + kPlannerEpoch;
    const double expected = planned(t);
    if (r.position.kind == rail_planner_adapters::RailPosition::Kind::AtStation) {
      // Its centre within half a zone (0.25 m) of the station.
      EXPECT_NEAR(along(r), expected, 0.25 + 1e-6) << t;
    } else {
      EXPECT_NEAR(along(r), expected, 1e-5) << t;
      EXPECT_NEAR(r.speed_mps, 1.0, 1e-6) << t;
    }
  }
  EXPECT_EQ(all.back().position.station, 1u);
  EXPECT_EQ(all.back().speed_mps, 0.0);

  // TDOA cycles at 2 Hz, on the anchors around the track, near the true range differences.
  EXPECT_NEAR(static_cast<double>(cycles.received.size()), 40.0, 2.0);
  for (const auto& msg : cycles.received) {
    const auto cycle = fromLcm(msg, options.anchors, kPlannerEpoch);
    ASSERT_TRUE(cycle) << cycle.error();
    EXPECT_EQ(cycle->robot, 7);
    EXPECT_EQ(cycle->measurement.size(), 7);
  }
}

TEST_F(RobotAgentTest, ItDropsWhatIsNotItsCurrentPlan) {
  RobotAgent agent(workshop, options, lcm, clock);
  send(plan(5, 15.0));
  send(plan(5, 15.0));  // the same plan again: nothing happens
  EXPECT_EQ(agent.reservationsTaken(), 1);
  EXPECT_EQ(agent.reservationsDropped(), 0);
  send(plan(4, 15.0));  // older
  EXPECT_EQ(agent.reservationsDropped(), 1);
  auto other = toLcm(plan(9, 15.0), workshop.track, kPlannerEpoch, 1999000000).value();
  other.robot_id = 8;  // someone else's, on our channel
  send(other);
  EXPECT_EQ(agent.reservationsDropped(), 2);
  auto unknown = toLcm(plan(9, 15.0), workshop.track, kPlannerEpoch, 1999000000).value();
  unknown.visits[1].station = 77;  // no such station
  send(unknown);
  EXPECT_EQ(agent.reservationsDropped(), 3);
  // A route from 30, where the robot is not: refused; it keeps plan 5.
  auto elsewhere = plan(10, 15.0);
  elsewhere.itinerary = rp::coordination::test::timed(workshop.track, workshop.kinematics, 7, {2, 1}, 15.0);
  send(elsewhere);
  EXPECT_EQ(agent.reservationsDropped(), 4);
  EXPECT_EQ(agent.planId(), 5);
  // A newer plan is taken: leaving 10 later, at plan time 20.
  send(plan(6, 20.0));
  EXPECT_EQ(agent.planId(), 6);
  runUntil(agent, 2012.0);
  EXPECT_NEAR(agent.state().arc_length_m, 2.0, 1e-9);
}

TEST_F(RobotAgentTest, ItBreaksDownIsRepairedAndReportsThatItIsLate) {
  options.motion.speed_noise = 0.0;
  options.motion.late_tolerance_s = 2.0;
  options.tdoa_rate_hz = 0.0;
  options.fault_at_s = 7.0;      // 7 s after the plan arrived (2000.3): at 2007.3, 2.3 m out
  options.repair_after_s = 4.0;  // repaired at 2011.3
  RobotAgent agent(workshop, options, lcm, clock);
  send(plan(5, 15.0));
  runUntil(agent, 2020.0);
  const auto all = reports();
  ASSERT_FALSE(all.empty());

  std::vector<RobotReport> events;
  for (const auto& r : all) {
    if (r.condition != RobotCondition::Ok) events.push_back(r);
  }
  ASSERT_EQ(events.size(), 3u);
  // Each at the first step (50 ms) from when it is due.
  EXPECT_EQ(events[0].condition, RobotCondition::Fault);
  const double fault_t = events[0].time + kPlannerEpoch;
  EXPECT_NEAR(fault_t, 2007.325, 0.026);
  EXPECT_NEAR(along(events[0]), planned(fault_t), 1e-5);
  EXPECT_EQ(events[1].condition, RobotCondition::Cleared);
  const double clear_t = events[1].time + kPlannerEpoch;
  EXPECT_NEAR(clear_t, fault_t + 4.025, 0.026);
  EXPECT_NEAR(along(events[1]), along(events[0]), 1e-9);  // it stood still
  // 4 s behind, less the half zone of slack (0.25 m at 1 m/s).
  EXPECT_EQ(events[2].condition, RobotCondition::Late);
  EXPECT_NEAR(events[2].delay_s, clear_t - fault_t - 0.25, 0.06);
  // Silent while broken down.
  for (const auto& r : all) {
    const double t = r.time + kPlannerEpoch;
    EXPECT_FALSE(t > fault_t + 1e-6 && t < clear_t - 1e-6) << t;
  }
  // It drives on 4 s behind and ends at 20.
  EXPECT_EQ(all.back().position.station, 1u);
  EXPECT_TRUE(agent.state().arrived);
}

TEST_F(RobotAgentTest, ItCanBreakDownSoLongAfterItSetsOff) {
  options.motion.speed_noise = 0.0;
  options.tdoa_rate_hz = 0.0;
  options.fault_after_departure_s = 2.5;  // it sets off at 2005 (plan 5): breaks down 2.5 m out
  RobotAgent agent(workshop, options, lcm, clock);
  rail_planner_adapters::ReservedPlan parked = plan(4, 15.0);
  parked.itinerary.visits = {{0, 0.0, rp::common::kInfiniteTime}};  // parked at home: it does not set off
  send(parked);
  runUntil(agent, 2003.0);
  send(plan(5, 15.0));
  runUntil(agent, 2012.0);
  std::vector<RobotReport> faults;
  for (const auto& r : reports()) {
    if (r.condition == RobotCondition::Fault) faults.push_back(r);
  }
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_NEAR(faults[0].time + kPlannerEpoch, 2007.5, 0.051);
  EXPECT_NEAR(along(faults[0]), 2.5, 0.051);
  EXPECT_EQ(faults[0].position.kind, rail_planner_adapters::RailPosition::Kind::OnSegment);
}

/// Robot 8 of the small workshop as the test sends it: it holds 20 from
/// plan time 0 and then drives to 40; robot 7's plan 5 (10 → 20) is to enter
/// 20 after it (after_robots {8} at 20).
class PassOrderTest : public RobotAgentTest {
 protected:
  PassOrderTest() {
    options.motion.speed_noise = 0.0;
    options.tdoa_rate_hz = 0.0;
    leader.itinerary = rp::coordination::test::timed(workshop.track, workshop.kinematics, 8, {1, 3}, 20.0);
    leader.itinerary.visits.front().t_in = 0.0;
    leader.plan_id = 3;
    follower = plan(5, 15.0);
    follower.pass_after = {{}, {8}};
  }

  /// Robot 8's state at unix time t: at 20, or `offset` m out towards 40.
  void leaderState(double t, std::optional<double> offset) {
    RobotReport report;
    report.robot = 8;
    report.time = t - kPlannerEpoch;
    if (offset) {
      report.position.kind = rail_planner_adapters::RailPosition::Kind::OnSegment;
      report.position.segment = *workshop.track.findSegment(1, 3);
      report.position.from = 1;
      report.position.to = 3;
      report.position.offset_m = *offset;
    } else {
      report.position.kind = rail_planner_adapters::RailPosition::Kind::AtStation;
      report.position.station = 1;
    }
    const auto msg = toLcm(report, workshop.track, kPlannerEpoch);
    ASSERT_TRUE(msg) << msg.error();
    ASSERT_EQ(lcm.publish(kRobotStateChannel, &*msg), 0);
  }

  /// Runs the agent until `until` in 50 ms steps, robot 8 reporting as `where` says (nothing: silent).
  template <typename Where>
  void runWithLeader(RobotAgent& agent, double until, Where where) {
    while (now < until - 1e-9) {
      now = kStart + 0.05 * ++steps;
      if (const auto w = where(now)) leaderState(now, *w);
      drain(lcm);
      agent.step();
      drain(lcm);
      arcs.emplace_back(now, agent.state().arc_length_m);
    }
  }

  rail_planner_adapters::ReservedPlan leader;
  rail_planner_adapters::ReservedPlan follower;
  std::vector<std::pair<double, double>> arcs;  ///< robot 7's centre, metres past 10, by unix time
};

// Its front would touch 20's zone at 2014.55 (centre h = 0.45 m before 20);
// robot 8, planned to leave 20 by 2010.5, is still there until 2018, and
// silent for a while in between: robot 7 stops at the zone's edge until 8
// is seen out of it, then drives on.
TEST_F(PassOrderTest, ItEntersAStationOnlyAfterThoseBeforeItThereHaveLeft) {
  const double leader_out = leader.itinerary.visits.front().t_out + kPlannerEpoch;
  ASSERT_LT(leader_out, 2014.0);
  RobotAgent agent(workshop, options, lcm, clock);
  const reservation_t leader_msg = toLcm(leader, workshop.track, kPlannerEpoch, 1999000000).value();
  ASSERT_EQ(lcm.publish(reservationChannel(8), &leader_msg), 0);
  send(follower);
  ASSERT_EQ(agent.planId(), 5);
  // At 20 (late), silent from 2012 to 2016 (stale), at 20 again, out at 2018.
  const auto where = [](double t) -> std::optional<std::optional<double>> {
    if (t >= 2012.0 && t < 2016.0) return std::nullopt;
    if (t < 2018.0) return std::optional<double>{};
    return std::optional<double>{1.0 + (t - 2018.0)};
  };
  runWithLeader(agent, 2013.0, where);
  ASSERT_EQ(lcm.publish(reservationChannel(8), &leader_msg), 0);  // republished: the agent listens by now
  runWithLeader(agent, 2015.0, where);
  EXPECT_EQ(agent.waitingBefore(), std::optional<std::size_t>(1));  // the stale state
  runWithLeader(agent, 2017.0, where);
  EXPECT_EQ(agent.waitingBefore(), std::optional<std::size_t>(1));  // 8 in the zone
  runWithLeader(agent, 2021.0, where);
  EXPECT_FALSE(agent.waitingBefore());
  EXPECT_EQ(agent.passOrderWaits(), 1);
  for (const auto& [t, s] : arcs) {
    if (t < 2018.0) {
      EXPECT_LE(s, 9.55 + 1e-9) << t;  // its front never in 20's zone while 8 may be there
    }
  }
  EXPECT_NEAR(arcs[static_cast<std::size_t>((2016.0 - kStart) / 0.05)].second, 9.55, 1e-6);
  EXPECT_TRUE(agent.state().arrived);  // on once 8 had left
  // Its states say where it waited: the centre 0.45 m before 20, on 10 — 20.
  bool waited_on_segment = false;
  for (const auto& r : reports()) {
    const double t = r.time + kPlannerEpoch;
    if (r.robot == 7 && t > 2015.0 && t < 2018.0) {
      EXPECT_NEAR(along(r), 9.55, 1e-6) << t;
      waited_on_segment = true;
    }
  }
  EXPECT_TRUE(waited_on_segment);
}

TEST_F(PassOrderTest, WithoutTheOrderItDrivesIntoTheZoneOfARobotStillThere) {
  options.follow_pass_order = false;
  RobotAgent agent(workshop, options, lcm, clock);
  const reservation_t leader_msg = toLcm(leader, workshop.track, kPlannerEpoch, 1999000000).value();
  ASSERT_EQ(lcm.publish(reservationChannel(8), &leader_msg), 0);
  send(follower);
  runWithLeader(agent, 2017.0, [](double) { return std::optional<std::optional<double>>{std::optional<double>{}}; });
  EXPECT_GT(agent.state().arc_length_m, 9.55);
  EXPECT_EQ(agent.passOrderWaits(), 0);
}

TEST_F(PassOrderTest, ARobotNeverHeardOfIsWaitedFor) {
  RobotAgent agent(workshop, options, lcm, clock);
  send(follower);
  runWithLeader(agent, 2017.0, [](double) { return std::optional<std::optional<double>>{}; });
  EXPECT_NEAR(agent.state().arc_length_m, 9.55, 1e-6);
  EXPECT_EQ(agent.waitingBefore(), std::optional<std::size_t>(1));
}

TEST_F(PassOrderTest, ItCanBeMadeLateAfterItSetsOff) {
  options.delay_after_departure_s = 2.0;  // it sets off at 2005: stopped at 2007, 2 m out, for 3 s
  options.delay_for_s = 3.0;
  RobotAgent agent(workshop, options, lcm, clock);
  send(plan(5, 15.0));
  runUntil(agent, 2009.0);
  EXPECT_NEAR(agent.state().arc_length_m, 2.0, 0.051);
  EXPECT_EQ(agent.state().mode, rp::sim::MotionMode::Delayed);
  runUntil(agent, 2012.0);
  EXPECT_NEAR(agent.state().arc_length_m, 4.0, 0.051);  // on again from 2010, 3 s behind
}

TEST_F(RobotAgentTest, BadOptionsAreRefused) {
  options.robot = 99;
  EXPECT_THROW(RobotAgent(workshop, options, lcm, clock), std::invalid_argument);
  options.robot = 7;
  options.state_rate_hz = 0.0;
  EXPECT_THROW(RobotAgent(workshop, options, lcm, clock), std::invalid_argument);
  options.state_rate_hz = 10.0;
  options.fault_at_s = -1.0;
  EXPECT_THROW(RobotAgent(workshop, options, lcm, clock), std::invalid_argument);
  options.fault_at_s = 1.0;
  options.fault_after_departure_s = 1.0;  // one or the other
  EXPECT_THROW(RobotAgent(workshop, options, lcm, clock), std::invalid_argument);
  options.fault_after_departure_s.reset();
  options.delay_after_departure_s = 1.0;  // a delay needs a duration
  EXPECT_THROW(RobotAgent(workshop, options, lcm, clock), std::invalid_argument);
  options.delay_for_s = 2.0;
  options.stale_after_s = 0.0;
  EXPECT_THROW(RobotAgent(workshop, options, lcm, clock), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner_lcm

// FleetSession: event order and bad input are status values that change
// nothing; the execution monitor turns reports into late events (or not);
// a call past its budget degrades to waits and holds. Every plan goes
// through the independent validator.
#include "rail_planner/session/fleet_session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "session/session_fixtures.hpp"

namespace rail_planner::session {
namespace {

using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using common::Time;
using coordination::RobotStatus;
using coordination::test::randomGrid;
using coordination::test::randomRequests;
using test::expectUnchanged;
using test::expectValid;
using test::state;
using test::workshop;

/// A Planned robot with a station still ahead before its goal, at or after `t`.
std::optional<std::pair<RobotId, std::size_t>> robotWithStationAhead(const FleetSession& s, Time t) {
  for (const RobotId id : s.coordinator().robots()) {
    if (s.coordinator().status(id) != RobotStatus::Planned) continue;
    const auto& visits = s.coordinator().itinerary(id).visits;
    for (std::size_t i = 1; i + 1 < visits.size(); ++i) {
      if (visits[i].t_in >= t) return std::make_pair(id, i);
    }
  }
  return std::nullopt;
}

TEST(FleetSessionTest, AnEventOlderThanTheLastIsOutOfOrderAndChangesNothing) {
  std::mt19937 rng(101);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  FleetSession session(workshop(map));
  ASSERT_TRUE(session.start(randomRequests(rng, map, 8)));
  const auto target = robotWithStationAhead(session, 0.0);
  ASSERT_TRUE(target);
  const Time t = session.coordinator().itinerary(target->first).visits[target->second].t_in;
  const SessionResult fault = session.robotFault(target->first, t);
  ASSERT_EQ(fault.status, SessionStatus::Ok) << fault.message;
  EXPECT_TRUE(fault.coordinated);
  EXPECT_EQ(session.now(), t);
  expectValid(session, "after the fault");

  const auto before = state(session);
  const auto other = robotWithStationAhead(session, t);
  ASSERT_TRUE(other);
  const StationIndex where = session.coordinator().itinerary(other->first).visits[other->second].station;
  const std::vector<std::pair<std::string, std::function<SessionResult()>>> older{
      {"fault", [&] { return session.robotFault(other->first, t - 1.0); }},
      {"late", [&] { return session.robotLate(other->first, where, 5.0, t - 0.5); }},
      {"clear", [&] { return session.faultCleared(target->first, t - 1e-6); }},
      {"request", [&] {
         planning::Request q = coordination::test::request(500, 3, 0, 1);
         return session.addRequest(q, t - 10.0);
       }},
      {"remove", [&] { return session.removeRobot(other->first, 0.0); }},
      {"tick", [&] { return session.tick(t - 1.0); }},
      {"position", [&] { return session.reportPosition(other->first, RailPosition::atStation(where), t - 2.0); }},
      {"fix", [&] {
         return session.reportFix(other->first, t - 2.0, map.station(where).position_m,
                                  Eigen::Matrix2d::Identity() * 0.01);
       }},
  };
  for (const auto& [what, call] : older) {
    const SessionResult r = call();
    EXPECT_EQ(r.status, SessionStatus::OutOfOrder) << what << ": " << r.message;
    EXPECT_FALSE(r.applied()) << what;
    EXPECT_FALSE(r.coordinated) << what;
    EXPECT_NE(r.message.find("before the last event"), std::string::npos) << what << ": " << r.message;
    expectUnchanged(session, before, what);
  }
  // The same time as the last event is in order.
  EXPECT_EQ(session.faultCleared(target->first, t).status, SessionStatus::Ok);
  expectValid(session, "after the clear");
}

TEST(FleetSessionTest, EveryKindOfBadInputIsRejectedAndChangesNothing) {
  std::mt19937 rng(103);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  FleetSession session(workshop(map));
  ASSERT_TRUE(session.start(randomRequests(rng, map, 8)));
  const auto faulty = robotWithStationAhead(session, 0.0);
  ASSERT_TRUE(faulty);
  const RobotId a = faulty->first;
  const Time t = session.coordinator().itinerary(a).visits[faulty->second].t_in;
  ASSERT_TRUE(session.robotFault(a, t));
  const auto live = robotWithStationAhead(session, t);
  ASSERT_TRUE(live);
  const RobotId b = live->first;
  const auto& b_plan = session.coordinator().itinerary(b);
  const StationIndex where = b_plan.visits[live->second].station;
  const auto b_route = b_plan.route();
  StationIndex off_route = 0;
  while (std::find(b_route.begin(), b_route.end(), off_route) != b_route.end()) ++off_route;
  const common::SegmentIndex on_route_segment = *map.findSegment(b_route[0], b_route[1]);
  // A station a robot is parked at for good (its goal), and a parked robot.
  RobotId parked = 0;
  StationIndex parked_at = 0;
  for (const RobotId id : session.coordinator().robots()) {
    if (id != a && id != b && session.coordinator().status(id) == RobotStatus::Planned) {
      parked = id;
      parked_at = session.coordinator().itinerary(id).goal();
      break;
    }
  }
  ASSERT_NE(parked, 0);
  const Time later = t + 1.0;
  const double nan = std::nan("");
  const auto request = [](RobotId id, int priority, StationIndex start, StationIndex goal, Time release) {
    planning::Request q = coordination::test::request(id, priority, start, goal);
    q.release_time = release;
    return q;
  };
  const Eigen::Matrix2d spd = Eigen::Matrix2d::Identity() * 0.01;
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  Eigen::Matrix2d asymmetric;
  asymmetric << 1.0, 0.5, 0.0, 1.0;
  const common::Point2 somewhere = map.station(where).position_m;

  const auto before = state(session);
  const std::vector<std::pair<std::string, std::function<SessionResult()>>> bad{
      {"late: unknown robot", [&] { return session.robotLate(999, where, 5.0, later); }},
      {"late: unknown station", [&] { return session.robotLate(b, 99999, 5.0, later); }},
      {"late: faulted robot", [&] { return session.robotLate(a, where, 5.0, later); }},
      {"late: NaN delay", [&] { return session.robotLate(b, where, nan, later); }},
      {"late: zero delay", [&] { return session.robotLate(b, where, 0.0, later); }},
      {"late: negative delay", [&] { return session.robotLate(b, where, -3.0, later); }},
      {"late: infinite delay", [&] { return session.robotLate(b, where, kInfiniteTime, later); }},
      {"late: station off its route", [&] { return session.robotLate(b, off_route, 5.0); }},
      {"late: station off its route, now given", [&] { return session.robotLate(b, off_route, 5.0, later); }},
      {"late: NaN time", [&] { return session.robotLate(b, where, 5.0, nan); }},
      {"late: not there at that time", [&] { return session.robotLate(b, where, 5.0, later + 1e5); }},
      {"fault: unknown robot", [&] { return session.robotFault(999, later); }},
      {"fault: already faulted", [&] { return session.robotFault(a, later); }},
      {"fault: NaN time", [&] { return session.robotFault(b, nan); }},
      {"fault: infinite time", [&] { return session.robotFault(b, kInfiniteTime); }},
      {"clear: unknown robot", [&] { return session.faultCleared(999, later); }},
      {"clear: not faulted", [&] { return session.faultCleared(b, later); }},
      {"request: unknown start", [&] { return session.addRequest(request(500, 2, 99999, 0, later), later); }},
      {"request: unknown goal", [&] { return session.addRequest(request(500, 2, off_route, 99999, later), later); }},
      {"request: priority 0", [&] { return session.addRequest(request(500, 0, off_route, 0, later), later); }},
      {"request: NaN release", [&] { return session.addRequest(request(500, 2, off_route, 0, nan), later); }},
      {"request: NaN time", [&] { return session.addRequest(request(500, 2, off_route, 0, later), nan); }},
      {"request: start taken", [&] { return session.addRequest(request(500, 2, parked_at, 0, 1e5), 1e5); }},
      {"request: robot underway", [&] { return session.addRequest(request(b, 2, b_plan.goal(), 0, later), later); }},
      {"request: not parked there", [&] {
         const StationIndex elsewhere = static_cast<StationIndex>((parked_at + 1) % map.stationCount());
         return session.addRequest(request(parked, 2, elsewhere, 0, 1e5), 1e5);
       }},
      {"remove: unknown robot", [&] { return session.removeRobot(999, later); }},
      {"tick: NaN", [&] { return session.tick(nan); }},
      {"position: unknown robot", [&] { return session.reportPosition(999, RailPosition::atStation(where), later); }},
      {"position: unknown station", [&] { return session.reportPosition(b, RailPosition::atStation(99999), later); }},
      {"position: unknown segment", [&] { return session.reportPosition(b, RailPosition::onSegment(99999, 0.0), later); }},
      {"position: neither", [&] { return session.reportPosition(b, RailPosition{}, later); }},
      {"position: both", [&] {
         RailPosition p = RailPosition::atStation(where);
         p.segment = on_route_segment;
         return session.reportPosition(b, p, later);
       }},
      {"position: off its route", [&] { return session.reportPosition(b, RailPosition::atStation(off_route), later); }},
      {"position: offset off the segment",
       [&] { return session.reportPosition(b, RailPosition::onSegment(on_route_segment, 1e3), later); }},
      {"position: NaN offset",
       [&] { return session.reportPosition(b, RailPosition::onSegment(on_route_segment, nan), later); }},
      {"position: NaN time", [&] { return session.reportPosition(b, RailPosition::atStation(where), nan); }},
      {"fix: unknown robot", [&] { return session.reportFix(999, later, somewhere, spd); }},
      {"fix: NaN position", [&] { return session.reportFix(b, later, common::Point2(nan, 0.0), spd); }},
      {"fix: NaN time", [&] { return session.reportFix(b, nan, somewhere, spd); }},
      {"fix: indefinite covariance", [&] { return session.reportFix(b, later, somewhere, indefinite); }},
      {"fix: asymmetric covariance", [&] { return session.reportFix(b, later, somewhere, asymmetric); }},
  };
  for (const auto& [what, call] : bad) {
    const SessionResult r = call();
    EXPECT_EQ(r.status, SessionStatus::Rejected) << what << ": " << toString(r.status) << " " << r.message;
    EXPECT_FALSE(r.coordinated) << what;
    EXPECT_FALSE(r.message.empty()) << what;
    expectUnchanged(session, before, what);
    if (::testing::Test::HasFatalFailure()) return;
  }
  // A fleet that cannot be coordinated leaves the current one as it is.
  auto twice = randomRequests(rng, map, 3);
  twice[1].robot = twice[0].robot;
  EXPECT_EQ(session.start(twice).status, SessionStatus::Rejected);
  auto shared_start = randomRequests(rng, map, 3);
  shared_start[2].start = shared_start[0].start;
  EXPECT_EQ(session.start(shared_start).status, SessionStatus::Rejected);
  auto outside = randomRequests(rng, map, 3);
  outside[1].goal = 99999;
  EXPECT_EQ(session.start(outside).status, SessionStatus::Rejected);
  auto unprioritised = randomRequests(rng, map, 3);
  unprioritised[0].priority = 0;
  EXPECT_EQ(session.start(unprioritised).status, SessionStatus::Rejected);
  expectUnchanged(session, before, "start");
  // The good inputs still go through.
  EXPECT_TRUE(session.robotLate(b, where, 5.0)) << "late";
  expectValid(session, "after the late event");
}

TEST(FleetSessionTest, ARequestBetweenUnjoinedPartsOfTheTrackIsRejected) {
  track::TrackMap map = coordination::test::gridMap(3, 1);
  map.addStation({100, track::StationKind::Junction, {50.0, 50.0}, ""});
  map.addStation({101, track::StationKind::Junction, {55.0, 50.0}, ""});
  map.addSegment(3, 4);
  FleetSession session(workshop(map));
  ASSERT_TRUE(session.start({coordination::test::request(1, 1, 0, 2)}));
  const auto before = state(session);
  const auto r = session.addRequest(coordination::test::request(2, 2, 3, 0), 0.0);
  EXPECT_EQ(r.status, SessionStatus::Rejected);
  EXPECT_NE(r.message.find("no route"), std::string::npos) << r.message;
  expectUnchanged(session, before, "no route");
  EXPECT_TRUE(session.addRequest(coordination::test::request(2, 2, 3, 4), 0.0));
  expectValid(session, "joined");
}

TEST(FleetSessionTest, TheMonitorTurnsLateReportsIntoLateEventsAndLeavesTheRestAlone) {
  std::mt19937 rng(107);
  int late_events = 0;
  int on_plan = 0;
  int ahead = 0;
  int corrections = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const auto map = randomGrid(rng, 9, 7, 0.15);
    FleetSession session(workshop(map));
    ASSERT_TRUE(session.start(randomRequests(rng, map, 8)));
    const std::string where = "trial " + std::to_string(trial);
    const auto target = robotWithStationAhead(session, 0.0);
    if (!target) continue;
    const auto [id, i] = *target;
    const timing::Itinerary plan = session.coordinator().itinerary(id);
    const StationIndex station = plan.visits[i].station;
    const auto route = *session.plannedRoute(id);
    const double s_i = test::arcLengths(map, plan)[i];
    const Time leaves = route.plannedTimesAt(s_i).second;  // its centre leaves the station
    const double tol = session.options().late_tolerance_s;

    // Within the tolerance: nothing.
    auto before = state(session);
    const auto fine = session.reportPosition(id, RailPosition::atStation(station), leaves + 0.5 * tol);
    ASSERT_EQ(fine.status, SessionStatus::Ok) << where << ": " << fine.message;
    ASSERT_TRUE(fine.check);
    EXPECT_EQ(fine.check->progress, Progress::OnPlan) << where;
    EXPECT_FALSE(fine.coordinated) << where;
    expectUnchanged(session, before, where + " within tolerance");
    ++on_plan;

    // Ahead: at the next station before the plan has it leave this one.
    if (i + 1 < plan.visits.size()) {
      const auto early = session.reportPosition(id, RailPosition::atStation(plan.visits[i + 1].station),
                                                route.plannedTimesAt(s_i).first - tol);
      ASSERT_EQ(early.status, SessionStatus::Ok) << where << ": " << early.message;
      ASSERT_TRUE(early.check);
      if (early.check->progress == Progress::Ahead) {
        ++ahead;
        EXPECT_LT(early.check->delay_s, -tol) << where;
      }
      EXPECT_FALSE(early.coordinated) << where;
      expectUnchanged(session, before, where + " ahead");
    }

    // Behind by more than the tolerance: a late event, a re-coordinated fleet.
    const double delay = tol + 3.0;
    const auto snapshot = coordination::test::snapshot(session.coordinator());
    const auto late = session.reportPosition(id, RailPosition::atStation(station), leaves + delay);
    ASSERT_EQ(late.status, SessionStatus::Ok) << where << ": " << late.message;
    ASSERT_TRUE(late.check);
    EXPECT_EQ(late.check->progress, Progress::Late) << where;
    // Behind the last time the plan has it within half a zone past the station.
    const double zone = 0.5 * session.config().kinematics.station_zone_m;
    const double behind = leaves + delay - route.plannedTimesAt(s_i + zone).second;
    EXPECT_NEAR(late.check->delay_s, behind, 1e-9) << where;
    ASSERT_TRUE(late.late) << where;
    ASSERT_TRUE(late.coordinated) << where;
    EXPECT_TRUE(late.late->exact) << where;
    EXPECT_EQ(late.late->where, station) << where;
    EXPECT_TRUE(late.event.conflicts_after.empty()) << where;
    coordination::test::expectUntouched(session.coordinator(), snapshot, late.event, where);
    expectValid(session, where + " after the late event");
    // It keeps its plan up to the station and leaves it at least that much later.
    const auto& now = session.coordinator().itinerary(id);
    ASSERT_GT(now.visits.size(), i) << where;
    for (std::size_t v = 0; v < i; ++v) EXPECT_EQ(now.visits[v].t_out, plan.visits[v].t_out) << where;
    EXPECT_GE(now.visits[i].t_out, plan.visits[i].t_out + late.check->delay_s - 1e-9) << where;
    // Reported again where the new plan has it: on plan, or one more late
    // event when the new plan turns at the station (robotLate keeps the
    // planned entry, so a turn's longer pass is timed from it; the next
    // report puts it right).
    bool settled = false;
    for (int k = 0; k < 3 && !settled; ++k) {
      const auto again = session.reportPosition(id, RailPosition::atStation(station), leaves + delay);
      ASSERT_TRUE(again.applied()) << where << ": " << again.message;
      ASSERT_TRUE(again.check);
      settled = again.check->progress != Progress::Late;
      if (!settled) ++corrections;
      expectValid(session, where + " after a correction");
    }
    EXPECT_TRUE(settled) << where;
    if (::testing::Test::HasFatalFailure()) return;
    ++late_events;
  }
  std::cout << "[ monitor ] " << late_events << " late events, " << corrections
            << " corrected once more by the next report\n";
  EXPECT_GT(late_events, 20);
  EXPECT_GT(ahead, 10);
  EXPECT_EQ(on_plan, late_events);
}

TEST(FleetSessionTest, RobotsThatAreNotUnderwayAreNotMonitored) {
  std::mt19937 rng(109);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  FleetSession session(workshop(map));
  ASSERT_TRUE(session.start(randomRequests(rng, map, 6)));
  const auto target = robotWithStationAhead(session, 0.0);
  ASSERT_TRUE(target);
  const Time t = session.coordinator().itinerary(target->first).visits[target->second].t_in;
  ASSERT_TRUE(session.robotFault(target->first, t));
  const auto before = state(session);
  const StationIndex stop = session.coordinator().itinerary(target->first).visits.back().station;
  const auto r = session.reportPosition(target->first, RailPosition::atStation(stop), t + 100.0);
  EXPECT_EQ(r.status, SessionStatus::Ok);
  ASSERT_TRUE(r.check);
  EXPECT_EQ(r.check->progress, Progress::NotUnderway);
  expectUnchanged(session, before, "faulted robot reported");
}

TEST(FleetSessionTest, AFixForARobotThatDoesNotMoveIsNotMonitored) {
  FleetSession session(workshop(coordination::test::gridMap(3, 1)));
  ASSERT_TRUE(session.start({coordination::test::request(1, 1, 2, 2)}));  // parked where it stands
  const auto before = state(session);
  const auto r = session.reportFix(1, 5.0, session.map().station(2).position_m, Eigen::Matrix2d::Identity() * 0.01);
  EXPECT_EQ(r.status, SessionStatus::Ok) << r.message;
  ASSERT_TRUE(r.check);
  EXPECT_EQ(r.check->progress, Progress::NotUnderway);
  expectUnchanged(session, before, "one visit");
}

TEST(FleetSessionTest, FixesThroughTheRailLocalizerOnPlanThenStoppedBecomeALateEvent) {
  std::mt19937 rng(113);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  FleetSession session(workshop(map));
  ASSERT_TRUE(session.start(randomRequests(rng, map, 6)));
  // The robot with the longest plan.
  RobotId id = 0;
  double longest = 0.0;
  for (const RobotId r : session.coordinator().robots()) {
    const auto& it = session.coordinator().itinerary(r);
    if (session.coordinator().status(r) == RobotStatus::Planned && it.distance_m > longest) {
      longest = it.distance_m;
      id = r;
    }
  }
  ASSERT_GT(longest, 20.0);
  const auto route = *session.plannedRoute(id);
  const Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * (0.05 * 0.05);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Time depart = session.coordinator().itinerary(id).departure;
  // On plan, with noise: accepted, nothing changes.
  const auto before = state(session);
  Time t = depart;
  for (; route.expectedArcLength(t) < 0.5 * route.length_m(); t += 0.5) {
    const common::Point2 p = route.pointAt(route.expectedArcLength(t)) + common::Point2(noise(rng), noise(rng));
    const auto r = session.reportFix(id, t, p, covariance);
    ASSERT_EQ(r.status, SessionStatus::Ok) << r.message;
    ASSERT_TRUE(r.fix);
    if (!r.check) continue;  // a fix the gate rejected
    EXPECT_EQ(r.check->progress, Progress::OnPlan) << "at " << t << " s, delay " << r.check->delay_s;
    EXPECT_FALSE(r.coordinated);
  }
  expectUnchanged(session, before, "on plan");
  // Then it stops where it is: within a few tolerances a late event re-coordinates the fleet.
  const common::Point2 stopped = route.pointAt(route.expectedArcLength(t));
  bool late = false;
  for (int k = 0; k < 60 && !late; ++k, t += 0.5) {
    const auto r = session.reportFix(id, t, stopped + common::Point2(noise(rng), noise(rng)), covariance);
    ASSERT_TRUE(r.applied()) << r.message;
    if (r.coordinated) {
      late = true;
      ASSERT_TRUE(r.late);
      EXPECT_GT(r.late->delay, session.options().late_tolerance_s);
      EXPECT_TRUE(r.event.conflicts_after.empty());
    }
  }
  EXPECT_TRUE(late) << "no late event after 30 s standing still";
  expectValid(session, "after the late event");
}

TEST(FleetSessionTest, AnInterruptedCallDegradesToWaitsAndHoldsAndStaysConflictFree) {
  std::mt19937 rng(127);
  int interrupted = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const auto map = randomGrid(rng, 16, 12, 0.12);
    SessionOptions options;
    options.bound_replanning_by_delay_waiting = false;
    FleetSession session(workshop(map), options);
    ASSERT_TRUE(session.start(randomRequests(rng, map, 16)));
    const auto target = robotWithStationAhead(session, 0.0);
    if (!target) continue;
    const Time t = session.coordinator().itinerary(target->first).visits[target->second].t_in;
    const auto snapshot = coordination::test::snapshot(session.coordinator());
    session.interrupt();  // the budget is spent before the call starts
    const auto r = session.robotFault(target->first, t);
    const std::string where = "trial " + std::to_string(trial);
    ASSERT_EQ(r.status, SessionStatus::Interrupted) << where << ": " << r.message;
    EXPECT_TRUE(r.applied());
    EXPECT_TRUE(r.event.conflicts_after.empty()) << where;
    coordination::test::expectUntouched(session.coordinator(), snapshot, r.event, where);
    expectValid(session, where);
    ++interrupted;
    // The next call runs with its whole budget again.
    const auto clear = session.faultCleared(target->first, t + 20.0);
    EXPECT_EQ(clear.status, SessionStatus::Ok) << where << ": " << clear.message;
    expectValid(session, where + " after the clear");
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GE(interrupted, 8);
}

TEST(FleetSessionTest, ACallPastItsDeadlineLeavesAValidatorCleanFleet) {
  std::mt19937 rng(131);
  int exceeded = 0;
  int calls = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const auto map = randomGrid(rng, 20, 15, 0.12);
    SessionOptions options;
    options.call_deadline_s = 1e-6;  // spent as soon as the call starts
    options.bound_replanning_by_delay_waiting = false;
    FleetSession session(workshop(map), options);
    const auto started = session.start(randomRequests(rng, map, 24));
    ASSERT_TRUE(started.applied()) << started.message;
    if (started.status == SessionStatus::DeadlineExceeded) ++exceeded;
    ++calls;
    const std::string where = "trial " + std::to_string(trial);
    EXPECT_TRUE(started.report.conflicts_after.empty()) << where;
    expectValid(session, where + " after start");
    for (int k = 0; k < 3; ++k) {
      const auto target = robotWithStationAhead(session, std::max(0.0, session.now()));
      if (!target) break;
      const Time t = session.coordinator().itinerary(target->first).visits[target->second].t_in;
      const auto r = session.robotFault(target->first, t);
      ASSERT_TRUE(r.applied()) << where << ": " << r.message;
      if (r.status == SessionStatus::DeadlineExceeded) ++exceeded;
      ++calls;
      EXPECT_TRUE(r.event.conflicts_after.empty()) << where;
      expectValid(session, where + " after a fault");
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  // Every call takes longer than 1 us, so each reports its budget overrun
  // (whether the watchdog thread cut its searches depends on the machine);
  // that the fleet stays clean does not depend on either.
  EXPECT_EQ(exceeded, calls);
}

TEST(FleetSessionTest, EventsGoThroughAndReportWhatChanged) {
  std::mt19937 rng(137);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  FleetSession session(workshop(map));
  const auto started = session.start(randomRequests(rng, map, 6));
  ASSERT_TRUE(started);
  EXPECT_EQ(started.report.after.size(), 6u);
  const auto target = robotWithStationAhead(session, 0.0);
  ASSERT_TRUE(target);
  const auto [id, i] = *target;
  const StationIndex where = session.coordinator().itinerary(id).visits[i].station;
  const auto late = session.robotLate(id, where, 7.5);
  ASSERT_EQ(late.status, SessionStatus::Ok) << late.message;
  EXPECT_TRUE(late.coordinated);
  ASSERT_FALSE(late.event.changes.empty());
  EXPECT_EQ(late.event.changes.front().robot, id);
  expectValid(session, "late");
  // A new robot at a free station, then removed.
  const auto q = coordination::test::newRequestAt(rng, session.coordinator(), session.now(), 50);
  ASSERT_TRUE(q);
  ASSERT_TRUE(session.addRequest(*q, session.now()));
  expectValid(session, "request");
  const auto removed = session.removeRobot(50, session.now() + 1.0);
  ASSERT_TRUE(removed);
  EXPECT_EQ(removed.event.changes.front().what, coordination::RobotChange::What::Removed);
  expectValid(session, "remove");
  // Without a horizon tick() never rolls.
  EXPECT_EQ(session.nextRoll(), kInfiniteTime);
  const auto before = state(session);
  const auto tick = session.tick(session.now() + 100.0);
  EXPECT_EQ(tick.status, SessionStatus::Ok);
  EXPECT_FALSE(tick.coordinated);
  expectUnchanged(session, before, "tick without a horizon");
}

}  // namespace
}  // namespace rail_planner::session

namespace rail_planner::session {
namespace {

// The request pre-check follows one-way segments: a goal the direction cuts
// off is rejected up front; one reachable only one way is planned that way.
TEST(FleetSessionTest, ReachabilityPreCheckFollowsOneWaySegments) {
  track::TrackMap map;
  for (int i = 0; i < 4; ++i) {
    map.addStation({i + 1, track::StationKind::Junction, {10.0 * i, 0.0}, ""});
  }
  map.addSegment(0, 1, std::nullopt, track::SegmentDirection::Forward);
  map.addSegment(1, 2, std::nullopt, track::SegmentDirection::Forward);
  map.addSegment(2, 3);
  FleetSession session(workshop(map));
  ASSERT_TRUE(session.start({}));
  const SessionResult with = session.addRequest(coordination::test::request(1, 1, 0, 3), 0.0);
  ASSERT_TRUE(with.applied()) << with.message;
  expectValid(session, "after the request with the direction");
  const auto before = state(session);
  const SessionResult against = session.addRequest(coordination::test::request(2, 1, 3, 1), 0.0);
  EXPECT_EQ(against.status, SessionStatus::Rejected) << against.message;
  EXPECT_NE(against.message.find("no route from"), std::string::npos) << against.message;
  expectUnchanged(session, before, "rejected request against the direction");
}

}  // namespace
}  // namespace rail_planner::session

// The session's clock on a rolling horizon: tick() rolls exactly when due
// (every roll period after the last roll), the window is conflict-free by the
// independent validator after every roll and event, robots a roll does not
// report keep their itineraries bit for bit, and the fleet gets home.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "rail_planner/session/fleet_session.hpp"
#include "session/session_fixtures.hpp"

namespace rail_planner::session {
namespace {

using common::RobotId;
using common::StationIndex;
using common::Time;
using coordination::RobotStatus;
using coordination::test::expectUntouched;
using coordination::test::expectValidInWindow;
using coordination::test::randomGrid;
using coordination::test::snapshot;
using coordination::test::staggered;
using test::expectUnchanged;
using test::state;
using test::workshop;

TEST(SessionHorizonTest, TickRollsExactlyWhenDue) {
  std::mt19937 rng(211);
  std::size_t rolls = 0;
  std::size_t replanned = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto map = randomGrid(rng, 10, 7, 0.12);
    SessionOptions options;
    options.horizon_s = 20.0;
    options.roll_period_s = 10.0;
    FleetSession session(workshop(map), options);
    ASSERT_TRUE(session.start(staggered(rng, map, 10, 3.0)));
    const std::string name = "trial " + std::to_string(trial);
    EXPECT_EQ(session.horizonEnd(), 20.0) << name;  // the earliest release (0 s) + 20 s
    EXPECT_EQ(session.nextRoll(), 10.0) << name;
    expectValidInWindow(session.coordinator(), name + " start");
    Time last_roll = 0.0;
    for (Time t = 0.0; t <= 400.0; t += 2.5) {
      const std::string where = name + " tick at " + std::to_string(t) + " s";
      const bool due = t >= last_roll + 10.0;
      const auto before = state(session);
      const auto plans = snapshot(session.coordinator());
      const auto r = session.tick(t);
      ASSERT_EQ(r.status, SessionStatus::Ok) << where << ": " << r.message;
      ASSERT_EQ(r.coordinated, due) << where;
      if (!due) {
        expectUnchanged(session, before, where);
        continue;
      }
      ++rolls;
      last_roll = t;
      EXPECT_EQ(session.horizonEnd(), t + 20.0) << where;
      EXPECT_EQ(session.nextRoll(), t + 10.0) << where;
      EXPECT_EQ(session.now(), t) << where;
      EXPECT_TRUE(r.event.conflicts_after.empty()) << where;
      expectValidInWindow(session.coordinator(), where);
      expectUntouched(session.coordinator(), plans, r.event, where);
      if (::testing::Test::HasFatalFailure()) return;
      replanned += r.event.replanned().size();
    }
    // Rolled to the end, the whole plans are conflict-free once everyone is home.
    bool home = true;
    for (const RobotId id : session.coordinator().robots()) {
      const auto& it = session.coordinator().itinerary(id);
      home = home && session.coordinator().status(id) == RobotStatus::Planned &&
             it.goal() == session.coordinator().request(id).goal;
    }
    if (home) test::expectValid(session, name + " whole plans");
  }
  EXPECT_EQ(rolls, 20u * 40u);  // 0 … 400 s every 10 s, from 10 s on
  EXPECT_GT(replanned, 20u);     // the windows did meet conflicts
}

TEST(SessionHorizonTest, TheDefaultPeriodIsHalfTheHorizonAndALateTickRollsOnce) {
  std::mt19937 rng(223);
  const auto map = randomGrid(rng, 9, 7, 0.15);
  SessionOptions options;
  options.horizon_s = 30.0;
  FleetSession session(workshop(map), options);
  ASSERT_TRUE(session.start(staggered(rng, map, 6, 2.0)));
  EXPECT_EQ(session.nextRoll(), 15.0);
  EXPECT_FALSE(session.tick(14.999).coordinated);
  EXPECT_TRUE(session.tick(15.0).coordinated);
  EXPECT_EQ(session.nextRoll(), 30.0);
  // A timer that fires late rolls once, to where it is.
  const auto late = session.tick(52.0);
  EXPECT_TRUE(late.coordinated);
  EXPECT_EQ(session.horizonEnd(), 82.0);
  EXPECT_EQ(session.nextRoll(), 67.0);
  expectValidInWindow(session.coordinator(), "late tick");
}

TEST(SessionHorizonTest, EventsAndReportsBetweenTicksKeepTheWindowConflictFree) {
  std::mt19937 rng(227);
  std::map<std::string, int> played;
  for (int trial = 0; trial < 30; ++trial) {
    const auto map = randomGrid(rng, 10, 7, 0.12);
    SessionOptions options;
    options.horizon_s = 20.0;
    FleetSession session(workshop(map), options);
    ASSERT_TRUE(session.start(staggered(rng, map, 8, 2.0)));
    RobotId next_id = 100;
    for (int step = 0; step < 30; ++step) {
      const Time now = std::max(0.0, session.now());
      const auto plans = snapshot(session.coordinator());
      SessionResult r;
      std::string what;
      switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
        case 0: {  // a robot reports itself behind its windows
          const auto id = coordination::test::randomRobot(rng, session.coordinator(), {RobotStatus::Planned});
          if (!id) continue;
          const auto& visits = session.coordinator().itinerary(*id).visits;
          std::size_t i = 1;
          while (i + 1 < visits.size() && visits[i].t_in < now) ++i;
          if (i + 1 >= visits.size() || visits[i].t_out > session.horizonEnd() - 2.0) continue;
          const auto route = *session.plannedRoute(*id);
          const double s_i = test::arcLengths(map, session.coordinator().itinerary(*id))[i];
          const Time at = route.plannedTimesAt(s_i).second + std::uniform_real_distribution<double>(3.0, 15.0)(rng);
          what = "late report";
          r = session.reportPosition(*id, RailPosition::atStation(visits[i].station), at);
          break;
        }
        case 1: {
          const auto id = coordination::test::randomRobot(rng, session.coordinator(),
                                                          {RobotStatus::Planned, RobotStatus::Held});
          if (!id) continue;
          // Not in the zone where a robot not yet released will appear: a
          // breakdown there leaves that robot no place to be (the
          // coordinator reports such a conflict, it cannot resolve it).
          const auto& c = session.coordinator();
          StationIndex here = common::kNoStation;
          for (const auto& v : c.itinerary(*id).visits) {
            if (v.t_in <= now) here = v.station;
          }
          bool someones_start = false;
          for (const RobotId other : c.robots()) {
            someones_start = someones_start ||
                             (other != *id && c.request(other).start == here && c.request(other).release_time > now);
          }
          if (someones_start) continue;
          what = "fault";
          r = session.robotFault(*id, now);
          break;
        }
        case 2: {
          const auto id = coordination::test::randomRobot(rng, session.coordinator(), {RobotStatus::Faulted});
          if (!id) continue;
          what = "clear";
          r = session.faultCleared(*id, now + 5.0);
          break;
        }
        case 3: {
          const auto q = coordination::test::newRequestAt(rng, session.coordinator(), now, next_id);
          if (!q) continue;
          ++next_id;
          what = "request";
          r = session.addRequest(*q, now);
          break;
        }
        case 4:  // the timer (a late one rolls once, to where it is)
          what = "tick";
          r = session.tick(std::max(session.now(), session.nextRoll()));
          break;
      }
      const std::string where = "trial " + std::to_string(trial) + " step " + std::to_string(step) + " (" + what +
                                " at " + std::to_string(session.now()) + " s)\n" +
                                coordination::test::explain(r.event, map);
      ASSERT_TRUE(r.applied()) << where << ": " << r.message;
      if (!r.coordinated) continue;
      ++played[what];
      EXPECT_TRUE(r.event.conflicts_after.empty()) << where;
      expectValidInWindow(session.coordinator(), where);
      expectUntouched(session.coordinator(), plans, r.event, where);
      if (::testing::Test::HasFatalFailure()) return;
      // Keep the window ahead of the events, as a timer would.
      if (session.nextRoll() <= session.now()) {
        const auto roll = session.tick(session.now());
        ASSERT_TRUE(roll.coordinated) << where;
        expectValidInWindow(session.coordinator(), where + " catching up");
      }
    }
  }
  for (const char* kind : {"late report", "fault", "clear", "request", "tick"}) {
    EXPECT_GT(played[kind], 5) << kind;
  }
}

}  // namespace
}  // namespace rail_planner::session

// The motion model against hand-computed Table 1 numbers (demo kinematics:
// v_s 1 m/s, v_g 0.5 m/s, L_n 2 m, L_a 1 m, so t_s = 3 s, t_0 = t_e = 1.5 s,
// t_g = (L_a + π/2 L_n) / v_g = 2 + 2π s).
#include "rail_planner/sim/motion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "coordination/fixtures.hpp"
#include "rail_planner/session/execution_monitor.hpp"
#include "rail_planner/timing/window_model.hpp"

namespace rail_planner::sim {
namespace {

using coordination::test::demoKinematics;
using coordination::test::gridMap;
using coordination::test::timed;

// 0 —5 m— 1 —5 m— 2 —5 m— 3: leaving 0 at 0 s, the robot holds 0 [0, 1.5],
// 1 [3.5, 6.5], 2 [8.5, 11.5], 3 [13.5, inf); its centre is at 1 at 5 s, at 2
// at 10 s, at 3 from 15 s, driving at 1 m/s in between.
class MotionModelTest : public ::testing::Test {
 protected:
  track::TrackMap map = gridMap(4, 1);
  track::Kinematics k = demoKinematics();
  timing::Itinerary plan = timed(map, k, 1, {0, 1, 2, 3}, 0.0);
};

TEST_F(MotionModelTest, WithoutNoiseItFollowsThePlanExactly) {
  MotionModel robot(map, k, 0, 0.0);
  EXPECT_EQ(robot.state().mode, MotionMode::Idle);
  EXPECT_EQ(robot.state().station, 0u);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  for (int step = 1; step <= 200; ++step) {
    const double t = 0.1 * step;
    robot.advanceTo(t);
    const MotionState s = robot.state();
    EXPECT_NEAR(s.arc_length_m, std::min(t, 15.0), 1e-9) << t;
    EXPECT_EQ(s.delay_s, 0.0) << t;
    EXPECT_FALSE(s.late);
  }
  EXPECT_TRUE(robot.state().arrived);
  EXPECT_EQ(robot.state().station, 3u);
  EXPECT_EQ(robot.state().mode, MotionMode::Waiting);
  EXPECT_EQ(robot.state().speed_mps, 0.0);
}

TEST_F(MotionModelTest, ItIsAtAStationWhileItsCentreIsInTheZone) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.advanceTo(0.9);  // 0.9 m past 0: in 0's zone (1 m each side)
  EXPECT_EQ(robot.state().station, 0u);
  robot.advanceTo(2.5);  // the middle of 0-1
  MotionState s = robot.state();
  EXPECT_EQ(s.station, common::kNoStation);
  EXPECT_EQ(s.segment, *map.findSegment(0, 1));
  EXPECT_EQ(s.from, 0u);
  EXPECT_EQ(s.to, 1u);
  EXPECT_DOUBLE_EQ(s.offset_m, 2.5);
  EXPECT_DOUBLE_EQ(s.speed_mps, 1.0);
  EXPECT_EQ(s.mode, MotionMode::Driving);
  EXPECT_NEAR(s.point_m.x(), 2.5, 1e-12);
  robot.advanceTo(4.2);
  EXPECT_EQ(robot.state().station, 1u);
  robot.advanceTo(8.0);  // 3 m past 1 towards 2
  s = robot.state();
  EXPECT_EQ(s.from, 1u);
  EXPECT_EQ(s.to, 2u);
  EXPECT_DOUBLE_EQ(s.offset_m, 3.0);
  // The session's form: offset from the segment's station a.
  const auto position = s.railPosition(map);
  EXPECT_EQ(position.segment, s.segment);
  EXPECT_DOUBLE_EQ(position.offset_m, map.segment(s.segment).a == 1u ? 3.0 : 2.0);
}

TEST_F(MotionModelTest, ItStopsWhereThePlanWaits) {
  // 4 s of waiting at 1: window [3.5, 10.5], centre there from 5 to 9 s.
  const auto waited = timed(map, k, 1, {0, 1, 2, 3}, 0.0, {0.0, 4.0, 0.0, 0.0});
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(waited, 0.0));
  robot.advanceTo(7.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 5.0);
  robot.advanceTo(7.5);
  EXPECT_EQ(robot.state().mode, MotionMode::Waiting);
  EXPECT_EQ(robot.state().station, 1u);
  robot.advanceTo(10.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 6.0);
  robot.advanceTo(19.0);
  EXPECT_TRUE(robot.state().arrived);
}

TEST_F(MotionModelTest, ItsLagIsExactlyHowLongAgoThePlanHadItWhereItIs) {
  MotionModel robot(map, k, 0, 0.0);
  EXPECT_EQ(robot.lag(), 0.0);  // no reservation
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.advanceTo(2.0);
  EXPECT_EQ(robot.lag(), 0.0);  // on time
  robot.delay(2.0, 4.0);
  robot.advanceTo(5.0);
  // Stopped at 2 m since 2 s: the plan had it at 2 m at 2 s, so 3 s behind
  // (the monitor's delay_s allows half a zone: 2 s).
  EXPECT_DOUBLE_EQ(robot.lag(), 3.0);
  EXPECT_DOUBLE_EQ(robot.state().delay_s, 2.0);
  robot.advanceTo(8.0);
  EXPECT_DOUBLE_EQ(robot.lag(), 4.0);  // driving on 4 s behind
  robot.advanceTo(30.0);
  EXPECT_EQ(robot.lag(), 0.0);  // parked at the goal
}

// The plan dwells 20 s at 1: window [3.5, 26.5], centre there from 5 to 25 s.
// A delay stops the robot 0.1 m short of that centre. However long the plan
// has waited there since, the robot still leaves on time as long as it can
// drive the 0.1 m and the 1.5 m pass out by 26.5 s: it is not late by the dwell.
TEST_F(MotionModelTest, HeldJustShortOfACentreWhereItsPlanDwellsItIsLateOnlyByWhatItLoses) {
  const auto dwell = timed(map, k, 1, {0, 1, 2, 3}, 0.0, {0.0, 20.0, 0.0, 0.0});
  ASSERT_DOUBLE_EQ(dwell.visits[1].t_out, 26.5);
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(dwell, 0.0));
  robot.delay(4.9, 15.0);  // until 19.9 s, 0.1 m short of 1
  robot.advanceTo(19.9);
  ASSERT_DOUBLE_EQ(robot.state().arc_length_m, 4.9);
  ASSERT_EQ(robot.state().station, 1u);
  EXPECT_NEAR(robot.lag(), 0.0, 1e-9);  // not 15 s: the plan's wait covers it
  EXPECT_NEAR(robot.lag(5.0), 0.0, 1e-9);  // so would 5 s more
  EXPECT_NEAR(robot.lag(6.0), 1.0, 1e-9);  // but not 6 s
  // And so it is: it is centred at 20 s and its rear leaves 1 at 26.5 s, as planned.
  robot.advanceTo(25.0);
  EXPECT_NEAR(robot.state().arc_length_m, 5.0, 1e-9);
  robot.advanceTo(26.5);
  EXPECT_NEAR(robot.state().arc_length_m, 6.5, 1e-9);
  EXPECT_NEAR(robot.lag(), 0.0, 1e-9);
  robot.advanceTo(40.0);
  EXPECT_TRUE(robot.state().arrived);

  // Held beyond the wait (until 29.9 s) it loses 29.9 + 0.1 + 1.5 − 26.5 = 5 s
  // on the exit, not the 25 s since the plan had it 0.1 m short of 1.
  MotionModel longer(map, k, 0, 0.0);
  ASSERT_FALSE(longer.setReservation(dwell, 0.0));
  longer.delay(4.9, 25.0);
  longer.advanceTo(29.9);
  EXPECT_NEAR(longer.lag(), 5.0, 1e-9);
  longer.advanceTo(31.4);
  EXPECT_LT(longer.state().arc_length_m, 6.5 - 1e-6);
  longer.advanceTo(31.5);  // its rear leaves 1 at 26.5 + 5 s
  EXPECT_NEAR(longer.state().arc_length_m, 6.5, 1e-9);
  longer.advanceTo(33.0);  // on 1-2, 5 s behind its entry into 2 (28.5 s)
  EXPECT_NEAR(longer.lag(), 5.0, 1e-9);
}

// Whatever has held it (delays, a fault), the lag is what the model's own
// motion then shows: driving on without stopping (or after standing a
// while), its rear leaves the zone its body is in (or, between zones, its
// front enters the next) exactly lag() (lag(stand)) later than that visit's
// window says, never earlier.
TEST_F(MotionModelTest, ItsLagIsHowMuchLaterItLeavesTheZoneItIsInOrEntersTheNext) {
  const double h = 0.5 * (k.station_zone_m + k.robot_length_m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> wait(0.0, 12.0);
  std::uniform_real_distribution<double> hold(0.2, 9.0);
  int in_zone = 0;
  for (int run = 0; run < 40; ++run) {
    const auto route = std::vector<common::StationIndex>{0, 1, 2, 3};
    const auto dwell = timed(map, k, 1, route, 0.0, {wait(rng), wait(rng), wait(rng), 0.0});
    MotionModel robot(map, k, 0, 0.0);
    ASSERT_FALSE(robot.setReservation(dwell, 0.0));
    double t = 0.0;
    while (!robot.state().arrived && t < 200.0) {
      t += 0.37;
      if (std::uniform_int_distribution<int>(0, 9)(rng) == 0) {
        if (run % 2 == 0) {
          robot.delay(t, hold(rng));
        } else {
          robot.fault(t);
          robot.repair(t + hold(rng));
          t = robot.time();
        }
        continue;
      }
      robot.advanceTo(t);
      if (robot.state().mode == MotionMode::Delayed || robot.state().arrived) continue;
      const double s = robot.state().arc_length_m;
      // The next planned instant: the exit of the zone its body is in, else the next entry.
      std::optional<std::pair<double, common::Time>> event;
      for (std::size_t i = 0; i < dwell.visits.size() && !event; ++i) {
        const double s_i = 5.0 * static_cast<double>(i);
        if (s <= s_i - h + 1e-9) {
          event = {{s_i - h, dwell.visits[i].t_in}};
        } else if (i + 1 < dwell.visits.size() && s <= s_i + h + 1e-9) {
          event = {{s_i + h, dwell.visits[i].t_out}};
          ++in_zone;
        }
      }
      if (!event) continue;  // in the goal zone
      // When it gets there, standing `stand` first, then driving on: the first instant (to 1e-7 s) it has.
      for (const double stand : {0.0, hold(rng)}) {
        const auto there = [&](common::Time when) {
          MotionModel copy = robot;
          if (stand > 0.0) copy.delay(t, stand);
          copy.advanceTo(when);
          return copy.state().arc_length_m >= event->first - 1e-9;
        };
        double lo = t;
        double hi = t + 100.0;
        ASSERT_TRUE(there(hi));
        while (hi - lo > 1e-7) {
          const double mid = 0.5 * (lo + hi);
          (there(mid) ? hi : lo) = mid;
        }
        EXPECT_GE(hi, event->second - 1e-6) << "run " << run << " t " << t;  // never early
        EXPECT_NEAR(robot.lag(stand), std::max(0.0, hi - event->second), 1e-6)
            << "run " << run << " t " << t << " stand " << stand;
      }
    }
  }
  EXPECT_GT(in_zone, 100);  // the zones were sampled, not only the segments
}

TEST_F(MotionModelTest, ADelayStopsItAndMakesItLate) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.delay(2.0, 4.0);
  robot.advanceTo(5.0);
  MotionState s = robot.state();
  EXPECT_EQ(s.mode, MotionMode::Delayed);
  EXPECT_DOUBLE_EQ(s.arc_length_m, 2.0);
  EXPECT_EQ(s.speed_mps, 0.0);
  // Half a zone of slack: the plan had the centre within 1 m of here until 3 s.
  EXPECT_DOUBLE_EQ(s.delay_s, 2.0);
  EXPECT_FALSE(s.late);  // not beyond the 2 s tolerance yet
  robot.advanceTo(6.0);
  EXPECT_DOUBLE_EQ(robot.state().delay_s, 3.0);
  EXPECT_TRUE(robot.state().late);
  // It drives on at the planned speed, 4 s behind: at 3 at 19 s.
  robot.advanceTo(8.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 4.0);
  EXPECT_DOUBLE_EQ(robot.state().speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(robot.state().delay_s, 3.0);
  robot.advanceTo(18.5);
  EXPECT_FALSE(robot.state().arrived);
  robot.advanceTo(19.0);
  EXPECT_TRUE(robot.state().arrived);
  EXPECT_EQ(robot.state().delay_s, 0.0);  // parked at its goal: on plan
}

TEST_F(MotionModelTest, AStopLineHoldsItsFrontAtAZoneUntilLifted) {
  MotionModel robot(map, k, 0, 0.0);
  EXPECT_FALSE(robot.nextEntry());  // no reservation
  EXPECT_THROW(robot.holdBefore(0), std::out_of_range);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  EXPECT_EQ(robot.nextEntry(), std::optional<std::size_t>(1));  // in 0's zone; 1's is next
  EXPECT_THROW(robot.holdBefore(4), std::out_of_range);
  // Stopped with its front at 2's zone: its centre h = 1.5 m before 2 (10 m).
  robot.holdBefore(2);
  EXPECT_EQ(robot.heldBefore(), std::optional<std::size_t>(2));
  EXPECT_FALSE(robot.atStopLine());
  robot.advanceTo(11.0);
  robot.advanceTo(12.0);
  MotionState s = robot.state();
  EXPECT_DOUBLE_EQ(s.arc_length_m, 8.5);
  EXPECT_TRUE(robot.atStopLine());
  EXPECT_EQ(s.mode, MotionMode::Waiting);
  EXPECT_EQ(s.speed_mps, 0.0);
  EXPECT_EQ(robot.nextEntry(), std::optional<std::size_t>(2));
  EXPECT_TRUE(s.late);  // the plan had it there at 8.5 s
  // Lifted at 12 s: on at the planned speeds, 3.5 s behind, at 3 at 18.5 s.
  robot.holdBefore(std::nullopt);
  robot.advanceTo(13.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 9.5);
  EXPECT_EQ(robot.nextEntry(), std::optional<std::size_t>(3));
  // A line at a zone it has entered already stops nothing.
  robot.holdBefore(2);
  EXPECT_FALSE(robot.atStopLine());
  robot.advanceTo(14.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 10.5);
  robot.advanceTo(18.4);
  EXPECT_FALSE(robot.state().arrived);
  robot.advanceTo(18.5);
  EXPECT_TRUE(robot.state().arrived);
  EXPECT_FALSE(robot.nextEntry());
}

TEST_F(MotionModelTest, ANewReservationLiftsTheStopLine) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.holdBefore(1);
  robot.advanceTo(5.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 3.5);
  ASSERT_FALSE(robot.setReservation(plan, 5.0));  // the same plan again, as a republish with a new id
  EXPECT_FALSE(robot.heldBefore());
  robot.advanceTo(7.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 5.5);
}

TEST_F(MotionModelTest, ALateRobotCatchesUpOnlyByCuttingAWaitShort) {
  const auto waited = timed(map, k, 1, {0, 1, 2, 3}, 0.0, {0.0, 4.0, 0.0, 0.0});
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(waited, 0.0));
  robot.delay(2.0, 3.0);  // at 1 at 8 s instead of 5 s; the plan keeps it there until 9 s
  robot.advanceTo(8.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 5.0);
  robot.advanceTo(9.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 5.0);  // no earlier than the plan
  robot.advanceTo(12.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 8.0);
  EXPECT_EQ(robot.state().delay_s, 0.0);
}

TEST_F(MotionModelTest, AFaultStopsItUntilRepaired) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.fault(2.0);
  EXPECT_TRUE(robot.faulted());
  robot.advanceTo(10.0);
  EXPECT_EQ(robot.state().mode, MotionMode::Faulted);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 2.0);
  EXPECT_TRUE(robot.state().late);
  robot.repair(10.0);
  robot.advanceTo(11.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 3.0);
  EXPECT_EQ(robot.state().mode, MotionMode::Driving);
  robot.advanceTo(23.0);
  EXPECT_TRUE(robot.state().arrived);
}

TEST(MotionModelTurn, ItsBodyIsInAZoneExactlyDuringTheWindow) {
  // 0 (0,0) — 1 (5,0) — 3 (5,5) on a 2×2 grid: a 90° turn at 1. Windows:
  // 0 [0, 1.5], 1 [3.5, 3.5 + t_g], 3 from 5.5 + t_g. With h = (L_n + L_a)/2
  // = 1.5 m, the centre is h before 1 at 3.5 s, at 1 from 3.5 + t_g/2 (the
  // turn at v_g: 1.5 m in t_g/2), h past 1 at 3.5 + t_g, and drives the gaps
  // at v_s; it is centred at 3 from 7 + t_g on.
  const auto map = gridMap(2, 2);
  const auto k = demoKinematics();
  const auto plan = timed(map, k, 1, {0, 1, 3}, 0.0);
  const double t_g = 2.0 + 2.0 * M_PI;
  ASSERT_NEAR(timing::WindowModel(k).turnPass(), t_g, 1e-12);
  ASSERT_NEAR(plan.visits[1].t_out, 3.5 + t_g, 1e-12);
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.advanceTo(1.5);  // the rear leaves 0's zone
  EXPECT_NEAR(robot.state().arc_length_m, 1.5, 1e-9);
  robot.advanceTo(2.5);
  EXPECT_NEAR(robot.state().speed_mps, 1.0, 1e-9);
  robot.advanceTo(3.5);  // the front enters 1's zone
  EXPECT_NEAR(robot.state().arc_length_m, 3.5, 1e-9);
  robot.advanceTo(3.5 + 0.25 * t_g);
  EXPECT_NEAR(robot.state().arc_length_m, 4.25, 1e-9);
  EXPECT_NEAR(robot.state().speed_mps, 3.0 / t_g, 1e-9);
  EXPECT_EQ(robot.state().station, 1u);
  robot.advanceTo(3.5 + t_g);  // the rear leaves 1's zone
  EXPECT_NEAR(robot.state().arc_length_m, 6.5, 1e-9);
  robot.advanceTo(4.5 + t_g);
  EXPECT_EQ(robot.state().from, 1u);
  EXPECT_EQ(robot.state().to, 3u);
  EXPECT_NEAR(robot.state().offset_m, 2.5, 1e-9);
  robot.advanceTo(5.5 + t_g);  // the front enters 3's zone
  EXPECT_NEAR(robot.state().arc_length_m, 8.5, 1e-9);
  robot.advanceTo(6.9 + t_g);
  EXPECT_FALSE(robot.state().arrived);
  robot.advanceTo(7.0 + t_g);
  EXPECT_TRUE(robot.state().arrived);
}

TEST_F(MotionModelTest, SpeedNoiseNeverPutsItAheadAndIsReproducible) {
  MotionOptions options;
  options.speed_noise = 0.2;
  options.seed = 7;
  // On 0-1-2-3 straight passes the plan's centre is at t metres at t seconds.
  const auto planned = [](double t) { return std::clamp(t, 0.0, 15.0); };
  const auto run = [&](std::uint64_t seed) {
    options.seed = seed;
    MotionModel robot(map, k, 0, 0.0, options);
    EXPECT_FALSE(robot.setReservation(plan, 0.0));
    std::vector<double> s;
    double behind = 0.0;
    for (int step = 1; step <= 300; ++step) {
      const double t = 0.1 * step;
      robot.advanceTo(t);
      s.push_back(robot.state().arc_length_m);
      EXPECT_LE(s.back(), planned(t) + 1e-9) << t;
      behind = std::max(behind, planned(t) - s.back());
    }
    EXPECT_GT(behind, 0.0);  // slower steps do put it behind
    EXPECT_TRUE(robot.state().arrived);
    return s;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

TEST_F(MotionModelTest, ANewReservationTakesOverWhereTheRobotIs) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.advanceTo(7.5);  // 2.5 m past 1 towards 2
  // From 1 again, departing at 5 s: the new plan has it 2.5 m past 1 at 7.5 s too.
  const auto replan = timed(map, k, 1, {1, 2, 3}, 5.0);
  ASSERT_FALSE(robot.setReservation(replan, 7.5));
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 2.5);
  EXPECT_EQ(robot.state().from, 1u);
  robot.advanceTo(10.0);
  EXPECT_EQ(robot.state().station, 2u);
  EXPECT_EQ(robot.reservation()->visits.front().station, 1u);
}

TEST_F(MotionModelTest, OnASegmentItTakesARouteFromTheStationItDrivesInto) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.advanceTo(7.5);  // 2.5 m past 1 towards 2
  // Planned from 2 with the window [9, 12] (another robot may hold 2 until
  // 9 s), then 3 from 14 s: it drives 1 m at v_s to touch 2's zone at 9 s
  // (centre h = 1.5 m short of 2), is centred t_e = 1.5 s later, sets off
  // t_0 = 1.5 s before its rear is due out at 12 s.
  timing::Itinerary from_2 = timed(map, k, 1, {2, 3}, 9.0);
  from_2.visits[0] = {2, 9.0, 12.0};
  from_2.visits[1] = {3, 14.0, common::kInfiniteTime};
  ASSERT_FALSE(robot.setReservation(from_2, 7.5));
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, -2.5);
  EXPECT_FALSE(robot.state().on_route);
  EXPECT_EQ(robot.state().from, 1u);
  EXPECT_EQ(robot.state().to, 2u);
  EXPECT_DOUBLE_EQ(robot.state().offset_m, 2.5);
  const double h = 0.5 * (k.station_zone_m + k.robot_length_m);
  for (int step = 76; step <= 200; ++step) {
    const double t = 0.1 * step;
    robot.advanceTo(t);
    const double s = robot.state().arc_length_m;
    // Its body is out of 2's zone before the window, and out of 3's before 14 s.
    if (t < 9.0 - 1e-9) {
      EXPECT_LE(s, -h + 1e-9) << t;
    }
    if (t < 14.0 - 1e-9) {
      EXPECT_LE(s, 5.0 - h + 1e-9) << t;
    }
    EXPECT_NEAR(robot.lag(), 0.0, 1e-9) << t;  // on time throughout
  }
  robot.advanceTo(20.0);
  EXPECT_TRUE(robot.state().arrived);
  MotionModel again(map, k, 0, 0.0);
  ASSERT_FALSE(again.setReservation(plan, 0.0));
  again.advanceTo(7.5);
  ASSERT_FALSE(again.setReservation(from_2, 7.5));
  again.advanceTo(8.0);
  EXPECT_NEAR(again.state().arc_length_m, -2.5, 1e-9);  // it waits on the segment first
  again.advanceTo(9.0);
  EXPECT_NEAR(again.state().arc_length_m, -h, 1e-9);  // touching the zone at the window
  EXPECT_FALSE(again.state().on_route);  // its centre is short of the route until it is at 2
  again.advanceTo(10.5);
  EXPECT_NEAR(again.state().arc_length_m, 0.0, 1e-9);
  EXPECT_EQ(again.state().station, 2u);
  again.advanceTo(12.0);
  EXPECT_NEAR(again.state().arc_length_m, h, 1e-9);  // its rear leaves 2 at the window's end
  EXPECT_EQ(again.state().from, 2u);
}

TEST_F(MotionModelTest, ARouteThatDoesNotPassTheRobotIsRefused) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.advanceTo(7.5);  // 2.5 m past 1 towards 2: beyond 1's zone and body
  const auto back = timed(map, k, 1, {1, 0}, 7.5);
  const auto refused = robot.setReservation(back, 7.5);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("between stations 2 and 3"), std::string::npos) << *refused;
  EXPECT_EQ(robot.reservation()->visits.size(), 4u);  // it keeps driving the old one
  robot.advanceTo(8.0);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 8.0);
  // Nothing to drive, stations not joined: refused with a reason, nothing changes.
  EXPECT_TRUE(robot.setReservation(timing::Itinerary{}, 8.0));
  timing::Itinerary jump = plan;
  jump.visits.erase(jump.visits.begin() + 1);
  const auto not_joined = robot.setReservation(jump, 8.0);
  ASSERT_TRUE(not_joined);
  EXPECT_NE(not_joined->find("not a drivable route"), std::string::npos) << *not_joined;
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 8.0);
}

TEST_F(MotionModelTest, NearAStationANewRouteFromThereIsTaken) {
  MotionModel robot(map, k, 0, 0.0);
  ASSERT_FALSE(robot.setReservation(plan, 0.0));
  robot.advanceTo(6.2);  // 1.2 m past 1: its body still reaches 1's zone
  const auto back = timed(map, k, 1, {1, 0}, 6.2);
  ASSERT_FALSE(robot.setReservation(back, 6.2));
  EXPECT_EQ(robot.state().station, 1u);
  EXPECT_DOUBLE_EQ(robot.state().arc_length_m, 0.0);
}

// The route holds its history: 3 -> 2 -> 1 -> 2, then on to 3 (arc 15 is
// the second 2). Just past it towards 3, the robot gets a plan that
// reverses at 2 back to 1: the only pass of segment 2-3 on the new route is
// the first one (arc 0-5, long ago), and it must not be put back there.
TEST_F(MotionModelTest, JustPastAStationAPlanThatReversesThereKeepsItThere) {
  const auto onward = timed(map, k, 1, {3, 2, 1, 2, 3}, 0.0);
  MotionModel robot(map, k, 3, 0.0);
  ASSERT_FALSE(robot.setReservation(onward, 0.0));
  double t = 0.0;
  while (robot.state().arc_length_m < 15.2 && t < 100.0) {
    t += 0.01;
    robot.advanceTo(t);
  }
  ASSERT_LT(robot.state().arc_length_m, 15.5);
  const auto back = timed(map, k, 1, {3, 2, 1, 2, 1}, 0.0);
  ASSERT_FALSE(robot.setReservation(back, t));
  EXPECT_NEAR(robot.state().arc_length_m, 15.0, 1e-9);
  EXPECT_EQ(robot.state().station, 2u);
  EXPECT_LT(robot.lag(), 5.0);
}

TEST_F(MotionModelTest, BadArgumentsThrow) {
  MotionOptions noisy;
  noisy.speed_noise = 0.6;
  EXPECT_THROW(MotionModel(map, k, 0, 0.0, noisy), std::invalid_argument);
  MotionOptions no_tolerance;
  no_tolerance.late_tolerance_s = 0.0;
  EXPECT_THROW(MotionModel(map, k, 0, 0.0, no_tolerance), std::invalid_argument);
  EXPECT_THROW(MotionModel(map, k, 99, 0.0), std::out_of_range);
  EXPECT_THROW(MotionModel(map, k, 0, std::nan("")), std::invalid_argument);
  MotionModel robot(map, k, 0, 5.0);
  EXPECT_THROW(robot.advanceTo(4.0), std::invalid_argument);
  EXPECT_THROW(robot.delay(6.0, 0.0), std::invalid_argument);
  EXPECT_THROW(robot.fault(std::nan("")), std::invalid_argument);
  EXPECT_THROW(robot.lag(-1.0), std::invalid_argument);
  EXPECT_THROW(robot.lag(std::nan("")), std::invalid_argument);
  EXPECT_EQ(robot.time(), 5.0);
}

}  // namespace
}  // namespace rail_planner::sim

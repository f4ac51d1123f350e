// The execution monitor on a hand-timed line: where the plan has a robot,
// schedule delays with tolerances, and where a late event goes.
#include "rail_planner/session/execution_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "coordination/fixtures.hpp"

namespace rail_planner::session {
namespace {

using common::kInfiniteTime;
using coordination::test::demoKinematics;
using coordination::test::gridMap;
using coordination::test::timed;

// 0 —5 m— 1 —5 m— 2 —5 m— 3, t_s 3 s, t_0 = t_e 1.5 s, 1 m/s: a robot leaving 0
// at 0 s holds 0 [0, 1.5], 1 [3.5, 6.5], 2 [8.5, 11.5], 3 [13.5, inf); its
// centre passes 1 at 5 s, 2 at 10 s and is at 3 at 15 s.
class ExecutionMonitorTest : public ::testing::Test {
 protected:
  track::TrackMap map = gridMap(4, 1);
  track::Kinematics k = demoKinematics();
  timing::Itinerary plan = timed(map, k, 1, {0, 1, 2, 3}, 0.0);
  ExecutionMonitor monitor{map, k, 2.0, 2.0};
};

TEST_F(ExecutionMonitorTest, ThePlannedRouteFollowsTheWindows) {
  const auto route = plannedRoute(map, timing::WindowModel(k), plan);
  EXPECT_EQ(route.length_m(), 15.0);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(0.0), 0.0);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(5.0), 5.0);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(7.5), 7.5);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(15.0), 15.0);
  EXPECT_DOUBLE_EQ(route.expectedArcLength(99.0), 15.0);
  // A wait at 1: its window [3.5, 10.5] holds the centre there from 5 to 9 s.
  const auto waited = timed(map, k, 1, {0, 1, 2, 3}, 0.0, {0.0, 4.0, 0.0, 0.0});
  const auto w = plannedRoute(map, timing::WindowModel(k), waited);
  EXPECT_DOUBLE_EQ(w.expectedArcLength(5.0), 5.0);
  EXPECT_DOUBLE_EQ(w.expectedArcLength(9.0), 5.0);
  EXPECT_DOUBLE_EQ(w.expectedArcLength(11.5), 7.5);
  EXPECT_EQ(w.plannedTimesAt(5.0).first, 5.0);
  EXPECT_EQ(w.plannedTimesAt(5.0).second, 9.0);
}

TEST_F(ExecutionMonitorTest, DelaysWithinTheTolerancesAreOnPlan) {
  // At 1 (s = 5 m), anywhere in its zone (±1 m): the plan has the centre
  // there from 4 to 6 s.
  for (const auto& [t, delay] : std::vector<std::pair<double, double>>{{5.0, 0.0}, {6.0, 0.0}, {7.0, 1.0},
                                                                         {8.0, 2.0}, {3.5, -0.5}, {2.0, -2.0}}) {
    const auto check = monitor.check(plan, RailPosition::atStation(1), t);
    ASSERT_TRUE(check);
    EXPECT_EQ(check->progress, Progress::OnPlan) << t;
    EXPECT_DOUBLE_EQ(check->delay_s, delay) << t;
    EXPECT_EQ(check->station, 1u);
    EXPECT_EQ(check->visit, 1u);
  }
  // Standing at the start until it leaves, parked at the goal after it arrives.
  EXPECT_EQ(monitor.check(plan, RailPosition::atStation(0), -30.0)->progress, Progress::OnPlan);
  EXPECT_EQ(monitor.check(plan, RailPosition::atStation(3), 500.0)->delay_s, 0.0);
}

TEST_F(ExecutionMonitorTest, BehindByMoreThanTheToleranceIsLate) {
  const auto check = monitor.check(plan, RailPosition::atStation(1), 9.0);
  ASSERT_TRUE(check);
  EXPECT_EQ(check->progress, Progress::Late);
  EXPECT_DOUBLE_EQ(check->delay_s, 3.0);  // the plan's centre left 1's zone at 6 s
  // On the segment 1-2, 2.5 m from 1 (the plan has it within 1 m of there until 8.5 s).
  const auto segment = *map.findSegment(1, 2);
  ASSERT_EQ(map.segment(segment).a, 1u);
  const auto on = monitor.check(plan, RailPosition::onSegment(segment, 2.5), 11.0);
  ASSERT_TRUE(on);
  EXPECT_EQ(on->progress, Progress::Late);
  EXPECT_DOUBLE_EQ(on->delay_s, 2.5);
  EXPECT_DOUBLE_EQ(on->arc_length_m, 7.5);
  EXPECT_EQ(on->station, 2u);  // its front (0.5 m ahead of its centre) is driving into 2
  // Still at its start 3 s after it should have left its zone (at 1 s).
  EXPECT_EQ(monitor.check(plan, RailPosition::atStation(0), 4.0)->progress, Progress::Late);
  EXPECT_EQ(monitor.check(plan, RailPosition::atStation(0), 3.0)->progress, Progress::OnPlan);
}

TEST_F(ExecutionMonitorTest, AheadByMoreThanTheToleranceIsAhead) {
  const auto check = monitor.check(plan, RailPosition::atStation(2), 6.0);
  ASSERT_TRUE(check);
  EXPECT_EQ(check->progress, Progress::Ahead);
  EXPECT_DOUBLE_EQ(check->delay_s, -3.0);  // the plan's centre enters 2's zone at 9 s
  EXPECT_EQ(monitor.check(plan, RailPosition::atStation(3), 11.0)->progress, Progress::Ahead);
  EXPECT_EQ(monitor.check(plan, RailPosition::atStation(3), 13.0)->progress, Progress::OnPlan);
}

TEST_F(ExecutionMonitorTest, PositionsOffTheRouteOrMalformed) {
  const auto other = gridMap(4, 2);  // the same line plus a second row
  const timing::Itinerary on_other = timed(other, k, 1, {0, 1, 2, 3}, 0.0);
  const ExecutionMonitor m(other, k, 2.0, 2.0);
  EXPECT_FALSE(m.check(on_other, RailPosition::atStation(5), 5.0));
  EXPECT_FALSE(m.check(on_other, RailPosition::onSegment(*other.findSegment(0, 4), 1.0), 5.0));
  EXPECT_THROW(monitor.check(plan, RailPosition::onSegment(0, 7.0), 5.0), std::invalid_argument);
  EXPECT_THROW(monitor.check(plan, RailPosition::onSegment(0, -1.0), 5.0), std::invalid_argument);
  EXPECT_THROW(monitor.check(plan, RailPosition{}, 5.0), std::invalid_argument);
  EXPECT_THROW(monitor.check(plan, RailPosition::atStation(1), std::nan("")), std::invalid_argument);
  EXPECT_THROW(monitor.check(plan, RailPosition::atStation(17), 5.0), std::out_of_range);
  EXPECT_THROW(ExecutionMonitor(map, k, 0.0, 1.0), std::invalid_argument);
}

TEST_F(ExecutionMonitorTest, ALateEventKeepsThePlanUpToWhereTheRobotIs) {
  // At 1 three seconds late at 9 s: the plan's front left 1 at 6.5 − 1 = 5.5 s,
  // so the event is dated then, at 1, delay 3.
  const auto check = *monitor.check(plan, RailPosition::atStation(1), 9.0);
  const auto event = monitor.lateEvent(plan, check, 9.0, -kInfiniteTime);
  ASSERT_TRUE(event);
  EXPECT_EQ(event->where, 1u);
  EXPECT_DOUBLE_EQ(event->delay, 3.0);
  EXPECT_DOUBLE_EQ(event->now, 5.5);
  EXPECT_TRUE(event->exact);
  // Driving into 2, 3 s late, while the plan has its front in 2's zone: dated at the report.
  const auto driving = *monitor.check(plan, RailPosition::onSegment(*map.findSegment(1, 2), 1.5), 10.25);
  ASSERT_EQ(driving.progress, Progress::Late);
  EXPECT_DOUBLE_EQ(driving.delay_s, 2.75);
  ASSERT_EQ(driving.station, 2u);
  const auto at_report = monitor.lateEvent(plan, driving, 10.25, -kInfiniteTime);
  ASSERT_TRUE(at_report);
  EXPECT_EQ(at_report->where, 2u);
  EXPECT_DOUBLE_EQ(at_report->now, 10.25);  // its front leaves 2 at 11.5 − 1 s
  // The last event came after the plan had it leave 1: the coordinator's view then.
  const auto after = monitor.lateEvent(plan, check, 9.0, 7.0);
  ASSERT_TRUE(after);
  EXPECT_FALSE(after->exact);
  EXPECT_EQ(after->where, 2u);
  EXPECT_EQ(after->now, 7.0);
  EXPECT_DOUBLE_EQ(after->delay, 3.0);  // 2's window can take it (its front out 5.5 m on: 14.5 s, not 10.5 s)
  // Late on its way into its goal: no event.
  const auto last = *monitor.check(plan, RailPosition::atStation(3), 20.0);
  EXPECT_EQ(last.progress, Progress::OnPlan);
  const auto into_goal = *monitor.check(plan, RailPosition::onSegment(*map.findSegment(2, 3), 3.0), 17.0);
  ASSERT_EQ(into_goal.progress, Progress::Late);
  EXPECT_FALSE(monitor.lateEvent(plan, into_goal, 17.0, -kInfiniteTime));
}

TEST_F(ExecutionMonitorTest, PositionsFromARailLocalizerEstimate) {
  localization::RailEstimate estimate;
  estimate.segment = *map.findSegment(1, 2);
  estimate.segment_fraction = 0.5;
  const RailPosition p = RailPosition::fromEstimate(estimate, map);
  EXPECT_EQ(p.segment, estimate.segment);
  EXPECT_DOUBLE_EQ(p.offset_m, 2.5);
  EXPECT_EQ(p.station, common::kNoStation);
  // As the messages give it: metres past one end.
  const auto seg = *map.findSegment(1, 2);
  EXPECT_DOUBLE_EQ(RailPosition::onSegmentFrom(map, seg, 2, 1.0).offset_m, 4.0);
  EXPECT_DOUBLE_EQ(RailPosition::onSegmentFrom(map, seg, 1, 1.0).offset_m, 1.0);
  EXPECT_THROW(RailPosition::onSegmentFrom(map, seg, 3, 1.0), std::invalid_argument);
  const auto check = monitor.checkArcLength(plan, 7.5, 7.5);
  EXPECT_EQ(check.progress, Progress::OnPlan);
  EXPECT_EQ(check.delay_s, 0.0);
}

}  // namespace
}  // namespace rail_planner::session

namespace rail_planner::session {
namespace {

// The live demo's re-planning loop: after an inexact event moved 2's window,
// the robot drives on from 1 behind the fixed windows before 2. Each report
// is late against them (3 s); 2 waits for it but 1 s short, within the
// tolerance: no further event (measured where the robot is, every report
// delayed 2 by another 3 s).
TEST_F(ExecutionMonitorTest, AnInexactEventIsNotRepeatedOnceTheWindowWaits) {
  const auto check = *monitor.check(plan, RailPosition::atStation(1), 9.0);
  const auto first = monitor.lateEvent(plan, check, 9.0, 7.0);
  ASSERT_TRUE(first);
  ASSERT_FALSE(first->exact);
  ASSERT_EQ(first->where, 2u);
  // The coordinator's answer: 2 and everything after it 3 s later.
  timing::Itinerary delayed = plan;
  delayed.visits[2].t_out += first->delay;
  delayed.visits[3].t_in += first->delay;
  delayed.arrival += first->delay;
  const auto segment = *map.findSegment(1, 2);
  for (const double t : {10.0, 11.0, 12.0}) {
    const double offset = t - 9.0;  // on at 1 m/s from 1, where it was at 9 s
    const auto driving = *monitor.check(delayed, RailPosition::onSegment(segment, offset), t);
    EXPECT_EQ(driving.progress, Progress::Late) << t;  // behind the fixed windows before 2
    EXPECT_FALSE(monitor.lateEvent(delayed, driving, t, 7.0)) << "another event at " << t << " s";
  }
  // Slower than that (stopped short of 2): late at 2 too, an event again.
  const auto stopped = *monitor.check(delayed, RailPosition::onSegment(segment, 1.0), 16.0);
  const auto again = monitor.lateEvent(delayed, stopped, 16.0, 7.0);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->where, 2u);
  EXPECT_GT(again->delay, 2.0);
}

}  // namespace
}  // namespace rail_planner::session

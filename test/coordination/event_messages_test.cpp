// The coordinator's texts (internal::EventMessages): stations by their map
// ids (not indices), times with one decimal, and the wording the reports and
// the scenario tables print.
#include <gtest/gtest.h>

#include <cmath>

#include "coordination/internal/event_messages.hpp"

namespace rail_planner::coordination {
namespace {

using internal::EventMessages;
using timing::Conflict;
using timing::ConflictKind;
using internal::formatTime;

/// Three stations in a row whose ids (101, 102, 103) differ from their indices.
track::TrackMap row() {
  track::TrackMap map;
  for (int i = 0; i < 3; ++i) map.addStation({101 + i, track::StationKind::Junction, {5.0 * i, 0.0}, ""});
  map.addSegment(0, 1);
  map.addSegment(1, 2);
  return map;
}

TEST(EventMessagesTest, TimesHaveOneDecimalAndInfinityInWords) {
  EXPECT_EQ(formatTime(42.5), "42.5");
  EXPECT_EQ(formatTime(3.04), "3.0");
  EXPECT_EQ(formatTime(0.0), "0.0");
  EXPECT_EQ(formatTime(common::kInfiniteTime), "inf");
  EXPECT_EQ(formatTime(-common::kInfiniteTime), "-inf");
}

TEST(EventMessagesTest, PlacesAreNamedByStationIds) {
  const auto map = row();
  const EventMessages text(map);
  Conflict at_station;
  at_station.kind = ConflictKind::Node;
  at_station.robots = {1, 2};
  at_station.station = 1;
  at_station.t_begin = 23.5;
  EXPECT_EQ(text.place(at_station), "station 102");
  EXPECT_EQ(text.conflict(1, at_station), "node conflict with robot 2 at station 102 at 23.5 s");
  EXPECT_EQ(text.conflict(2, at_station), "node conflict with robot 1 at station 102 at 23.5 s");

  Conflict on_segment;
  on_segment.kind = ConflictKind::OppositeDirection;
  on_segment.robots = {3, 4, 5};
  on_segment.from = 2;
  on_segment.to = 1;
  on_segment.t_begin = 7.25;
  EXPECT_EQ(text.place(on_segment), "segment 103-102");
  EXPECT_EQ(text.conflict(4, on_segment),
            "opposite_direction conflict with robot 3, 5 at segment 103-102 at 7.2 s");

  Conflict nowhere;
  nowhere.kind = ConflictKind::Closure;
  nowhere.robots = {6};
  EXPECT_EQ(text.conflict(6, nowhere), "closure conflict at the track at 0.0 s");

  timing::Closure station;
  station.resource = timing::Closure::Resource::Station;
  station.index = 2;
  timing::Closure segment;
  segment.resource = timing::Closure::Resource::Segment;
  segment.index = 1;  // 102-103
  EXPECT_EQ(text.resource(station), "station 103");
  EXPECT_EQ(text.resource(segment), "segment 102-103");
  EXPECT_EQ(text.faultChange({station, segment}),
            "broke down; priority 0, station 103, segment 102-103 closed");
  EXPECT_EQ(text.crossesFault(segment, 3), "its route crosses segment 102-103, closed by robot 3's fault");
  EXPECT_EQ(text.crossesStranded(station, 4), "its route crosses station 103, where robot 4 is stranded");
}

TEST(EventMessagesTest, EventTitles) {
  const auto map = row();
  const EventMessages text(map);
  EXPECT_EQ(text.lateEvent(6, 1, 20.0, 40.0), "robot 6 late by 20.0 s at station 102 (known at 40.0 s)");
  EXPECT_EQ(text.faultEvent(3, 42.5), "fault of robot 3 at 42.5 s");
  EXPECT_EQ(text.faultClearedEvent(3, 150.0), "fault of robot 3 cleared at 150.0 s");
  EXPECT_EQ(text.requestEvent(7, 0, 2, 130.0), "new request: robot 7 from station 101 to 103 at 130.0 s");
  EXPECT_EQ(text.removedEvent(6, 150.0), "robot 6 removed at 150.0 s");
  EXPECT_EQ(text.horizonEvent(true, 90.0, 30.0), "planning window moved on to 90.0 s (at 30.0 s)");
  EXPECT_EQ(text.horizonEvent(false, common::kInfiniteTime, 30.0),
            "no planning horizon: the time (30.0 s) is recorded");
}

TEST(EventMessagesTest, ReasonsCarryTheEventAndTheCascade) {
  const auto map = row();
  const EventMessages text(map);
  Conflict c;
  c.kind = ConflictKind::Occupying;
  c.robots = {2, 1};
  c.station = 0;
  c.t_begin = 12.0;
  EXPECT_EQ(
      text.meetsEventRobot(2, c, 1, text.lateHappened(0)),
      "occupying conflict with robot 1 at station 101 at 12.0 s with robot 1, which is late at station 101");
  EXPECT_EQ(text.yieldsToEventRobot(2, c, 1, text.addedHappened()),
            "occupying conflict with robot 1 at station 101 at 12.0 s with robot 1, which was just added and "
            "has the higher priority");
  EXPECT_EQ(text.yieldsToHigher(2, c, 1),
            "occupying conflict with robot 1 at station 101 at 12.0 s with robot 1, which has the higher "
            "priority and no other way");
  EXPECT_EQ(text.brakes(2, c), "it brakes: occupying conflict with robot 1 at station 101 at 12.0 s on the way "
                               "it is committed to");
  EXPECT_EQ(text.withinWindow(2, c),
            "occupying conflict with robot 1 at station 101 at 12.0 s, now within the planning window");
  EXPECT_EQ(text.standsInTheWay(5, 1, true),
            "robot 5 has no feasible plan and stands at station 102 on its route");
  EXPECT_EQ(text.standsInTheWay(5, 1, false), "robot 5 has no feasible plan and stands at station 102");
  EXPECT_EQ(text.makesWayFor(5, 1), "steps aside from station 102 for robot 5, stopped on the segment before it");
  EXPECT_EQ(EventMessages::plannedJointly(true, 2, true),
            "no plan fitted around the others (a knot: robots each waiting on the next); planned jointly with 2 "
            "other robots by the config-space solver");
  EXPECT_EQ(EventMessages::plannedJointly(false, 1, false),
            "it stood in the way of a robot with no plan; planned jointly with 1 other robot by the "
            "config-space solver");
  EXPECT_EQ(text.held("why", "dw", "rp", false, 1),
            "why; no feasible plan (delay waiting: dw; replanning: rp), it stands at station 102");
  EXPECT_EQ(text.held("why", "dw", "rp", true, 2),
            "why; no feasible plan (delay waiting: dw; replanning: rp), it clears the way to station 103 and "
            "waits there");
  EXPECT_EQ(text.carriesOn("its fault was cleared", true, 1),
            "its fault was cleared; it carries on from station 102");
  EXPECT_EQ(text.carriesOn("robot 3's fault was cleared", false, 1),
            "robot 3's fault was cleared; it carries on");
  EXPECT_EQ(text.faultOfOtherCleared(3), "robot 3's fault was cleared");
  EXPECT_EQ(text.stoppedOnSegment(4, 0, 1), "robot 4 has stopped on segment 101-102");
  EXPECT_EQ(text.stuckOnSegment("why", 2), "why; station 103 ahead is held for good, it stays on the segment");
  EXPECT_EQ(EventMessages::plannedBeforeLower("why"), "why (planned before the lower robots in its way)");
  EXPECT_EQ(text.lateChange(1, 20.0), "it leaves station 102 20.0 s later than planned");
  EXPECT_EQ(text.appearsChange(0, 3.0), "appears at station 101 at 3.0 s");
  EXPECT_EQ(text.goalCutOff(2), "station 103 cannot be reached while the track stays closed");
  EXPECT_EQ(EventMessages::plannerFailed("interrupted", ""), "planner: interrupted");
  EXPECT_EQ(EventMessages::plannerFailed("no_route", "goal cut off"), "planner: no_route (goal cut off)");
}

}  // namespace
}  // namespace rail_planner::coordination

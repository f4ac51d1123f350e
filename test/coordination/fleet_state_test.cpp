// The fleet state alone (internal::FleetState) on a hand-built line: where a
// robot is at a time, what of its plan is committed, where it stops and what
// that closes, who meets a closure, when a station is free again, and its
// input errors. No rule, no cascade.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "coordination/fixtures.hpp"
#include "coordination/internal/fleet_state.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using internal::FleetState;
using internal::RobotRecord;
using test::demoKinematics;
using test::gridMap;

/// Five stations in a row (indices 0..4, ids 1..5, 5 m apart).
struct Line {
  track::TrackMap map = gridMap(5, 1);
  FleetState fleet{map, demoKinematics(), CoordinatorOptions{}};

  /// Robot `id` planned on `route` from `departure`, reserved.
  RobotRecord& add(common::RobotId id, const std::vector<StationIndex>& route, double departure = 0.0) {
    RobotRecord r;
    r.request = test::request(id, static_cast<int>(id), route.front(), route.back());
    r.priority = static_cast<int>(id);
    r.itinerary = test::timed(map, fleet.kinematics, id, route, departure);
    r.intended_route = route;
    auto& inserted = fleet.robots.emplace(id, r).first->second;
    fleet.reserve(inserted.itinerary);
    return inserted;
  }
};

TEST(FleetStateTest, PositionIsTheZoneItIsInOrDrivesInto) {
  Line line;
  const RobotRecord& r = line.add(1, {0, 1, 2, 3});
  const auto& visits = r.itinerary.visits;
  const auto at_start = line.fleet.position(r, 0.0);
  EXPECT_EQ(at_start.index, 0u);
  EXPECT_EQ(at_start.anchor.station, 0u);
  EXPECT_TRUE(at_start.anchor.prefix.empty());
  EXPECT_FALSE(at_start.at_goal);
  // Its rear has left the start zone: it drives into station 1.
  const auto driving = line.fleet.position(r, visits[0].t_out + 0.1);
  EXPECT_EQ(driving.index, 1u);
  EXPECT_EQ(driving.anchor.station, 1u);
  ASSERT_EQ(driving.anchor.prefix.size(), 1u);
  EXPECT_DOUBLE_EQ(driving.anchor.t_in, visits[1].t_in);
  EXPECT_DOUBLE_EQ(driving.anchor.earliest_departure, visits[0].t_out + 0.1);
  const auto parked = line.fleet.position(r, r.itinerary.arrival + 10.0);
  EXPECT_TRUE(parked.at_goal);
  EXPECT_EQ(parked.index, 3u);
  EXPECT_EQ(parked.commit_until, kInfiniteTime);
  EXPECT_EQ(line.fleet.routeFrom(r, driving), (std::vector<StationIndex>{1, 2, 3}));
}

TEST(FleetStateTest, CommittedIsThePlanUpToWhereItIsHeldAsLittleAsItMust) {
  Line line;
  const RobotRecord& r = line.add(1, {0, 1, 2, 3});
  const auto& visits = r.itinerary.visits;
  const double t = visits[0].t_out + 0.1;
  const auto committed = line.fleet.committed(r, t);
  ASSERT_EQ(committed.visits.size(), 2u);
  EXPECT_DOUBLE_EQ(committed.visits[0].t_out, visits[0].t_out);
  EXPECT_GE(committed.visits[1].t_out, visits[1].t_in);
  EXPECT_LE(committed.visits[1].t_out, visits[1].t_out);
  // Parked: all of it.
  EXPECT_EQ(line.fleet.committed(r, r.itinerary.arrival + 1.0).visits.size(), 4u);
}

TEST(FleetStateTest, ParkingLeavesOnlyTheCommittedPartInTheTable) {
  Line line;
  RobotRecord& r = line.add(1, {0, 1, 2, 3});
  EXPECT_FALSE(line.fleet.table.stationHolds(3).empty());
  line.fleet.park(r, 0.0, /*initial=*/false);
  EXPECT_TRUE(line.fleet.table.stationHolds(3).empty());
  EXPECT_TRUE(line.fleet.table.stationHolds(2).empty());
  EXPECT_FALSE(line.fleet.table.stationHolds(0).empty());
  line.fleet.park(r, 0.0, /*initial=*/true);  // its start window only
  ASSERT_EQ(line.fleet.table.stationHolds(0).size(), 1u);
  EXPECT_DOUBLE_EQ(line.fleet.table.stationHolds(0).front().t_out, line.fleet.model.startExit());
}

TEST(FleetStateTest, AStopInAZoneClosesTheStationAndOnTrackTheSegment) {
  Line line;
  RobotRecord& r = line.add(1, {0, 1, 2, 3});
  const auto visits = r.itinerary.visits;
  // In the zone of station 1 (in, front not out).
  const double in_zone = visits[1].t_in + 0.1;
  RobotRecord copy = r;
  const auto stop = line.fleet.stopAt(copy, in_zone);
  ASSERT_EQ(stop.itinerary.visits.size(), 2u);
  EXPECT_EQ(stop.itinerary.visits.back().t_out, kInfiniteTime);
  ASSERT_FALSE(stop.closures.empty());
  EXPECT_EQ(stop.closures.front().resource, timing::Closure::Resource::Station);
  EXPECT_EQ(stop.closures.front().index, 1u);
  EXPECT_EQ(stop.closures.front().cause, 1);
  EXPECT_FALSE(copy.stopped_on_segment);
  // Between the zones of 1 and 2: on segment 1-2, heading for 2.
  const double on_track = (visits[1].t_out + visits[2].t_in) / 2.0;
  const auto on_segment = line.fleet.stopAt(r, on_track);
  ASSERT_EQ(on_segment.closures.size(), 1u);
  EXPECT_EQ(on_segment.closures.front().resource, timing::Closure::Resource::Segment);
  EXPECT_EQ(on_segment.closures.front().index, *line.map.findSegment(1, 2));
  EXPECT_TRUE(r.stopped_on_segment);
  EXPECT_EQ(r.stop_next, 2u);
  EXPECT_NEAR(r.stop_remaining, visits[2].t_in - on_track, 1e-9);
  EXPECT_EQ(r.intended_route, (std::vector<StationIndex>{2, 3}));
}

TEST(FleetStateTest, RobotsMeetingAClosureAreTheOthersWhosePlansCrossIt) {
  Line line;
  line.add(1, {0, 1});
  line.add(2, {4, 3, 2});
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Station;
  closure.index = 2;
  closure.from = 0.0;
  closure.cause = 1;
  EXPECT_EQ(line.fleet.robotsMeeting(closure), (std::vector<common::RobotId>{2}));
  closure.cause = 2;  // the cause itself is never listed
  EXPECT_TRUE(line.fleet.robotsMeeting(closure).empty());
  closure.cause = 1;
  closure.index = 0;  // robot 1's own start: nobody else
  EXPECT_TRUE(line.fleet.robotsMeeting(closure).empty());
}

TEST(FleetStateTest, AStationParkedForGoodIsNeverFreeAgain) {
  Line line;
  const RobotRecord& r = line.add(1, {0, 1});
  EXPECT_FALSE(line.fleet.firstFreeArrival(1, r.itinerary.arrival + 5.0, /*park=*/false).has_value());
  const auto free = line.fleet.firstFreeArrival(3, 7.0, /*park=*/true);
  ASSERT_TRUE(free.has_value());
  EXPECT_DOUBLE_EQ(*free, 7.0);
}

TEST(FleetStateTest, UnknownRobotsAndTimeGoingBackAreErrors) {
  Line line;
  line.add(1, {0, 1});
  EXPECT_EQ(&line.fleet.record(1, "status"), &line.fleet.robots.at(1));
  try {
    line.fleet.record(9, "status");
    FAIL() << "no error for an unknown robot";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "[Coordinator::status] unknown robot 9");
  }
  line.fleet.advance(10.0, "robotFault");
  EXPECT_DOUBLE_EQ(line.fleet.now, 10.0);
  EXPECT_THROW(line.fleet.advance(5.0, "robotFault"), std::invalid_argument);
  EXPECT_THROW(line.fleet.advance(kInfiniteTime, "robotFault"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(line.fleet.now, 10.0);  // unchanged by the errors
}

// A robot its plan has standing centred in a zone (waiting there) that is
// re-planned then cannot have its rear out of the zone at once: it sets off
// from the centre, half a pass (t_0 at a start) before its rear is out. A
// re-plan at t had it leave at t (fab20k, 200 robots: a robot re-planned by
// a roll while it waited in a spur left 1.2 s after its window, and the
// robot that came in next met it there).
TEST(FleetStateTest, ARobotStandingInAZoneIsReplannedToLeaveNoSoonerThanItCan) {
  Line line;
  RobotRecord& r = line.add(1, {0, 1, 2, 3, 4});
  r.itinerary = test::timed(line.map, line.fleet.kinematics, 1, {0, 1, 2, 3, 4}, 0.0, {0.0, 0.0, 10.0, 0.0, 0.0});
  const auto& visits = r.itinerary.visits;
  const timing::WindowModel& model = line.fleet.model;
  const double t = visits[2].t_in + model.straightPass() / 2.0 + 4.0;  // waiting at station 2
  ASSERT_LT(t + model.exitFromCentre(timing::PassKind::Straight), visits[2].t_out);
  const auto p = line.fleet.position(r, t);
  ASSERT_EQ(p.index, 2u);
  EXPECT_DOUBLE_EQ(p.anchor.centred_at, t);
  const reservation::ReservationTable empty(line.map, line.fleet.kinematics);
  const auto again = scheduleFixedRoute(line.map, model, empty, p.anchor, {2, 3, 4}, 1, 1, nullptr);
  ASSERT_TRUE(again) << again.reason;
  EXPECT_NEAR(again.itinerary.visits[2].t_out, t + model.exitFromCentre(timing::PassKind::Straight), 1e-9);
  // Re-planned while its plan has it on its way out already: its exit stays.
  const double leaving = visits[2].t_out - model.exitFromCentre(timing::PassKind::Straight) + 0.2;
  ASSERT_EQ(line.fleet.position(r, leaving).index, 2u);
  const auto q = line.fleet.position(r, leaving);
  const auto kept = scheduleFixedRoute(line.map, model, empty, q.anchor, {2, 3, 4}, 1, 1, nullptr);
  ASSERT_TRUE(kept) << kept.reason;
  EXPECT_NEAR(kept.itinerary.visits[2].t_out, visits[2].t_out, 1e-9);
}

}  // namespace
}  // namespace rail_planner::coordination

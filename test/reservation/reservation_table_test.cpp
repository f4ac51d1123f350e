#include "rail_planner/reservation/reservation_table.hpp"

#include <gtest/gtest.h>

#include "rail_planner/timing/route_timing.hpp"
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::reservation {
namespace {

using common::kInfiniteTime;
using common::StationIndex;

track::Kinematics kinematics() { return test::kinematics(1.0, 0.5, 0.5, 0.4, 2); }

// 0 —1m— 1 —10m— 2 —1m— 3   (segment 1-2 holds two robots per direction)
track::TrackMap lineMap() { return test::lineMap({0, 1, 11, 12}); }

timing::Itinerary itineraryOf(common::RobotId robot, const std::vector<timing::Visit>& visits) {
  timing::Itinerary itinerary;
  itinerary.robot = robot;
  itinerary.visits = visits;
  return itinerary;
}

TEST(ReservationTableTest, SafeIntervalsAreTheGapsBetweenHolds) {
  const auto map = lineMap();
  ReservationTable table(map, kinematics());
  table.reserve(itineraryOf(1, {{1, 5.0, 6.0}}));
  table.reserve(itineraryOf(2, {{1, 6.0, 8.0}}));  // touches robot 1's window
  table.reserve(itineraryOf(3, {{1, 10.0, kInfiniteTime}}));
  const auto gaps = table.safeIntervals(1);
  ASSERT_EQ(gaps.size(), 3u);
  EXPECT_EQ(gaps[0], (SafeInterval{-kInfiniteTime, 5.0}));
  EXPECT_EQ(gaps[1], (SafeInterval{6.0, 6.0}));  // zero length between touching windows
  EXPECT_EQ(gaps[2], (SafeInterval{8.0, 10.0}));
  EXPECT_TRUE(table.isStationFree(1, 8.0, 10.0));
  EXPECT_FALSE(table.isStationFree(1, 7.9, 9.0));
  EXPECT_FALSE(table.isStationFree(1, 9.0, 10.1));
  EXPECT_TRUE(table.isStationFree(1, 0.0, 5.0));
  ASSERT_TRUE(table.permanentHold(1).has_value());
  EXPECT_EQ(table.permanentHold(1)->robot, 3);
  EXPECT_FALSE(table.permanentHold(0).has_value());
  // Only the gaps overlapping the query range.
  EXPECT_EQ(table.safeIntervals(1, 7.0, 9.0).size(), 1u);
  EXPECT_EQ(table.gapContaining(1, 5.5), std::nullopt);
  EXPECT_EQ(table.gapContaining(1, 5.0), std::optional<std::size_t>(0));
}

TEST(ReservationTableTest, OverlappingClosureHidesTheGapsItCovers) {
  const auto map = lineMap();
  ReservationTable table(map, kinematics());
  table.reserve(itineraryOf(1, {{2, 5.0, 6.0}}));
  table.reserve(itineraryOf(2, {{2, 8.0, 9.0}}));
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Station;
  closure.index = 2;
  closure.from = 4.0;
  closure.until = 12.0;
  closure.cause = 7;
  table.addClosure(closure);
  const auto gaps = table.safeIntervals(2);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0], (SafeInterval{-kInfiniteTime, 4.0}));
  EXPECT_EQ(gaps[1], (SafeInterval{12.0, kInfiniteTime}));
  EXPECT_FALSE(table.release(7));  // closures are not the robot's reservations
  EXPECT_EQ(table.removeClosures(7), 1u);
  EXPECT_EQ(table.safeIntervals(2).size(), 3u);
  EXPECT_TRUE(table.closures().empty());
}

TEST(ReservationTableTest, ReserveStoresTheRouteTimingOccupancies) {
  const auto map = lineMap();
  const auto k = kinematics();
  ReservationTable table(map, k);
  const timing::WindowModel model(k);
  const auto timing = timing::computeRouteTiming(map, model, {0, 1, 2, 3}, 2.0, {0.0, 1.0, 0.0, 0.0});
  timing::Itinerary itinerary;
  itinerary.robot = 4;
  for (const auto& window : timing.stations) itinerary.visits.push_back({window.station, window.t_in, window.t_out});
  table.reserve(itinerary);
  EXPECT_EQ(table.holdCount(), 4u);
  EXPECT_EQ(table.passageCount(), 3u);
  for (const auto& occupancy : timing.segments) {
    const auto& lane = table.passages(occupancy.segment, occupancy.from);
    ASSERT_EQ(lane.size(), 1u);
    EXPECT_DOUBLE_EQ(lane[0].enter, occupancy.t_enter);
    EXPECT_DOUBLE_EQ(lane[0].exit, occupancy.t_exit);
    EXPECT_TRUE(table.passages(occupancy.segment, occupancy.to).empty());
  }
  EXPECT_TRUE(table.release(4));
  EXPECT_EQ(table.holdCount(), 0u);
  EXPECT_EQ(table.passageCount(), 0u);
  EXPECT_FALSE(table.hasReservations(4));
}

TEST(ReservationTableTest, ReserveRejectsNonAdjacentVisitsWithoutSideEffects) {
  const auto map = lineMap();
  ReservationTable table(map, kinematics());
  EXPECT_THROW(table.reserve(itineraryOf(1, {{0, 0.0, 1.0}, {2, 3.0, kInfiniteTime}})),
               std::invalid_argument);
  EXPECT_EQ(table.holdCount(), 0u);
  EXPECT_THROW(table.reserve(itineraryOf(1, {{9, 0.0, 1.0}})), std::out_of_range);
}

// Robot 1 drives 1 → 2 on the long segment (passage [enter, exit]).
ReservationTable tableWithPassage(const track::TrackMap& map, double t_out_1) {
  ReservationTable table(map, kinematics());
  const double gap = table.windowModel().segmentGap(10.0);
  const double ts = table.windowModel().straightPass();
  table.reserve(itineraryOf(1, {{1, t_out_1 - ts, t_out_1}, {2, t_out_1 + gap, kInfiniteTime}}));
  return table;
}

TEST(ReservationTableTest, OppositeDirectionWaitsUntilTheSegmentIsClear) {
  const auto map = lineMap();
  const auto table = tableWithPassage(map, 10.0);
  const auto& lane = table.passages(1, 1);
  ASSERT_EQ(lane.size(), 1u);
  const double enter = lane[0].enter;
  const double exit = lane[0].exit;
  EXPECT_DOUBLE_EQ(enter, 9.6);
  // The other way: any overlap, even touching, is refused.
  EXPECT_FALSE(table.canEnterSegment(1, 2, exit, exit + 9.0));
  EXPECT_FALSE(table.canEnterSegment(1, 2, enter - 9.0, enter));
  EXPECT_TRUE(table.canEnterSegment(1, 2, enter - 9.5, enter - 0.01));
  const auto earliest = table.earliestSegmentEntry(1, 2, 0.0, kInfiniteTime, 9.0);
  ASSERT_TRUE(earliest.has_value());
  EXPECT_DOUBLE_EQ(*earliest, 0.0);  // fits before
  const auto after = table.earliestSegmentEntry(1, 2, 1.0, kInfiniteTime, 9.0);
  ASSERT_TRUE(after.has_value());
  EXPECT_GT(*after, exit);
  EXPECT_LT(*after, exit + 1e-3);
  EXPECT_FALSE(table.earliestSegmentEntry(1, 2, 1.0, 15.0, 9.0).has_value());
}

TEST(ReservationTableTest, ZeroLengthOppositePassagesAtOneInstantConflict) {
  // MAPF swap: two zero-length passages at the same instant.
  track::TrackMap map;
  map.addStation({1, track::StationKind::Junction, {0, 0}, ""});
  map.addStation({2, track::StationKind::Junction, {1, 0}, ""});
  map.addSegment(0, 1);
  track::Kinematics k;
  k.straight_speed_mps = 1.0;
  k.turn_speed_mps = 1.0;
  k.station_zone_m = 1.0;
  k.robot_length_m = 0.0;
  k.turn_angle_deg = 180.0;
  ReservationTable table(map, k);
  table.reserve(itineraryOf(1, {{0, 0.0, 0.5}, {1, 0.5, kInfiniteTime}}));
  EXPECT_FALSE(table.canEnterSegment(0, 1, 0.5, 0.5));
  EXPECT_TRUE(table.canEnterSegment(0, 0, 1.5, 1.5));  // following, same direction
  EXPECT_TRUE(table.canEnterSegment(0, 1, 0.4, 0.4));
}

TEST(ReservationTableTest, CapacityAdmitsTheNextRobotWhenTheFirstLeaves) {
  const auto map = lineMap();
  ReservationTable table(map, kinematics());
  ASSERT_EQ(table.segmentCapacity(1), 2);
  ASSERT_EQ(table.segmentCapacity(0), 2);  // floor(1 / 0.5) = 2
  const double gap = table.windowModel().segmentGap(10.0);
  const double ts = table.windowModel().straightPass();
  table.reserve(itineraryOf(1, {{1, 0.0, ts}, {2, ts + gap, kInfiniteTime}}));
  table.reserve(itineraryOf(2, {{1, ts, 2 * ts}, {2, 2 * ts + gap, 3 * ts + gap}}));
  const auto& lane = table.passages(1, 1);
  ASSERT_EQ(lane.size(), 2u);
  const double duration = lane[0].exit - lane[0].enter;
  // A third robot right behind would make three at once: it must wait until the first is off.
  EXPECT_FALSE(table.canEnterSegment(1, 1, lane[1].enter + ts, lane[1].enter + ts + duration));
  const auto earliest = table.earliestSegmentEntry(1, 1, lane[1].enter + ts, kInfiniteTime, duration);
  ASSERT_TRUE(earliest.has_value());
  EXPECT_DOUBLE_EQ(*earliest, lane[0].exit);
  EXPECT_TRUE(table.canEnterSegment(1, 1, lane[0].exit, lane[0].exit + duration));
}

TEST(ReservationTableTest, FifoForbidsLeavingAfterSomeoneWhoEnteredLater) {
  const auto map = lineMap();
  ReservationTable table(map, kinematics());
  table.reserve(itineraryOf(1, {{1, 0.0, 10.0}, {2, 10.0 + table.windowModel().segmentGap(10.0), kInfiniteTime}}));
  const auto& lane = table.passages(1, 1);
  ASSERT_EQ(lane.size(), 1u);
  // Entering before robot 1 but leaving after it (a slower passage) is refused ...
  EXPECT_FALSE(table.canEnterSegment(1, 1, lane[0].enter - 1.0, lane[0].exit + 1.0));
  // ... entering after it but leaving before it too.
  EXPECT_FALSE(table.canEnterSegment(1, 1, lane[0].enter + 1.0, lane[0].exit - 0.5));
  EXPECT_TRUE(table.canEnterSegment(1, 1, lane[0].enter + 1.0, lane[0].exit + 1.0));
  // A passage 1 s longer entering 0.5 s before robot 1 would be overtaken by
  // it: the earliest entry from there is just behind robot 1 ...
  const double duration = lane[0].exit - lane[0].enter + 1.0;
  const auto earliest = table.earliestSegmentEntry(1, 1, lane[0].enter - 0.5, kInfiniteTime, duration);
  ASSERT_TRUE(earliest.has_value());
  EXPECT_GT(*earliest, lane[0].enter);
  EXPECT_LT(*earliest, lane[0].enter + 1e-3);
  // ... while entering 2 s before it, it is off the segment before robot 1 leaves.
  const auto early = table.earliestSegmentEntry(1, 1, lane[0].enter - 2.0, kInfiniteTime, duration);
  ASSERT_TRUE(early.has_value());
  EXPECT_DOUBLE_EQ(*early, lane[0].enter - 2.0);
  const auto inner = table.earliestSegmentEntry(1, 1, lane[0].enter + 0.1, kInfiniteTime, duration - 2.0);
  ASSERT_TRUE(inner.has_value());
  EXPECT_NEAR(*inner + duration - 2.0, lane[0].exit, 1e-12);  // waits to leave right after robot 1
}

TEST(ReservationTableTest, SegmentClosureBlocksBothDirectionsUntilItEnds) {
  const auto map = lineMap();
  ReservationTable table(map, kinematics());
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Segment;
  closure.index = 1;
  closure.from = 5.0;
  closure.until = 20.0;
  table.addClosure(closure);
  EXPECT_FALSE(table.canEnterSegment(1, 1, 0.0, 9.5));
  EXPECT_FALSE(table.canEnterSegment(1, 2, 19.0, 25.0));
  EXPECT_TRUE(table.canEnterSegment(1, 2, 20.5, 29.5));
  EXPECT_TRUE(table.canEnterSegment(1, 2, -5.0, 4.0));
  const auto earliest = table.earliestSegmentEntry(1, 1, 0.0, kInfiniteTime, 9.5);
  ASSERT_TRUE(earliest.has_value());
  EXPECT_GE(*earliest, 20.0);
  EXPECT_LT(*earliest, 20.001);
  closure.until = kInfiniteTime;
  closure.index = 2;
  table.addClosure(closure);
  EXPECT_FALSE(table.earliestSegmentEntry(2, 2, 4.5, kInfiniteTime, 1.0).has_value());
  EXPECT_TRUE(table.earliestSegmentEntry(2, 2, 0.0, kInfiniteTime, 1.0).has_value());
}

TEST(ReservationTableTest, StandingHoldIsOpenEndedUntilReleased) {
  const auto map = lineMap();
  ReservationTable table(map, kinematics());
  table.holdStation(9, 3, 0.0);
  ASSERT_TRUE(table.permanentHold(3).has_value());
  EXPECT_EQ(table.permanentHold(3)->kind, HoldKind::Standing);
  EXPECT_FALSE(table.isStationFree(3, 100.0, 101.0));
  EXPECT_TRUE(table.isStationFree(3, -3.0, 0.0));
  // Planned: the standing hold is replaced by its itinerary.
  EXPECT_TRUE(table.release(9));
  table.reserve(itineraryOf(9, {{3, 0.0, 0.45}, {2, 0.55, kInfiniteTime}}));
  EXPECT_FALSE(table.permanentHold(3).has_value());
  EXPECT_TRUE(table.isStationFree(3, 0.45, 100.0));
  EXPECT_THROW(table.holdStation(9, 42, 0.0), std::out_of_range);
}

}  // namespace
}  // namespace rail_planner::reservation

#include "rail_planner/track/track_map.hpp"

#include <gtest/gtest.h>

namespace rail_planner::track {
namespace {

TrackMap makeL() {
  TrackMap map;
  map.addStation({1, StationKind::MaterialStation, {0, 0}, "M1"});
  map.addStation({2, StationKind::Junction, {5, 0}, ""});
  map.addStation({3, StationKind::Workstation, {5, 5}, ""});
  map.addSegment(0, 1);
  map.addSegment(1, 2, 7.5);
  return map;
}

TEST(TrackMapTest, LengthFromPositionsOrGiven) {
  const TrackMap map = makeL();
  EXPECT_DOUBLE_EQ(map.segment(0).length_m, 5.0);
  EXPECT_DOUBLE_EQ(map.segment(1).length_m, 7.5);
  EXPECT_DOUBLE_EQ(map.routeLength({0, 1, 2}), 12.5);
}

TEST(TrackMapTest, DetectsTurnAboveAngle) {
  const TrackMap map = makeL();
  EXPECT_NEAR(map.headingChangeDeg(0, 1, 2), 90.0, 1e-9);
  EXPECT_TRUE(map.isTurn(0, 1, 2, 30.0));
  EXPECT_FALSE(map.isTurn(0, 1, 2, 90.0));
  EXPECT_EQ(map.countTurns({0, 1, 2}, 30.0), 1);
}

TEST(TrackMapTest, RejectsDuplicateStationId) {
  TrackMap map = makeL();
  EXPECT_THROW(map.addStation({2, StationKind::Junction, {9, 9}, ""}), std::invalid_argument);
}

TEST(TrackMapTest, RejectsSelfLoopDuplicateAndZeroLength) {
  TrackMap map = makeL();
  EXPECT_THROW(map.addSegment(0, 0), std::invalid_argument);
  EXPECT_THROW(map.addSegment(1, 0), std::invalid_argument);
  EXPECT_THROW(map.addSegment(0, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(map.addSegment(0, 7), std::out_of_range);
}

TEST(TrackMapTest, FindsStationsAndSegments) {
  const TrackMap map = makeL();
  EXPECT_EQ(map.indexOf(3), 2u);
  EXPECT_FALSE(map.findStation(42).has_value());
  EXPECT_THROW(map.indexOf(42), std::out_of_range);
  EXPECT_EQ(map.findSegment(2, 1).value(), 1u);
  EXPECT_FALSE(map.findSegment(0, 2).has_value());
}

TEST(TrackMapTest, CheckFlagsShortSegmentsAndDisconnection) {
  TrackMap map = makeL();
  map.addStation({4, StationKind::Junction, {20, 20}, ""});
  Kinematics kinematics;
  kinematics.robot_length_m = 3.0;
  kinematics.station_zone_m = 2.5;  // L_a + L_n = 5.5 > 5
  const auto issues = map.check(kinematics);
  int errors = 0, warnings = 0;
  for (const auto& issue : issues) {
    (issue.severity == TrackIssue::Severity::Error ? errors : warnings)++;
  }
  EXPECT_EQ(errors, 1);
  EXPECT_EQ(warnings, 2);  // isolated station, two components
  EXPECT_EQ(map.componentCount(), 2u);
}

TEST(KinematicsTest, SegmentCapacityIsMinOfCapAndFit) {
  Kinematics kinematics;
  kinematics.station_zone_m = 2.0;
  kinematics.max_robots_per_segment = 4;
  EXPECT_EQ(kinematics.segmentCapacity(5.0), 2);
  EXPECT_EQ(kinematics.segmentCapacity(100.0), 4);
  EXPECT_TRUE(kinematics.problems().empty());
  kinematics.straight_speed_mps = -1;
  EXPECT_EQ(kinematics.problems().size(), 1u);
}

}  // namespace
}  // namespace rail_planner::track

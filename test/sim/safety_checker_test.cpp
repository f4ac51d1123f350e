// The safety checker finds crafted violations on true positions (so a
// simulation's "0 violations" means something), counts an episode once and
// leaves safe configurations alone. Demo kinematics: L_n 2 m, L_a 1 m, so a
// body is in a zone while its centre is within 1.5 m of the station; 5 m
// segments hold min(4, floor(5 / 2)) = 2 robots.
#include "rail_planner/sim/safety_checker.hpp"

#include <gtest/gtest.h>

#include "coordination/fixtures.hpp"

namespace rail_planner::sim {
namespace {

using coordination::test::demoKinematics;
using coordination::test::gridMap;

TruePosition at(common::RobotId robot, common::StationIndex station) {
  TruePosition p;
  p.robot = robot;
  p.station = station;
  return p;
}

TruePosition on(const track::TrackMap& map, common::RobotId robot, common::StationIndex from,
                common::StationIndex to, double offset_m) {
  TruePosition p;
  p.robot = robot;
  p.segment = *map.findSegment(from, to);
  p.from = from;
  p.to = to;
  p.offset_m = offset_m;
  return p;
}

class SafetyCheckerTest : public ::testing::Test {
 protected:
  track::TrackMap map = gridMap(4, 1);  // 0 — 1 — 2 — 3, 5 m apart
  track::Kinematics k = demoKinematics();
};

TEST_F(SafetyCheckerTest, TwoRobotsInOneStationZone) {
  SafetyChecker checker(map, k);
  const auto found = checker.check(10.0, {at(1, 1), at(2, 1), at(3, 3)});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, SafetyKind::Zone);
  EXPECT_EQ(found[0].station, 1u);
  EXPECT_EQ(found[0].robots, (std::vector<common::RobotId>{1, 2}));
  EXPECT_EQ(found[0].first_seen, 10.0);
  EXPECT_EQ(found[0].describe(map), "zone: robots 1 and 2 at station 2 from 10.000 s to 10.000 s");
}

TEST_F(SafetyCheckerTest, ABodyReachingIntoAnOccupiedZoneFromItsSegment) {
  SafetyChecker checker(map, k);
  // Robot 2's centre 1.2 m past station 1: its body (0.5 m each way) is in 1's zone (1 m each way).
  EXPECT_EQ(checker.check(0.0, {at(1, 1), on(map, 2, 1, 2, 1.2)}).size(), 1u);
  // At 1.6 m it has left the zone: safe.
  SafetyChecker later(map, k);
  EXPECT_TRUE(later.check(0.0, {at(1, 1), on(map, 2, 1, 2, 1.6)}).empty());
  // Arriving at 2 while 3 stands there: 4.0 m past 1 is 1.0 m before 2.
  SafetyChecker arriving(map, k);
  const auto found = arriving.check(0.0, {at(3, 2), on(map, 2, 1, 2, 4.0)});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].station, 2u);
}

TEST_F(SafetyCheckerTest, HeadOnOnASegment) {
  SafetyChecker checker(map, k);
  const auto found = checker.check(5.0, {on(map, 1, 0, 1, 2.0), on(map, 2, 1, 0, 2.5)});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, SafetyKind::HeadOn);
  EXPECT_EQ(found[0].segment, *map.findSegment(0, 1));
  EXPECT_EQ(found[0].robots, (std::vector<common::RobotId>{1, 2}));
  // The same direction, apart: safe.
  SafetyChecker same(map, k);
  EXPECT_TRUE(same.check(5.0, {on(map, 1, 0, 1, 2.0), on(map, 2, 0, 1, 3.0)}).empty());
}

TEST_F(SafetyCheckerTest, OverSegmentCapacity) {
  track::TrackMap wide = gridMap(2, 1, 5.0);
  SafetyChecker checker(wide, k);
  const auto found = checker.check(1.0, {on(wide, 1, 0, 1, 1.6), on(wide, 2, 0, 1, 2.5), on(wide, 3, 0, 1, 3.4)});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, SafetyKind::Capacity);
  EXPECT_EQ(found[0].robots, (std::vector<common::RobotId>{1, 2, 3}));
}

TEST_F(SafetyCheckerTest, AViolationThatPersistsCountsOnceAndANewOneAgain) {
  SafetyChecker checker(map, k);
  EXPECT_EQ(checker.check(1.0, {at(1, 1), at(2, 1)}).size(), 1u);
  EXPECT_TRUE(checker.check(2.0, {at(1, 1), at(2, 1)}).empty());
  EXPECT_EQ(checker.count(), 1u);
  EXPECT_EQ(checker.violations()[0].last_seen, 2.0);
  EXPECT_TRUE(checker.check(3.0, {at(1, 1), at(2, 2)}).empty());
  EXPECT_EQ(checker.check(4.0, {at(1, 2), at(2, 2)}).size(), 1u);
  EXPECT_EQ(checker.count(), 2u);
  EXPECT_EQ(checker.checks(), 4u);
}

TEST_F(SafetyCheckerTest, ASafeFleetHasNone) {
  SafetyChecker checker(map, k);
  EXPECT_TRUE(checker.check(0.0, {at(1, 0), on(map, 2, 1, 2, 2.5), at(3, 3)}).empty());
  EXPECT_EQ(checker.count(), 0u);
}

}  // namespace
}  // namespace rail_planner::sim

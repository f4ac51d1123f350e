// Hand-made itineraries, each number worked out by hand from Table 1 as read
// in ERRATA 4-6: every violation kind is reported with the right robots, place
// and time, and valid plans report nothing.
#include "rail_planner/validation/validator.hpp"
#include "fixtures/track_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rail_planner::validation {
namespace {

using common::kInfiniteTime;
using common::RobotId;
using common::StationId;
using timing::Itinerary;

constexpr double kInf = kInfiniteTime;

// v_s 1, v_g 0.5, L_n 1, L_a 1:
//   t_0 = 1, t_s = 2, t_g = (1 + π/2)/0.5 = 2 + π, t_e = 1,
//   lag L_a/v_s = 1, L_a/v_g = 2; a 10 m segment takes 8 s between the zones,
//   a 2 m one 0 s.
track::Kinematics testKinematics() { return test::kinematics(1.0, 0.5, 1.0, 1.0, 4); }
const double kTurnPass = 2.0 + M_PI;

//                4 (10,2)
//                |2 m
//  1 ---10 m---- 2 --2 m-- 3 (12,0)
// (0,0)       (10,0)
//                |2 m
//                5 (10,-2)
track::TrackMap crossMap() {
  track::TrackMap map;
  map.addStation({1, track::StationKind::MaterialStation, {0, 0}, "M1"});
  map.addStation({2, track::StationKind::Junction, {10, 0}, ""});
  map.addStation({3, track::StationKind::Workstation, {12, 0}, ""});
  map.addStation({4, track::StationKind::Workstation, {10, 2}, ""});
  map.addStation({5, track::StationKind::Workstation, {10, -2}, ""});
  map.addSegment(0, 1);
  map.addSegment(1, 2);
  map.addSegment(1, 3);
  map.addSegment(1, 4);
  return map;
}

struct V {
  StationId station;
  double t_in;
  double t_out;
};

Itinerary robot(const track::TrackMap& map, RobotId id, const std::vector<V>& visits) {
  Itinerary it;
  it.robot = id;
  for (const V& v : visits) it.visits.push_back({map.indexOf(v.station), v.t_in, v.t_out});
  return it;
}

common::SegmentIndex segmentOf(const track::TrackMap& map, StationId a, StationId b) {
  return *map.findSegment(map.indexOf(a), map.indexOf(b));
}

std::string dump(const ValidationReport& report, const track::TrackMap& map) {
  std::string text = report.summary();
  for (const auto& v : report.violations) text += "\n  " + v.describe(map);
  return text;
}

// ------------------------------------------------------------- one-way ---

// crossMap with 1-2 one-way from 2 to 1 and 2-3 one-way from 2 to 3.
track::TrackMap oneWayCrossMap() {
  track::TrackMap map;
  map.addStation({1, track::StationKind::MaterialStation, {0, 0}, "M1"});
  map.addStation({2, track::StationKind::Junction, {10, 0}, ""});
  map.addStation({3, track::StationKind::Workstation, {12, 0}, ""});
  map.addStation({4, track::StationKind::Workstation, {10, 2}, ""});
  map.addStation({5, track::StationKind::Workstation, {10, -2}, ""});
  map.addSegment(1, 0, std::nullopt, track::SegmentDirection::Forward);
  map.addSegment(1, 2, std::nullopt, track::SegmentDirection::Forward);
  map.addSegment(1, 3);
  map.addSegment(1, 4);
  return map;
}

TEST(ValidatorTest, DrivingAgainstAOneWaySegmentIsWrongWay) {
  const auto map = oneWayCrossMap();
  // 1 [0,1] → 2 [9,11] → 3 parked: kinematically exact (valid on crossMap()),
  // but 1 → 2 is against the direction; 2 → 3 is with it.
  const auto report = validate(map, testKinematics(),
                               {robot(map, 1, {{1, 0, 1}, {2, 9, 11}, {3, 11, kInf}})});
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  EXPECT_EQ(report.count(ViolationKind::WrongWay), 1u);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::WrongWay);
  EXPECT_EQ(v.robots, std::vector<RobotId>{1});
  EXPECT_EQ(v.visits, std::vector<std::size_t>{0});
  EXPECT_EQ(v.segment, segmentOf(map, 1, 2));
  EXPECT_EQ(v.from_id, 1);
  EXPECT_EQ(v.to_id, 2);
  EXPECT_DOUBLE_EQ(v.t_begin, 1.0);
  EXPECT_DOUBLE_EQ(v.t_end, 9.0);
  EXPECT_NE(v.describe(map).find("wrong_way: robot 1 on segment 1 (M1) -> 2"), std::string::npos)
      << v.describe(map);
  EXPECT_NE(v.describe(map).find("one-way from station 2 to 1"), std::string::npos);
}

TEST(ValidatorTest, DrivingWithOneWaySegmentsIsValidAndTwoWayOnesStayTwoWay) {
  const auto map = oneWayCrossMap();
  // 4 [0,1] → 2 [1, 3+π] (turn) → 1 parked: with the direction of 2 → 1.
  const double leave = 1.0 + kTurnPass;
  const auto with = validate(map, testKinematics(),
                             {robot(map, 1, {{4, 0, 1}, {2, 1, leave}, {1, leave + 8, kInf}})});
  EXPECT_TRUE(with.ok()) << dump(with, map);
  // 3 [0,1] → 2 [1,3] → 5 (turn) parked: 3 → 2 is against the direction.
  const auto against = validate(map, testKinematics(),
                                {robot(map, 2, {{3, 0, 1}, {2, 1, 1 + kTurnPass}, {5, 1 + kTurnPass, kInf}})});
  ASSERT_EQ(against.count(ViolationKind::WrongWay), 1u) << dump(against, map);
  EXPECT_EQ(against.violations.size(), 1u) << dump(against, map);
  EXPECT_EQ(against.violations[0].from_id, 3);
}

// ---------------------------------------------------------------- valid ---

TEST(ValidatorTest, FollowingAtADistanceIsValid) {
  const auto map = crossMap();
  // Robot 1: 1 [0,1] → 2 [9,11] → 3 parked from 11.
  // Robot 2 stands at 1 until 3, then follows: 2 [11,13] → 4 parked from 13
  // (4 is a turn: window 2 + π). Both on 1→2 at once: [0,10] and [2,12].
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 11}, {3, 11, kInf}}),
      robot(map, 2, {{1, 1, 3}, {2, 11, 11 + kTurnPass}, {4, 11 + kTurnPass, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  EXPECT_TRUE(report.ok()) << dump(report, map);
  EXPECT_EQ(report.robots_checked, 2u);
  EXPECT_EQ(report.visits_checked, 6u);
  EXPECT_EQ(report.occupancies_checked, 4u);
}

TEST(ValidatorTest, WaitingInAZoneAndParkingUncrossedAreValid) {
  const auto map = crossMap();
  // Robot 1 waits 5 s at 2 ([9,16] instead of [9,11]) and parks at 3.
  // Robot 2 comes from 4, waits at 4 until robot 1 has left 2, then crosses to 5.
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 16}, {3, 16, kInf}}),
      robot(map, 2, {{4, 0, 16}, {2, 16, 18}, {5, 18, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  EXPECT_TRUE(report.ok()) << dump(report, map);
}

TEST(ValidatorTest, OppositeDirectionsOneAfterTheOtherAreValid) {
  const auto map = crossMap();
  // Robot 1 drives 1→2 (occupancy [0,10]) and on to 3; robot 2 leaves 2 for 1
  // once robot 1 is out of zone 2 (occupancy 2→1 [11,21]).
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 11}, {3, 11, 12}}),
      robot(map, 2, {{2, 11, 12}, {1, 20, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  EXPECT_TRUE(report.ok()) << dump(report, map);
}

TEST(ValidatorTest, EmptyItinerariesAreSkipped) {
  const auto map = crossMap();
  const auto report = validate(map, testKinematics(), {Itinerary{}, robot(map, 2, {{3, 0, kInf}})});
  EXPECT_TRUE(report.ok()) << dump(report, map);
  EXPECT_EQ(report.robots_checked, 1u);
}

// ---------------------------------------------------------------- kinds ---

TEST(ValidatorTest, NodeConflictAtACrossing) {
  const auto map = crossMap();
  // Robot 1 straight through 2 during [9,11]; robot 2 straight 4→2→5 through
  // 2 during [10.5,12.5]. Both are plain passes: a node conflict on [10.5,11].
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 11}, {3, 11, kInf}}),
      robot(map, 2, {{4, 9.5, 10.5}, {2, 10.5, 12.5}, {5, 12.5, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Node);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{1, 2}));
  EXPECT_EQ(v.visits, (std::vector<std::size_t>{1, 1}));
  EXPECT_EQ(v.station, map.indexOf(2));
  EXPECT_EQ(v.station_id, 2);
  EXPECT_DOUBLE_EQ(v.t_begin, 10.5);
  EXPECT_DOUBLE_EQ(v.t_end, 11.0);
  EXPECT_EQ(report.count(ViolationKind::Node), 1u);
  EXPECT_FALSE(report.ok());
  EXPECT_EQ(v.describe(map).rfind("node: robots 1, 2 at station 2 during [10.5, 11] s", 0), 0u)
      << v.describe(map);
}

TEST(ValidatorTest, TouchingWindowsDoNotConflict) {
  const auto map = crossMap();
  // Robot 2 enters 2 at exactly 11, when robot 1's rear leaves it.
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 11}, {3, 11, kInf}}),
      robot(map, 2, {{4, 10, 11}, {2, 11, 13}, {5, 13, kInf}}),
  };
  EXPECT_TRUE(validate(map, testKinematics(), plan).ok());
}

TEST(ValidatorTest, DrivingThroughAParkedRobotIsOccupying) {
  const auto map = crossMap();
  // Robot 1 parks at 2 from 9; robot 2 crosses 4→2→5 during [10,12].
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, kInf}}),
      robot(map, 2, {{4, 9, 10}, {2, 10, 12}, {5, 12, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Occupying);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{2, 1}));  // the one coming in, then the holder
  EXPECT_EQ(v.visits, (std::vector<std::size_t>{1, 1}));
  EXPECT_EQ(v.station_id, 2);
  EXPECT_DOUBLE_EQ(v.t_begin, 10.0);
  EXPECT_DOUBLE_EQ(v.t_end, 12.0);
  EXPECT_NE(v.detail.find("parked"), std::string::npos) << v.detail;
}

TEST(ValidatorTest, EnteringAZoneWhereAnotherWaitsIsOccupying) {
  const auto map = crossMap();
  // Robot 1 waits at 2 during [9,16]; robot 2 passes 2 during [14,16].
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 16}, {3, 16, kInf}}),
      robot(map, 2, {{4, 13, 14}, {2, 14, 16}, {5, 16, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Occupying);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{2, 1}));
  EXPECT_DOUBLE_EQ(v.t_begin, 14.0);
  EXPECT_DOUBLE_EQ(v.t_end, 16.0);
  EXPECT_NE(v.detail.find("waits"), std::string::npos) << v.detail;
}

TEST(ValidatorTest, HeadOnSwapIsOppositeDirection) {
  const auto map = crossMap();
  // Robot 1: 1 → 2, robot 2: 2 → 1, both leave at 0. No station is shared in
  // time, but both hold segment 1-2 during [0,10], one each way.
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, kInf}}),
      robot(map, 2, {{2, 0, 1}, {1, 9, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::OppositeDirection);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{1, 2}));
  EXPECT_EQ(v.segment, segmentOf(map, 1, 2));
  EXPECT_EQ(v.from_id, 1);
  EXPECT_EQ(v.to_id, 2);
  EXPECT_DOUBLE_EQ(v.t_begin, 0.0);
  EXPECT_DOUBLE_EQ(v.t_end, 10.0);
  EXPECT_FALSE(v.atStation());
}

TEST(ValidatorTest, TooManyRobotsOnASegmentIsCapacity) {
  const auto map = crossMap();
  auto kinematics = testKinematics();
  kinematics.turn_angle_deg = 100.0;        // the 90° passes at 2 count as straight
  kinematics.max_robots_per_segment = 2;    // capacity of 1-2: min(2, floor(10/1)) = 2
  // Robot k (0, 1, 2) leaves 1 at 2k+1 and holds 1→2 during [2k, 2k+10]:
  // three at once during [4, 10]. Zone 2 is passed one after the other.
  std::vector<Itinerary> plan;
  const StationId goals[] = {3, 4, 5};
  for (int k = 0; k < 3; ++k) {
    const double t = 2.0 * k;
    plan.push_back(robot(map, 10 + k, {{1, t, t + 1}, {2, t + 9, t + 11}, {goals[k], t + 11, kInf}}));
  }
  const auto report = validate(map, kinematics, plan);
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Capacity);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{10, 11, 12}));
  EXPECT_EQ(v.segment, segmentOf(map, 1, 2));
  EXPECT_EQ(v.from_id, 1);
  EXPECT_EQ(v.to_id, 2);
  EXPECT_NEAR(v.t_begin, 4.0, 1e-12);
  EXPECT_NEAR(v.t_end, 10.0, 1e-12);
  EXPECT_NE(v.detail.find("3 robots at once, capacity 2"), std::string::npos) << v.detail;

  // With the default cap of 4 the same plan is fine.
  kinematics.max_robots_per_segment = 4;
  EXPECT_TRUE(validate(map, kinematics, plan).ok());
}

TEST(ValidatorTest, CapacityFollowsSegmentLength) {
  // A 2.5 m segment with L_n 1 holds floor(2.5) = 2 robots although the cap is 4.
  //        3
  //  1 --- 2 --- 5
  //        4
  track::TrackMap map;
  map.addStation({1, track::StationKind::Junction, {0, 0}, ""});
  map.addStation({2, track::StationKind::Junction, {2.5, 0}, ""});
  map.addStation({3, track::StationKind::Junction, {2.5, 2}, ""});
  map.addStation({4, track::StationKind::Junction, {2.5, -2}, ""});
  map.addStation({5, track::StationKind::Junction, {4.5, 0}, ""});
  map.addSegment(0, 1);
  map.addSegment(1, 2);
  map.addSegment(1, 3);
  map.addSegment(1, 4);
  auto kinematics = testKinematics();
  kinematics.turn_angle_deg = 100.0;
  kinematics.robot_length_m = 0.0;  // occupancy = open-track time
  // t_0 = 0.5, t_s = 1; open track takes 1.5 s on 1-2 and 1 s on the 2 m spurs.
  // Leaving 1 at 0.5, 1.0, 1.5 the robots hold 1->2 during [0.5,2], [1,2.5],
  // [1.5,3]: three at once during [1.5,2]. (Their zones at 2 overlap as well:
  // node conflicts, not what this test looks at.)
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0.0, 0.5}, {2, 2.0, 3.0}, {3, 4.0, kInf}}),
      robot(map, 2, {{1, 0.5, 1.0}, {2, 2.5, 3.5}, {4, 4.5, kInf}}),
      robot(map, 3, {{1, 1.0, 1.5}, {2, 3.0, 4.0}, {5, 5.0, kInf}}),
  };
  const auto report = validate(map, kinematics, plan);
  EXPECT_EQ(report.count(ViolationKind::Kinematic), 0u) << dump(report, map);
  EXPECT_EQ(report.count(ViolationKind::Node), 2u) << dump(report, map);
  ASSERT_EQ(report.count(ViolationKind::Capacity), 1u) << dump(report, map);
  for (const auto& v : report.violations) {
    if (v.kind != ViolationKind::Capacity) continue;
    EXPECT_EQ(v.robots, (std::vector<RobotId>{1, 2, 3}));
    EXPECT_EQ(v.from_id, 1);
    EXPECT_EQ(v.to_id, 2);
    EXPECT_NEAR(v.t_begin, 1.5, 1e-9);
    EXPECT_NEAR(v.t_end, 2.0, 1e-9);
    EXPECT_NE(v.detail.find("capacity 2"), std::string::npos) << v.detail;
  }
}

TEST(ValidatorTest, OvertakingOnASegmentIsFifo) {
  const auto map = crossMap();
  // Robot 1 enters 1→2 first (occupancy from 0) but stops on the track and
  // reaches 2 only at 20 (occupancy to 21); robot 2 enters at 2 and, turning
  // at 2 (rear lag L_a/v_g = 2), leaves at 13, overtaking it. The stop itself
  // is a kinematic violation.
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 20, 22}, {3, 22, kInf}}),
      robot(map, 2, {{1, 1, 3}, {2, 11, 11 + kTurnPass}, {4, 11 + kTurnPass, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  ASSERT_EQ(report.violations.size(), 2u) << dump(report, map);
  ASSERT_EQ(report.count(ViolationKind::Fifo), 1u);
  ASSERT_EQ(report.count(ViolationKind::Kinematic), 1u);
  const Violation& stop = report.violations[0];  // t_begin 1 < 2
  EXPECT_EQ(stop.kind, ViolationKind::Kinematic);
  EXPECT_EQ(stop.robots, (std::vector<RobotId>{1}));
  EXPECT_NE(stop.detail.find("stops on open track"), std::string::npos) << stop.detail;
  const Violation& fifo = report.violations[1];
  EXPECT_EQ(fifo.kind, ViolationKind::Fifo);
  EXPECT_EQ(fifo.robots, (std::vector<RobotId>{1, 2}));  // entered first and left last, then the overtaker
  EXPECT_EQ(fifo.segment, segmentOf(map, 1, 2));
  EXPECT_EQ(fifo.from_id, 1);
  EXPECT_DOUBLE_EQ(fifo.t_begin, 2.0);
  EXPECT_DOUBLE_EQ(fifo.t_end, 13.0);
}

TEST(ValidatorTest, ClosedStationAdmitsOnlyItsCause) {
  const auto map = crossMap();
  // Robot 9 faulted at 2 at time 5 and stands there; station 2 is closed from
  // 5 on. Robot 1 drives through 2 during [9,11].
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Station;
  closure.index = map.indexOf(2);
  closure.from = 5.0;
  closure.cause = 9;
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 11}, {3, 11, kInf}}),
      robot(map, 9, {{2, 5, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan, {closure});
  ASSERT_EQ(report.violations.size(), 2u) << dump(report, map);
  EXPECT_EQ(report.count(ViolationKind::Closure), 1u);
  EXPECT_EQ(report.count(ViolationKind::Occupying), 1u);
  for (const auto& v : report.violations) {
    EXPECT_EQ(v.robots, (std::vector<RobotId>{1, 9}));
    EXPECT_EQ(v.station_id, 2);
    EXPECT_DOUBLE_EQ(v.t_begin, 9.0);
    EXPECT_DOUBLE_EQ(v.t_end, 11.0);
  }
}

TEST(ValidatorTest, ClosedSegmentUsesTheTurnLag) {
  const auto map = crossMap();
  // Robot 1 turns at 2 (window [9, 9 + t_g]) towards 4; its front leaves zone 2
  // at turn speed, so it is on 2-4 from 9 + t_g − L_a/v_g = 7 + t_g ≈ 12.14.
  // Segment 2-4 is closed until 12.2: the straight lag (13.14) would miss it.
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Segment;
  closure.index = segmentOf(map, 2, 4);
  closure.from = 0.0;
  closure.until = 12.2;
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, 9 + kTurnPass}, {4, 9 + kTurnPass, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan, {closure});
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Closure);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{1}));
  EXPECT_EQ(v.segment, closure.index);
  EXPECT_EQ(v.from_id, 2);
  EXPECT_EQ(v.to_id, 4);
  EXPECT_NEAR(v.t_begin, 7 + kTurnPass, 1e-12);
  EXPECT_DOUBLE_EQ(v.t_end, 12.2);

  closure.until = 12.1;  // closed only before the robot gets there
  EXPECT_TRUE(validate(map, testKinematics(), plan, {closure}).ok());
}

// ------------------------------------------------------------ kinematic ---

struct KinematicCase {
  const char* name;
  std::vector<V> visits;
  const char* expected_detail;
  StationId place;  // station of the violation, or the segment's first station
  bool at_station;
};

class KinematicViolationTest : public ::testing::TestWithParam<KinematicCase> {};

TEST_P(KinematicViolationTest, IsReportedOnce) {
  const auto map = crossMap();
  const KinematicCase& c = GetParam();
  const auto report = validate(map, testKinematics(), {robot(map, 7, c.visits)});
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::Kinematic);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{7}));
  EXPECT_NE(v.detail.find(c.expected_detail), std::string::npos) << v.describe(map);
  EXPECT_EQ(v.atStation(), c.at_station);
  EXPECT_EQ(c.at_station ? v.station_id : v.from_id, c.place);
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    Kinds, KinematicViolationTest,
    ::testing::Values(
        KinematicCase{"ShortStraightPass", {{1, 0, 1}, {2, 9, 10}, {3, 10, kInf}},
                      "shorter than its straight pass t_s 2 s", 2, true},
        KinematicCase{"ShortTurnPass", {{1, 0, 1}, {2, 9, 11}, {4, 11, kInf}},
                      "shorter than its turn pass t_g", 2, true},
        KinematicCase{"ShortStart", {{1, 0.5, 1}, {2, 9, kInf}}, "start exit t_0", 1, true},
        KinematicCase{"ShortGoal", {{1, 0, 1}, {2, 9, 9.5}}, "goal entry t_e", 2, true},
        KinematicCase{"StopOnTrack", {{1, 0, 1}, {2, 9.5, kInf}}, "stops on open track", 1, false},
        KinematicCase{"TooFast", {{1, 0, 1}, {2, 8, kInf}}, "drives too fast", 1, false},
        KinematicCase{"NotJoined", {{1, 0, 1}, {3, 9, kInf}}, "not joined", 1, false},
        KinematicCase{"SameStationTwice", {{1, 0, 1}, {1, 1, kInf}}, "same station twice", 1, false},
        KinematicCase{"OutBeforeIn", {{1, 0, 1}, {2, 9, 8}, {3, 8, kInf}}, "is before t_in", 2, true},
        KinematicCase{"NaN", {{1, 0, 1}, {2, kNaN, 11}, {3, 11, kInf}}, "times must be numbers", 2, true},
        KinematicCase{"OpenEndedTooEarly", {{1, 0, kInf}, {2, 9, kInf}}, "open-ended window before", 1, true}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ValidatorTest, KinematicToleranceIsOneMicrosecond) {
  const auto map = crossMap();
  const auto near = validate(map, testKinematics(), {robot(map, 1, {{1, 0, 1}, {2, 9 + 5e-7, kInf}})});
  EXPECT_TRUE(near.ok()) << dump(near, map);
  const auto off = validate(map, testKinematics(), {robot(map, 1, {{1, 0, 1}, {2, 9 + 5e-6, kInf}})});
  EXPECT_EQ(off.count(ViolationKind::Kinematic), 1u) << dump(off, map);
}

// ----------------------------------------------------------------- MAPF ---

// Unit cells: L_a = 0, L_n = 1, L = 1, v = 1. A pass takes 1, the open-track
// gap is 0 and occupancies have zero length.
track::Kinematics mapfKinematics() { return test::kinematics(1.0, 1.0, 1.0, 0.0, 1); }

// 1 2 3 4   (row y = 0)
//       5   (row y = 1, below 4)
track::TrackMap mapfRow() {
  track::TrackMap map;
  for (int x = 0; x < 4; ++x) map.addStation({x + 1, track::StationKind::Junction, {double(x), 0}, ""});
  map.addStation({5, track::StationKind::Junction, {3, 1}, ""});
  for (common::StationIndex x = 0; x + 1 < 4; ++x) map.addSegment(x, x + 1);
  map.addSegment(3, 4);
  return map;
}

TEST(ValidatorMapfTest, FollowingIsAllowed) {
  const auto map = mapfRow();
  // Robot 1: 2 → 3 → 4, robot 2 one cell behind: 1 → 2 → 3; each enters a cell
  // at the instant the other leaves it.
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{2, 0, 1}, {3, 1, 2}, {4, 2, kInf}}),
      robot(map, 2, {{1, 0, 1}, {2, 1, 2}, {3, 2, kInf}}),
  };
  const auto report = validate(map, mapfKinematics(), plan, {}, ValidatorOptions::mapf());
  EXPECT_TRUE(report.ok()) << dump(report, map);
}

TEST(ValidatorMapfTest, SwapIsOppositeDirection) {
  const auto map = mapfRow();
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{2, 0, 1}, {3, 1, kInf}}),
      robot(map, 2, {{3, 0, 1}, {2, 1, kInf}}),
  };
  const auto report = validate(map, mapfKinematics(), plan, {}, ValidatorOptions::mapf());
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  const Violation& v = report.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::OppositeDirection);
  EXPECT_EQ(v.robots, (std::vector<RobotId>{1, 2}));
  EXPECT_EQ(v.segment, segmentOf(map, 2, 3));
  EXPECT_DOUBLE_EQ(v.t_begin, 1.0);
  EXPECT_DOUBLE_EQ(v.t_end, 1.0);
}

TEST(ValidatorMapfTest, VertexConflictIsCaught) {
  const auto map = mapfRow();
  // Both move into cell 2 at time 1 and stay.
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 1, kInf}}),
      robot(map, 2, {{3, 0, 1}, {2, 1, kInf}}),
  };
  const auto report = validate(map, mapfKinematics(), plan, {}, ValidatorOptions::mapf());
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  EXPECT_EQ(report.violations[0].kind, ViolationKind::Occupying);
  EXPECT_EQ(report.violations[0].station_id, 2);
  EXPECT_DOUBLE_EQ(report.violations[0].t_begin, 1.0);
  EXPECT_EQ(report.violations[0].t_end, kInf);
}

TEST(ValidatorMapfTest, CrossingAClosedCellEdgeIsCaughtAtAnInstant) {
  const auto map = mapfRow();
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Segment;
  closure.index = segmentOf(map, 2, 3);
  closure.from = 0.5;
  closure.until = 3.0;
  const std::vector<Itinerary> plan = {robot(map, 1, {{2, 0, 1}, {3, 1, kInf}})};
  const auto report = validate(map, mapfKinematics(), plan, {closure}, ValidatorOptions::mapf());
  ASSERT_EQ(report.violations.size(), 1u) << dump(report, map);
  EXPECT_EQ(report.violations[0].kind, ViolationKind::Closure);
  EXPECT_DOUBLE_EQ(report.violations[0].t_begin, 1.0);
}

TEST(ValidatorMapfTest, MapfModeHasNoTurnCost) {
  const auto map = mapfRow();
  // 3 → 4 → 5 turns at 4 in one time unit.
  const std::vector<Itinerary> plan = {robot(map, 1, {{3, 0, 1}, {4, 1, 2}, {5, 2, kInf}})};
  EXPECT_TRUE(validate(map, mapfKinematics(), plan, {}, ValidatorOptions::mapf()).ok());
  // Without MAPF mode the turn pass is (π/2)/v_g ≈ 1.57 > 1.
  const auto strict = validate(map, mapfKinematics(), plan);
  ASSERT_EQ(strict.violations.size(), 1u) << dump(strict, map);
  EXPECT_EQ(strict.violations[0].kind, ViolationKind::Kinematic);
}

// ------------------------------------------------------------ contracts ---

TEST(ValidatorTest, RejectsBadInput) {
  const auto map = crossMap();
  auto bad = testKinematics();
  bad.straight_speed_mps = 0.0;
  EXPECT_THROW(validate(map, bad, {}), std::invalid_argument);
  Itinerary outside;
  outside.visits.push_back({99, 0.0, kInf});
  EXPECT_THROW(validate(map, testKinematics(), {outside}), std::out_of_range);
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Segment;
  closure.index = 99;
  EXPECT_THROW(validate(map, testKinematics(), {}, {closure}), std::out_of_range);
}

TEST(ValidatorTest, SummaryCountsKinds) {
  const auto map = crossMap();
  const std::vector<Itinerary> plan = {
      robot(map, 1, {{1, 0, 1}, {2, 9, kInf}}),
      robot(map, 2, {{2, 0, 1}, {1, 9, kInf}}),
  };
  const auto report = validate(map, testKinematics(), plan);
  EXPECT_EQ(report.summary(),
            "1 violation (1 opposite_direction): 2 robots, 4 visits, 2 segment occupancies");
  EXPECT_EQ(validate(map, testKinematics(), {}).summary(),
            "conflict-free: 0 robots, 0 visits, 0 segment occupancies");
}

}  // namespace
}  // namespace rail_planner::validation

#include "rail_planner/coordination/conflict_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "coordination/fixtures.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using test::demoKinematics;
using test::gridMap;
using test::timed;

/// Stations on a line at the given x positions, joined in order.
track::TrackMap lineMap(const std::vector<double>& xs) {
  track::TrackMap map;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    map.addStation({static_cast<common::StationId>(i + 1), track::StationKind::Junction, {xs[i], 0.0}, ""});
  }
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    map.addSegment(static_cast<common::StationIndex>(i), static_cast<common::StationIndex>(i + 1));
  }
  return map;
}

std::multiset<std::string> kindsOf(const std::vector<Conflict>& conflicts) {
  std::multiset<std::string> kinds;
  for (const Conflict& c : conflicts) kinds.insert(toString(c.kind));
  return kinds;
}

/// The validator's kinds (Kinematic left out): the detector must agree with them.
std::multiset<std::string> validatorKinds(const track::TrackMap& map, const track::Kinematics& k,
                                          const std::vector<timing::Itinerary>& plans,
                                          const std::vector<timing::Closure>& closures = {}) {
  std::multiset<std::string> kinds;
  for (const auto& v : validation::validate(map, k, plans, closures).violations) {
    if (v.kind != validation::ViolationKind::Kinematic) kinds.insert(validation::toString(v.kind));
  }
  return kinds;
}

/// The conflicts of plans[0] against a table holding the others.
std::vector<Conflict> againstTable(const track::TrackMap& map, const track::Kinematics& k,
                                   const std::vector<timing::Itinerary>& plans,
                                   const std::vector<timing::Closure>& closures = {}) {
  reservation::ReservationTable table(map, k);
  for (std::size_t i = 1; i < plans.size(); ++i) table.reserve(plans[i]);
  for (const auto& closure : closures) table.addClosure(closure);
  return ConflictDetector(map, k).conflictsWith(plans[0], table);
}

TEST(ConflictDetectorTest, NodeConflictAtACrossing) {
  const auto map = gridMap(3, 3);
  const auto k = demoKinematics();
  // West-east and north-south through the centre (index 4), both there during [3.5, 6.5].
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {3, 4, 5}, 0.0),
                                             timed(map, k, 2, {1, 4, 7}, 0.0)};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  ASSERT_EQ(conflicts.size(), 1u);
  const Conflict& c = conflicts[0];
  EXPECT_EQ(c.kind, ConflictKind::Node);
  EXPECT_EQ(c.station, 4u);
  EXPECT_EQ(c.robots, (std::vector<common::RobotId>{1, 2}));
  EXPECT_EQ(c.visits, (std::vector<std::size_t>{1, 1}));
  EXPECT_DOUBLE_EQ(c.t_begin, 3.5);
  EXPECT_DOUBLE_EQ(c.t_end, 6.5);
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans));
  EXPECT_EQ(kindsOf(againstTable(map, k, plans)), kindsOf(conflicts));
  EXPECT_EQ(c.describe(map), "node: robots 1 and 2 at station 5 during [3.500, 6.500] s");
}

TEST(ConflictDetectorTest, OccupyingConflictWithAParkedRobot) {
  const auto map = lineMap({0, 5, 10, 15});
  const auto k = demoKinematics();
  // Robot 1 parks at index 1 from 3.5 s; robot 2 drives through it at 28.5 s.
  const std::vector<timing::Itinerary> plans{timed(map, k, 2, {3, 2, 1, 0}, 20.0),
                                             timed(map, k, 1, {0, 1}, 0.0)};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].kind, ConflictKind::Occupying);
  EXPECT_EQ(conflicts[0].station, 1u);
  EXPECT_EQ(conflicts[0].robots, (std::vector<common::RobotId>{2, 1}));  // comes in, holder
  EXPECT_DOUBLE_EQ(conflicts[0].t_begin, 28.5);
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans));
  EXPECT_EQ(kindsOf(againstTable(map, k, plans)), kindsOf(conflicts));
}

TEST(ConflictDetectorTest, OccupyingConflictWithAWaitingRobot) {
  const auto map = gridMap(3, 3);
  const auto k = demoKinematics();
  // Robot 1 waits 10 s in the centre; robot 2 crosses it while it waits.
  const std::vector<timing::Itinerary> plans{timed(map, k, 2, {1, 4, 7}, 5.0),
                                             timed(map, k, 1, {3, 4, 5}, 0.0, {0, 10, 0})};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].kind, ConflictKind::Occupying);
  EXPECT_EQ(conflicts[0].robots, (std::vector<common::RobotId>{2, 1}));
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans));
}

TEST(ConflictDetectorTest, OppositeDirectionConflictOnALongSegment) {
  const auto map = lineMap({0, 20});
  const auto k = demoKinematics();
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {0, 1}, 0.0),
                                             timed(map, k, 2, {1, 0}, 0.0)};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].kind, ConflictKind::OppositeDirection);
  EXPECT_EQ(conflicts[0].segment, 0u);
  EXPECT_DOUBLE_EQ(conflicts[0].t_begin, 0.5);   // both fronts leave their zones
  EXPECT_DOUBLE_EQ(conflicts[0].t_end, 19.5);    // both rears enter the far zones
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans));
  EXPECT_EQ(kindsOf(againstTable(map, k, plans)), kindsOf(conflicts));
}

TEST(ConflictDetectorTest, HeadOnMeetingIsNodeAndOpposite) {
  const auto map = lineMap({0, 5, 10});
  const auto k = demoKinematics();
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {0, 1, 2}, 0.0),
                                             timed(map, k, 2, {2, 1, 0}, 2.0)};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  EXPECT_EQ(kindsOf(conflicts), (std::multiset<std::string>{"node", "opposite_direction"}));
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans));
}

TEST(ConflictDetectorTest, CapacityConflictNamesEveryoneOnTheSegment) {
  const auto map = lineMap({0, 5, 10, 30, 35, 40, 45});
  auto k = demoKinematics();
  k.max_robots_per_segment = 2;
  // Three robots follow each other onto the 20 m segment 10-30 and are on it
  // together during [10.5, 19.5].
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {2, 3, 4, 5, 6}, 0.0),
                                             timed(map, k, 2, {1, 2, 3, 4, 5}, 0.0),
                                             timed(map, k, 3, {0, 1, 2, 3, 4}, 0.0)};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].kind, ConflictKind::Capacity);
  EXPECT_EQ(conflicts[0].segment, *map.findSegment(2, 3));
  EXPECT_EQ(conflicts[0].robots, (std::vector<common::RobotId>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(conflicts[0].t_begin, 10.5);
  EXPECT_NEAR(conflicts[0].t_end, 19.5, 1e-8);
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans));
  // The third robot against a table holding the first two: over capacity.
  std::vector<timing::Itinerary> third_first{plans[2], plans[0], plans[1]};
  const auto against = againstTable(map, k, third_first);
  ASSERT_EQ(against.size(), 1u);
  EXPECT_EQ(against[0].kind, ConflictKind::Capacity);
  EXPECT_EQ(against[0].robots.size(), 3u);
}

TEST(ConflictDetectorTest, FifoConflictWhenTheLaterEntrantLeavesFirst) {
  const auto map = lineMap({0, 20, 25});
  const auto k = demoKinematics();
  // Robot 1 creeps along the segment (not drivable, but it shows the rule);
  // robot 2 enters after it and leaves before it.
  timing::Itinerary slow;
  slow.robot = 1;
  slow.visits = {{0, -1.5, 0.0}, {1, 40.0, kInfiniteTime}};
  const std::vector<timing::Itinerary> plans{slow, timed(map, k, 2, {0, 1, 2}, 3.5)};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].kind, ConflictKind::Fifo);
  EXPECT_EQ(conflicts[0].robots, (std::vector<common::RobotId>{1, 2}));
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans));
  const std::vector<timing::Itinerary> fast_first{plans[1], plans[0]};
  EXPECT_EQ(kindsOf(againstTable(map, k, fast_first)), (std::multiset<std::string>{"fifo"}));
}

TEST(ConflictDetectorTest, ClosureConflictsNameTheCauseAndSpareIt) {
  const auto map = lineMap({0, 5, 10, 15});
  const auto k = demoKinematics();
  timing::Closure station;
  station.resource = timing::Closure::Resource::Station;
  station.index = 1;
  station.from = 0.0;
  station.cause = 9;
  timing::Closure segment;
  segment.resource = timing::Closure::Resource::Segment;
  segment.index = *map.findSegment(2, 3);
  segment.from = 5.0;
  segment.until = 100.0;
  segment.cause = 9;
  // Robot 9 (the cause) stands at index 1 and is exempt.
  timing::Itinerary faulted;
  faulted.robot = 9;
  faulted.visits = {{1, -10.0, kInfiniteTime}};
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {0, 1, 2, 3}, 0.0)};
  const auto conflicts = ConflictDetector(map, k).detect(plans, {station, segment});
  ASSERT_EQ(conflicts.size(), 2u);
  EXPECT_EQ(conflicts[0].kind, ConflictKind::Closure);
  EXPECT_EQ(conflicts[0].station, 1u);
  EXPECT_EQ(conflicts[0].robots, (std::vector<common::RobotId>{1, 9}));
  EXPECT_EQ(conflicts[1].kind, ConflictKind::Closure);
  EXPECT_EQ(conflicts[1].segment, *map.findSegment(2, 3));
  EXPECT_EQ(kindsOf(conflicts), validatorKinds(map, k, plans, {station, segment}));
  EXPECT_TRUE(ConflictDetector(map, k).detect({faulted}, {station, segment}).empty());
  const std::vector<timing::Itinerary> with_faulted{plans[0], faulted};
  // Against the table: the closures and the faulted robot's open-ended hold.
  EXPECT_EQ(kindsOf(againstTable(map, k, with_faulted, {station, segment})),
            (std::multiset<std::string>{"closure", "closure", "occupying"}));
}

TEST(ConflictDetectorTest, ReportsEveryPairNotOnlyTheFirst) {
  const auto map = gridMap(3, 3);
  const auto k = demoKinematics();
  // Three robots in the centre at once: three pairs.
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {3, 4, 5}, 0.0),
                                             timed(map, k, 2, {1, 4, 7}, 0.0),
                                             timed(map, k, 3, {5, 4, 3}, 1.0)};
  const auto conflicts = ConflictDetector(map, k).detect(plans);
  const auto counts = countByKind(conflicts);
  EXPECT_EQ(counts[static_cast<std::size_t>(ConflictKind::Node)], 3u);
  EXPECT_GE(counts[static_cast<std::size_t>(ConflictKind::OppositeDirection)], 1u);
  for (const Conflict& c : conflicts) EXPECT_EQ(c.robots.size(), 2u);
}

TEST(ConflictDetectorTest, SeparatedPlansHaveNoConflict) {
  const auto map = gridMap(3, 3);
  const auto k = demoKinematics();
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {3, 4, 5}, 0.0),
                                             timed(map, k, 2, {1, 4, 7}, 10.0)};
  EXPECT_TRUE(ConflictDetector(map, k).detect(plans).empty());
  EXPECT_TRUE(validation::validate(map, k, plans).ok());
  EXPECT_TRUE(againstTable(map, k, plans).empty());
}

}  // namespace
}  // namespace rail_planner::coordination

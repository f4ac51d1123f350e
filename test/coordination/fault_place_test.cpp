// A robot that breaks down between two stations, where it says it stands
// (Coordinator::robotFault() with a StopPlace): the segment and the zones
// its body reaches into are closed to everyone until the fault is cleared,
// whatever its plan says; then it drives on into the station ahead.
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "fixtures.hpp"

namespace rail_planner::coordination::test {
namespace {

using common::StationIndex;
using common::Time;

// A line S - L0 - L1 - L2 - L3 - L4 - L5 (5 m apart), a spur L4 - G1 and a
// bypass L0 - B0 - B1 - B2 - B3 - L3 beside it.
struct Bypass {
  track::TrackMap map;
  StationIndex S, L0, L1, L2, L3, L4, L5, G1, B0, B1, B2, B3;
  common::SegmentIndex L1L2;

  Bypass() {
    const auto add = [&](int id, double x, double y) {
      return map.addStation({id, track::StationKind::Junction, {x, y}, ""});
    };
    S = add(1, -5, 0);
    L0 = add(2, 0, 0);
    L1 = add(3, 5, 0);
    L2 = add(4, 10, 0);
    L3 = add(5, 15, 0);
    L4 = add(6, 20, 0);
    L5 = add(7, 25, 0);
    G1 = add(8, 20, -5);
    B0 = add(9, 0, 5);
    B1 = add(10, 5, 5);
    B2 = add(11, 10, 5);
    B3 = add(12, 15, 5);
    map.addSegment(S, L0);
    map.addSegment(L0, L1);
    L1L2 = map.addSegment(L1, L2);
    map.addSegment(L2, L3);
    map.addSegment(L3, L4);
    map.addSegment(L4, L5);
    map.addSegment(L4, G1);
    map.addSegment(L0, B0);
    map.addSegment(B0, B1);
    map.addSegment(B1, B2);
    map.addSegment(B2, B3);
    map.addSegment(B3, L3);
  }
};

/// Whether an itinerary drives segment a - b (either way) or holds a zone
/// during [from, until): read from its visits here (with the longest body
/// lag, L_a / v_g), not through the coordinator's table.
bool drivesSegment(const timing::Itinerary& it, StationIndex a, StationIndex b, Time from, Time until,
                   double lag) {
  for (std::size_t i = 0; i + 1 < it.visits.size(); ++i) {
    const auto& p = it.visits[i];
    const auto& q = it.visits[i + 1];
    if (!((p.station == a && q.station == b) || (p.station == b && q.station == a))) continue;
    if (p.t_out - lag < until && q.t_in + lag > from) return true;
  }
  return false;
}

bool holdsZone(const timing::Itinerary& it, StationIndex s, Time from, Time until) {
  for (const auto& v : it.visits) {
    if (v.station == s && v.t_in < until && v.t_out > from) return true;
  }
  return false;
}

bool closed(const Coordinator& c, timing::Closure::Resource resource, std::uint32_t index) {
  for (const auto& closure : c.closures()) {
    if (closure.resource == resource && closure.index == index && closure.cause == 1) return true;
  }
  return false;
}

void expectValid(const Coordinator& c, const std::string& where) {
  const auto report = validation::validate(c.map(), c.kinematics(), c.itineraries(), c.closures());
  ASSERT_TRUE(report.ok()) << where << ": " << report.summary() << "\n" << report.violations[0].describe(c.map());
}

struct Case {
  double offset_m;  // robot 1's centre past L1, driving toward L2
  bool rear_in_l1;  // its body reaches into L1's zone (L_n / 2 = 1 m, L_a / 2 = 0.5 m)
  bool front_in_l2;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.offset_m << " m past L1"; }

class FaultPlaceTest : public ::testing::TestWithParam<Case> {};

// Robot 1 drives L0 → G1 along the line; robot 2, released later, from S to
// L5 along the line too, behind it. Robot 1 breaks down on L1 → L2 at 14 s,
// when its plan has it past L2 already (it is late): robot 2 must not enter
// that segment, nor the zones robot 1's body reaches into, until the fault
// is cleared at 60 s, and still reaches L5 (by the bypass). Once cleared,
// robot 1 drives on into L2 and is planned from there.
TEST_P(FaultPlaceTest, TheOthersKeepOffWhereItStandsAndItCarriesOnFromThere) {
  const Case k = GetParam();
  const Bypass b;
  const auto kin = demoKinematics();
  Coordinator c(b.map, kin);
  c.coordinate({request(1, 1, b.L0, b.G1), request(2, 2, b.S, b.L5, "", 12.0)});
  ASSERT_EQ(c.status(1), RobotStatus::Planned);
  ASSERT_EQ(c.status(2), RobotStatus::Planned);
  const double lag = kin.robot_length_m / kin.turn_speed_mps;
  const Time t_fault = 14.0;
  const Time t_clear = 60.0;
  // Meaningful: robot 2's plan drove the segment after the fault, and robot 1's plan has it elsewhere then.
  ASSERT_TRUE(drivesSegment(c.itinerary(2), b.L1, b.L2, t_fault, t_clear, lag));
  ASSERT_FALSE(drivesSegment(c.itinerary(1), b.L1, b.L2, t_fault, t_fault + 1e-3, 0.0));

  const auto fault = c.robotFault(1, t_fault, StopPlace::onSegment(b.L1L2, b.L2, k.offset_m));
  ASSERT_EQ(c.status(1), RobotStatus::Faulted);
  EXPECT_TRUE(fault.conflicts_after.empty());
  expectValid(c, "after the fault");
  EXPECT_TRUE(closed(c, timing::Closure::Resource::Segment, b.L1L2));
  EXPECT_EQ(closed(c, timing::Closure::Resource::Station, b.L1), k.rear_in_l1);
  EXPECT_EQ(closed(c, timing::Closure::Resource::Station, b.L2), k.front_in_l2);
  // Its own plan is not open-ended anywhere: it stands on the segment.
  EXPECT_LT(c.itinerary(1).visits.back().t_out, common::kInfiniteTime);
  // Robot 2, checked from its visits: off the segment and the zones robot 1 reaches into.
  const auto& two = c.itinerary(2);
  EXPECT_EQ(c.status(2), RobotStatus::Planned);
  EXPECT_EQ(two.visits.back().station, b.L5);
  EXPECT_FALSE(drivesSegment(two, b.L1, b.L2, t_fault, t_clear, lag));
  if (k.rear_in_l1) {
    EXPECT_FALSE(holdsZone(two, b.L1, t_fault, t_clear));
  }
  if (k.front_in_l2) {
    EXPECT_FALSE(holdsZone(two, b.L2, t_fault, t_clear));
  }

  const auto cleared = c.faultCleared(1, t_clear);
  EXPECT_TRUE(cleared.conflicts_after.empty());
  ASSERT_EQ(c.status(1), RobotStatus::Planned);
  const auto& one = c.itinerary(1);
  // It drives on from where it stands: into L2 (its front there after
  // (L − L_n/2 − offset − L_a/2) / v_s at the earliest), then to its goal.
  ASSERT_GE(one.visits.size(), 2u);
  EXPECT_EQ(one.visits.front().station, b.L2);
  const double to_zone = std::max(0.0, 5.0 - 1.0 - (k.offset_m + 0.5));
  EXPECT_GE(one.visits.front().t_in, t_clear + to_zone - 1e-9);
  EXPECT_EQ(one.visits.back().station, b.G1);
  // The segment stays closed until its rear is in L2's zone; the zone behind until its rear is out.
  EXPECT_TRUE(closed(c, timing::Closure::Resource::Segment, b.L1L2));
  EXPECT_EQ(closed(c, timing::Closure::Resource::Station, b.L1), k.rear_in_l1);
  expectValid(c, "after clearing");
  EXPECT_FALSE(drivesSegment(c.itinerary(2), b.L1, b.L2, t_fault, t_clear, lag));
}

INSTANTIATE_TEST_SUITE_P(Offsets, FaultPlaceTest,
                         ::testing::Values(Case{0.8, true, false}, Case{2.5, false, false},
                                           Case{4.6, false, true}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return "offset_" + std::to_string(static_cast<int>(info.param.offset_m * 10)) + "dm";
                         });

// Without a place the plan says where it is (the behaviour before): the same
// fault closes what its plan has it on at 14 s, and not L1 → L2.
TEST(FaultPlaceTest, WithoutAPlaceItStopsWhereItsPlanHasIt) {
  const Bypass b;
  Coordinator c(b.map, demoKinematics());
  c.coordinate({request(1, 1, b.L0, b.G1), request(2, 2, b.S, b.L5, "", 12.0)});
  c.robotFault(1, 14.0);
  EXPECT_FALSE(closed(c, timing::Closure::Resource::Segment, b.L1L2));
  expectValid(c, "plan's place");
}

TEST(FaultPlaceTest, AStationPlaceClosesThatZone) {
  const Bypass b;
  Coordinator c(b.map, demoKinematics());
  c.coordinate({request(1, 1, b.L0, b.G1), request(2, 2, b.S, b.L5, "", 12.0)});
  c.robotFault(1, 14.0, StopPlace::atStation(b.L2));
  EXPECT_TRUE(closed(c, timing::Closure::Resource::Station, b.L2));
  EXPECT_FALSE(holdsZone(c.itinerary(2), b.L2, 14.0, common::kInfiniteTime));
  expectValid(c, "station place");
}

TEST(FaultPlaceTest, ABadPlaceIsRefusedAndChangesNothing) {
  const Bypass b;
  Coordinator c(b.map, demoKinematics());
  c.coordinate({request(1, 1, b.L0, b.G1), request(2, 2, b.S, b.L5, "", 12.0)});
  const auto before = snapshot(c);
  const Time t0 = c.now();
  EXPECT_THROW(c.robotFault(1, 14.0, StopPlace::onSegment(b.L1L2, b.L4, 1.0)), std::invalid_argument);
  EXPECT_THROW(c.robotFault(1, 14.0, StopPlace::onSegment(b.L1L2, b.L2, 5.5)), std::invalid_argument);
  EXPECT_THROW(c.robotFault(1, 14.0, StopPlace::onSegment(b.L1L2, b.L2, -0.1)), std::invalid_argument);
  EXPECT_THROW(c.robotFault(1, 14.0, StopPlace::onSegment(999, b.L2, 1.0)), std::out_of_range);
  EXPECT_THROW(c.robotFault(1, 14.0, StopPlace{}), std::invalid_argument);
  EXPECT_EQ(c.status(1), RobotStatus::Planned);
  EXPECT_TRUE(c.closures().empty());
  EXPECT_EQ(c.now(), t0);
  const EventResult none;
  expectUntouched(c, before, none, "refused places");
}

}  // namespace
}  // namespace rail_planner::coordination::test

// FleetSession::robotFault() with the position a robot reports: on a
// segment it is taken as standing there (not where its plan has it), and
// once cleared it drives on into the station ahead.
#include <gtest/gtest.h>

#include <string>

#include "rail_planner/session/fleet_session.hpp"
#include "session/session_fixtures.hpp"

namespace rail_planner::session {
namespace {

using common::StationIndex;
using coordination::RobotStatus;
using coordination::test::gridMap;
using coordination::test::request;
using test::expectUnchanged;
using test::expectValid;
using test::state;
using test::workshop;

bool segmentClosed(const FleetSession& s, common::SegmentIndex segment) {
  for (const auto& c : s.coordinator().closures()) {
    if (c.resource == timing::Closure::Resource::Segment && c.index == segment) return true;
  }
  return false;
}

// A line of six stations 5 m apart (indices 0 .. 5); robot 1 drives 0 → 5.
// At 14 s its plan has it in station 3's zone; it reports standing on
// 1 → 2, 2.5 m past 1 (it is late).
class FaultPositionTest : public ::testing::Test {
 protected:
  FaultPositionTest() : session(workshop(gridMap(6, 1))) {
    EXPECT_TRUE(session.start({request(1, 1, 0, 5)}));
    segment = *session.map().findSegment(1, 2);
  }
  FleetSession session;
  common::SegmentIndex segment = 0;
};

TEST_F(FaultPositionTest, OnASegmentItStandsWhereItSaysAndCarriesOnFromThere) {
  const auto fault = session.robotFault(1, 14.0, RailPosition::onSegmentFrom(session.map(), segment, 1, 2.5));
  ASSERT_TRUE(fault) << fault.message;
  EXPECT_EQ(session.coordinator().status(1), RobotStatus::Faulted);
  EXPECT_TRUE(segmentClosed(session, segment));
  expectValid(session, "faulted");
  const auto cleared = session.faultCleared(1, 30.0);
  ASSERT_TRUE(cleared) << cleared.message;
  const auto& plan = session.coordinator().itinerary(1);
  EXPECT_EQ(plan.visits.front().station, StationIndex{2});
  EXPECT_GE(plan.visits.front().t_in, 30.0 + (5.0 - 1.0 - 3.0));  // its front into 2's zone, at v_s
  EXPECT_EQ(plan.visits.back().station, StationIndex{5});
  expectValid(session, "cleared");
}

TEST_F(FaultPositionTest, WithoutADirectionItIsTheWayItsPlanDrivesTheSegment) {
  // Offset from the segment's station a (1): 2.5 m; its plan drives 1 → 2.
  const auto fault = session.robotFault(1, 14.0, RailPosition::onSegment(segment, 2.5));
  ASSERT_TRUE(fault) << fault.message;
  ASSERT_TRUE(session.faultCleared(1, 30.0));
  EXPECT_EQ(session.coordinator().itinerary(1).visits.front().station, StationIndex{2});
}

TEST_F(FaultPositionTest, ABadPositionIsRejectedAndChangesNothing) {
  const auto before = state(session);
  const auto outside_map = RailPosition::onSegment(999, 1.0);
  struct Bad {
    std::string what;
    RailPosition where;
  };
  RailPosition both = RailPosition::onSegment(segment, 1.0);
  both.station = 1;
  RailPosition wrong_end = RailPosition::onSegment(segment, 1.0);
  wrong_end.toward = 4;
  for (const Bad& bad : {Bad{"offset past the end", RailPosition::onSegment(segment, 5.5)},
                         Bad{"negative offset", RailPosition::onSegment(segment, -1.0)},
                         Bad{"segment outside the map", outside_map},
                         Bad{"station outside the map", RailPosition::atStation(99)},
                         Bad{"both", both},
                         Bad{"toward a station not on it", wrong_end}}) {
    const auto result = session.robotFault(1, 14.0, bad.where);
    EXPECT_EQ(result.status, SessionStatus::Rejected) << bad.what;
    EXPECT_NE(result.message.find("fault position"), std::string::npos) << bad.what << ": " << result.message;
    expectUnchanged(session, before, bad.what);
  }
}

TEST(FaultPositionOffPlanTest, ASegmentWithoutDirectionThatItsPlanDoesNotDriveIsRejected) {
  FleetSession session(workshop(gridMap(3, 3)));
  ASSERT_TRUE(session.start({request(1, 1, 0, 2)}));  // along the top row
  const auto before = state(session);
  const auto elsewhere = *session.map().findSegment(4, 5);
  const auto result = session.robotFault(1, 3.0, RailPosition::onSegment(elsewhere, 1.0));
  EXPECT_EQ(result.status, SessionStatus::Rejected);
  EXPECT_NE(result.message.find("without a direction"), std::string::npos) << result.message;
  expectUnchanged(session, before, "off its plan");
  // With the direction it is taken there.
  auto stated = RailPosition::onSegment(elsewhere, 1.0);
  stated.toward = 5;
  ASSERT_TRUE(session.robotFault(1, 3.0, stated));
  EXPECT_TRUE(segmentClosed(session, elsewhere));
  expectValid(session, "off its plan, stated");
}

}  // namespace
}  // namespace rail_planner::session

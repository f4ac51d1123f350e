// The cascade alone (internal::Cascade, internal::EventContext) on
// hand-built fleets: what a call records, "close track and queue the robots
// that meet it", a robot committed onto a fault's track is stranded, and the
// first coordination from scratch. Every plan it makes goes through the
// independent validator.
#include <gtest/gtest.h>

#include "coordination/fixtures.hpp"
#include "coordination/internal/cascade.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using internal::Cascade;
using internal::EventContext;
using internal::FleetState;
using internal::RobotRecord;
using internal::Work;
using test::demoKinematics;
using test::gridMap;

RobotChange change(common::RobotId robot, RobotChange::What what, double before, double after) {
  RobotChange c;
  c.robot = robot;
  c.what = what;
  c.arrival_before = before;
  c.arrival_after = after;
  return c;
}

TEST(EventContextTest, AnEventRecordsOneChangePerRobotAndNoDecisions) {
  EventContext cx = EventContext::event(12.0);
  EXPECT_FALSE(cx.isInitial());
  EXPECT_DOUBLE_EQ(cx.time(), 12.0);
  cx.record(change(3, RobotChange::What::Delayed, 100.0, 120.0));
  cx.record(change(4, RobotChange::What::Replanned, 80.0, 90.0));
  // A later change of robot 3: its outcome, but the event's reason stays in
  // front and the arrival before is the first one.
  cx.record(change(3, RobotChange::What::Replanned, 120.0, 130.0));
  ASSERT_EQ(cx.result.changes.size(), 2u);
  EXPECT_EQ(cx.result.changes[0].what, RobotChange::What::Delayed);
  EXPECT_DOUBLE_EQ(cx.result.changes[0].arrival_before, 100.0);
  EXPECT_DOUBLE_EQ(cx.result.changes[0].arrival_after, 130.0);
  // ... unless it ends up held.
  cx.record(change(3, RobotChange::What::Held, 130.0, kInfiniteTime));
  EXPECT_EQ(cx.result.changes[0].what, RobotChange::What::Held);
  cx.recordDecision(Decision{});
  cx.recordStrategy(3, Strategy::Replanning);
  EXPECT_TRUE(cx.decisions.empty());
  EXPECT_TRUE(cx.strategies.empty());
}

TEST(EventContextTest, TheFirstCoordinationRecordsDecisionsAndNoChanges) {
  EventContext cx = EventContext::initial();
  EXPECT_TRUE(cx.isInitial());
  cx.record(change(3, RobotChange::What::Replanned, 1.0, 2.0));
  EXPECT_TRUE(cx.result.changes.empty());
  Decision d;
  d.robot = 3;
  cx.recordDecision(d);
  cx.recordStrategy(3, Strategy::DelayWaiting);
  ASSERT_EQ(cx.decisions.size(), 1u);
  EXPECT_EQ(cx.decisions[0].robot, 3);
  EXPECT_EQ(cx.strategies.at(3), Strategy::DelayWaiting);
}

TEST(EventContextTest, AQueuedRobotKeepsItsFirstReason) {
  EventContext cx = EventContext::event(0.0);
  Work first;
  first.why = "first";
  Work second;
  second.why = "second";
  cx.enqueue({2, 7}, first);
  cx.enqueue({2, 7}, second);
  cx.enqueue({1, 9}, second);
  EXPECT_TRUE(cx.queued({2, 7}));
  EXPECT_FALSE(cx.queued({2, 8}));
  ASSERT_EQ(cx.queue.size(), 2u);
  EXPECT_EQ(cx.queue.begin()->first.second, 9);  // rank order: priority 1 first
  EXPECT_EQ(cx.queue.at({2, 7}).why, "first");
}

/// Five stations in a row (indices 0..4, ids 1..5); robots added as planned and reserved.
struct Line {
  track::TrackMap map = gridMap(5, 1);
  FleetState fleet{map, demoKinematics(), CoordinatorOptions{}};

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

timing::Closure stationClosure(StationIndex station, common::RobotId cause) {
  timing::Closure c;
  c.resource = timing::Closure::Resource::Station;
  c.index = station;
  c.from = 0.0;
  c.cause = cause;
  return c;
}

TEST(CascadeTest, ClosingTrackQueuesAndParksTheRobotsThatMeetIt) {
  Line line;
  line.add(1, {0, 1});
  line.add(2, {4, 3, 2});
  line.fleet.ensurePlanner();
  Cascade cascade(line.fleet);
  EventContext cx = EventContext::event(0.0);
  const auto queued = cascade.closeTrackAndQueue(stationClosure(2, 1), "why", cx);
  EXPECT_EQ(queued, (std::vector<common::RobotId>{2}));
  ASSERT_TRUE(cx.queued(line.fleet.rank(2)));
  EXPECT_EQ(cx.queue.at(line.fleet.rank(2)).why, "why");
  EXPECT_FALSE(cx.queue.at(line.fleet.rank(2)).has_trigger);
  ASSERT_EQ(line.fleet.table.closures().size(), 1u);
  // Parked: only its committed part (its start) is left in the table.
  for (const auto& hold : line.fleet.table.stationHolds(2)) EXPECT_NE(hold.robot, 2);
  EXPECT_FALSE(line.fleet.table.stationHolds(4).empty());
  // Closing more of it queues nobody twice, and never a robot that cannot change.
  EXPECT_TRUE(cascade.closeTrackAndQueue(stationClosure(3, 1), "again", cx).empty());
  line.fleet.robots.at(1).status = RobotStatus::Faulted;
  EventContext other = EventContext::event(0.0);
  EXPECT_TRUE(cascade.closeTrackAndQueue(stationClosure(1, 2), "why", other).empty());
}

TEST(CascadeTest, ARobotCommittedOntoAFaultsTrackIsStranded) {
  Line line;
  RobotRecord& faulted = line.add(1, {0});
  faulted.status = RobotStatus::Faulted;
  faulted.priority = 0;
  RobotRecord& r = line.add(2, {4, 3, 2, 1});
  line.fleet.ensurePlanner();
  // Robot 2 is driving into station 2 when station 2 is closed by robot 1's fault.
  const double t = r.itinerary.visits[1].t_out + 0.1;
  EventContext cx = EventContext::event(t);
  Cascade cascade(line.fleet);
  timing::Closure closure = stationClosure(2, 1);
  line.fleet.table.addClosure(closure);
  cx.enqueue(line.fleet.rank(r), Work{});
  cascade.processQueue(cx);
  EXPECT_TRUE(cx.queue.empty());
  EXPECT_EQ(r.status, RobotStatus::Stranded);
  EXPECT_EQ(r.stranded_by, 1);
  EXPECT_EQ(r.strategy, Strategy::Forced);
  ASSERT_EQ(cx.result.changes.size(), 1u);
  EXPECT_EQ(cx.result.changes[0].what, RobotChange::What::Stranded);
  EXPECT_EQ(cx.result.changes[0].why, line.fleet.text.strandedBy(1));
  EXPECT_EQ(cx.result.changes[0].arrival_after, kInfiniteTime);
  // It stops where it is: nothing of its plan lies beyond station 2.
  EXPECT_LE(r.itinerary.visits.size(), 3u);
}

TEST(CascadeTest, TheFirstCoordinationResolvesAHeadOnMeetingByTheRule) {
  const track::TrackMap map = gridMap(3, 2);  // 0 1 2 over 3 4 5
  FleetState fleet(map, demoKinematics(), CoordinatorOptions{});
  for (const auto& q : {test::request(1, 1, 0, 2), test::request(2, 2, 2, 0)}) {
    RobotRecord r;
    r.request = q;
    r.priority = q.priority;
    fleet.robots.emplace(q.robot, r);
  }
  CoordinationReport report;
  Cascade(fleet).coordinateFleet(report);
  EXPECT_FALSE(report.conflicts_before.empty());
  EXPECT_TRUE(report.conflicts_after.empty());
  ASSERT_EQ(report.decisions.size(), 1u);
  EXPECT_EQ(report.decisions[0].robot, 2);  // the lower robot yields
  EXPECT_EQ(report.strategy.at(1), Strategy::Initial);
  EXPECT_NE(report.strategy.at(2), Strategy::Initial);
  EXPECT_EQ(report.replans, 1u);
  const auto validated = validation::validate(map, fleet.kinematics, report.after, fleet.table.closures());
  EXPECT_TRUE(validated.ok()) << validated.summary();
}

}  // namespace
}  // namespace rail_planner::coordination

// Bad input changes nothing: a call the coordinator rejects leaves every
// piece of its state as it was (compared through the public API against a
// copy taken before), and the next valid call behaves as if the rejected one
// had never been made.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using test::demoKinematics;
using test::gridMap;
using test::request;

void expectSameItinerary(const timing::Itinerary& a, const timing::Itinerary& b, const std::string& where) {
  EXPECT_EQ(a.robot, b.robot) << where;
  EXPECT_EQ(a.priority, b.priority) << where;
  EXPECT_EQ(a.departure, b.departure) << where;
  EXPECT_EQ(a.arrival, b.arrival) << where;
  EXPECT_EQ(a.travel_time, b.travel_time) << where;
  EXPECT_EQ(a.waiting, b.waiting) << where;
  EXPECT_EQ(a.distance_m, b.distance_m) << where;
  EXPECT_EQ(a.turns, b.turns) << where;
  ASSERT_EQ(a.visits.size(), b.visits.size()) << where << ": robot " << a.robot;
  for (std::size_t i = 0; i < a.visits.size(); ++i) {
    EXPECT_EQ(a.visits[i].station, b.visits[i].station) << where << ": robot " << a.robot << " visit " << i;
    EXPECT_EQ(a.visits[i].t_in, b.visits[i].t_in) << where << ": robot " << a.robot << " visit " << i;
    EXPECT_EQ(a.visits[i].t_out, b.visits[i].t_out) << where << ": robot " << a.robot << " visit " << i;
  }
}

/// Everything the public API shows of a coordinator is the same in both.
void expectSameState(const Coordinator& a, const Coordinator& b, const std::string& where) {
  // now() is -inf before any event; EXPECT_EQ compares infinities exactly.
  EXPECT_EQ(a.now(), b.now()) << where << ": the clock moved";
  EXPECT_EQ(a.horizonEnd(), b.horizonEnd()) << where;
  ASSERT_EQ(a.robots(), b.robots()) << where;
  for (const auto id : a.robots()) {
    const std::string robot = where + ": robot " + std::to_string(id);
    const Request& qa = a.request(id);
    const Request& qb = b.request(id);
    EXPECT_EQ(qa.robot, qb.robot) << robot;
    EXPECT_EQ(qa.priority, qb.priority) << robot;
    EXPECT_EQ(qa.start, qb.start) << robot << ": the request was rewritten";
    EXPECT_EQ(qa.goal, qb.goal) << robot << ": the request was rewritten";
    EXPECT_EQ(qa.release_time, qb.release_time) << robot << ": the request was rewritten";
    EXPECT_EQ(qa.name, qb.name) << robot;
    EXPECT_EQ(a.status(id), b.status(id)) << robot;
    EXPECT_EQ(a.priority(id), b.priority(id)) << robot;
    EXPECT_EQ(a.strategy(id), b.strategy(id)) << robot;
  }
  const auto plans_a = a.itineraries();
  const auto plans_b = b.itineraries();
  ASSERT_EQ(plans_a.size(), plans_b.size()) << where;
  for (std::size_t k = 0; k < plans_a.size(); ++k) expectSameItinerary(plans_a[k], plans_b[k], where);
  ASSERT_EQ(a.closures().size(), b.closures().size()) << where;
  for (std::size_t k = 0; k < a.closures().size(); ++k) {
    EXPECT_EQ(a.closures()[k].index, b.closures()[k].index) << where;
    EXPECT_EQ(a.closures()[k].from, b.closures()[k].from) << where;
    EXPECT_EQ(a.closures()[k].until, b.closures()[k].until) << where;
    EXPECT_EQ(a.closures()[k].cause, b.closures()[k].cause) << where;
  }
  for (StationIndex s = 0; s < a.map().stationCount(); ++s) {
    const auto& ha = a.table().stationHolds(s);
    const auto& hb = b.table().stationHolds(s);
    ASSERT_EQ(ha.size(), hb.size()) << where << ": holds of station index " << s;
    for (std::size_t i = 0; i < ha.size(); ++i) {
      EXPECT_EQ(ha[i].robot, hb[i].robot) << where << ": station index " << s;
      EXPECT_EQ(ha[i].t_in, hb[i].t_in) << where << ": station index " << s;
      EXPECT_EQ(ha[i].t_out, hb[i].t_out) << where << ": station index " << s;
    }
  }
}

void expectSameResult(const EventResult& a, const EventResult& b, const std::string& where) {
  EXPECT_EQ(a.event, b.event) << where;
  EXPECT_EQ(a.time, b.time) << where;
  EXPECT_EQ(a.conflicts_before.size(), b.conflicts_before.size()) << where;
  EXPECT_EQ(a.conflicts_after.size(), b.conflicts_after.size()) << where;
  ASSERT_EQ(a.changes.size(), b.changes.size()) << where;
  for (std::size_t k = 0; k < a.changes.size(); ++k) {
    EXPECT_EQ(a.changes[k].robot, b.changes[k].robot) << where;
    EXPECT_EQ(a.changes[k].what, b.changes[k].what) << where;
    EXPECT_EQ(a.changes[k].why, b.changes[k].why) << where;
    EXPECT_EQ(a.changes[k].strategy, b.changes[k].strategy) << where;
    EXPECT_EQ(a.changes[k].arrival_before, b.changes[k].arrival_before) << where;
    EXPECT_EQ(a.changes[k].arrival_after, b.changes[k].arrival_after) << where;
  }
}

void expectValid(const Coordinator& c, const std::string& where) {
  const auto report = validation::validate(c.map(), c.kinematics(), c.itineraries(), c.closures());
  EXPECT_TRUE(report.ok()) << where << ": " << report.summary();
}

/// A 5 × 3 grid (indices y * 5 + x) and one station no track joins (index 15).
track::TrackMap gridWithIsland() {
  track::TrackMap map = gridMap(5, 3);
  map.addStation({99, track::StationKind::Junction, {50.0, 50.0}, ""});
  return map;
}

constexpr StationIndex kIsland = 15;

TEST(CoordinatorRejectedInputTest, RejectedAddRequestChangesNothing) {
  const auto map = gridWithIsland();
  Coordinator c(map, demoKinematics());
  c.coordinate({request(1, 1, 0, 4, "r1"), request(2, 2, 10, 14, "r2")});
  const common::Time parked = c.itinerary(1).arrival;
  ASSERT_GT(c.itinerary(2).arrival, 1.0);  // robot 2 is underway at 1 s
  const Coordinator before = c;
  const auto rejected = [&](const Request& bad, common::Time now, const std::string& what) {
    SCOPED_TRACE(what);
    try {
      c.addRequest(bad, now);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("[Coordinator::addRequest]"), std::string::npos) << e.what();
    } catch (const std::out_of_range& e) {
      EXPECT_NE(std::string(e.what()).find("[Coordinator::addRequest]"), std::string::npos) << e.what();
    }
    expectSameState(c, before, what);
  };
  // Robot 1 is parked at its goal (index 4); no track joins the island.
  rejected(request(1, 1, 4, kIsland, "r1"), parked + 20.0, "parked robot, no route");
  rejected(request(1, 1, 3, 9, "r1"), parked + 20.0, "parked robot, not at the start");
  rejected(request(2, 2, 14, 4, "r2"), 1.0, "robot still underway");
  rejected(request(3, 3, 7, kIsland, "r3"), parked + 20.0, "new robot, no route");
  rejected(request(3, 3, 4, 9, "r3"), parked + 20.0, "new robot on a station taken for good");
  rejected(request(3, 3, 7, 99, "r3"), parked + 20.0, "goal outside the map");
  rejected(request(3, 0, 7, 9, "r3"), parked + 20.0, "priority 0");
  rejected(request(3, 3, 7, 9, "r3", std::numeric_limits<double>::quiet_NaN()), parked + 20.0, "NaN release");
  rejected(request(3, 3, 7, 9, "r3"), std::numeric_limits<double>::infinity(), "infinite time");

  // The next events, earlier than the rejected ones, go as if those had never been made.
  Coordinator reference = before;
  const auto again = request(1, 1, 4, 9, "r1");
  expectSameResult(c.addRequest(again, parked + 10.0), reference.addRequest(again, parked + 10.0),
                   "robot 1 sets off again");
  expectSameState(c, reference, "after robot 1 set off again");
  const auto added = request(3, 3, 7, 5, "r3", parked + 12.0);
  expectSameResult(c.addRequest(added, parked + 11.0), reference.addRequest(added, parked + 11.0),
                   "robot 3 appears");
  expectSameState(c, reference, "after robot 3 appeared");
  expectValid(c, "after the valid events");
}

TEST(CoordinatorRejectedInputTest, RejectedCoordinateKeepsThePreviousFleet) {
  const auto map = gridWithIsland();
  Coordinator c(map, demoKinematics());
  c.coordinate({request(1, 1, 0, 4, "r1"), request(2, 2, 10, 14, "r2")});
  c.addRequest(request(3, 3, 7, 5, "r3", 2.0), 2.0);
  const Coordinator before = c;
  const auto good = [](common::RobotId id, StationIndex start, StationIndex goal) {
    return request(id, static_cast<int>(id), start, goal);
  };
  const auto rejected = [&](const std::vector<Request>& bad, bool out_of_range, const std::string& what) {
    SCOPED_TRACE(what);
    try {
      c.coordinate(bad);
      ADD_FAILURE() << "accepted";
    } catch (const std::out_of_range& e) {
      EXPECT_TRUE(out_of_range) << e.what();
      EXPECT_NE(std::string(e.what()).find("[Coordinator::coordinate]"), std::string::npos) << e.what();
    } catch (const std::invalid_argument& e) {
      EXPECT_FALSE(out_of_range) << e.what();
      EXPECT_NE(std::string(e.what()).find("[Coordinator::coordinate]"), std::string::npos) << e.what();
    }
    expectSameState(c, before, what);
  };
  // The bad request comes last: the good ones before it must not be taken either.
  rejected({good(4, 1, 3), good(5, 11, 13), good(4, 6, 8)}, false, "duplicate id");
  rejected({good(4, 1, 3), good(5, 1, 13)}, false, "two robots at one start");
  rejected({good(4, 1, 3), request(5, 0, 11, 13)}, false, "priority 0");
  rejected({good(4, 1, 3), request(5, 5, 11, 13, "", std::numeric_limits<double>::infinity())}, false,
           "infinite release");
  rejected({good(4, 1, 3), good(5, 11, 16)}, true, "goal outside the map");

  // The next event goes as if the rejected calls had never been made.
  Coordinator reference = before;
  expectSameResult(c.removeRobot(2, 3.0), reference.removeRobot(2, 3.0), "remove robot 2");
  expectSameState(c, reference, "after removing robot 2");
  // And a valid coordinate() replaces the fleet as on a fresh coordinator.
  Coordinator fresh(map, demoKinematics());
  const std::vector<Request> fleet{good(4, 1, 3), good(5, 11, 13)};
  c.coordinate(fleet);
  fresh.coordinate(fleet);
  expectSameState(c, fresh, "after a valid coordinate()");
  expectValid(c, "after a valid coordinate()");
}

}  // namespace
}  // namespace rail_planner::coordination

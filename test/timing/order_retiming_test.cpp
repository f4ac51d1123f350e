// Retiming a timed plan along its pass order (issue 15 item 4): a late
// robot delays only those behind it, planned waits absorb delay, the past
// and fixed plans are never moved, and the result stays conflict-free.
#include "rail_planner/timing/order_retiming.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "fixtures/track_fixtures.hpp"
#include "rail_planner/timing/pass_order.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::timing {
namespace {

using common::Duration;
using common::kInfiniteTime;
using common::StationIndex;
using common::Time;

track::Kinematics demoKinematics() { return test::kinematics(1.0, 0.5, 2.0, 1.0); }

Itinerary plan(const track::TrackMap& map, const WindowModel& model, common::RobotId robot,
               const std::vector<StationIndex>& route, Time departure, std::vector<Duration> waits = {}) {
  const RouteTiming t = computeRouteTiming(map, model, route, departure, waits, true);
  Itinerary it;
  it.robot = robot;
  for (const StationWindow& w : t.stations) it.visits.push_back({w.station, w.t_in, w.t_out});
  it.departure = it.visits.front().t_out;
  it.arrival = t.arrival;
  it.travel_time = t.arrival - departure;
  it.waiting = t.waiting;
  it.distance_m = t.distance_m;
  return it;
}

void expectValid(const track::TrackMap& map, const std::vector<Itinerary>& plans) {
  const auto report = validation::validate(map, demoKinematics(), plans);
  ASSERT_TRUE(report.ok()) << report.summary() << ": " << report.violations[0].describe(map);
}

std::vector<Itinerary> applied(std::vector<Itinerary> plans, const OrderRetiming& r) {
  for (std::size_t n = 0; n < r.changed.size(); ++n) plans[r.changed[n]] = r.itineraries[n];
  return plans;
}

// 0 - 1 - 2 - 3 - 4 - 5 - 6 - 7, 5 m apart.
track::TrackMap line() { return test::lineMap({0, 5, 10, 15, 20, 25, 30, 35}); }

TEST(OrderRetimingTest, TheRobotBehindWaitsAndTheOthersKeepTheirPlans) {
  const auto map = line();
  const WindowModel model(demoKinematics());
  // Robot 1 drives 1 -> 4; robot 2 follows it from 0 to 3; robot 3 stands at 7 for good.
  const std::vector<Itinerary> plans{plan(map, model, 1, {1, 2, 3, 4}, 0.0),
                                     plan(map, model, 2, {0, 1, 2, 3}, 2.0),
                                     plan(map, model, 3, {7}, 0.0)};
  expectValid(map, plans);
  const auto r = retimeAlongPassOrder(map, model, plans, LateVisit{0, 1, 10.0});
  ASSERT_TRUE(r) << r.reason;
  ASSERT_EQ(r.changed, (std::vector<std::size_t>{0, 1}));
  // Robot 1 leaves station 2 ten seconds later, the rest of its route as fast as before.
  EXPECT_DOUBLE_EQ(r.itineraries[0].visits[1].t_out, plans[0].visits[1].t_out + 10.0);
  EXPECT_DOUBLE_EQ(r.itineraries[0].arrival, plans[0].arrival + 10.0);
  EXPECT_EQ(r.itineraries[0].visits[1].t_in, plans[0].visits[1].t_in);  // the past bit for bit
  // Robot 2 enters station 2 only when robot 1's rear has left it.
  EXPECT_GE(r.itineraries[1].visits[2].t_in, r.itineraries[0].visits[1].t_out);
  EXPECT_EQ(r.itineraries[1].route(), plans[1].route());
  EXPECT_GT(r.itineraries[1].arrival, plans[1].arrival);
  expectValid(map, applied(plans, r));
}

TEST(OrderRetimingTest, APlannedWaitAbsorbsTheDelay) {
  const auto map = line();
  const WindowModel model(demoKinematics());
  // Robot 1 planned to wait 12 s at station 3: a 5 s delay at station 1 costs it nothing at its goal.
  const std::vector<Itinerary> plans{plan(map, model, 1, {0, 1, 2, 3, 4}, 0.0, {0, 0, 0, 12, 0})};
  const auto r = retimeAlongPassOrder(map, model, plans, LateVisit{0, 1, 5.0});
  ASSERT_TRUE(r) << r.reason;
  ASSERT_EQ(r.changed.size(), 1u);
  EXPECT_DOUBLE_EQ(r.itineraries[0].arrival, plans[0].arrival);
  EXPECT_DOUBLE_EQ(r.itineraries[0].visits[3].t_out, plans[0].visits[3].t_out);
  EXPECT_DOUBLE_EQ(r.itineraries[0].visits[3].t_in, plans[0].visits[3].t_in + 5.0);
  EXPECT_DOUBLE_EQ(r.itineraries[0].waiting, plans[0].waiting);
}

TEST(OrderRetimingTest, OppositeTraversalsStayOneAfterTheOther) {
  const auto map = line();
  const WindowModel model(demoKinematics());
  // A siding (station 99) off station 4: robot 1 drives 2 -> 3 -> 4 into it, robot 2 comes
  // the other way, 6 -> ... -> 1, over station 4 and segment 3-4 once robot 1 is in.
  track::TrackMap siding = line();
  const auto spur = siding.addStation({99, track::StationKind::Workstation, {20, 5}, ""});
  siding.addSegment(4, spur, 5.0);
  const Itinerary one = plan(siding, model, 1, {2, 3, 4, spur}, 0.0);
  const Time free_at = one.visits[2].t_out;  // robot 1's rear out of zone 4
  Itinerary two = plan(siding, model, 2, {6, 5, 4, 3, 2, 1}, 0.0, {20.0, 0, 0, 0, 0, 0});
  ASSERT_GT(two.visits[2].t_in, free_at);
  const std::vector<Itinerary> plans{one, two};
  expectValid(siding, plans);
  const auto r = retimeAlongPassOrder(siding, model, plans, LateVisit{0, 0, 30.0});
  ASSERT_TRUE(r) << r.reason;
  ASSERT_EQ(r.changed.size(), 2u);
  const auto after = applied(plans, r);
  expectValid(siding, after);
  // Robot 2 comes into station 4 only after robot 1's rear has left it for the siding.
  EXPECT_GE(after[1].visits[2].t_in, after[0].visits[2].t_out);
  EXPECT_EQ(after[1].route(), two.route());
}

TEST(OrderRetimingTest, PushingThePastOrAFixedPlanIsInfeasible) {
  const auto map = line();
  const WindowModel model(demoKinematics());
  const std::vector<Itinerary> plans{plan(map, model, 1, {1, 2, 3, 4}, 0.0),
                                     plan(map, model, 2, {0, 1, 2, 3}, 2.0)};
  // Robot 1 stays at station 2 until 16.5 s, robot 2 waits at station 1 for it; at 14 s robot 2's
  // front has left station 1 (it leaves at 14.5 s): it cannot wait there any longer.
  const std::vector<Itinerary> waiting{plan(map, model, 1, {1, 2, 3, 4}, 0.0, {0, 10.0, 0, 0}),
                                       plan(map, model, 2, {0, 1, 2, 3}, 2.0, {0, 6.0, 0, 0})};
  expectValid(map, waiting);
  RetimingLimits past;
  past.now = 14.0;
  const auto late = retimeAlongPassOrder(map, model, waiting, LateVisit{0, 1, 20.0}, past);
  EXPECT_FALSE(late);
  EXPECT_NE(late.reason.find("robot 2"), std::string::npos) << late.reason;
  // Earlier it can.
  past.now = 10.0;
  EXPECT_TRUE(retimeAlongPassOrder(map, model, waiting, LateVisit{0, 1, 20.0}, past));
  RetimingLimits fixed;
  fixed.fixed = {false, true};
  EXPECT_FALSE(retimeAlongPassOrder(map, model, plans, LateVisit{0, 1, 10.0}, fixed));
  // A fixed robot that comes after the late one nowhere is no reason to fail.
  fixed.fixed = {true, false};
  EXPECT_TRUE(retimeAlongPassOrder(map, model, plans, LateVisit{1, 2, 10.0}, fixed));
  EXPECT_THROW(retimeAlongPassOrder(map, model, plans, LateVisit{0, 3, 1.0}), std::invalid_argument);
  EXPECT_THROW(retimeAlongPassOrder(map, model, plans, LateVisit{0, 1, 0.0}), std::invalid_argument);
}

TEST(OrderRetimingTest, BeyondTheOrderHorizonNothingIsOrdered) {
  const auto map = line();
  const WindowModel model(demoKinematics());
  const std::vector<Itinerary> plans{plan(map, model, 1, {1, 2, 3, 4}, 0.0),
                                     plan(map, model, 2, {0, 1, 2, 3}, 2.0)};
  RetimingLimits window;
  window.order_until = plans[1].visits[1].t_in - 0.1;  // robot 2's pass of station 1 is beyond it
  const auto r = retimeAlongPassOrder(map, model, plans, LateVisit{0, 0, 10.0}, window);
  ASSERT_TRUE(r) << r.reason;
  EXPECT_EQ(r.changed, (std::vector<std::size_t>{0}));
  // A late visit beyond the window: the late robot alone shifts, nothing is ordered there.
  window.order_until = plans[0].visits[1].t_in - 0.1;
  const auto beyond = retimeAlongPassOrder(map, model, plans, LateVisit{0, 2, 10.0}, window);
  ASSERT_TRUE(beyond) << beyond.reason;
  EXPECT_EQ(beyond.changed, (std::vector<std::size_t>{0}));
  EXPECT_DOUBLE_EQ(beyond.itineraries[0].arrival, plans[0].arrival + 10.0);
}

TEST(OrderRetimingTest, SegmentPassOrderListsEachSegmentsTraversalsByEntry) {
  const auto map = line();
  const WindowModel model(demoKinematics());
  const std::vector<Itinerary> plans{plan(map, model, 1, {1, 2, 3}, 0.0), plan(map, model, 2, {0, 1, 2}, 2.0)};
  const auto order = segmentPassOrder(map, model, plans);
  ASSERT_EQ(order.size(), 3u);  // 0-1, 1-2, 2-3
  const auto s12 = std::find_if(order.begin(), order.end(), [&](const SegmentPasses& p) {
    return p.segment == *map.findSegment(1, 2);
  });
  ASSERT_NE(s12, order.end());
  ASSERT_EQ(s12->traversals.size(), 2u);
  EXPECT_EQ(s12->traversals[0].itinerary, 0u);
  EXPECT_EQ(s12->traversals[1].itinerary, 1u);
  EXPECT_EQ(s12->traversals[1].visit, 1u);
}

}  // namespace
}  // namespace rail_planner::timing

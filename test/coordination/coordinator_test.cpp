#include "rail_planner/coordination/coordinator.hpp"

#include <gtest/gtest.h>

#include "coordination/fixtures.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using test::demoKinematics;
using test::request;

/// A corridor c0..c6 (5 m apart) with a siding below from c1 to c5
/// (c1 - s1 - s2 - s3 - s4 - s5 - c5, 5 m cells one row down), spurs A, B
/// above c0 and c6 (the starts) and C, D below c0 and c6 (the targets).
struct Corridor {
  track::TrackMap map;
  StationIndex c[7];
  StationIndex s[5];
  StationIndex a, b, cc, d;
};

Corridor corridor() {
  Corridor k;
  common::StationId id = 1;
  const auto add = [&](double x, double y, track::StationKind kind = track::StationKind::Junction) {
    return k.map.addStation({id++, kind, {x, y}, ""});
  };
  for (int i = 0; i < 7; ++i) k.c[i] = add(5.0 * i, 0.0);
  for (int i = 0; i < 5; ++i) k.s[i] = add(5.0 * (i + 1), 5.0);
  k.a = add(0.0, -5.0, track::StationKind::MaterialStation);
  k.b = add(30.0, -5.0, track::StationKind::MaterialStation);
  k.cc = add(0.0, 5.0, track::StationKind::Workstation);
  k.d = add(30.0, 5.0, track::StationKind::Workstation);
  for (int i = 0; i + 1 < 7; ++i) k.map.addSegment(k.c[i], k.c[i + 1]);
  // The siding leaves c1 downwards and rejoins at c5: c1 - s0 ... s4 - c5.
  k.map.addSegment(k.c[1], k.s[0]);
  for (int i = 0; i + 1 < 5; ++i) k.map.addSegment(k.s[i], k.s[i + 1]);
  k.map.addSegment(k.s[4], k.c[5]);
  k.map.addSegment(k.a, k.c[0]);
  k.map.addSegment(k.b, k.c[6]);
  k.map.addSegment(k.cc, k.c[0]);
  k.map.addSegment(k.d, k.c[6]);
  return k;
}

TEST(CoordinatorTest, HeadOnCorridorTheLowerRobotTakesTheEarlierStrategy) {
  const auto k = corridor();
  const auto kin = demoKinematics();
  Coordinator coordinator(k.map, kin);
  const std::vector<Request> requests{request(1, 1, k.a, k.d, "r1"), request(2, 2, k.b, k.cc, "r2")};
  const auto report = coordinator.coordinate(requests);
  EXPECT_FALSE(report.conflicts_before.empty());
  EXPECT_TRUE(report.conflicts_after.empty());
  const auto validation = validation::validate(k.map, kin, report.after, coordinator.closures());
  EXPECT_TRUE(validation.ok()) << validation.summary();
  // The higher robot keeps its classic route and times.
  ASSERT_EQ(report.before.size(), 2u);
  EXPECT_EQ(report.after[0].route(), report.before[0].route());
  EXPECT_DOUBLE_EQ(report.after[0].arrival, report.before[0].arrival);
  EXPECT_EQ(report.strategy.at(1), Strategy::Initial);
  ASSERT_EQ(report.decisions.size(), 1u);
  const Decision& d = report.decisions[0];
  EXPECT_EQ(d.robot, 2);
  ASSERT_TRUE(d.delay_waiting.feasible) << d.delay_waiting.reason;
  ASSERT_TRUE(d.replanning.feasible) << d.replanning.reason;
  const bool replan_earlier = d.replanning.arrival < d.delay_waiting.arrival;
  EXPECT_EQ(d.chosen, replan_earlier ? Strategy::Replanning : Strategy::DelayWaiting);
  const auto& chosen = d.chosen == Strategy::Replanning ? d.replanning : d.delay_waiting;
  EXPECT_DOUBLE_EQ(report.after[1].arrival, chosen.arrival);
  EXPECT_EQ(report.after[1].route(), chosen.route);
  std::printf("initial %.1f s %.0f m | delay %.1f s %.0f m (wait %.1f) | replan %.1f s %.0f m -> %s\n",
              d.initial.travel_time, d.initial.distance_m, d.delay_waiting.travel_time,
              d.delay_waiting.distance_m, d.delay_waiting.waiting, d.replanning.travel_time,
              d.replanning.distance_m, toString(d.chosen));
}

}  // namespace
}  // namespace rail_planner::coordination

#include "rail_planner/tasks/travel_times.hpp"

#include <gtest/gtest.h>

#include "rail_planner/routing/classic_dijkstra.hpp"
#include "tasks/dispatch_fixtures.hpp"

namespace rail_planner::tasks {
namespace {

using test::at;
using test::demoWorkshop;

TEST(TravelTimesTest, LowerBoundsAndExactTimesFromTheDepots) {
  const auto& w = demoWorkshop();
  const TravelTimes bound(w.track, w.kinematics, {at(339), at(819)});
  const TravelTimes exact(w.track, w.kinematics, {at(339), at(819)}, TravelTimeModel::Fastest);
  // 339 (M1) to 1127 (W34): 180 m at 1 m/s, plus four turns of t_g − t_s = 5.2832 s.
  EXPECT_NEAR(bound.time(0, at(1127)), 180.0, 1e-9);
  EXPECT_NEAR(exact.time(0, at(1127)), 180.0 + 4 * 5.28318530718, 1e-6);
  const routing::ClassicDijkstra dijkstra(w.track, w.kinematics);
  for (const common::StationIndex s : test::demoWorkstations()) {
    for (std::size_t slot = 0; slot < 2; ++slot) {
      const double fastest = dijkstra.fastest(bound.depot(slot), s).travel_time_s;
      EXPECT_NEAR(exact.time(slot, s), fastest, 1e-9);
      EXPECT_LE(bound.time(slot, s), fastest + 1e-9);
    }
  }
  EXPECT_EQ(bound.time(1, at(819)), 0.0);
  EXPECT_THROW(bound.time(2, 0), std::out_of_range);
  EXPECT_THROW(TravelTimes(w.track, w.kinematics, {100000}), std::out_of_range);
}

}  // namespace
}  // namespace rail_planner::tasks

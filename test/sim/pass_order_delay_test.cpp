// Delay-proof execution (issue 15 item 4), checked from simulated positions:
// a step plan timed with random delays injected into its pass order
// (timeStepPlan(..., delays)) is driven by sim::MotionModel, robot by robot;
// sampled every 50 ms no two robots are ever in one station zone or with
// overlapping bodies on one segment, and everyone arrives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/planning/config_space_solver.hpp"
#include "rail_planner/planning/config_space_timing.hpp"
#include "rail_planner/sim/motion_model.hpp"
#include "rail_planner/timing/order_retiming.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/validation/validator.hpp"
#include "sim/meeting_check.hpp"

namespace rail_planner::sim {
namespace {

using test::firstMeeting;

using common::StationIndex;

/// A ring of `ring` junctions 5 m apart with a 5 m spur off every third.
track::TrackMap ringWithSpurs(int ring) {
  track::TrackMap map;
  const double radius = ring * 5.0 / (2.0 * M_PI);
  for (int i = 0; i < ring; ++i) {
    const double a = 2.0 * M_PI * i / ring;
    map.addStation({i + 1, track::StationKind::Junction, {radius * std::cos(a), radius * std::sin(a)}, ""});
  }
  for (int i = 0; i < ring; ++i) {
    map.addSegment(static_cast<StationIndex>(i), static_cast<StationIndex>((i + 1) % ring), 5.0);
  }
  for (int i = 0; i < ring; i += 3) {
    const double a = 2.0 * M_PI * i / ring;
    const auto spur = map.addStation(
        {100 + i, track::StationKind::Workstation, {(radius + 5.0) * std::cos(a), (radius + 5.0) * std::sin(a)}, ""});
    map.addSegment(static_cast<StationIndex>(i), spur, 5.0);
  }
  return map;
}

TEST(PassOrderDelayTest, TheMeetingCheckSeesARobotDrivingThroughAnother) {
  // The check itself: robot 2 stands at station 2, robot 1 drives 0 -> 4 through it.
  const track::TrackMap map = ringWithSpurs(18);
  const track::Kinematics kinematics;
  const timing::WindowModel model(kinematics);
  planning::StepPlan plan;
  for (StationIndex s = 0; s <= 4; ++s) plan.configurations.push_back({s});
  std::vector<planning::Request> requests(1);
  requests[0].robot = 1;
  requests[0].start = 0;
  requests[0].goal = 4;
  const auto timed = planning::timeStepPlan(map, model, plan, requests);
  std::vector<MotionModel> models;
  models.emplace_back(map, kinematics, 0, 0.0);
  ASSERT_FALSE(models.back().setReservation(timed[0], 0.0).has_value());
  models.emplace_back(map, kinematics, 2, 0.0);
  EXPECT_NE(firstMeeting(map, kinematics, models, timed[0].arrival + 1.0), "");
}

TEST(PassOrderDelayTest, RandomDelaysInThePassOrderNeverBringTwoRobotsTogether) {
  const track::TrackMap map = ringWithSpurs(18);
  const track::Kinematics kinematics;  // L_n 0.5 m, L_a 0.4 m: 5 m segments hold a few robots
  const timing::WindowModel model(kinematics);
  std::size_t delayed_runs = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::vector<StationIndex> cells(map.stationCount());
    std::iota(cells.begin(), cells.end(), 0);
    const std::size_t robots = 5 + seed % 4;
    std::shuffle(cells.begin(), cells.end(), rng);
    const std::vector<StationIndex> starts(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(robots));
    std::shuffle(cells.begin(), cells.end(), rng);
    const std::vector<StationIndex> goals(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(robots));
    planning::ConfigSpaceOptions options;
    options.time_limit_s = 30.0;
    options.seed = seed;
    const auto found = planning::ConfigSpaceSolver(map).solve(starts, goals, options);
    ASSERT_EQ(found.status, planning::ConfigSpaceStatus::Solved) << found.message;
    std::vector<planning::Request> requests(robots);
    for (std::size_t i = 0; i < robots; ++i) {
      requests[i].robot = static_cast<common::RobotId>(i + 1);
      requests[i].start = starts[i];
      requests[i].goal = goals[i];
    }
    const auto on_time = planning::timeStepPlan(map, model, found.plan, requests);
    // Random delays: up to three robots stop 1-20 s longer in one of their zones.
    std::vector<planning::VisitDelay> delays;
    for (int d = 0; d < 3; ++d) {
      const std::size_t r = std::uniform_int_distribution<std::size_t>(0, robots - 1)(rng);
      if (on_time[r].visits.size() < 2) continue;
      planning::VisitDelay delay;
      delay.robot = r;
      delay.visit = std::uniform_int_distribution<std::size_t>(0, on_time[r].visits.size() - 2)(rng);
      delay.delay_s = std::uniform_real_distribution<double>(1.0, 20.0)(rng);
      delays.push_back(delay);
    }
    delayed_runs += delays.empty() ? 0 : 1;
    const auto late = planning::timeStepPlan(map, model, found.plan, requests, 0.0, delays);
    const auto report = validation::validate(map, kinematics, late);
    ASSERT_TRUE(report.ok()) << report.summary();
    // The same stations in the same order: nobody replans.
    for (std::size_t r = 0; r < robots; ++r) ASSERT_EQ(late[r].route(), on_time[r].route());

    std::vector<MotionModel> models;
    common::Time end = 0.0;
    for (std::size_t r = 0; r < robots; ++r) {
      models.emplace_back(map, kinematics, starts[r], 0.0);
      ASSERT_FALSE(models.back().setReservation(late[r], 0.0).has_value());
      end = std::max(end, late[r].arrival);
    }
    const std::string met = firstMeeting(map, kinematics, models, end + 5.0);
    ASSERT_TRUE(met.empty()) << met;
    for (std::size_t r = 0; r < robots; ++r) {
      EXPECT_TRUE(models[r].state().arrived) << "robot " << r + 1;
      EXPECT_EQ(models[r].state().station, goals[r]) << "robot " << r + 1;
    }
  }
  EXPECT_GT(delayed_runs, 5u);
}


TEST(PassOrderDelayTest, APrioritizedPlanRetimedAlongItsOrderNeverBringsTwoRobotsTogether) {
  // Plans without a step plan (the coordinator's prioritized planning, with
  // its waits): a random robot is late at a random visit, the fleet retimed
  // along the order its windows imply (timing::retimeAlongPassOrder).
  const track::TrackMap map = ringWithSpurs(18);
  const track::Kinematics kinematics;
  const timing::WindowModel model(kinematics);
  std::size_t behind = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::vector<StationIndex> cells(map.stationCount());
    std::iota(cells.begin(), cells.end(), 0);
    const std::size_t robots = 4 + seed % 4;
    std::shuffle(cells.begin(), cells.end(), rng);
    std::vector<planning::Request> requests(robots);
    for (std::size_t i = 0; i < robots; ++i) {
      requests[i].robot = static_cast<common::RobotId>(i + 1);
      requests[i].priority = static_cast<int>(i + 1);
      requests[i].start = cells[i];
      requests[i].goal = cells[robots + i];
    }
    coordination::Coordinator coordinator(map, kinematics);
    coordinator.coordinate(requests);
    const std::vector<timing::Itinerary> on_time = coordinator.itineraries();
    ASSERT_TRUE(validation::validate(map, kinematics, on_time).ok());
    std::vector<std::size_t> movers;
    for (std::size_t r = 0; r < on_time.size(); ++r) {
      if (on_time[r].visits.size() >= 2) movers.push_back(r);
    }
    if (movers.empty()) continue;
    timing::LateVisit late;
    late.itinerary = movers[std::uniform_int_distribution<std::size_t>(0, movers.size() - 1)(rng)];
    late.visit = std::uniform_int_distribution<std::size_t>(0, on_time[late.itinerary].visits.size() - 2)(rng);
    late.delay = std::uniform_real_distribution<double>(1.0, 20.0)(rng);
    const auto retimed = timing::retimeAlongPassOrder(map, model, on_time, late);
    ASSERT_TRUE(retimed) << retimed.reason;
    behind += retimed.changed.size() - 1;
    std::vector<timing::Itinerary> plans = on_time;
    for (std::size_t n = 0; n < retimed.changed.size(); ++n) plans[retimed.changed[n]] = retimed.itineraries[n];
    const auto report = validation::validate(map, kinematics, plans);
    ASSERT_TRUE(report.ok()) << report.summary();
    std::vector<MotionModel> models;
    common::Time end = 0.0;
    for (const timing::Itinerary& plan : plans) {
      ASSERT_EQ(plan.route(), on_time[static_cast<std::size_t>(&plan - plans.data())].route());
      models.emplace_back(map, kinematics, plan.start(), 0.0);
      ASSERT_FALSE(models.back().setReservation(plan, 0.0).has_value());
      end = std::max(end, plan.arrival);
    }
    const std::string met = firstMeeting(map, kinematics, models, end + 5.0);
    ASSERT_TRUE(met.empty()) << met;
    for (std::size_t r = 0; r < plans.size(); ++r) {
      EXPECT_TRUE(models[r].state().arrived) << "robot " << plans[r].robot;
      EXPECT_EQ(models[r].state().station, plans[r].goal()) << "robot " << plans[r].robot;
    }
  }
  EXPECT_GT(behind, 2u);  // the delays did reach robots behind the late ones
}

}  // namespace
}  // namespace rail_planner::sim

// The dispatcher's legs through the planners: the first legs through the
// FleetPlanner, every leg chained through the Coordinator (a robot parked at
// the end of one leg sets off on the next after its dwell), and each plan
// through the independent validator.
#include "rail_planner/tasks/leg_requests.hpp"
#include "rail_planner/tasks/leg_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/tasks/dispatcher.hpp"
#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/validation/validator.hpp"
#include "tasks/dispatch_fixtures.hpp"

namespace rail_planner::tasks {
namespace {

using test::demoWorkshop;

Assignment demoAssignment() {
  const TaskConfig tasks =
      loadTaskConfig(std::string(TEST_DATA_DIR) + "/tasks/demo_tasks.yaml", demoWorkshop());
  DispatchOptions options;
  options.max_rounds = 50;
  options.time_budget_s = 60.0;
  Dispatcher dispatcher(demoWorkshop().track, demoWorkshop().kinematics, tasks.setup, options);
  return dispatcher.addNotifications(tasks.notifications, 0.0);
}

TEST(LegRequestsTest, OneRequestPerLegInOrder) {
  const Assignment a = demoAssignment();
  const auto legs = legRequests(a);
  ASSERT_EQ(legs.size(), a.robots.size());
  for (std::size_t v = 0; v < legs.size(); ++v) {
    ASSERT_EQ(legs[v].size(), a.robots[v].legs.size());
    for (std::size_t k = 0; k < legs[v].size(); ++k) {
      const planning::Request& r = legs[v][k].request;
      EXPECT_EQ(r.robot, a.robots[v].robot);
      EXPECT_EQ(r.priority, a.robots[v].priority);
      EXPECT_EQ(r.start, a.robots[v].legs[k].from);
      EXPECT_EQ(r.goal, a.robots[v].legs[k].to);
      EXPECT_NE(r.start, r.goal);
      EXPECT_DOUBLE_EQ(r.release_time, a.robots[v].legs[k].release);
      if (k > 0) {
        EXPECT_EQ(r.start, legs[v][k - 1].request.goal);
      }
    }
  }
  EXPECT_EQ(firstLegRequests(a).size(),
            static_cast<std::size_t>(std::count_if(legs.begin(), legs.end(),
                                                   [](const auto& l) { return !l.empty(); })));
}

TEST(LegRequestsTest, FirstLegsPlanConflictFreeWithTheFleetPlanner) {
  const Assignment a = demoAssignment();
  const auto requests = firstLegRequests(a);
  ASSERT_FALSE(requests.empty());
  planning::FleetPlanner planner(
      planning::TimeWindowPlanner::Configuration(demoWorkshop().track, demoWorkshop().kinematics));
  const planning::FleetPlan plan = planner.plan(requests);
  // One request per robot cannot hand a depot on: where two first legs end at
  // one station, or end where another robot starts (the demo: r5 and r6 both
  // load at M3, which r3 leaves; r3 is walled in by them), some robots stay.
  // Chaining the legs (next test) resolves that; here every robot that stays
  // must be in such a cycle, and the plan must be conflict-free.
  EXPECT_GE(plan.succeeded, requests.size() / 2) << plan.summary();
  for (std::size_t i = 0; i < plan.robots.size(); ++i) {
    if (plan.robots[i].status == planning::PlanStatus::Success) continue;
    EXPECT_NE(plan.robots[i].status, planning::PlanStatus::NoPath);
    bool contended = false;
    for (std::size_t j = 0; j < requests.size(); ++j) {
      if (j == i) continue;
      contended = contended || requests[j].goal == requests[i].goal ||
                  requests[j].start == requests[i].goal || requests[j].goal == requests[i].start;
    }
    EXPECT_TRUE(contended) << "robot " << plan.robots[i].robot << ": " << plan.robots[i].message;
  }
  const auto report = validation::validate(demoWorkshop().track, demoWorkshop().kinematics, plan.itineraries());
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(LegRequestsTest, EveryLegChainsThroughTheCoordinatorConflictFree) {
  const Assignment a = demoAssignment();
  coordination::Coordinator coordinator(demoWorkshop().track, demoWorkshop().kinematics);
  const LegRun run = driveLegs(coordinator, a);
  EXPECT_TRUE(run.complete()) << run.legs_issued << " of " << run.legs << " legs, "
                              << run.stuck.size() << " robots stuck";
  EXPECT_EQ(run.deliveries.size(), a.deliveries);
  for (const CoordinatedDelivery& d : run.deliveries) {
    // The dispatcher's times are lower bounds: no waiting, no turns.
    EXPECT_GE(d.complete, d.planned_complete - 1e-6) << "delivery " << d.delivery;
    EXPECT_LT(d.complete, common::kInfiniteTime) << "delivery " << d.delivery;
  }
  EXPECT_GE(run.sum_of_completions, a.sum_of_completions - 1e-6);
  const auto legs = legRequests(a);
  for (const auto& legs_of : legs) {
    if (legs_of.empty()) continue;
    const common::RobotId robot = legs_of.front().request.robot;
    EXPECT_EQ(coordinator.status(robot), coordination::RobotStatus::Planned) << "robot " << robot;
    EXPECT_EQ(coordinator.itinerary(robot).goal(), legs_of.back().request.goal) << "robot " << robot;
    // It stands at its start from 0, whenever its first leg is released.
    EXPECT_EQ(coordinator.itinerary(robot).visits.front().t_in, 0.0) << "robot " << robot;
    EXPECT_EQ(coordinator.itinerary(robot).start(), legs_of.front().request.start) << "robot " << robot;
    // The route passes every leg's goal in order.
    const auto route = coordinator.itinerary(robot).route();
    auto it = route.begin();
    for (const LegRequest& leg : legs_of) {
      it = std::find(it, route.end(), leg.request.goal);
      EXPECT_NE(it, route.end()) << "robot " << robot << " misses station " << leg.request.goal;
    }
  }
  const auto report = validation::validate(demoWorkshop().track, demoWorkshop().kinematics,
                                           coordinator.itineraries(), coordinator.closures());
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(LegRequestsTest, RandomDemoDaysDriveConflictFree) {
  const TaskConfig tasks =
      loadTaskConfig(std::string(TEST_DATA_DIR) + "/tasks/demo_tasks.yaml", demoWorkshop());
  const auto ws = test::demoWorkstations();
  int complete = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<Notification> notes;
    for (int i = 0; i < 20; ++i) {
      const std::string& material = tasks.setup.materials[rng() % tasks.setup.materials.size()].name;
      notes.push_back({i + 1, ws[rng() % ws.size()], material, 1 + static_cast<int>(rng() % 4),
                       static_cast<double>(rng() % 600), std::nullopt});
    }
    DispatchOptions options;
    options.max_rounds = 20;
    options.time_budget_s = 60.0;
    options.seed = seed;
    Dispatcher dispatcher(demoWorkshop().track, demoWorkshop().kinematics, tasks.setup, options);
    const Assignment& a = dispatcher.addNotifications(notes, 0.0);
    coordination::Coordinator coordinator(demoWorkshop().track, demoWorkshop().kinematics);
    const LegRun run = driveLegs(coordinator, a);
    complete += run.complete() ? 1 : 0;
    if (!run.complete()) std::cout << "[ drive ] seed " << seed << ": " << run.legs_issued << " of " << run.legs << " legs\n";
    const auto report = validation::validate(demoWorkshop().track, demoWorkshop().kinematics,
                                             coordinator.itineraries(), coordinator.closures());
    EXPECT_TRUE(report.ok()) << "seed " << seed << ": " << report.summary();
  }
  // Measured: 24 of 24 (and 40 of seeds 1..40). What could still stop a day:
  // two parked robots that are to take each other's station hold each other
  // (conflict-free, but neither gives way): the dispatcher does not model one
  // robot at a time per station.
  EXPECT_EQ(complete, 24);
  std::cout << "[ drive ] " << complete << " of 24 days drove every leg\n";
}

TEST(LegRequestsTest, AnEmptyAssignmentDrivesNothing) {
  coordination::Coordinator coordinator(demoWorkshop().track, demoWorkshop().kinematics);
  const LegRun run = driveLegs(coordinator, Assignment{});
  EXPECT_TRUE(run.complete());
  EXPECT_EQ(run.legs, 0u);
  EXPECT_TRUE(coordinator.robots().empty());
}

}  // namespace
}  // namespace rail_planner::tasks

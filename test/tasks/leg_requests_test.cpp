// The dispatcher's legs through the planners: the first legs through the
// FleetPlanner, every leg chained through the Coordinator (a robot parked at
// the end of one leg sets off on the next after its dwell), and each plan
// through the independent validator.
#include "rail_planner/tasks/leg_requests.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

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
  const auto legs = legRequests(a);
  coordination::Coordinator coordinator(demoWorkshop().track, demoWorkshop().kinematics);
  coordinator.coordinate(firstLegRequests(a));
  std::map<common::RobotId, std::size_t> next;  // the robot's next leg
  std::map<common::RobotId, const std::vector<LegRequest>*> of;
  std::size_t issued = 0, total = 0;
  for (const auto& l : legs) {
    total += l.size();
    if (l.empty()) continue;
    next[l.front().request.robot] = 1;
    of[l.front().request.robot] = &l;
    ++issued;
  }
  for (std::size_t step = 0; step < total; ++step) {
    // The robot that arrives first at the end of its leg sets off on the next one.
    common::RobotId who = 0;
    common::Time when = common::kInfiniteTime;
    for (const auto& [robot, k] : next) {
      if (k >= of[robot]->size() || coordinator.status(robot) != coordination::RobotStatus::Planned) continue;
      const common::Time arrival = coordinator.itinerary(robot).arrival;
      if (arrival < when) {
        when = arrival;
        who = robot;
      }
    }
    if (who == 0) break;
    const LegRequest& leg = (*of[who])[next[who]++];
    planning::Request request = leg.request;
    request.release_time = std::max(request.release_time, when + leg.dwell_s);
    const auto result = coordinator.addRequest(request, std::max(when, coordinator.now()));
    EXPECT_TRUE(result.conflicts_after.empty()) << result.event;
    ++issued;
  }
  EXPECT_EQ(issued, total) << "some legs were never driven";
  for (const auto& [robot, k] : next) {
    EXPECT_EQ(coordinator.status(robot), coordination::RobotStatus::Planned) << "robot " << robot;
    const auto& legs_of = *of[robot];
    EXPECT_EQ(coordinator.itinerary(robot).goal(), legs_of.back().request.goal) << "robot " << robot;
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

}  // namespace
}  // namespace rail_planner::tasks

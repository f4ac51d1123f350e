// Seeding a session from a plan: the `fleet` command's path (FleetPlanner,
// adopted by the session, written as plan.json), read back, adopted again
// and written again gives the same file; events then apply to the adopted
// fleet; plans that cannot be adopted are refused and change nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <unistd.h>

#include "rail_planner/io/plan_json.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/request_loader.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "session/session_fixtures.hpp"
#include "test_helpers.hpp"

namespace rail_planner::session {
namespace {

using common::kInfiniteTime;
using coordination::RobotStatus;
using test::expectUnchanged;
using test::expectValid;
using test::state;
using test::workshop;

std::string written(const FleetSession& session) {
  std::ostringstream out;
  session.writePlan(out);
  return out.str();
}

/// What `rail_planner fleet` does: FleetPlanner, then the session adopts it.
planning::FleetPlan fleetPlan(const track::WorkshopConfig& config, const std::vector<planning::Request>& requests,
                              planning::FleetOptions options = {}) {
  planning::FleetPlanner planner(planning::TimeWindowPlanner::Configuration(config.track, config.kinematics));
  return planner.plan(requests, options);
}

std::string tempFile(const std::string& stem) {
  return (std::filesystem::temp_directory_path() /
          ("rail_planner_seed_test_" + stem + "_" + std::to_string(::getpid()) + ".json"))
      .string();
}

TEST(SessionSeedTest, AFleetPlanWrittenReadAndWrittenAgainIsTheSame) {
  const auto config = track::loadWorkshopConfig(rail_planner::test::configFile("workshop_demo.yaml"));
  const auto requests =
      planning::loadFleetRequests(rail_planner::test::configFile("requests/demo_requests.yaml"), config);
  const auto plan = fleetPlan(config, requests);
  ASSERT_TRUE(plan.complete());
  FleetSession first(config);
  const auto seeded = first.seed(plan, requests);
  ASSERT_EQ(seeded.status, SessionStatus::Ok) << seeded.message;
  EXPECT_EQ(first.now(), 0.0);  // when the plan starts
  expectValid(first, "adopted");
  // The adopted itineraries are the planner's, bit for bit.
  for (const auto& robot : plan.robots) {
    const auto& it = first.coordinator().itinerary(robot.robot);
    ASSERT_EQ(it.visits.size(), robot.itinerary.visits.size());
    for (std::size_t i = 0; i < it.visits.size(); ++i) {
      EXPECT_EQ(it.visits[i].t_in, robot.itinerary.visits[i].t_in);
      EXPECT_EQ(it.visits[i].t_out, robot.itinerary.visits[i].t_out);
    }
    EXPECT_EQ(first.coordinator().request(robot.robot).release_time,
              requests[static_cast<std::size_t>(robot.robot - 1)].release_time);
  }
  const std::string text = written(first);
  const std::string path = tempFile("demo");
  {
    std::ofstream out(path);
    out << text;
  }
  FleetSession second(config);
  const auto read = io::readPlanJson(path, second.map());
  std::filesystem::remove(path);
  ASSERT_EQ(second.seed(read).status, SessionStatus::Ok);
  EXPECT_EQ(written(second), text);
  expectValid(second, "seeded from the file");

  // Events apply to the adopted fleet.
  const auto& r1 = second.coordinator().itinerary(1);
  const auto fault = second.robotFault(1, r1.visits[3].t_in);
  ASSERT_EQ(fault.status, SessionStatus::Ok) << fault.message;
  EXPECT_EQ(second.coordinator().status(1), RobotStatus::Faulted);
  expectValid(second, "after a fault");
  const auto document = second.planDocument();
  EXPECT_EQ(document.robots.front().status, io::PlanRobotStatus::Faulted);
  EXPECT_FALSE(document.closures.empty());
  ASSERT_TRUE(second.faultCleared(1, r1.visits[3].t_in + 30.0));
  expectValid(second, "after the clear");
}

TEST(SessionSeedTest, HeldRobotsKeepTheirReasonAndGoalAndAreRetried) {
  // Dense random fleets until the planner leaves some robots without a plan.
  std::mt19937 rng(307);
  int with_failures = 0;
  int retried = 0;
  for (int trial = 0; trial < 40 && with_failures < 5; ++trial) {
    const auto map = coordination::test::randomGrid(rng, 7, 6, 0.2);
    const auto config = workshop(map, "dense");
    const auto requests = coordination::test::randomRequests(rng, map, 12);
    planning::FleetOptions options;
    options.blockers_first = false;
    options.retry_failed_last = false;
    const auto plan = fleetPlan(config, requests, options);
    if (plan.complete()) continue;
    ++with_failures;
    FleetSession session(config);
    ASSERT_EQ(session.seed(plan, requests).status, SessionStatus::Ok);
    expectValid(session, "trial " + std::to_string(trial));
    const auto document = session.planDocument();
    for (std::size_t r = 0; r < plan.robots.size(); ++r) {
      const auto& robot = plan.robots[r];
      const auto& entry = *std::find_if(document.robots.begin(), document.robots.end(),
                                        [&](const auto& e) { return e.itinerary.robot == robot.robot; });
      const auto outcome = io::planStatus(robot.status);
      EXPECT_EQ(entry.status, outcome.status);
      EXPECT_EQ(entry.reason, outcome.reason);
      if (robot.status != planning::PlanStatus::Success) {
        EXPECT_EQ(session.coordinator().status(robot.robot),
                  outcome.status == io::PlanRobotStatus::Held ? RobotStatus::Held : RobotStatus::NoRoute);
        EXPECT_EQ(entry.goal, requests[r].goal);
      }
    }
    // The file round trip keeps them.
    const std::string text = written(session);
    FleetSession again(config);
    ASSERT_EQ(again.seed(io::parsePlanJson(text, "plan.json", again.map())).status, SessionStatus::Ok);
    EXPECT_EQ(written(again), text);
    // The next event retries the held robots against the whole fleet.
    const auto removed = again.removeRobot(requests.front().robot, 1.0);
    ASSERT_TRUE(removed);
    for (const auto& change : removed.event.changes) {
      if (change.what != coordination::RobotChange::What::Removed) ++retried;
    }
    expectValid(again, "after the retry");
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GE(with_failures, 3);
  std::cout << "[ seeding ] " << with_failures << " fleets with held robots, " << retried
            << " robots re-planned by the next event\n";
}

TEST(SessionSeedTest, PlansThatCannotBeAdoptedAreRefusedAndChangeNothing) {
  const auto map = coordination::test::gridMap(4, 1);  // 0 - 1 - 2 - 3
  const auto config = workshop(map);
  const auto k = config.kinematics;
  FleetSession session(config);
  ASSERT_TRUE(session.start({coordination::test::request(7, 1, 3, 2)}));
  const auto before = state(session);
  const auto refuse = [&](const io::PlanDocument& plan, const std::string& needle) {
    const auto r = session.seed(plan);
    EXPECT_EQ(r.status, SessionStatus::Rejected) << needle;
    EXPECT_NE(r.message.find(needle), std::string::npos) << r.message;
    expectUnchanged(session, before, needle);
  };
  io::PlanDocument plan;
  plan.kinematics = k;
  io::PlannedRobot east{coordination::test::timed(map, k, 1, {0, 1, 2, 3}, 0.0), io::PlanRobotStatus::Success,
                        "", common::kNoStation};
  io::PlannedRobot west{coordination::test::timed(map, k, 2, {3, 2, 1, 0}, 0.0), io::PlanRobotStatus::Success,
                        "", common::kNoStation};
  plan.robots = {east, west};
  refuse(plan, "not conflict-free");
  plan.robots = {east};
  plan.kinematics.straight_speed_mps = 2.0;
  refuse(plan, "kinematics differ");
  plan.kinematics = k;
  plan.robots[0].status = io::PlanRobotStatus::Faulted;
  refuse(plan, "faulted");
  plan.robots[0].status = io::PlanRobotStatus::Held;
  refuse(plan, "does not say its goal");
  plan.robots[0].status = io::PlanRobotStatus::Success;
  plan.robots[0].itinerary.visits.clear();
  refuse(plan, "no visits");
  plan.robots = {east};
  timing::Closure closure;
  closure.index = 1;
  plan.closures = {closure};
  refuse(plan, "closures");
  // And a good one replaces the fleet.
  plan.closures.clear();
  const auto ok = session.seed(plan, 0.0);
  ASSERT_EQ(ok.status, SessionStatus::Ok) << ok.message;
  EXPECT_EQ(session.coordinator().robots(), std::vector<common::RobotId>{1});
}

TEST(SessionSeedTest, SeedingWithAHorizonOpensTheWindowThen) {
  const auto config = track::loadWorkshopConfig(rail_planner::test::configFile("workshop_demo.yaml"));
  const auto requests =
      planning::loadFleetRequests(rail_planner::test::configFile("requests/demo_requests.yaml"), config);
  SessionOptions options;
  options.horizon_s = 40.0;
  FleetSession session(config, options);
  ASSERT_TRUE(session.seed(fleetPlan(config, requests), requests, 10.0));
  EXPECT_EQ(session.now(), 10.0);
  EXPECT_EQ(session.horizonEnd(), 50.0);
  EXPECT_EQ(session.nextRoll(), 30.0);
  for (double t = 30.0; t <= 400.0; t += 20.0) {
    const auto r = session.tick(t);
    ASSERT_TRUE(r.coordinated) << t;
    coordination::test::expectValidInWindow(session.coordinator(), "roll at " + std::to_string(t));
  }
  expectValid(session, "rolled past every arrival");
}

// SessionOptions::initial_improve_s: start() runs the improver on the
// coordinator's first plan and holds the improved plan, validated, when it
// is cheaper; 0 (the default) leaves the coordinator's plan as it is.
TEST(SessionSeedTest, StartImprovesTheCoordinatorsFirstPlanWhenAsked) {
  const auto config = track::loadWorkshopConfig(rail_planner::test::configFile("workshop_demo.yaml"));
  const auto requests =
      planning::loadFleetRequests(rail_planner::test::configFile("requests/demo_requests.yaml"), config);
  const auto sumOfArrivals = [&](const FleetSession& session) {
    double sum = 0.0;
    for (const auto& q : requests) {
      if (session.coordinator().status(q.robot) == RobotStatus::Planned) {
        sum += session.coordinator().itinerary(q.robot).arrival;
      }
    }
    return sum;
  };
  FleetSession plain(config);
  const StartResult coordinated = plain.start(requests);
  ASSERT_TRUE(coordinated.applied()) << coordinated.message;
  EXPECT_FALSE(coordinated.improved);
  EXPECT_EQ(coordinated.improvement.iterations, 0u);
  const double coordinator_sum = sumOfArrivals(plain);

  SessionOptions options;
  options.initial_improve_s = 60.0;  // six robots: it stops once their 720 orders were tried
  const auto run = [&] {
    FleetSession session(config, options);
    const StartResult result = session.start(requests);
    return std::make_pair(std::move(session), result);
  };
  auto [improved, result] = run();
  ASSERT_TRUE(result.applied()) << result.message;
  SCOPED_TRACE(result.improvement.summary());
  RecordProperty("improvement", result.improvement.summary());
  expectValid(improved, "the improved first plan");
  EXPECT_GT(result.improvement.iterations, 0u);
  EXPECT_FALSE(result.improvement.interrupted);
  EXPECT_NEAR(result.improvement.first_cost, coordinator_sum, 1e-6);
  EXPECT_LE(result.improvement.final_cost, result.improvement.first_cost + 1e-9);
  EXPECT_TRUE(result.improved);  // the demo's coordinated plan leaves room
  EXPECT_NEAR(sumOfArrivals(improved), result.improvement.final_cost, 1e-6);
  EXPECT_LT(sumOfArrivals(improved), coordinator_sum);
  for (const auto& q : requests) {
    const auto& it = improved.coordinator().itinerary(q.robot);
    EXPECT_EQ(it.visits.front().station, q.start);
    if (improved.coordinator().status(q.robot) == RobotStatus::Planned) {
      EXPECT_EQ(it.visits.back().station, q.goal);
    }
  }
  // Events apply to the improved fleet.
  const auto& r1 = improved.coordinator().itinerary(1);
  ASSERT_GT(r1.visits.size(), 3u);
  const auto fault = improved.robotFault(1, r1.visits[2].t_in);
  ASSERT_EQ(fault.status, SessionStatus::Ok) << fault.message;
  expectValid(improved, "a fault after the improved first plan");

  // The same seed, the same plan.
  auto [again, again_result] = run();
  EXPECT_DOUBLE_EQ(again_result.improvement.final_cost, result.improvement.final_cost);

  SessionOptions bad;
  bad.initial_improve_s = -1.0;
  EXPECT_THROW(FleetSession(config, bad), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::session

#include "rail_planner/planning/config_space_timing.hpp"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <tuple>

#include "config_space_test_support.hpp"
#include "planning_test_support.hpp"
#include "rail_planner/planning/config_space_fleet.hpp"
#include "rail_planner/validation/validator.hpp"
#include "test_helpers.hpp"

namespace rail_planner::planning {
namespace {

std::vector<Request> requestsFor(const test::Instance& instance) {
  std::vector<Request> requests;
  for (std::size_t i = 0; i < instance.starts.size(); ++i) {
    Request request;
    request.robot = static_cast<common::RobotId>(10 + i);
    request.priority = 1 + static_cast<int>(i % 3);
    request.start = instance.starts[i];
    request.goal = instance.goals[i];
    requests.push_back(request);
  }
  return requests;
}

Request request(common::RobotId robot, int priority, common::StationIndex start, common::StationIndex goal) {
  Request r;
  r.robot = robot;
  r.priority = priority;
  r.start = start;
  r.goal = goal;
  return r;
}

ConfigSpaceOptions lacam(std::uint64_t seed = 1) {
  ConfigSpaceOptions options;
  options.seed = seed;
  options.time_limit_s = 60.0;
  return options;
}

// The order in which the timed windows pass each station equals the order of
// the step plan (the action dependency graph is kept).
void expectPassOrderKept(const StepPlan& steps, const std::vector<timing::Itinerary>& itineraries) {
  std::map<common::StationIndex, std::vector<std::pair<std::size_t, std::size_t>>> by_step;  // station -> (step, robot)
  for (std::size_t r = 0; r < itineraries.size(); ++r) {
    const auto path = steps.path(r);
    for (std::size_t t = 0; t < path.size(); ++t) {
      if (t == 0 || path[t] != path[t - 1]) by_step[path[t]].push_back({t, r});
    }
  }
  std::map<common::StationIndex, std::vector<std::pair<double, std::size_t>>> by_time;
  for (std::size_t r = 0; r < itineraries.size(); ++r) {
    for (const auto& visit : itineraries[r].visits) by_time[visit.station].push_back({visit.t_in, r});
  }
  for (auto& [station, visits] : by_time) {
    std::stable_sort(visits.begin(), visits.end());
    auto& steps_order = by_step[station];
    std::sort(steps_order.begin(), steps_order.end());
    ASSERT_EQ(visits.size(), steps_order.size());
    for (std::size_t i = 0; i < visits.size(); ++i) EXPECT_EQ(visits[i].second, steps_order[i].second);
  }
}

void solveTimeAndValidate(const track::TrackMap& map, const track::Kinematics& kinematics,
                          const test::Instance& instance, std::uint64_t seed,
                          const validation::ValidatorOptions& validator_options = {}) {
  const ConfigSpaceResult steps = ConfigSpaceSolver(map).solve(instance.starts, instance.goals, lacam(seed));
  ASSERT_EQ(steps.status, ConfigSpaceStatus::Solved) << steps.message;
  const timing::WindowModel model(kinematics);
  const auto requests = requestsFor(instance);
  const auto itineraries = timeStepPlan(map, model, steps.plan, requests);
  ASSERT_EQ(itineraries.size(), requests.size());
  for (std::size_t i = 0; i < itineraries.size(); ++i) {
    const auto& it = itineraries[i];
    EXPECT_EQ(it.robot, requests[i].robot);
    EXPECT_EQ(it.start(), instance.starts[i]);
    EXPECT_EQ(it.goal(), instance.goals[i]);
    EXPECT_EQ(it.visits.back().t_out, common::kInfiniteTime);
    EXPECT_EQ(it.visits.front().t_in, 0.0);
  }
  const auto report = validation::validate(map, kinematics, itineraries, {}, validator_options);
  EXPECT_TRUE(report.ok()) << report.summary() << "\n" << report.violations.front().describe(map);
  expectPassOrderKept(steps.plan, itineraries);
}

TEST(ConfigSpaceTimingTest, RailKinematicsOnRingsWithSpursPassTheValidator) {
  const track::TrackMap ring = test::ringWithSpurs(30, 2);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    solveTimeAndValidate(ring, test::railKinematics(), test::randomInstance(ring, 16, seed), seed);
  }
}

TEST(ConfigSpaceTimingTest, RailKinematicsOnGridsWithTurnsAndCapacityOnePassTheValidator) {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto grid = test::randomGrid(seed, 14, 14, 0.2);
    solveTimeAndValidate(grid.track, test::railKinematics(seed % 2 == 0 ? 1 : 4),
                         test::randomInstance(grid.track, 30, seed), seed);
  }
}

TEST(ConfigSpaceTimingTest, MapfModeTimesStayOnTheStepGridAndPassTheValidator) {
  const auto grid = test::randomGrid(4, 16, 16, 0.15);
  solveTimeAndValidate(grid.track, mapfKinematics(1.0), test::randomInstance(grid.track, 40, 4), 4,
                       validation::ValidatorOptions::mapf());
}

TEST(ConfigSpaceTimingTest, ReleaseTimesDelayTheDepartureOnly) {
  const auto grid = test::gridFromRows({"......"});
  const track::Kinematics kinematics = test::railKinematics();
  const timing::WindowModel model(kinematics);
  test::Instance instance{{0, 2}, {3, 5}};
  const ConfigSpaceResult steps = ConfigSpaceSolver(grid.track).solve(instance.starts, instance.goals, lacam());
  ASSERT_TRUE(steps);
  auto requests = requestsFor(instance);
  requests[1].release_time = 5.0;
  const auto itineraries = timeStepPlan(grid.track, model, steps.plan, requests);
  EXPECT_GE(itineraries[1].departure, 5.0 + model.startExit() - 1e-9);
  // The robot behind waits for the late one ahead (it follows it).
  EXPECT_GT(itineraries[0].arrival, 5.0);
  EXPECT_TRUE(validation::validate(grid.track, kinematics, itineraries).ok());
  EXPECT_THROW(timeStepPlan(grid.track, model, steps.plan, requests, 6.0), std::invalid_argument);
}

TEST(ConfigSpaceTimingTest, RejectsPlansThatDoNotMatch) {
  const auto grid = test::gridFromRows({"....", "@@@."});
  const timing::WindowModel model(test::railKinematics());
  test::Instance instance{{0}, {3}};
  StepPlan jump;
  jump.configurations = {{0}, {2}, {3}};
  EXPECT_THROW(timeStepPlan(grid.track, model, jump, requestsFor(instance)), std::invalid_argument);
  StepPlan wrong_goal;
  wrong_goal.configurations = {{0}, {1}};
  EXPECT_THROW(timeStepPlan(grid.track, model, wrong_goal, requestsFor(instance)), std::invalid_argument);
  EXPECT_THROW(timeStepPlan(grid.track, model, StepPlan{}, requestsFor(instance)), std::invalid_argument);
  StepPlan ring;  // four robots turning round a 2×2 block at once: no pass order
  const auto square = test::gridFromRows({"..", ".."});
  ring.configurations = {{0, 1, 3, 2}, {1, 3, 2, 0}};
  test::Instance four{{0, 1, 3, 2}, {1, 3, 2, 0}};
  EXPECT_THROW(timeStepPlan(square.track, model, ring, requestsFor(four)), std::invalid_argument);
  StepPlan chain;  // three of them: a chain of followers, timed fine
  chain.configurations = {{0, 1, 3}, {1, 3, 2}};
  const auto chained = timeStepPlan(square.track, model, chain, requestsFor(test::Instance{{0, 1, 3}, {1, 3, 2}}));
  EXPECT_TRUE(validation::validate(square.track, test::railKinematics(), chained).ok());
}

// A single lane with one siding: robots stand in the lane in each other's way.
const std::vector<std::string> kLane = {
    "@@@@.@@@@@",
    "..........",
};

std::vector<Request> laneRequests(const track::MovingAiMap& grid) {
  const auto at = [&](int x) { return *grid.stationAt(x, 1); };
  std::vector<Request> requests(3);
  requests[0] = request(1, 1, at(0), at(9));
  requests[1] = request(2, 1, at(9), at(0));
  requests[2] = request(3, 2, at(6), at(2));
  return requests;
}

TEST(ConfigSpaceTimingTest, AutoPlansTheLaneWherePrioritizedPlanningLeavesRobotsStanding) {
  const auto grid = test::gridFromRows(kLane);
  const track::Kinematics kinematics = test::railKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(grid.track, kinematics));
  const auto requests = laneRequests(grid);
  FleetOptions options;
  options.time_limit_s = 20.0;
  const FleetPlan prioritized = planFleetWith(planner, requests, options, FleetSolver::Prioritized);
  EXPECT_FALSE(prioritized.complete());
  options.unplanned_starts = UnplannedStarts::Lazy;
  options.max_restarts = 10;
  EXPECT_FALSE(planFleetWith(planner, requests, options, FleetSolver::Prioritized).complete());
  for (const FleetSolver solver : {FleetSolver::Auto, FleetSolver::Lacam}) {
    SCOPED_TRACE(toString(solver));
    const FleetPlan plan = planFleetWith(planner, requests, options, solver);
    ASSERT_TRUE(plan.complete()) << plan.robots.front().message;
    EXPECT_EQ(plan.succeeded, 3u);
    const auto report = validation::validate(grid.track, kinematics, plan.itineraries());
    EXPECT_TRUE(report.ok()) << report.summary();
    for (std::size_t i = 0; i < requests.size(); ++i) {
      EXPECT_EQ(plan.robots[i].robot, requests[i].robot);
      EXPECT_EQ(plan.robots[i].itinerary.goal(), requests[i].goal);
    }
    // The plan's reservations hold every itinerary: a further robot plans around them.
    EXPECT_EQ(plan.reservations.robotCount(), 3u);
  }
}

TEST(ConfigSpaceTimingTest, FailedSearchLeavesEveryoneStandingWithTheStatus) {
  const auto grid = test::gridFromRows({"..."});
  const track::Kinematics kinematics = test::railKinematics();
  std::vector<Request> requests(2);
  requests[0] = request(1, 1, 0, 2);
  requests[1] = request(2, 1, 2, 0);
  const FleetPlan plan = planFleetInConfigSpace(grid.track, kinematics, requests, lacam());
  EXPECT_EQ(plan.failures, 2u);
  for (const RobotPlan& robot : plan.robots) {
    EXPECT_EQ(robot.status, PlanStatus::WindowInfeasible);
    EXPECT_NE(robot.message.find("no_solution"), std::string::npos) << robot.message;
    ASSERT_EQ(robot.itinerary.visits.size(), 1u);
  }
  EXPECT_TRUE(validation::validate(grid.track, kinematics, plan.itineraries()).ok());
  requests[1].goal = 2;
  EXPECT_THROW(planFleetInConfigSpace(grid.track, kinematics, requests, lacam()), std::invalid_argument);
  requests[1].goal = 0;
  requests[1].deadline = 100.0;
  EXPECT_THROW(planFleetInConfigSpace(grid.track, kinematics, requests, lacam()), std::invalid_argument);
}

TEST(ConfigSpaceTimingTest, SolverNamesRoundTrip) {
  for (const FleetSolver s : {FleetSolver::Prioritized, FleetSolver::Pibt, FleetSolver::Lacam, FleetSolver::Auto}) {
    EXPECT_EQ(parseFleetSolver(toString(s)), s);
  }
  EXPECT_FALSE(parseFleetSolver("cbs").has_value());
}

// The step checker of the MAPF convention, apart from the validator: chains of
// 4-neighbours without gaps, no two agents on a cell at a timestep, no swaps.
std::size_t mapfConflicts(const MapfResult& result) {
  std::map<std::tuple<std::int64_t, int, int>, std::size_t> at;
  std::map<std::tuple<std::int64_t, int, int, int, int>, std::size_t> moves;
  std::int64_t horizon = 0;
  for (const auto& agent : result.agents) horizon = std::max(horizon, agent.path.back().t_in + 1);
  std::size_t conflicts = 0;
  for (const auto& agent : result.agents) {
    std::vector<track::GridCell> cells;
    for (const auto& entry : agent.path) {
      const std::int64_t until = entry.t_out ? *entry.t_out : horizon;
      if (static_cast<std::int64_t>(cells.size()) != entry.t_in) ++conflicts;  // a gap in time
      for (std::int64_t t = entry.t_in; t <= until; ++t) cells.push_back(entry.cell);
    }
    for (std::size_t t = 0; t < cells.size(); ++t) {
      if (!at.emplace(std::make_tuple(static_cast<std::int64_t>(t), cells[t].x, cells[t].y), agent.id).second) ++conflicts;
      if (t + 1 < cells.size() && cells[t] != cells[t + 1]) {
        if (std::abs(cells[t].x - cells[t + 1].x) + std::abs(cells[t].y - cells[t + 1].y) != 1) ++conflicts;
        moves[std::make_tuple(static_cast<std::int64_t>(t), cells[t].x, cells[t].y, cells[t + 1].x, cells[t + 1].y)] = agent.id;
      }
    }
  }
  for (const auto& [move, agent] : moves) {
    const auto& [t, x0, y0, x1, y1] = move;
    if (moves.count(std::make_tuple(t, x1, y1, x0, y0)) != 0) ++conflicts;
  }
  return conflicts;
}

TEST(ConfigSpaceTimingTest, MapfSolutionsPassTheValidatorAndTheStepChecker) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto grid = test::randomGrid(seed, 18, 18, 0.2);
    const auto instance = test::randomInstance(grid.track, 50, seed);
    std::vector<track::ScenarioAgent> agents(instance.starts.size());
    for (std::size_t i = 0; i < agents.size(); ++i) {
      agents[i].start = grid.cellOf(instance.starts[i]);
      agents[i].goal = grid.cellOf(instance.goals[i]);
    }
    MapfOptions options;
    options.time_limit_s = 30.0;
    const MapfResult result = solveMapfWith(grid, agents, options, FleetSolver::Lacam, seed);
    ASSERT_TRUE(result.solved);
    EXPECT_EQ(mapfConflicts(result), 0u);
    EXPECT_GE(result.soc, result.sum_of_shortest);
    const auto report = validation::validate(grid.track, mapfKinematics(1.0), result.itineraries, {},
                                             validation::ValidatorOptions::mapf());
    EXPECT_TRUE(report.ok()) << report.summary();
  }
}

TEST(ConfigSpaceTimingTest, RailBenchmarkMapsInRailKinematics) {
  RAIL_PLANNER_REQUIRE_SHARED(map_path, "mapf/synthetic/rail_ladder.map");
  RAIL_PLANNER_REQUIRE_SHARED(scen_path, "mapf/synthetic/rail_ladder-k30.scen");
  const auto grid = track::loadMovingAiMap(map_path, 1.0);
  const auto agents = track::loadMovingAiScenario(scen_path, 30);
  test::Instance instance;
  for (const auto& agent : agents) {
    instance.starts.push_back(*grid.stationAt(agent.start.x, agent.start.y));
    instance.goals.push_back(*grid.stationAt(agent.goal.x, agent.goal.y));
  }
  solveTimeAndValidate(grid.track, test::railKinematics(), instance, 1);
}

}  // namespace
}  // namespace rail_planner::planning

namespace rail_planner::planning {
namespace {

TEST(ConfigSpaceTimingTest, FabSmallWithRobotsOnAnyTrackCell) {
  // The fab layout (single-lane bay loops with load-port spurs), robots
  // standing anywhere on it, rail kinematics: planned, valid, pass order kept.
  RAIL_PLANNER_REQUIRE_SHARED(map_path, "fab/fab_small.map");
  const auto grid = track::loadMovingAiMap(map_path, 1.0);
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    solveTimeAndValidate(grid.track, track::Kinematics{}, test::randomInstance(grid.track, 40, seed), seed);
  }
}

}  // namespace
}  // namespace rail_planner::planning

namespace rail_planner::planning {
namespace {

TEST(ConfigSpaceTimingTest, RandomDelaysKeepThePassOrderAndStayConflictFree) {
  // Delay-proof execution: late robots (random extra stops) shift only the
  // windows behind them in the pass order; no conflict, no replanning, and
  // everyone still arrives.
  const track::TrackMap ring = test::ringWithSpurs(30, 2);
  const track::Kinematics kinematics = test::railKinematics(2);
  const timing::WindowModel model(kinematics);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto instance = test::randomInstance(ring, 14, seed);
    const ConfigSpaceResult steps = ConfigSpaceSolver(ring).solve(instance.starts, instance.goals, lacam(seed));
    ASSERT_TRUE(steps);
    const auto requests = requestsFor(instance);
    const auto planned = timeStepPlan(ring, model, steps.plan, requests);
    const auto order = stationPassOrder(steps.plan);
    std::mt19937 random(seed);
    std::vector<VisitDelay> delays;
    for (std::size_t r = 0; r < planned.size(); ++r) {
      for (std::size_t k = 0; k < planned[r].visits.size(); ++k) {
        if (random() % 4 == 0) delays.push_back({r, k, std::uniform_real_distribution<double>(0.0, 20.0)(random)});
      }
    }
    const auto delayed = timeStepPlan(ring, model, steps.plan, requests, 0.0, delays);
    const auto report = validation::validate(ring, kinematics, delayed);
    EXPECT_TRUE(report.ok()) << report.summary();
    expectPassOrderKept(steps.plan, delayed);
    for (std::size_t r = 0; r < delayed.size(); ++r) {
      EXPECT_TRUE(std::isfinite(delayed[r].arrival));
      EXPECT_GE(delayed[r].arrival, planned[r].arrival - 1e-9);
      EXPECT_EQ(delayed[r].route(), planned[r].route());  // no replanning
      ASSERT_EQ(order[r].size(), delayed[r].visits.size());
      for (std::size_t k = 0; k < order[r].size(); ++k) {
        if (!order[r][k]) continue;
        const auto& before = delayed[order[r][k]->robot].visits[order[r][k]->visit];
        EXPECT_EQ(before.station, delayed[r].visits[k].station);
        EXPECT_LE(before.t_out, delayed[r].visits[k].t_in + 1e-9);
      }
    }
  }
}

TEST(ConfigSpaceTimingTest, ALateRobotDelaysOnlyThoseBehindIt) {
  // Two robots far apart on a lane, one late: the other keeps its windows.
  const auto grid = test::gridFromRows({"............"});
  const timing::WindowModel model(test::railKinematics());
  const test::Instance instance{{0, 11}, {4, 7}};
  const ConfigSpaceResult steps = ConfigSpaceSolver(grid.track).solve(instance.starts, instance.goals, lacam());
  ASSERT_TRUE(steps);
  const auto planned = timeStepPlan(grid.track, model, steps.plan, requestsFor(instance));
  const auto delayed = timeStepPlan(grid.track, model, steps.plan, requestsFor(instance), 0.0, {{0, 1, 7.5}});
  EXPECT_NEAR(delayed[0].arrival, planned[0].arrival + 7.5, 1e-9);
  EXPECT_DOUBLE_EQ(delayed[1].arrival, planned[1].arrival);
  EXPECT_THROW(timeStepPlan(grid.track, model, steps.plan, requestsFor(instance), 0.0, {{5, 0, 1.0}}),
               std::invalid_argument);
  EXPECT_THROW(timeStepPlan(grid.track, model, steps.plan, requestsFor(instance), 0.0, {{0, 0, -1.0}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::planning

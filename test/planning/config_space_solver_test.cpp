#include "rail_planner/planning/config_space_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <tuple>

#include "config_space_test_support.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "test_helpers.hpp"

namespace rail_planner::planning {
namespace {

using test::bruteForceSolvable;
using test::gridFromRows;
using test::stepRuleViolations;

ConfigSpaceOptions lacam(std::uint64_t seed = 1) {
  ConfigSpaceOptions options;
  options.algorithm = ConfigSpaceAlgorithm::Lacam;
  options.seed = seed;
  options.time_limit_s = 60.0;
  return options;
}

void expectSolvedAndLegal(const track::TrackMap& map, const test::Instance& instance,
                          const ConfigSpaceOptions& options) {
  const ConfigSpaceSolver solver(map);
  const ConfigSpaceResult result = solver.solve(instance.starts, instance.goals, options);
  ASSERT_EQ(result.status, ConfigSpaceStatus::Solved) << result.message;
  const auto problems = stepRuleViolations(map, result.plan, instance.starts, instance.goals);
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_GT(result.pibt_calls, 0u);
}

TEST(ConfigSpaceSolverTest, LacamSolvesRandomGrids) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const auto grid = test::randomGrid(seed, 16, 16, 0.2);
    const auto instance = test::randomInstance(grid.track, 40, seed);
    SCOPED_TRACE("seed " + std::to_string(seed));
    expectSolvedAndLegal(grid.track, instance, lacam(seed));
  }
}

TEST(ConfigSpaceSolverTest, PibtAloneSolvesAnOpenGrid) {
  const auto grid = test::randomGrid(3, 20, 20, 0.0);
  const auto instance = test::randomInstance(grid.track, 30, 3);
  ConfigSpaceOptions options;
  options.algorithm = ConfigSpaceAlgorithm::Pibt;
  expectSolvedAndLegal(grid.track, instance, options);
}

TEST(ConfigSpaceSolverTest, LacamSolvesRingsWithSpursFullOfRobots) {
  // A single-lane ring with spurs: robots pass each other only in spurs.
  const track::TrackMap ring = test::ringWithSpurs(24, 3);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    for (const bool swap : {true, false}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + (swap ? " swap" : ""));
      ConfigSpaceOptions options = lacam(seed);
      options.swap = swap;
      expectSolvedAndLegal(ring, test::randomInstance(ring, 12, seed), options);
    }
  }
}

// A single lane with one siding in the middle: two robots stand at the ends
// and must trade places; three more stand in the lane.
const std::vector<std::string> kLaneWithSiding = {
    "@@@@.@@@@",
    ".........",
};

TEST(ConfigSpaceSolverTest, SolvesALaneWherePrioritizedPlanningFails) {
  const auto grid = gridFromRows(kLaneWithSiding);
  const auto at = [&](int x, int y) { return *grid.stationAt(x, y); };
  test::Instance instance;
  instance.starts = {at(0, 1), at(8, 1)};
  instance.goals = {at(8, 1), at(0, 1)};
  // Prioritized planning (the MAPF mode, lazy starts, restarts) gives up here.
  std::vector<track::ScenarioAgent> agents(2);
  agents[0].start = {0, 1};
  agents[0].goal = {8, 1};
  agents[1].start = {8, 1};
  agents[1].goal = {0, 1};
  MapfOptions prioritized;
  prioritized.time_limit_s = 5.0;
  prioritized.max_restarts = 10;
  EXPECT_FALSE(solveMapf(grid, agents, prioritized).solved);
  expectSolvedAndLegal(grid.track, instance, lacam());
}

TEST(ConfigSpaceSolverTest, AgreesWithBruteForceOnSmallTracks) {
  // Small rings with spurs, lanes, a ladder and a tree with sidings, 2-3
  // robots anywhere: solved exactly when the exhaustive search says a plan
  // exists, NoSolution otherwise.
  std::size_t solvable = 0;
  std::size_t unsolvable = 0;
  const std::vector<track::TrackMap> maps = {
      test::ringWithSpurs(5, 5), test::ringWithSpurs(6, 3), test::ringWithSpurs(4, 2),
      gridFromRows({"@.@", "...", "@.@"}).track, gridFromRows({"....", ".@@."}).track,
      gridFromRows({"@.@@", "...."}).track,
      gridFromRows({".....", ".@.@.", "....."}).track,   // a ladder
      gridFromRows({"@.@.@", ".....", "@@.@@"}).track};  // a lane with sidings (a tree)
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const track::TrackMap& map = maps[m];
    for (std::uint32_t seed = 1; seed <= 12; ++seed) {
      const std::size_t robots = 2 + seed % 2;
      if (map.stationCount() < robots + 1) continue;
      const auto instance = test::randomInstance(map, robots, seed * 31 + static_cast<std::uint32_t>(m));
      const bool expected = bruteForceSolvable(map, instance.starts, instance.goals);
      for (const bool swap : {true, false}) {
        ConfigSpaceOptions options = lacam(seed);
        options.swap = swap;
        const ConfigSpaceResult result = ConfigSpaceSolver(map).solve(instance.starts, instance.goals, options);
        SCOPED_TRACE("map " + std::to_string(m) + " seed " + std::to_string(seed) + (swap ? " swap" : ""));
        if (expected) {
          ++solvable;
          ASSERT_EQ(result.status, ConfigSpaceStatus::Solved) << result.message;
          const auto problems = stepRuleViolations(map, result.plan, instance.starts, instance.goals);
          EXPECT_TRUE(problems.empty()) << problems.front();
        } else {
          ++unsolvable;
          EXPECT_EQ(result.status, ConfigSpaceStatus::NoSolution);
          EXPECT_FALSE(result.message.empty());
          EXPECT_TRUE(result.plan.configurations.empty());
        }
      }
    }
  }
  EXPECT_GT(solvable, 10u);
  EXPECT_GT(unsolvable, 0u);  // the set holds both kinds
}

TEST(ConfigSpaceSolverTest, TwoRobotsSwappingOnTwoCellsHaveNoSolution) {
  const auto grid = gridFromRows({".."});
  const ConfigSpaceResult result = ConfigSpaceSolver(grid.track).solve({0, 1}, {1, 0}, lacam());
  EXPECT_EQ(result.status, ConfigSpaceStatus::NoSolution);
  EXPECT_STREQ(toString(result.status), "no_solution");
}

TEST(ConfigSpaceSolverTest, ToyInfeasibleInstanceFromTheBenchmarkHasNoSolution) {
  RAIL_PLANNER_REQUIRE_SHARED(map_path, "mapf/toy/2x1.map");
  RAIL_PLANNER_REQUIRE_SHARED(scen_path, "mapf/toy/2x1.scen");
  const auto grid = track::loadMovingAiMap(map_path, 1.0);
  const auto agents = track::loadMovingAiScenario(scen_path, 2);
  std::vector<common::StationIndex> starts;
  std::vector<common::StationIndex> goals;
  for (const auto& agent : agents) {
    starts.push_back(*grid.stationAt(agent.start.x, agent.start.y));
    goals.push_back(*grid.stationAt(agent.goal.x, agent.goal.y));
  }
  EXPECT_EQ(ConfigSpaceSolver(grid.track).solve(starts, goals, lacam()).status,
            ConfigSpaceStatus::NoSolution);
}

TEST(ConfigSpaceSolverTest, UnreachableGoalIsNoSolutionNamingTheRobot) {
  const auto grid = gridFromRows({"..@.."});
  const ConfigSpaceResult result =
      ConfigSpaceSolver(grid.track).solve({*grid.stationAt(0, 0), *grid.stationAt(4, 0)},
                                          {*grid.stationAt(1, 0), *grid.stationAt(0, 0)}, lacam());
  EXPECT_EQ(result.status, ConfigSpaceStatus::NoSolution);
  EXPECT_NE(result.message.find("robot 1"), std::string::npos) << result.message;
}

TEST(ConfigSpaceSolverTest, ParkedRobotsHoldTheirStations) {
  // The only way from one end to the other passes a parked robot: no plan;
  // with the siding free of it, there is one that never enters its station.
  const auto grid = gridFromRows(kLaneWithSiding);
  const auto at = [&](int x, int y) { return *grid.stationAt(x, y); };
  EXPECT_EQ(ConfigSpaceSolver(grid.track, {at(6, 1)}).solve({at(0, 1)}, {at(8, 1)}, lacam()).status,
            ConfigSpaceStatus::NoSolution);
  const ConfigSpaceSolver solver(grid.track, {at(4, 0)});
  const ConfigSpaceResult result = solver.solve({at(0, 1), at(8, 1)}, {at(7, 1), at(1, 1)}, lacam());
  EXPECT_EQ(result.status, ConfigSpaceStatus::NoSolution);  // the siding is taken: they cannot pass
  const ConfigSpaceResult ok = solver.solve({at(0, 1)}, {at(8, 1)}, lacam());
  ASSERT_EQ(ok.status, ConfigSpaceStatus::Solved);
  for (const auto& q : ok.plan.configurations) EXPECT_NE(q[0], at(4, 0));
}

TEST(ConfigSpaceSolverTest, ClosedSegmentsAreNeverDriven) {
  // A ring of 12: with segment 0-1 closed (a robot broken down on it) the
  // robot from 0 to 1 goes the long way round, never over the closed one;
  // with both ways round closed there is no plan; reopened, one step.
  const track::TrackMap ring = test::ringWithSpurs(12, 100);
  const auto closed = *ring.findSegment(0, 1);
  ConfigSpaceSolver solver(ring);
  solver.closeSegments({closed});
  const ConfigSpaceResult result = solver.solve({0}, {1}, lacam());
  ASSERT_EQ(result.status, ConfigSpaceStatus::Solved) << result.message;
  EXPECT_TRUE(stepRuleViolations(ring, result.plan, {0}, {1}).empty());
  const auto path = result.plan.path(0);
  EXPECT_GE(path.size(), 12u);  // 11 moves round the ring at least
  for (std::size_t t = 1; t < path.size(); ++t) {
    if (path[t] != path[t - 1]) {
      EXPECT_NE(*ring.findSegment(path[t - 1], path[t]), closed);
    }
  }
  solver.closeSegments({closed, *ring.findSegment(6, 7)});
  EXPECT_EQ(solver.solve({0}, {1}, lacam()).status, ConfigSpaceStatus::NoSolution);
  solver.closeSegments({});
  EXPECT_EQ(solver.solve({0}, {1}, lacam()).plan.steps(), 1u);
  EXPECT_THROW(solver.closeSegments({static_cast<common::SegmentIndex>(ring.segmentCount())}),
               std::out_of_range);
}

TEST(ConfigSpaceSolverTest, SameSeedSamePlan) {
  const auto grid = test::randomGrid(11, 16, 16, 0.25);
  const auto instance = test::randomInstance(grid.track, 50, 11);
  const ConfigSpaceSolver solver(grid.track);
  const auto a = solver.solve(instance.starts, instance.goals, lacam(7));
  const auto b = solver.solve(instance.starts, instance.goals, lacam(7));
  ASSERT_EQ(a.status, ConfigSpaceStatus::Solved);
  EXPECT_EQ(a.plan.configurations, b.plan.configurations);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.pibt_calls, b.pibt_calls);
}

TEST(ConfigSpaceSolverTest, TheWorkBudgetStopsAtTheSamePointOnEveryRun) {
  // max_work counts robot placements (generator runs x robots): a budget
  // short of what the search needs stops it with WorkLimit after exactly
  // max_work / robots runs, whatever the clock; one that covers the search
  // leaves the plan as it is without a budget.
  const auto grid = test::randomGrid(11, 16, 16, 0.25);
  const auto instance = test::randomInstance(grid.track, 50, 11);
  const std::uint64_t robots = instance.starts.size();
  const ConfigSpaceSolver solver(grid.track);
  const auto free = solver.solve(instance.starts, instance.goals, lacam(7));
  ASSERT_EQ(free.status, ConfigSpaceStatus::Solved) << free.message;
  ASSERT_GT(free.pibt_calls, 2u);
  EXPECT_EQ(free.work, free.pibt_calls * robots);
  ConfigSpaceOptions covered = lacam(7);
  covered.max_work = free.work;
  const auto within = solver.solve(instance.starts, instance.goals, covered);
  ASSERT_EQ(within.status, ConfigSpaceStatus::Solved) << within.message;
  EXPECT_EQ(within.plan.configurations, free.plan.configurations);
  EXPECT_EQ(within.work, free.work);
  ConfigSpaceOptions short_of = lacam(7);
  short_of.max_work = free.work / 2;
  for (const double clock : {60.0, 1e9}) {  // a safety net far above, or none
    short_of.time_limit_s = clock;
    const auto a = solver.solve(instance.starts, instance.goals, short_of);
    const auto b = solver.solve(instance.starts, instance.goals, short_of);
    EXPECT_EQ(a.status, ConfigSpaceStatus::WorkLimit);
    EXPECT_STREQ(toString(a.status), "work_limit");
    EXPECT_TRUE(a.plan.configurations.empty());
    EXPECT_EQ(a.pibt_calls, short_of.max_work / robots);
    EXPECT_LE(a.work, short_of.max_work);
    EXPECT_EQ(b.status, a.status);
    EXPECT_EQ(b.pibt_calls, a.pibt_calls);
    EXPECT_EQ(b.nodes, a.nodes);
  }
  // PIBT alone: the budget binds before its step limit.
  ConfigSpaceOptions pibt = short_of;
  pibt.algorithm = ConfigSpaceAlgorithm::Pibt;
  pibt.max_work = 3 * robots;
  const auto steps = solver.solve(instance.starts, instance.goals, pibt);
  EXPECT_EQ(steps.status, ConfigSpaceStatus::WorkLimit);
  EXPECT_EQ(steps.pibt_calls, 3u);
}

TEST(ConfigSpaceSolverTest, InterruptAndTimeLimitStopCleanly) {
  const auto grid = test::randomGrid(5, 20, 20, 0.2);
  const auto instance = test::randomInstance(grid.track, 60, 5);
  const ConfigSpaceSolver solver(grid.track);
  std::atomic<bool> interrupt{true};
  ConfigSpaceOptions options = lacam();
  options.interrupt_flag = &interrupt;
  const auto interrupted = solver.solve(instance.starts, instance.goals, options);
  EXPECT_EQ(interrupted.status, ConfigSpaceStatus::Interrupted);
  EXPECT_TRUE(interrupted.plan.configurations.empty());
  options.interrupt_flag = nullptr;
  options.time_limit_s = 0.0;
  const auto timed_out = solver.solve(instance.starts, instance.goals, options);
  EXPECT_EQ(timed_out.status, ConfigSpaceStatus::Timeout);
  EXPECT_STREQ(toString(timed_out.status), "timeout");
  // The solver is usable again afterwards.
  EXPECT_EQ(solver.solve(instance.starts, instance.goals, lacam()).status, ConfigSpaceStatus::Solved);
}

TEST(ConfigSpaceSolverTest, RejectsBadInput) {
  const auto grid = gridFromRows({"...."});
  const ConfigSpaceSolver solver(grid.track);
  EXPECT_THROW(solver.solve({0, 1}, {2}), std::invalid_argument);
  EXPECT_THROW(solver.solve({0, 0}, {2, 3}), std::invalid_argument);
  EXPECT_THROW(solver.solve({0, 1}, {2, 2}), std::invalid_argument);
  EXPECT_THROW(solver.solve({0}, {99}), std::invalid_argument);
  EXPECT_THROW(ConfigSpaceSolver(grid.track, {42}), std::out_of_range);
  EXPECT_THROW(ConfigSpaceSolver(grid.track, {1}).solve({1}, {2}), std::invalid_argument);
}

TEST(ConfigSpaceSolverTest, SolvesTheRailLikeBenchmarkMaps) {
  for (const std::string name : {"rail_ring", "rail_ladder"}) {
    RAIL_PLANNER_REQUIRE_SHARED(map_path, "mapf/synthetic/" + name + ".map");
    RAIL_PLANNER_REQUIRE_SHARED(scen_path, "mapf/synthetic/" + name + "-k30.scen");
    const auto grid = track::loadMovingAiMap(map_path, 1.0);
    const auto agents = track::loadMovingAiScenario(scen_path, 30);
    test::Instance instance;
    for (const auto& agent : agents) {
      instance.starts.push_back(*grid.stationAt(agent.start.x, agent.start.y));
      instance.goals.push_back(*grid.stationAt(agent.goal.x, agent.goal.y));
    }
    SCOPED_TRACE(name);
    expectSolvedAndLegal(grid.track, instance, lacam());
  }
}

}  // namespace
}  // namespace rail_planner::planning

namespace rail_planner::planning {
namespace {

std::size_t moves(const StepPlan& plan) {
  std::size_t count = 0;
  for (std::size_t t = 1; t < plan.configurations.size(); ++t) {
    for (std::size_t i = 0; i < plan.configurations[t].size(); ++i) {
      count += plan.configurations[t][i] != plan.configurations[t - 1][i] ? 1 : 0;
    }
  }
  return count;
}

TEST(ConfigSpaceSolverTest, RemoveReturnsKeepsTheRulesAndNeverAddsMoves) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const track::TrackMap ring = test::ringWithSpurs(30, 2);
    const auto instance = test::randomInstance(ring, 18, seed);
    ConfigSpaceOptions options = lacam(seed);
    options.remove_returns = false;
    const ConfigSpaceResult raw = ConfigSpaceSolver(ring).solve(instance.starts, instance.goals, options);
    ASSERT_TRUE(raw);
    StepPlan refined = raw.plan;
    const std::size_t removed = removeReturns(refined);
    const auto problems = stepRuleViolations(ring, refined, instance.starts, instance.goals);
    EXPECT_TRUE(problems.empty()) << problems.front();
    EXPECT_LE(moves(refined), moves(raw.plan));
    EXPECT_LE(refined.sumOfCosts(), raw.plan.sumOfCosts());
    if (removed > 0) {
      EXPECT_LT(moves(refined), moves(raw.plan));
    }
  }
}

/// removeReturns() as first written (every visit sorted by station), kept
/// here as the reference the single sweep must match move for move.
std::size_t removeReturnsBySorting(StepPlan& plan, std::size_t max_passes = 8) {
  auto& qs = plan.configurations;
  if (qs.size() < 3) return 0;
  const std::size_t robots = qs.front().size();
  std::size_t removed = 0;
  struct Visit {
    std::size_t begin;
    std::size_t end;
    std::size_t robot;
  };
  std::vector<std::pair<common::StationIndex, Visit>> visits;
  for (std::size_t pass = 0; pass < max_passes; ++pass) {
    visits.clear();
    for (std::size_t r = 0; r < robots; ++r) {
      for (std::size_t t = 0; t < qs.size(); ++t) {
        if (t > 0 && qs[t][r] == qs[t - 1][r]) {
          visits.back().second.end = t;
        } else {
          visits.push_back({qs[t][r], Visit{t, t, r}});
        }
      }
    }
    std::sort(visits.begin(), visits.end(), [](const auto& a, const auto& b) {
      return std::tie(a.first, a.second.begin) < std::tie(b.first, b.second.begin);
    });
    std::vector<std::vector<std::tuple<std::size_t, std::size_t, common::StationIndex>>> gaps(robots);
    for (std::size_t i = 1; i < visits.size(); ++i) {
      const auto& [s0, a] = visits[i - 1];
      const auto& [s1, b] = visits[i];
      if (s0 == s1 && a.robot == b.robot && b.begin > a.end + 1) gaps[a.robot].emplace_back(a.end, b.begin, s0);
    }
    std::size_t merged = 0;
    std::vector<std::pair<std::size_t, std::size_t>> taken;
    for (std::size_t r = 0; r < robots; ++r) {
      auto& mine = gaps[r];
      std::sort(mine.begin(), mine.end(), [](const auto& x, const auto& y) {
        return std::get<1>(x) - std::get<0>(x) > std::get<1>(y) - std::get<0>(y);
      });
      taken.clear();
      for (const auto& [from, to, station] : mine) {
        const bool overlaps = std::any_of(taken.begin(), taken.end(), [&](const auto& t) {
          return from < t.second && t.first < to;
        });
        if (overlaps) continue;
        taken.emplace_back(from, to);
        for (std::size_t t = from + 1; t < to; ++t) qs[t][r] = station;
        ++merged;
      }
    }
    removed += merged;
    if (merged == 0) break;
  }
  while (qs.size() >= 2 && qs[qs.size() - 1] == qs[qs.size() - 2]) qs.pop_back();
  return removed;
}

TEST(ConfigSpaceSolverTest, RemoveReturnsMatchesTheSortingReferenceOnRawPlans) {
  // Raw LaCAM and PIBT plans (full of out-and-back moves) on a ring with
  // spurs and on an open grid: the sweep removes exactly what sorting every
  // visit by station removed, and the result keeps the step rules.
  const track::TrackMap ring = test::ringWithSpurs(40, 3);
  const auto grid = gridFromRows({"..........", "..@@..@...", "..........", ".@....@@..", ".........."});
  std::size_t removed_in_all = 0;
  for (const track::TrackMap* map : {&ring, &grid.track}) {
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      for (const bool pibt : {false, true}) {
        SCOPED_TRACE("seed " + std::to_string(seed) + (pibt ? " pibt" : " lacam"));
        const auto instance = test::randomInstance(*map, 16, seed);
        ConfigSpaceOptions options = lacam(seed);
        if (pibt) options.algorithm = ConfigSpaceAlgorithm::Pibt;
        options.remove_returns = false;
        const ConfigSpaceResult raw = ConfigSpaceSolver(*map).solve(instance.starts, instance.goals, options);
        if (!raw) continue;
        StepPlan swept = raw.plan;
        StepPlan sorted = raw.plan;
        const std::size_t removed = removeReturns(swept);
        EXPECT_EQ(removed, removeReturnsBySorting(sorted));
        EXPECT_EQ(swept.configurations, sorted.configurations);
        const auto problems = stepRuleViolations(*map, swept, instance.starts, instance.goals);
        EXPECT_TRUE(problems.empty()) << problems.front();
        removed_in_all += removed;
      }
    }
  }
  EXPECT_GT(removed_in_all, 0u);  // the comparison saw returns to remove
}

TEST(ConfigSpaceSolverTest, RemoveReturnsDropsAnOutAndBackNobodyNeeded) {
  // Robot 0 steps 1 -> 2 -> 1 while robot 1 passes elsewhere; nobody enters 1 meanwhile.
  const auto grid = gridFromRows({"....."});
  StepPlan plan;
  plan.configurations = {{1, 4}, {2, 3}, {1, 3}};
  EXPECT_EQ(removeReturns(plan), 1u);
  const std::vector<std::vector<common::StationIndex>> expected = {{1, 4}, {1, 3}};
  EXPECT_EQ(plan.configurations, expected);
  // Robot 0 steps into a spur to let robot 1 through its station: that return stays.
  const auto lane = gridFromRows({"....", "@.@@"});
  const auto at = [&](int x, int y) { return *lane.stationAt(x, y); };
  StepPlan needed;
  needed.configurations = {{at(1, 0), at(3, 0)}, {at(1, 1), at(2, 0)}, {at(1, 1), at(1, 0)},
                           {at(1, 1), at(0, 0)}, {at(1, 0), at(0, 0)}};
  const StepPlan before = needed;
  EXPECT_EQ(removeReturns(needed), 0u);
  EXPECT_EQ(needed.configurations, before.configurations);
  EXPECT_TRUE(stepRuleViolations(lane.track, needed, before.configurations.front(), before.configurations.back()).empty());
}

}  // namespace
}  // namespace rail_planner::planning

#include "rail_planner/planning/mapf_mode.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "planning_test_support.hpp"
#include "rail_planner/validation/validator.hpp"
#include "test_helpers.hpp"

namespace rail_planner::planning {
namespace {

/// Where an agent is at timestep t under the JSON convention (at its goal after the end).
track::GridCell cellAt(const MapfAgentResult& agent, std::int64_t t) {
  for (const MapfPathEntry& entry : agent.path) {
    if (t >= entry.t_in && (!entry.t_out || t <= *entry.t_out)) return entry.cell;
  }
  return agent.path.front().cell;  // before the first entry: where it stands
}

/**
 * The second, independent check on the JSON-convention paths: each path is a
 * chain of 4-neighbours with no gap in time, from the start at timestep 0 to
 * the goal where it stays, and no two agents share a cell at a timestep
 * (vertex conflict) or cross one edge in opposite directions between two
 * timesteps (swap). Returns the number of conflicts found.
 */
std::size_t independentConflictCount(const MapfResult& result) {
  std::size_t conflicts = 0;
  std::int64_t horizon = 0;
  for (const MapfAgentResult& agent : result.agents) {
    EXPECT_FALSE(agent.path.empty());
    if (agent.path.empty()) continue;
    EXPECT_EQ(agent.path.front().cell, agent.start);
    EXPECT_EQ(agent.path.front().t_in, 0);
    EXPECT_FALSE(agent.path.back().t_out.has_value());
    for (std::size_t i = 0; i + 1 < agent.path.size(); ++i) {
      const auto& a = agent.path[i];
      const auto& b = agent.path[i + 1];
      EXPECT_TRUE(a.t_out.has_value());
      EXPECT_GE(*a.t_out, a.t_in);
      EXPECT_EQ(b.t_in, *a.t_out + 1) << "agent " << agent.id << " entry " << i;
      EXPECT_EQ(std::abs(a.cell.x - b.cell.x) + std::abs(a.cell.y - b.cell.y), 1)
          << "agent " << agent.id << " entry " << i;
    }
    if (agent.status == PlanStatus::Success) {
      EXPECT_EQ(agent.path.back().cell, agent.goal);
      EXPECT_EQ(agent.path.back().t_in, agent.arrival);
      EXPECT_GE(agent.arrival, agent.shortest);
    }
    horizon = std::max(horizon, agent.path.back().t_in);
  }
  for (std::int64_t t = 0; t <= horizon + 1; ++t) {
    std::map<std::pair<int, int>, std::size_t> occupied;
    std::map<std::tuple<int, int, int, int>, std::size_t> moves;
    for (const MapfAgentResult& agent : result.agents) {
      const track::GridCell here = cellAt(agent, t);
      if (!occupied.emplace(std::make_pair(here.x, here.y), agent.id).second) ++conflicts;
      const track::GridCell next = cellAt(agent, t + 1);
      if (next != here) moves.emplace(std::make_tuple(here.x, here.y, next.x, next.y), agent.id);
    }
    for (const auto& move : moves) {
      const auto& [x0, y0, x1, y1] = move.first;
      if (moves.count(std::make_tuple(x1, y1, x0, y0)) != 0) ++conflicts;  // counted once per agent
    }
  }
  return conflicts;
}

void checkInstance(const std::string& map_name, std::size_t agents_count, std::size_t min_solved) {
  RAIL_PLANNER_REQUIRE_SHARED(map_path, "mapf/dev/" + map_name + ".map");
  RAIL_PLANNER_REQUIRE_SHARED(scen_path, "mapf/dev/" + map_name + "-random-1.scen");
  const auto map = track::loadMovingAiMap(map_path, 1.0);
  const auto agents = track::loadMovingAiScenario(scen_path, agents_count);
  ASSERT_EQ(agents.size(), agents_count);
  MapfOptions options;
  options.time_limit_s = 60.0;
  const MapfResult result = solveMapf(map, agents, options);
  ASSERT_EQ(result.agents.size(), agents_count);
  const auto report = validation::validate(map.track, mapfKinematics(), result.itineraries, {},
                                           validation::ValidatorOptions::mapf());
  EXPECT_TRUE(report.ok()) << map_name << " k=" << agents_count << ": " << report.summary();
  for (std::size_t i = 0; i < std::min<std::size_t>(report.violations.size(), 5); ++i) {
    ADD_FAILURE() << report.violations[i].describe(map.track);
  }
  EXPECT_EQ(independentConflictCount(result), 0u) << map_name << " k=" << agents_count;
  EXPECT_GE(agents_count - result.failures, min_solved) << map_name << " k=" << agents_count;
  std::int64_t soc = 0;
  for (const auto& agent : result.agents) soc += std::max<std::int64_t>(agent.arrival, 0);
  EXPECT_EQ(result.soc, soc);
  EXPECT_GE(result.soc, result.sum_of_shortest - 0);  // never below the individual optimum when solved
  std::printf("%s k=%zu: solved=%d failures=%zu soc=%lld ratio=%.3f makespan=%lld attempts=%zu %.3f s\n",
              map_name.c_str(), agents_count, result.solved ? 1 : 0, result.failures,
              static_cast<long long>(result.soc), result.socRatio(),
              static_cast<long long>(result.makespan), result.attempts, result.runtime_s);
}

TEST(MapfModeTest, KinematicsMakeEveryMoveOneTimestep) {
  const auto k = mapfKinematics();
  EXPECT_TRUE(k.problems().empty());
  EXPECT_EQ(k.segmentCapacity(1.0), 1);
  const timing::WindowModel model(k);
  EXPECT_DOUBLE_EQ(model.straightPass(), 1.0);
  EXPECT_DOUBLE_EQ(model.startExit(), 0.5);
  EXPECT_DOUBLE_EQ(model.goalEntry(), 0.5);
  EXPECT_DOUBLE_EQ(model.segmentGap(1.0), 0.0);
  EXPECT_THROW(mapfKinematics(0.0), std::invalid_argument);
}

TEST(MapfModeTest, JsonConventionOfAHandMadeItinerary) {
  const auto map = track::parseMovingAiMap("type octile\nheight 1\nwidth 3\nmap\n...\n", "line.map");
  timing::Itinerary itinerary;
  itinerary.visits = {{0, 0.0, 2.5}, {1, 2.5, 3.5}, {2, 3.5, common::kInfiniteTime}};
  const auto path = toMapfPath(map, itinerary);
  ASSERT_EQ(path.size(), 3u);
  EXPECT_EQ(path[0].t_in, 0);
  EXPECT_EQ(*path[0].t_out, 2);  // waits at the start during timesteps 0..2
  EXPECT_EQ(path[1].t_in, 3);
  EXPECT_EQ(*path[1].t_out, 3);
  EXPECT_EQ(path[2].t_in, 4);
  EXPECT_FALSE(path[2].t_out.has_value());
  EXPECT_EQ(path[2].cell, (track::GridCell{2, 0}));
  itinerary.visits[1].t_in = 2.7;
  EXPECT_THROW(toMapfPath(map, itinerary), std::invalid_argument);
}

TEST(MapfModeTest, ToyTwoByOneSwapIsReportedAsAFailure) {
  RAIL_PLANNER_REQUIRE_SHARED(map_path, "mapf/toy/2x1.map");
  RAIL_PLANNER_REQUIRE_SHARED(scen_path, "mapf/toy/2x1.scen");
  const auto map = track::loadMovingAiMap(map_path, 1.0);
  const auto agents = track::loadMovingAiScenario(scen_path, 10);
  ASSERT_EQ(agents.size(), 2u);
  MapfOptions options;
  options.max_restarts = 50;
  const MapfResult result = solveMapf(map, agents, options);
  EXPECT_FALSE(result.solved);
  EXPECT_EQ(result.failures, 2u);
  EXPECT_LE(result.attempts, 51u);
  EXPECT_EQ(independentConflictCount(result), 0u);
  const auto report = validation::validate(map.track, mapfKinematics(), result.itineraries, {},
                                           validation::ValidatorOptions::mapf());
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(MapfModeTest, RandomMapsWithUpTo200Agents) {
  for (const std::size_t k : {50u, 100u, 200u}) checkInstance("random-32-32-10", k, k);
}
TEST(MapfModeTest, EmptyMapWithUpTo200Agents) {
  for (const std::size_t k : {50u, 100u, 200u}) checkInstance("empty-32-32", k, k);
}
TEST(MapfModeTest, MazeWithUpTo100Agents) {
  for (const std::size_t k : {50u, 100u}) checkInstance("maze-32-32-2", k, k * 9 / 10);
}
TEST(MapfModeTest, RoomsWithUpTo100Agents) {
  for (const std::size_t k : {50u, 100u}) checkInstance("room-32-32-4", k, k * 9 / 10);
}
TEST(MapfModeTest, WarehouseWith200Agents) { checkInstance("warehouse-10-20-10-2-1", 200, 200); }
TEST(MapfModeTest, Den520dWith200Agents) { checkInstance("den520d", 200, 200); }

}  // namespace
}  // namespace rail_planner::planning

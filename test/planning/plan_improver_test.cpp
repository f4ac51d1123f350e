#include "rail_planner/planning/plan_improver.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <map>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <tuple>

#include "planning_test_support.hpp"
#include "rail_planner/planning/config_space_fleet.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "test_helpers.hpp"

namespace rail_planner::planning {
namespace {

using common::kInfiniteTime;
using common::StationIndex;
using test::expectConflictFree;

/// A random W×H grid with `density` obstacles, and `count` agents with
/// distinct starts and distinct goals in its largest-ish component.
struct GridInstance {
  track::MovingAiMap map;
  std::vector<track::ScenarioAgent> agents;
};

GridInstance randomGrid(std::uint32_t seed, int width, int height, double density, std::size_t count) {
  std::mt19937 random(seed);
  std::bernoulli_distribution blocked(density);
  std::string text = "type octile\nheight " + std::to_string(height) + "\nwidth " +
                     std::to_string(width) + "\nmap\n";
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) text += blocked(random) ? '@' : '.';
    text += '\n';
  }
  GridInstance instance{track::parseMovingAiMap(text, "random.map", 1.0), {}};
  const track::MovingAiMap& map = instance.map;
  // The component of the first free cell with the most reachable cells among a few tries.
  std::vector<StationIndex> component;
  for (int attempt = 0; attempt < 5; ++attempt) {
    const auto seedStation = static_cast<StationIndex>(random() % map.track.stationCount());
    std::vector<char> seen(map.track.stationCount(), 0);
    std::vector<StationIndex> reached{seedStation};
    seen[seedStation] = 1;
    for (std::size_t i = 0; i < reached.size(); ++i) {
      for (const auto& next : map.track.neighbours(reached[i])) {
        if (!seen[next.station]) {
          seen[next.station] = 1;
          reached.push_back(next.station);
        }
      }
    }
    if (reached.size() > component.size()) component = reached;
  }
  EXPECT_GE(component.size(), count);
  std::vector<StationIndex> starts = component;
  std::vector<StationIndex> goals = component;
  std::shuffle(starts.begin(), starts.end(), random);
  std::shuffle(goals.begin(), goals.end(), random);
  for (std::size_t i = 0; i < count; ++i) {
    track::ScenarioAgent agent;
    agent.start = map.cell_of_station[starts[i]];
    agent.goal = map.cell_of_station[goals[i]];
    instance.agents.push_back(agent);
  }
  return instance;
}

std::vector<Request> mapfRequests(const GridInstance& instance) {
  std::vector<Request> requests;
  for (std::size_t i = 0; i < instance.agents.size(); ++i) {
    Request request;
    request.robot = static_cast<common::RobotId>(i);
    request.start = *instance.map.stationAt(instance.agents[i].start.x, instance.agents[i].start.y);
    request.goal = *instance.map.stationAt(instance.agents[i].goal.x, instance.agents[i].goal.y);
    requests.push_back(request);
  }
  return requests;
}

/**
 * The MAPF checker on integer timesteps, independent of the validator: every
 * path a chain of 4-neighbours without gaps from timestep 0, no two agents on
 * one cell at a timestep, no two swapping across an edge. Returns the conflicts.
 */
std::size_t mapfConflicts(const track::MovingAiMap& map, const FleetPlan& plan) {
  std::vector<std::vector<MapfPathEntry>> paths;
  std::int64_t horizon = 0;
  for (const RobotPlan& robot : plan.robots) {
    paths.push_back(toMapfPath(map, robot.itinerary));
    const auto& path = paths.back();
    EXPECT_EQ(path.front().t_in, 0);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      EXPECT_EQ(path[i + 1].t_in, *path[i].t_out + 1);
      EXPECT_EQ(std::abs(path[i].cell.x - path[i + 1].cell.x) + std::abs(path[i].cell.y - path[i + 1].cell.y), 1);
    }
    horizon = std::max(horizon, path.back().t_in);
  }
  const auto cellAt = [](const std::vector<MapfPathEntry>& path, std::int64_t t) {
    for (const MapfPathEntry& entry : path) {
      if (t >= entry.t_in && (!entry.t_out || t <= *entry.t_out)) return entry.cell;
    }
    return path.back().cell;
  };
  std::size_t conflicts = 0;
  for (std::int64_t t = 0; t <= horizon + 1; ++t) {
    std::set<std::pair<int, int>> occupied;
    std::set<std::tuple<int, int, int, int>> moves;
    for (const auto& path : paths) {
      const track::GridCell here = cellAt(path, t);
      const track::GridCell next = cellAt(path, t + 1);
      if (!occupied.emplace(here.x, here.y).second) ++conflicts;
      if (next != here) {
        if (moves.count({next.x, next.y, here.x, here.y}) != 0) ++conflicts;
        moves.emplace(here.x, here.y, next.x, next.y);
      }
    }
  }
  return conflicts;
}

/// The plan's reservations hold exactly its itineraries: every robot
/// re-reserved from scratch gives the same counts.
void expectTableMatches(const FleetPlan& plan, const track::TrackMap& map,
                        const track::Kinematics& kinematics) {
  reservation::ReservationTable rebuilt(map, kinematics);
  for (const RobotPlan& robot : plan.robots) {
    if (robot.status == PlanStatus::Success) {
      rebuilt.reserve(robot.itinerary);
    } else {
      rebuilt.holdStation(robot.robot, robot.itinerary.visits.front().station,
                          robot.itinerary.visits.front().t_in);
    }
  }
  EXPECT_EQ(plan.reservations.holdCount(), rebuilt.holdCount() + plan.reservations.closures().size());
  EXPECT_EQ(plan.reservations.passageCount(), rebuilt.passageCount());
}

TEST(PlanImproverTest, RandomGridsImprovedPlansAreValidAndNeverCostlier) {
  std::size_t improved_instances = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    const GridInstance instance = randomGrid(seed, 16, 16, 0.2, 24 + 4 * seed);
    const auto requests = mapfRequests(instance);
    const auto kinematics = mapfKinematics();
    FleetPlanner planner(TimeWindowPlanner::Configuration(instance.map.track, kinematics));
    FleetOptions fleet_options;
    fleet_options.unplanned_starts = UnplannedStarts::Lazy;
    fleet_options.max_restarts = 3;
    FleetPlan plan = planner.plan(requests, fleet_options);
    expectConflictFree(instance.map.track, kinematics, plan.itineraries(), {},
                       validation::ValidatorOptions::mapf());
    const double first = plan.sum_of_arrivals;
    const std::size_t first_failures = plan.failures;

    ImproverOptions options;
    options.time_limit_s = 60.0;
    options.max_iterations = 150;
    options.seed = seed;
    const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + stats.summary());
    expectConflictFree(instance.map.track, kinematics, plan.itineraries(), {},
                       validation::ValidatorOptions::mapf());
    EXPECT_EQ(mapfConflicts(instance.map, plan), 0u);
    expectTableMatches(plan, instance.map.track, kinematics);
    EXPECT_LE(plan.failures, first_failures);
    if (plan.failures == first_failures) {
      EXPECT_LE(plan.sum_of_arrivals, first + 1e-9);
    }
    EXPECT_EQ(stats.first_failures, first_failures);
    EXPECT_DOUBLE_EQ(stats.first_cost, first);
    EXPECT_DOUBLE_EQ(stats.final_cost, plan.sum_of_arrivals);
    EXPECT_EQ(stats.final_failures, plan.failures);
    EXPECT_LE(stats.iterations, options.max_iterations);
    EXPECT_LE(stats.improvements + stats.cut + stats.incomplete, stats.iterations);
    std::size_t tried = 0;
    for (const std::size_t n : stats.tried) tried += n;
    EXPECT_EQ(tried, stats.iterations);
    for (std::size_t i = 0; i < requests.size(); ++i) {
      const RobotPlan& robot = plan.robots[i];
      EXPECT_EQ(robot.robot, requests[i].robot);
      if (robot.status != PlanStatus::Success) continue;
      EXPECT_EQ(robot.itinerary.visits.front().station, requests[i].start);
      EXPECT_EQ(robot.itinerary.visits.back().station, requests[i].goal);
      EXPECT_EQ(robot.itinerary.visits.front().t_in, 0.0);
    }
    if (stats.improvements > 0 && plan.sum_of_arrivals < first) ++improved_instances;
  }
  // Dense random grids leave prioritized planning room: the search finds it.
  EXPECT_GE(improved_instances, 6u);
}

TEST(PlanImproverTest, SameSeedSamePlan) {
  const GridInstance instance = randomGrid(11, 16, 16, 0.2, 40);
  const auto requests = mapfRequests(instance);
  const auto kinematics = mapfKinematics();
  const auto run = [&](std::uint64_t seed) {
    FleetPlanner planner(TimeWindowPlanner::Configuration(instance.map.track, kinematics));
    FleetOptions fleet_options;
    fleet_options.unplanned_starts = UnplannedStarts::Lazy;
    FleetPlan plan = planner.plan(requests, fleet_options);
    ImproverOptions options;
    options.time_limit_s = 60.0;
    options.max_iterations = 80;
    options.seed = seed;
    const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
    return std::make_pair(plan, stats);
  };
  const auto [a, stats_a] = run(5);
  const auto [b, stats_b] = run(5);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  EXPECT_EQ(stats_a.improvements, stats_b.improvements);
  EXPECT_EQ(stats_a.tried, stats_b.tried);
  EXPECT_DOUBLE_EQ(a.sum_of_arrivals, b.sum_of_arrivals);
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const auto& va = a.robots[i].itinerary.visits;
    const auto& vb = b.robots[i].itinerary.visits;
    ASSERT_EQ(va.size(), vb.size()) << "robot " << i;
    for (std::size_t v = 0; v < va.size(); ++v) {
      EXPECT_EQ(va[v].station, vb[v].station);
      EXPECT_EQ(va[v].t_in, vb[v].t_in);
      EXPECT_EQ(va[v].t_out, vb[v].t_out);
    }
  }
  EXPECT_GT(stats_a.improvements, 0u);
}

TEST(PlanImproverTest, AnInterruptMidSearchReturnsAValidPlan) {
  const GridInstance instance = randomGrid(3, 24, 24, 0.2, 90);
  const auto requests = mapfRequests(instance);
  const auto kinematics = mapfKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(instance.map.track, kinematics));
  FleetOptions fleet_options;
  fleet_options.unplanned_starts = UnplannedStarts::Lazy;
  FleetPlan plan = planner.plan(requests, fleet_options);
  const double first = plan.sum_of_arrivals;
  const std::size_t first_failures = plan.failures;

  std::atomic<bool> interrupt{false};
  std::atomic<std::size_t> progress{0};
  // Raised while the search runs: after a few neighbourhoods, at whatever
  // point of the next one it lands.
  std::thread raiser([&] {
    while (progress.load() < 5) std::this_thread::yield();
    interrupt.store(true);
  });
  ImproverOptions options;
  options.time_limit_s = 600.0;  // only the interrupt ends it
  options.interrupt_flag = &interrupt;
  options.progress = &progress;
  const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
  raiser.join();
  EXPECT_TRUE(stats.interrupted);
  EXPECT_GE(stats.iterations, 5u);
  expectConflictFree(instance.map.track, kinematics, plan.itineraries(), {},
                     validation::ValidatorOptions::mapf());
  EXPECT_EQ(mapfConflicts(instance.map, plan), 0u);
  expectTableMatches(plan, instance.map.track, kinematics);
  EXPECT_LE(plan.failures, first_failures);
  if (plan.failures == first_failures) {
    EXPECT_LE(plan.sum_of_arrivals, first + 1e-9);
  }

  // Raised before the call: nothing changes.
  const FleetPlan before = plan;
  const ImprovementStats none = PlanImprover(planner.planner()).improve(requests, plan, options);
  EXPECT_TRUE(none.interrupted);
  EXPECT_EQ(none.iterations, 0u);
  EXPECT_DOUBLE_EQ(plan.sum_of_arrivals, before.sum_of_arrivals);
}

TEST(PlanImproverTest, RailTracksWithReleasesDeadlinesAndClosures) {
  std::size_t improved = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    for (const int max_per_segment : {1, 4}) {
      const auto kinematics = test::railKinematics(max_per_segment);
      const auto map = rail_planner::test::randomLatticeTrack(seed, 7, 9, seed % 3 == 0 ? 0.1 : 0.5);
      const TimeWindowPlanner::Configuration config(map, kinematics);
      FleetPlanner planner(config);
      std::mt19937 random(seed * 13 + static_cast<std::uint32_t>(max_per_segment));
      const std::size_t count = 10 + seed % 8;
      const auto starts = test::distinctStations(random, count + 1, map.stationCount());
      const auto goals = test::distinctStations(random, count, map.stationCount());
      // One station closed for a while, off every start and goal.
      reservation::ReservationTable initial(map, kinematics);
      timing::Closure closure;
      closure.resource = timing::Closure::Resource::Station;
      closure.index = starts[count];
      closure.from = 5.0;
      closure.until = 40.0;
      bool closed_is_goal = false;
      for (const StationIndex goal : goals) closed_is_goal = closed_is_goal || goal == starts[count];
      if (!closed_is_goal) initial.addClosure(closure);
      std::uniform_real_distribution<double> release(0.0, 10.0);
      std::vector<Request> requests;
      for (std::size_t i = 0; i < count; ++i) {
        Request request;
        request.robot = static_cast<common::RobotId>(200 + i);
        request.priority = 1 + static_cast<int>(i % 3);
        request.start = starts[i];
        request.goal = goals[i];
        request.release_time = release(random);
        if (i % 4 == 0) request.deadline = request.release_time + 200.0;
        requests.push_back(request);
      }
      FleetOptions fleet_options;
      fleet_options.unplanned_starts = seed % 2 == 0 ? UnplannedStarts::Held : UnplannedStarts::Lazy;
      FleetPlan plan = planner.plan(requests, initial, fleet_options);
      const double first = plan.sum_of_arrivals;
      const std::size_t first_failures = plan.failures;
      ImproverOptions options;
      options.time_limit_s = 60.0;
      options.max_iterations = 60;
      options.seed = seed;
      const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
      SCOPED_TRACE("seed " + std::to_string(seed) + " capacity " + std::to_string(max_per_segment) +
                   ": " + stats.summary());
      expectConflictFree(map, kinematics, plan.itineraries(), initial.closures());
      EXPECT_LE(plan.failures, first_failures);
      if (plan.failures == first_failures) {
        EXPECT_LE(plan.sum_of_arrivals, first + 1e-9);
      }
      for (std::size_t i = 0; i < count; ++i) {
        const RobotPlan& robot = plan.robots[i];
        if (robot.status != PlanStatus::Success) continue;
        EXPECT_LE(robot.itinerary.arrival, requests[i].deadline + 1e-9);
        EXPECT_GE(robot.itinerary.departure,
                  requests[i].release_time + config.windowModel().startExit() - 1e-9);
        EXPECT_EQ(robot.itinerary.visits.back().station, requests[i].goal);
        test::expectMatchesRouteTiming(map, config.windowModel(), robot.itinerary);
      }
      if (plan.sum_of_arrivals < first - 1e-9 || plan.failures < first_failures) ++improved;
    }
  }
  EXPECT_GE(improved, 4u);
}

TEST(PlanImproverTest, AnInfeasibleSwapEndsAfterEveryOrderWasTried) {
  const auto map = track::parseMovingAiMap("type octile\nheight 1\nwidth 2\nmap\n..\n", "2x1.map");
  const auto kinematics = mapfKinematics();
  FleetPlanner planner(TimeWindowPlanner::Configuration(map.track, kinematics));
  std::vector<Request> requests(2);
  requests[0].robot = 0;
  requests[0].start = 0;
  requests[0].goal = 1;
  requests[1].robot = 1;
  requests[1].start = 1;
  requests[1].goal = 0;
  FleetOptions fleet_options;
  fleet_options.unplanned_starts = UnplannedStarts::Lazy;
  FleetPlan plan = planner.plan(requests, fleet_options);
  ASSERT_EQ(plan.failures, 2u);
  ImproverOptions options;
  options.time_limit_s = 600.0;  // ends by itself
  const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
  EXPECT_EQ(stats.iterations, 2u);  // both orders, each once
  EXPECT_EQ(stats.improvements, 0u);
  EXPECT_EQ(plan.failures, 2u);
  expectConflictFree(map.track, kinematics, plan.itineraries(), {}, validation::ValidatorOptions::mapf());
}

TEST(PlanImproverTest, NamesAndSummary) {
  EXPECT_STREQ(toString(NeighbourhoodKind::DelayedPath), "delayed_path");
  EXPECT_STREQ(toString(NeighbourhoodKind::Intersection), "intersection");
  EXPECT_STREQ(toString(NeighbourhoodKind::Random), "random");
  EXPECT_STREQ(toString(NeighbourhoodKind::PriorityOrder), "priority_order");
  ImprovementStats stats;
  stats.first_cost = 200.0;
  stats.final_cost = 190.0;
  stats.iterations = 40;
  stats.improvements = 3;
  stats.last_improvement_s = 0.25;
  stats.runtime_s = 1.0;
  EXPECT_EQ(stats.summary(),
            "cost 200.000 -> 190.000 (-5.00 %), failures 0 -> 0, 3 of 40 neighbourhoods kept, "
            "last at 0.250 s, 1.000 s");
}

TEST(PlanImproverTest, RejectsAPlanForOtherRequests) {
  const GridInstance instance = randomGrid(2, 8, 8, 0.1, 6);
  auto requests = mapfRequests(instance);
  FleetPlanner planner(TimeWindowPlanner::Configuration(instance.map.track, mapfKinematics()));
  FleetPlan plan = planner.plan(requests);
  PlanImprover improver(planner.planner());
  auto fewer = requests;
  fewer.pop_back();
  EXPECT_THROW(improver.improve(fewer, plan), std::invalid_argument);
  auto renamed = requests;
  renamed[2].robot = 77;
  EXPECT_THROW(improver.improve(renamed, plan), std::invalid_argument);
  ImproverOptions bad;
  bad.neighbourhood_size = 0;
  EXPECT_THROW(improver.improve(requests, plan, bad), std::invalid_argument);
  bad = ImproverOptions{};
  bad.reaction = 0.0;
  EXPECT_THROW(improver.improve(requests, plan, bad), std::invalid_argument);
  bad = ImproverOptions{};
  bad.order_suffix = 1;
  EXPECT_THROW(improver.improve(requests, plan, bad), std::invalid_argument);
  bad = ImproverOptions{};
  bad.kinds.fill(false);
  EXPECT_THROW(improver.improve(requests, plan, bad), std::invalid_argument);
}

TEST(PlanImproverTest, SolveMapfReportsTheFirstAndTheImprovedSolution) {
  const GridInstance instance = randomGrid(9, 16, 16, 0.2, 45);
  MapfOptions options;
  options.improve_time_s = 0.3;
  const MapfResult result = solveMapf(instance.map, instance.agents, options);
  expectConflictFree(instance.map.track, mapfKinematics(), result.itineraries, {},
                     validation::ValidatorOptions::mapf());
  EXPECT_LE(result.failures, result.first_failures);
  if (result.failures == result.first_failures) {
    EXPECT_LE(result.soc, result.first_soc);
  }
  EXPECT_GE(result.soc, result.sum_of_shortest);
  EXPECT_EQ(static_cast<double>(result.soc), result.improvement.final_cost);
  EXPECT_LE(result.first_runtime_s, result.runtime_s);

  MapfOptions first_only;
  const MapfResult first = solveMapf(instance.map, instance.agents, first_only);
  EXPECT_EQ(first.improvement.iterations, 0u);
  EXPECT_EQ(first.first_soc, first.soc);
  EXPECT_EQ(first.first_soc, result.first_soc);  // the same first solution either way
}

// The toys of ../shared/data/mapf/toy/normalized with no solution, and the
// single-lane ring: a status for every agent, not a long search; the ring is
// solved and improved.
TEST(PlanImproverTest, SharedToysEndWithAStatusAndTheRingIsImproved) {
  for (const std::string name : {"tunnel", "tree", "loop-chain", "connector"}) {
    RAIL_PLANNER_REQUIRE_SHARED(map_path, "mapf/toy/normalized/" + name + ".map");
    RAIL_PLANNER_REQUIRE_SHARED(scen_path, "mapf/toy/normalized/" + name + ".scen");
    const auto map = track::loadMovingAiMap(map_path, 1.0);
    const auto agents = track::loadMovingAiScenario(scen_path, 100);
    MapfOptions options;
    options.improve_time_s = 60.0;  // it ends by itself long before
    const MapfResult result = solveMapf(map, agents, options);
    SCOPED_TRACE(name + ": " + result.improvement.summary());
    EXPECT_FALSE(result.solved);
    EXPECT_GT(result.failures, 0u);
    EXPECT_LE(result.failures, result.first_failures);
    EXPECT_GT(result.improvement.iterations, 0u);
    EXPECT_FALSE(result.improvement.interrupted);
    for (const MapfAgentResult& agent : result.agents) {
      if (agent.status == PlanStatus::Success) continue;
      EXPECT_EQ(agent.path.size(), 1u);  // stands at its start, with the planner's reason
      EXPECT_EQ(agent.path.front().cell, agent.start);
    }
    expectConflictFree(map.track, mapfKinematics(), result.itineraries, {},
                       validation::ValidatorOptions::mapf());
  }
  RAIL_PLANNER_REQUIRE_SHARED(ring_map, "mapf/synthetic/rail_ring.map");
  RAIL_PLANNER_REQUIRE_SHARED(ring_scen, "mapf/synthetic/rail_ring-k30.scen");
  const auto map = track::loadMovingAiMap(ring_map, 1.0);
  const auto agents = track::loadMovingAiScenario(ring_scen, 30);
  // A fixed amount of search, the same on every run (no time involved).
  FleetPlanner planner(TimeWindowPlanner::Configuration(map.track, mapfKinematics()));
  std::vector<Request> requests;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    Request request;
    request.robot = static_cast<common::RobotId>(i);
    request.start = *map.stationAt(agents[i].start.x, agents[i].start.y);
    request.goal = *map.stationAt(agents[i].goal.x, agents[i].goal.y);
    requests.push_back(request);
  }
  FleetOptions fleet_options;
  fleet_options.unplanned_starts = UnplannedStarts::Lazy;
  fleet_options.max_restarts = 100;
  fleet_options.order_rule = OrderRule::ShortestFirst;
  FleetPlan plan = planner.plan(requests, fleet_options);
  ASSERT_TRUE(plan.complete());
  ImproverOptions improver_options;
  improver_options.time_limit_s = 600.0;
  improver_options.max_iterations = 500;
  const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, improver_options);
  EXPECT_TRUE(plan.complete());
  EXPECT_LT(stats.final_cost, stats.first_cost);  // a single lane leaves PP much to gain
  expectConflictFree(map.track, mapfKinematics(), plan.itineraries(), {},
                     validation::ValidatorOptions::mapf());
  EXPECT_EQ(mapfConflicts(map, plan), 0u);
}

// Fail fast (FleetOptions::fail_fast, MAPF mode's default): the same plan
// as without it when the first attempt has no failure, a valid one always,
// and the probe that stops early is exercised on dense grids.
TEST(PlanImproverTest, FailFastPlansAreValidAndTheSameWithoutAFailure) {
  std::size_t probes_stopped = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const GridInstance instance = randomGrid(100 + seed, 14, 14, 0.25, 30 + 3 * seed);
    const auto requests = mapfRequests(instance);
    const auto kinematics = mapfKinematics();
    const auto run = [&](bool fail_fast) {
      FleetPlanner planner(TimeWindowPlanner::Configuration(instance.map.track, kinematics));
      FleetOptions options;
      options.unplanned_starts = UnplannedStarts::Lazy;
      options.max_restarts = 20;
      options.order_rule = OrderRule::ShortestFirst;
      options.fail_fast = fail_fast;
      options.time_limit_s = 600.0;
      return planner.plan(requests, options);
    };
    const FleetPlan usual = run(false);
    const FleetPlan fast = run(true);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + usual.summary() + " / " + fast.summary());
    expectConflictFree(instance.map.track, kinematics, fast.itineraries(), {},
                       validation::ValidatorOptions::mapf());
    EXPECT_EQ(mapfConflicts(instance.map, fast), 0u);
    expectTableMatches(fast, instance.map.track, kinematics);
    if (usual.attempts == 1) {
      // No failure in the first attempt: the probe is that attempt.
      EXPECT_EQ(fast.attempts, 1u);
      EXPECT_DOUBLE_EQ(fast.sum_of_arrivals, usual.sum_of_arrivals);
      EXPECT_EQ(fast.failures, 0u);
    } else {
      ++probes_stopped;
      EXPECT_GE(fast.attempts, 2u);
      EXPECT_LE(fast.attempts, 21u);
    }
  }
  EXPECT_GE(probes_stopped, 1u);
}

// mapf --solver pibt|lacam --improve S: the configuration-space plan is the
// first solution and the improver lowers it, validated.
TEST(PlanImproverTest, SolveMapfWithImprovesAConfigurationSpacePlan) {
  RAIL_PLANNER_REQUIRE_SHARED(ring_map, "mapf/synthetic/rail_ring.map");
  RAIL_PLANNER_REQUIRE_SHARED(ring_scen, "mapf/synthetic/rail_ring-k30.scen");
  const GridInstance instance{track::loadMovingAiMap(ring_map, 1.0), track::loadMovingAiScenario(ring_scen, 30)};
  for (const FleetSolver solver : {FleetSolver::Pibt, FleetSolver::Lacam}) {
    MapfOptions first_only;
    first_only.improve_time_s = 0.0;
    const MapfResult first = solveMapfWith(instance.map, instance.agents, first_only, solver, 3);
    ASSERT_TRUE(first.solved) << toString(solver) << ": " << first.failures << " failed";
    EXPECT_EQ(first.first_soc, first.soc);
    EXPECT_EQ(first.improvement.iterations, 0u);
    MapfOptions options;
    options.improve_time_s = 600.0;
    options.improve_iterations = 200;  // a fixed amount of search
    const MapfResult improved = solveMapfWith(instance.map, instance.agents, options, solver, 3);
    SCOPED_TRACE(std::string(toString(solver)) + ": " + improved.improvement.summary());
    ASSERT_TRUE(improved.solved);
    EXPECT_EQ(improved.first_soc, first.soc);  // the same first solution
    EXPECT_EQ(improved.improvement.iterations, 200u);
    EXPECT_LE(improved.soc, improved.first_soc);
    EXPECT_LT(improved.soc, improved.first_soc);  // a PIBT / LaCAM plan leaves room on a single lane
    EXPECT_GE(improved.soc, improved.sum_of_shortest);
    EXPECT_EQ(static_cast<double>(improved.soc), improved.improvement.final_cost);
    expectConflictFree(instance.map.track, mapfKinematics(), improved.itineraries, {},
                       validation::ValidatorOptions::mapf());
  }
}

// Only priority-order moves (the neighbourhood: the new order from the moved
// robot's new rank on), on rail tracks with single lanes (sparse lattices,
// one robot per segment) and wider ones: every plan validator-clean with the
// planner's timing, never costlier, releases and deadlines kept, the
// reservations equal to the itineraries, the same plan for the same seed;
// and the move pays on some of them.
TEST(PlanImproverTest, PriorityOrderMovesOnRailTracksAreValidAndDeterministic) {
  std::size_t tried = 0;
  std::size_t kept = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    for (const int max_per_segment : {1, 4}) {
      const auto kinematics = test::railKinematics(max_per_segment);
      const auto map = rail_planner::test::randomLatticeTrack(seed + 40, 6, 8, seed % 2 == 0 ? 0.1 : 0.4);
      const TimeWindowPlanner::Configuration config(map, kinematics);
      std::mt19937 random(seed * 7 + static_cast<std::uint32_t>(max_per_segment));
      const std::size_t count = 8 + seed % 6;
      // Goals apart from every start: each robot has a trip.
      const auto stations = test::distinctStations(random, 2 * count, map.stationCount());
      const std::vector<StationIndex> starts(stations.begin(), stations.begin() + static_cast<std::ptrdiff_t>(count));
      const std::vector<StationIndex> goals(stations.begin() + static_cast<std::ptrdiff_t>(count), stations.end());
      std::uniform_real_distribution<double> release(0.0, 8.0);
      std::vector<Request> requests;
      for (std::size_t i = 0; i < count; ++i) {
        Request request;
        request.robot = static_cast<common::RobotId>(10 + i);
        request.priority = 1 + static_cast<int>(i % 2);
        request.start = starts[i];
        request.goal = goals[i];
        request.release_time = release(random);
        if (i % 3 == 0) request.deadline = request.release_time + 300.0;
        requests.push_back(request);
      }
      const auto run = [&]() {
        FleetPlanner planner(config);
        FleetOptions fleet_options;
        fleet_options.unplanned_starts = seed % 3 == 0 ? UnplannedStarts::Lazy : UnplannedStarts::Held;
        FleetPlan plan = planner.plan(requests, fleet_options);
        ImproverOptions options;
        options.time_limit_s = 60.0;
        options.max_iterations = 40;
        options.seed = seed;
        options.neighbourhood_size = 4;  // below the fleet: real order moves, not restarts
        options.kinds.fill(false);
        options.kinds[static_cast<std::size_t>(NeighbourhoodKind::PriorityOrder)] = true;
        const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
        return std::make_pair(plan, stats);
      };
      const auto [plan, stats] = run();
      SCOPED_TRACE("seed " + std::to_string(seed) + " capacity " + std::to_string(max_per_segment) + ": " +
                   stats.summary());
      expectConflictFree(map, kinematics, plan.itineraries());
      expectTableMatches(plan, map, kinematics);
      EXPECT_LE(stats.final_failures, stats.first_failures);
      if (stats.final_failures == stats.first_failures) {
        EXPECT_LE(stats.final_cost, stats.first_cost + 1e-9);
      }
      EXPECT_DOUBLE_EQ(stats.final_cost, plan.sum_of_arrivals);
      EXPECT_EQ(stats.tried[static_cast<std::size_t>(NeighbourhoodKind::PriorityOrder)], stats.iterations);
      for (std::size_t i = 0; i < count; ++i) {
        const RobotPlan& robot = plan.robots[i];
        EXPECT_EQ(robot.robot, requests[i].robot);
        if (robot.status != PlanStatus::Success) continue;
        EXPECT_LE(robot.itinerary.arrival, requests[i].deadline + 1e-9);
        EXPECT_GE(robot.itinerary.departure,
                  requests[i].release_time + config.windowModel().startExit() - 1e-9);
        EXPECT_EQ(robot.itinerary.visits.front().station, requests[i].start);
        EXPECT_EQ(robot.itinerary.visits.back().station, requests[i].goal);
        test::expectMatchesRouteTiming(map, config.windowModel(), robot.itinerary);
      }
      tried += stats.iterations;
      kept += stats.improvements;
      if (seed <= 3) {
        const auto [again, stats_again] = run();
        EXPECT_EQ(stats_again.improvements, stats.improvements);
        EXPECT_EQ(stats_again.iterations, stats.iterations);
        ASSERT_EQ(again.robots.size(), plan.robots.size());
        for (std::size_t i = 0; i < plan.robots.size(); ++i) {
          const auto& va = plan.robots[i].itinerary.visits;
          const auto& vb = again.robots[i].itinerary.visits;
          ASSERT_EQ(va.size(), vb.size()) << "robot " << i;
          for (std::size_t v = 0; v < va.size(); ++v) {
            EXPECT_EQ(va[v].station, vb[v].station);
            EXPECT_EQ(va[v].t_in, vb[v].t_in);
            EXPECT_EQ(va[v].t_out, vb[v].t_out);
          }
        }
      }
    }
  }
  EXPECT_GT(tried, 0u);
  EXPECT_GE(kept, 1u);
}

// The rail model on the shared small fab (single-lane loops and spurs, 40
// robots port to port, priorities 1-3, as plan_improver_bench runs it): order
// moves alone lower the prioritized plan's Σ arrival, validator-clean.
TEST(PlanImproverTest, PriorityOrderMovesImproveTheSmallFab) {
  RAIL_PLANNER_REQUIRE_SHARED(path, "fab/fab_small.map");
  const track::MovingAiMap grid = track::loadMovingAiMap(path, 1.0);
  const track::TrackMap& map = grid.track;
  std::vector<StationIndex> ports;
  for (StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.neighbours(s).size() == 1) ports.push_back(s);
  }
  std::mt19937 random(7);
  std::shuffle(ports.begin(), ports.end(), random);
  std::vector<Request> requests;
  for (std::size_t i = 0; i < 40 && 2 * i + 1 < ports.size(); ++i) {
    Request request;
    request.robot = static_cast<common::RobotId>(i + 1);
    request.priority = 1 + static_cast<int>(i % 3);
    request.start = ports[2 * i];
    request.goal = ports[2 * i + 1];
    requests.push_back(request);
  }
  const track::Kinematics kinematics{};
  FleetPlanner planner(TimeWindowPlanner::Configuration(map, kinematics));
  FleetPlan plan = planner.plan(requests);
  ImproverOptions options;
  options.time_limit_s = 600.0;
  options.max_iterations = 40;
  options.kinds.fill(false);
  options.kinds[static_cast<std::size_t>(NeighbourhoodKind::PriorityOrder)] = true;
  const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
  SCOPED_TRACE(stats.summary());
  expectConflictFree(map, kinematics, plan.itineraries());
  expectTableMatches(plan, map, kinematics);
  EXPECT_LE(stats.final_failures, stats.first_failures);
  EXPECT_LT(stats.final_cost, stats.first_cost);
  EXPECT_EQ(stats.iterations, 40u);
}

// The same on MAPF grids and on a single-lane ring with one-cell sidings
// (the rail_ring layout, small): validator, the timestep checker, never
// costlier; an interrupt during order moves returns a valid plan.
TEST(PlanImproverTest, PriorityOrderMovesOnGridsAndARingAreValid) {
  // A ring of 2 × 14 + 2 × 4 cells, sidings above and below every second column.
  std::string ring = "type octile\nheight 8\nwidth 16\nmap\n";
  const auto row = [](const std::string& text) { return text + "\n"; };
  ring += row("@@.@.@.@.@.@.@@@");
  ring += row("@..............@");
  for (int r = 0; r < 4; ++r) ring += row("@.@@@@@@@@@@@@.@");
  ring += row("@..............@");
  ring += row("@@.@.@.@.@.@.@@@");
  std::vector<GridInstance> instances;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) instances.push_back(randomGrid(60 + seed, 14, 14, 0.2, 30 + 4 * seed));
  {
    GridInstance instance{track::parseMovingAiMap(ring, "ring.map", 1.0), {}};
    // The 12 sidings; robots start in 9 of them and go to others.
    std::vector<track::GridCell> sidings;
    for (int x = 2; x <= 12; x += 2) {
      sidings.push_back({x, 0});
      sidings.push_back({x, 7});
    }
    std::mt19937 random(5);
    for (int k = 0; k < 3; ++k) {
      std::vector<track::GridCell> goals = sidings;
      std::shuffle(goals.begin(), goals.end(), random);
      GridInstance copy = instance;
      for (std::size_t i = 0; i < 9; ++i) {
        track::ScenarioAgent agent;
        agent.start = sidings[i];
        agent.goal = goals[i];
        copy.agents.push_back(agent);
      }
      instances.push_back(copy);
    }
  }
  std::size_t kept = 0;
  for (std::size_t n = 0; n < instances.size(); ++n) {
    const GridInstance& instance = instances[n];
    const auto requests = mapfRequests(instance);
    const auto kinematics = mapfKinematics();
    FleetPlanner planner(TimeWindowPlanner::Configuration(instance.map.track, kinematics));
    FleetOptions fleet_options;
    fleet_options.unplanned_starts = UnplannedStarts::Lazy;
    fleet_options.max_restarts = 10;
    FleetPlan plan = planner.plan(requests, fleet_options);
    ImproverOptions options;
    options.time_limit_s = 60.0;
    options.max_iterations = 60;
    options.seed = n + 1;
    options.neighbourhood_size = 4;
    options.kinds.fill(false);
    options.kinds[static_cast<std::size_t>(NeighbourhoodKind::PriorityOrder)] = true;
    const ImprovementStats stats = PlanImprover(planner.planner()).improve(requests, plan, options);
    SCOPED_TRACE("instance " + std::to_string(n) + ": " + stats.summary());
    expectConflictFree(instance.map.track, kinematics, plan.itineraries(), {},
                       validation::ValidatorOptions::mapf());
    EXPECT_EQ(mapfConflicts(instance.map, plan), 0u);
    expectTableMatches(plan, instance.map.track, kinematics);
    EXPECT_LE(stats.final_failures, stats.first_failures);
    if (stats.final_failures == stats.first_failures) {
      EXPECT_LE(stats.final_cost, stats.first_cost + 1e-9);
    }
    kept += stats.improvements;

    // Interrupted after a few order moves, at whatever point it lands.
    std::atomic<bool> interrupt{false};
    std::atomic<std::size_t> progress{0};
    std::thread raiser([&] {
      while (progress.load() < 3) std::this_thread::yield();
      interrupt.store(true);
    });
    ImproverOptions endless = options;
    endless.time_limit_s = 600.0;
    endless.max_iterations = 0;
    endless.interrupt_flag = &interrupt;
    endless.progress = &progress;
    const double before = plan.sum_of_arrivals;
    const std::size_t before_failures = plan.failures;
    const ImprovementStats cut = PlanImprover(planner.planner()).improve(requests, plan, endless);
    if (!cut.interrupted) interrupt.store(true);  // it ran out of moves first: let the raiser end
    raiser.join();
    expectConflictFree(instance.map.track, kinematics, plan.itineraries(), {},
                       validation::ValidatorOptions::mapf());
    EXPECT_EQ(mapfConflicts(instance.map, plan), 0u);
    expectTableMatches(plan, instance.map.track, kinematics);
    EXPECT_LE(plan.failures, before_failures);
    if (plan.failures == before_failures) {
      EXPECT_LE(plan.sum_of_arrivals, before + 1e-9);
    }
  }
  EXPECT_GE(kept, 1u);
}

// delayed_first (MAPF mode's choice) on random grids and rail lattices: valid
// (validator, timestep checker, timing), never costlier, the same plan for
// the same seed.
TEST(PlanImproverTest, DelayedFirstPlansAreValidNeverCostlierAndRepeatable) {
  const auto improve = [](TimeWindowPlanner& planner, const std::vector<Request>& requests, FleetPlan& plan,
                          std::uint64_t seed) {
    ImproverOptions options;
    options.time_limit_s = 60.0;
    options.max_iterations = 60;
    options.seed = seed;
    options.delayed_first = true;
    return PlanImprover(planner).improve(requests, plan, options);
  };
  std::size_t improved = 0;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const GridInstance instance = randomGrid(80 + seed, 16, 16, 0.2, 30 + 5 * seed);
    const auto requests = mapfRequests(instance);
    const auto kinematics = mapfKinematics();
    std::vector<FleetPlan> plans;
    for (int run = 0; run < 2; ++run) {
      FleetPlanner planner(TimeWindowPlanner::Configuration(instance.map.track, kinematics));
      FleetOptions fleet_options;
      fleet_options.unplanned_starts = UnplannedStarts::Lazy;
      fleet_options.max_restarts = 3;
      FleetPlan plan = planner.plan(requests, fleet_options);
      const ImprovementStats stats = improve(planner.planner(), requests, plan, seed);
      SCOPED_TRACE("grid seed " + std::to_string(seed) + ": " + stats.summary());
      expectConflictFree(instance.map.track, kinematics, plan.itineraries(), {},
                         validation::ValidatorOptions::mapf());
      EXPECT_EQ(mapfConflicts(instance.map, plan), 0u);
      expectTableMatches(plan, instance.map.track, kinematics);
      EXPECT_LE(stats.final_failures, stats.first_failures);
      if (stats.final_failures == stats.first_failures) {
        EXPECT_LE(stats.final_cost, stats.first_cost + 1e-9);
      }
      if (run == 0 && stats.final_cost < stats.first_cost) ++improved;
      plans.push_back(plan);
    }
    ASSERT_EQ(plans[0].robots.size(), plans[1].robots.size());
    for (std::size_t i = 0; i < plans[0].robots.size(); ++i) {
      const auto& va = plans[0].robots[i].itinerary.visits;
      const auto& vb = plans[1].robots[i].itinerary.visits;
      ASSERT_EQ(va.size(), vb.size()) << "robot " << i;
      for (std::size_t v = 0; v < va.size(); ++v) {
        EXPECT_EQ(va[v].station, vb[v].station);
        EXPECT_EQ(va[v].t_in, vb[v].t_in);
      }
    }
  }
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const auto kinematics = test::railKinematics(1 + static_cast<int>(seed % 2) * 3);
    const auto map = rail_planner::test::randomLatticeTrack(seed + 90, 7, 8, 0.3);
    const TimeWindowPlanner::Configuration config(map, kinematics);
    std::mt19937 random(seed);
    const std::size_t count = 10;
    const auto stations = test::distinctStations(random, 2 * count, map.stationCount());
    std::vector<Request> requests;
    for (std::size_t i = 0; i < count; ++i) {
      Request request;
      request.robot = static_cast<common::RobotId>(i + 1);
      request.priority = 1 + static_cast<int>(i % 3);
      request.start = stations[i];
      request.goal = stations[count + i];
      request.release_time = static_cast<double>(i % 4);
      requests.push_back(request);
    }
    FleetPlanner planner(config);
    FleetPlan plan = planner.plan(requests);
    const ImprovementStats stats = improve(planner.planner(), requests, plan, seed);
    SCOPED_TRACE("rail seed " + std::to_string(seed) + ": " + stats.summary());
    expectConflictFree(map, kinematics, plan.itineraries());
    expectTableMatches(plan, map, kinematics);
    EXPECT_LE(stats.final_failures, stats.first_failures);
    if (stats.final_failures == stats.first_failures) {
      EXPECT_LE(stats.final_cost, stats.first_cost + 1e-9);
    }
    for (std::size_t i = 0; i < count; ++i) {
      if (plan.robots[i].status != PlanStatus::Success) continue;
      EXPECT_EQ(plan.robots[i].itinerary.visits.back().station, requests[i].goal);
      test::expectMatchesRouteTiming(map, config.windowModel(), plan.robots[i].itinerary);
    }
  }
  EXPECT_GE(improved, 2u);
}

// MAPF mode leaves priority-order moves out unless asked (MapfOptions::order_moves).
TEST(PlanImproverTest, MapfModeDrawsOrderMovesOnlyWhenAsked) {
  const GridInstance instance = randomGrid(21, 16, 16, 0.2, 50);
  MapfOptions options;
  options.improve_time_s = 600.0;
  options.improve_iterations = 80;
  const MapfResult without = solveMapf(instance.map, instance.agents, options);
  EXPECT_EQ(without.improvement.tried[static_cast<std::size_t>(NeighbourhoodKind::PriorityOrder)], 0u);
  EXPECT_EQ(without.improvement.iterations, 80u);
  options.order_moves = true;
  const MapfResult with = solveMapf(instance.map, instance.agents, options);
  EXPECT_GT(with.improvement.tried[static_cast<std::size_t>(NeighbourhoodKind::PriorityOrder)], 0u);
  expectConflictFree(instance.map.track, mapfKinematics(), with.itineraries, {},
                     validation::ValidatorOptions::mapf());
  EXPECT_LE(with.soc, with.first_soc);
  EXPECT_EQ(with.first_soc, without.first_soc);
}

}  // namespace
}  // namespace rail_planner::planning

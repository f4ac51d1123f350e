// The config-space solver on fab20k with robots anywhere (issue 15,
// "Benchmarks"): robots on random track cells (distinct), random distinct
// goals, 25 / 100 / 200 / 300 / 1,000 robots, seed = robots. Every track cell
// is a station (the workshop raster form of fab20k.map: same stations, same
// segments, 1 m cells).
//
// * BM_Fleet: rail kinematics (track::Kinematics defaults: v_s 1 m/s, v_g
//   0.5 m/s, L_n 0.5 m, L_a 0.4 m, turns above 30°). Solvers: `held` =
//   FleetPlanner as `rail_planner fleet --solver prioritized` (unplanned
//   robots hold their starts), `lazy` = the same with --lazy-starts, `lacam`,
//   `pibt`, and `auto` (prioritized held, then lacam). Counters: planned
//   robots, solved (1 when all), the sum of arrivals over the sum of classic
//   fastest times (free track, each robot alone) as `soa_ratio`, the
//   validator's violations, and the step search's nodes.
// * BM_Mapf: MAPF mode (unit cells, one second a step) as `rail_planner mapf
//   --solver X`: prioritized (lazy starts, restarts) vs lacam: solved, soc,
//   soc / Σ shortest.
// * BM_MapfDev: MAPF mode on the dev maps (first k agents of
//   <map>-random-1.scen) beside the prioritized planner.
// Time limit 30 s per solve. Figures and commands: docs/config_space_solver.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <string>

#include "rail_planner/planning/config_space_fleet.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace {

using namespace rail_planner;

constexpr double kTimeLimit = 30.0;

const track::MovingAiMap* fab20k() {
  static std::unique_ptr<track::MovingAiMap> map;
  if (!map) {
    try {
      map = std::make_unique<track::MovingAiMap>(
          track::loadMovingAiMap(std::string(SHARED_DATA_DIR) + "/fab/fab20k.map", 1.0));
    } catch (const std::exception&) {
      return nullptr;
    }
  }
  return map.get();
}

struct Instance {
  std::vector<common::StationIndex> starts;
  std::vector<common::StationIndex> goals;
};

Instance randomInstance(const track::TrackMap& map, std::size_t robots) {
  std::vector<common::StationIndex> cells(map.stationCount());
  std::iota(cells.begin(), cells.end(), 0);
  std::mt19937 random(static_cast<std::uint32_t>(robots));
  Instance instance;
  std::shuffle(cells.begin(), cells.end(), random);
  instance.starts.assign(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(robots));
  std::shuffle(cells.begin(), cells.end(), random);
  instance.goals.assign(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(robots));
  return instance;
}

enum Solver : int { kHeld, kLazy, kLacam, kPibt, kAuto };

void BM_Fleet(benchmark::State& state) {
  const track::MovingAiMap* grid = fab20k();
  if (grid == nullptr) {
    state.SkipWithError("../shared/data/fab/fab20k.map is absent");
    return;
  }
  const auto solver = static_cast<Solver>(state.range(0));
  const auto robots = static_cast<std::size_t>(state.range(1));
  const Instance instance = randomInstance(grid->track, robots);
  std::vector<planning::Request> requests(robots);
  for (std::size_t i = 0; i < robots; ++i) {
    requests[i].robot = static_cast<common::RobotId>(i + 1);
    requests[i].priority = 1;
    requests[i].start = instance.starts[i];
    requests[i].goal = instance.goals[i];
  }
  const track::Kinematics kinematics;
  std::optional<planning::FleetPlan> result;
  for (auto _ : state) {
    planning::FleetPlanner planner(planning::TimeWindowPlanner::Configuration(grid->track, kinematics));
    planning::FleetOptions options;
    options.time_limit_s = kTimeLimit;
    options.unplanned_starts = solver == kLazy ? planning::UnplannedStarts::Lazy : planning::UnplannedStarts::Held;
    const planning::FleetSolver which = solver == kLacam  ? planning::FleetSolver::Lacam
                                        : solver == kPibt ? planning::FleetSolver::Pibt
                                        : solver == kAuto ? planning::FleetSolver::Auto
                                                          : planning::FleetSolver::Prioritized;
    result.emplace(planning::planFleetWith(planner, requests, options, which));
    benchmark::DoNotOptimize(result->succeeded);
  }
  const planning::FleetPlan& plan = *result;
  // The classic fastest time of each robot alone on free track.
  planning::TimeWindowPlanner single(planning::TimeWindowPlanner::Configuration(grid->track, kinematics));
  const reservation::ReservationTable empty(grid->track, kinematics);
  double fastest = 0.0;
  double arrivals = 0.0;
  for (std::size_t i = 0; i < robots; ++i) {
    if (plan.robots[i].status != planning::PlanStatus::Success) continue;
    planning::Request alone = requests[i];
    fastest += single.plan(alone, empty).itinerary.arrival;
    arrivals += plan.robots[i].itinerary.arrival;
  }
  const auto report = validation::validate(grid->track, kinematics, plan.itineraries());
  state.counters["planned"] = static_cast<double>(plan.succeeded);
  state.counters["solved"] = plan.complete() ? 1 : 0;
  state.counters["soa_ratio"] = fastest > 0 ? arrivals / fastest : 0.0;
  state.counters["violations"] = static_cast<double>(report.violations.size());
  state.counters["nodes"] = static_cast<double>(plan.expansions);
}

void BM_Mapf(benchmark::State& state) {
  const track::MovingAiMap* grid = fab20k();
  if (grid == nullptr) {
    state.SkipWithError("../shared/data/fab/fab20k.map is absent");
    return;
  }
  const auto solver = state.range(0) == kLacam ? planning::FleetSolver::Lacam : planning::FleetSolver::Prioritized;
  const auto robots = static_cast<std::size_t>(state.range(1));
  const Instance instance = randomInstance(grid->track, robots);
  std::vector<track::ScenarioAgent> agents(robots);
  for (std::size_t i = 0; i < robots; ++i) {
    agents[i].start = grid->cellOf(instance.starts[i]);
    agents[i].goal = grid->cellOf(instance.goals[i]);
  }
  planning::MapfResult result;
  for (auto _ : state) {
    planning::MapfOptions options;
    options.time_limit_s = kTimeLimit;
    result = planning::solveMapfWith(*grid, agents, options, solver);
    benchmark::DoNotOptimize(result.soc);
  }
  const auto report = validation::validate(grid->track, planning::mapfKinematics(1.0), result.itineraries, {},
                                           validation::ValidatorOptions::mapf());
  state.counters["solved"] = result.solved ? 1 : 0;
  state.counters["failures"] = static_cast<double>(result.failures);
  state.counters["soc"] = static_cast<double>(result.soc);
  state.counters["soc_ratio"] = result.socRatio();
  state.counters["violations"] = static_cast<double>(report.violations.size());
}

// MAPF mode on the dev maps, first k agents of <map>-random-1.scen.
const char* const kDevMaps[] = {"warehouse-10-20-10-2-1", "den520d", "random-32-32-10"};

void BM_MapfDev(benchmark::State& state) {
  const std::string name = kDevMaps[state.range(0)];
  const auto solver = state.range(1) == kLacam ? planning::FleetSolver::Lacam : planning::FleetSolver::Prioritized;
  const auto count = static_cast<std::size_t>(state.range(2));
  const std::string base = std::string(SHARED_DATA_DIR) + "/mapf/dev/" + name;
  std::unique_ptr<track::MovingAiMap> grid;
  std::vector<track::ScenarioAgent> agents;
  try {
    grid = std::make_unique<track::MovingAiMap>(track::loadMovingAiMap(base + ".map", 1.0));
    agents = track::loadMovingAiScenario(base + "-random-1.scen", count);
  } catch (const std::exception&) {
    state.SkipWithError(("../shared/data/mapf/dev/" + name + " is absent").c_str());
    return;
  }
  planning::MapfResult result;
  for (auto _ : state) {
    planning::MapfOptions options;
    options.time_limit_s = kTimeLimit;
    result = planning::solveMapfWith(*grid, agents, options, solver);
    benchmark::DoNotOptimize(result.soc);
  }
  const auto report = validation::validate(grid->track, planning::mapfKinematics(1.0), result.itineraries, {},
                                           validation::ValidatorOptions::mapf());
  state.counters["solved"] = result.solved ? 1 : 0;
  state.counters["failures"] = static_cast<double>(result.failures);
  state.counters["soc_ratio"] = result.socRatio();
  state.counters["violations"] = static_cast<double>(report.violations.size());
}

void devArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"map", "solver", "agents"});
  for (const auto& [map, agents] : {std::pair{0, 200}, {0, 400}, {1, 100}, {1, 300}, {2, 200}}) {
    for (const int solver : {kLazy, kLacam}) b->Args({map, solver, agents});
  }
}

void fleetArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"solver", "robots"});
  for (const int robots : {25, 100, 200, 300, 1000}) {
    for (const int solver : {kHeld, kLazy, kLacam, kPibt, kAuto}) b->Args({solver, robots});
  }
}

void mapfArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"solver", "robots"});
  for (const int robots : {25, 100, 200, 300, 1000}) {
    for (const int solver : {kLazy, kLacam}) b->Args({solver, robots});
  }
}

}  // namespace

// solver: 0 held (fleet --solver prioritized), 1 lazy (--lazy-starts / mapf
// prioritized), 2 lacam, 3 pibt, 4 auto.
BENCHMARK(BM_Fleet)->Apply(fleetArgs)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Mapf)->Apply(mapfArgs)->Unit(benchmark::kMillisecond)->Iterations(1);
// map: 0 warehouse-10-20-10-2-1, 1 den520d, 2 random-32-32-10; solver as BM_Mapf.
BENCHMARK(BM_MapfDev)->Apply(devArgs)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();

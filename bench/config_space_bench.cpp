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
// * BM_CoordinatorFault: the coordinator's config-space fallback after a
//   fault. The fleet of BM_Fleet (lacam, timed) is adopted by a Coordinator
//   (whole plans or a 60 s rolling horizon); at 10 s the robot nearest the
//   middle of its route breaks down; timed: robotFault() alone, with the
//   fallback (1) or without it (0, the robots left held stay held).
//   Counters: held after the event, robots the joint plan moved, searches,
//   and the validator's violations on the window (whole plans: everything).
// Time limit 30 s per solve. Figures and commands: docs/config_space_solver.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <string>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/planning/config_space_fleet.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace {

using namespace rail_planner;

constexpr double kTimeLimit = 30.0;
/// The coordinator's fallback: a work budget of about what kTimeLimit takes
/// on one idle core at 1,000 robots on fab20k (about 6 million robot
/// placements a second), so that its figures repeat, with a wall clock far
/// above it as the safety net (a loaded machine takes several times longer).
constexpr std::uint64_t kJointWork = 200'000'000;
constexpr double kJointSafetyNet = 20 * kTimeLimit;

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

void BM_CoordinatorFault(benchmark::State& state) {
  const track::MovingAiMap* grid = fab20k();
  if (grid == nullptr) {
    state.SkipWithError("../shared/data/fab/fab20k.map is absent");
    return;
  }
  const bool fallback = state.range(0) != 0;
  const auto robots = static_cast<std::size_t>(state.range(1));
  const double horizon = state.range(2) > 0 ? static_cast<double>(state.range(2)) : common::kInfiniteTime;
  const Instance instance = randomInstance(grid->track, robots);
  std::vector<planning::Request> requests(robots);
  for (std::size_t i = 0; i < robots; ++i) {
    requests[i].robot = static_cast<common::RobotId>(i + 1);
    requests[i].priority = 1 + static_cast<int>(i % 5);
    requests[i].start = instance.starts[i];
    requests[i].goal = instance.goals[i];
  }
  const track::Kinematics kinematics;
  planning::ConfigSpaceOptions search;
  search.time_limit_s = kTimeLimit;
  const planning::FleetPlan plan = planning::planFleetInConfigSpace(grid->track, kinematics, requests, search);
  if (!plan.complete()) {
    state.SkipWithError("the config-space solver left robots unplanned");
    return;
  }
  coordination::CoordinatorOptions options;
  options.horizon_s = horizon;
  options.joint_fallback = fallback;
  options.joint_time_limit_s = kJointSafetyNet;
  options.joint_max_work = kJointWork;
  coordination::Coordinator seeded(grid->track, kinematics, options);
  std::vector<coordination::AdoptedRobot> adopted;
  for (std::size_t i = 0; i < robots; ++i) {
    coordination::AdoptedRobot a;
    a.request = requests[i];
    a.itinerary = plan.robots[i].itinerary;
    adopted.push_back(a);
  }
  seeded.adopt(adopted, 0.0);
  // The robot underway at 10 s whose arrival is latest (most robots behind it).
  const double when = 10.0;
  common::RobotId robot = 1;
  double latest = -1.0;
  for (const auto& a : adopted) {
    if (a.itinerary.departure < when && a.itinerary.arrival > when && a.itinerary.arrival > latest) {
      latest = a.itinerary.arrival;
      robot = a.request.robot;
    }
  }
  std::optional<coordination::Coordinator> copy;
  coordination::EventResult result;
  for (auto _ : state) {
    state.PauseTiming();
    copy.emplace(seeded);
    state.ResumeTiming();
    result = copy->robotFault(robot, when);
    benchmark::DoNotOptimize(result.changes.size());
  }
  std::size_t held = 0;
  for (const common::RobotId id : copy->robots()) held += copy->status(id) == coordination::RobotStatus::Held ? 1 : 0;
  std::vector<timing::Itinerary> checked = copy->itineraries();
  if (std::isfinite(horizon)) {
    for (auto& it : checked) {
      std::size_t keep = 0;
      while (keep < it.visits.size() && it.visits[keep].t_in <= copy->horizonEnd()) ++keep;
      it.visits.resize(keep);
      if (!it.visits.empty() && it.visits.back().t_out == common::kInfiniteTime &&
          copy->status(it.robot) == coordination::RobotStatus::Held) {
        it.visits.back().t_out = std::max(copy->horizonEnd(), it.visits.back().t_in + 3.0);
      }
    }
  }
  const auto report = validation::validate(grid->track, kinematics, checked, copy->closures());
  state.counters["changed"] = static_cast<double>(result.changes.size());
  state.counters["held"] = static_cast<double>(held);
  state.counters["joint_moved"] = static_cast<double>(result.fallback.robots_moved);
  state.counters["joint_planned"] = static_cast<double>(result.fallback.planned);
  state.counters["searches"] = static_cast<double>(result.fallback.searches);
  state.counters["knots"] = static_cast<double>(result.fallback.knots_found);
  state.counters["knots_untied"] = static_cast<double>(result.fallback.knots_untied);
  state.counters["conflicts_after"] = static_cast<double>(result.conflicts_after.size());
  state.counters["violations"] = static_cast<double>(report.violations.size());
  state.SetLabel(result.fallback.last_status);
}

void coordinatorArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"fallback", "robots", "horizon_s"});
  for (const int horizon : {0, 60}) {
    for (const int robots : {100, 300, 1000}) {
      for (const int fallback : {0, 1}) b->Args({fallback, robots, horizon});
    }
  }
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
// fallback: 0 off, 1 on; horizon_s 0: whole plans.
BENCHMARK(BM_CoordinatorFault)->Apply(coordinatorArgs)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();

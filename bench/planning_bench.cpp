// Time-window planning at fab scale (issue 3, "Benchmarks"):
//
// * BM_SingleRobot: one robot's plan against the reservations of 0, 100 and
//   1,000 other robots (a fleet planned beforehand with random starts and
//   goals: load ports on fab20k, any cell on den520d) on fab20k and den520d, with rail kinematics (1 m cells, v_s 1 m/s,
//   v_g 0.5 m/s, L_n 0.5 m, L_a 0.4 m, turns above 30°: the track::Kinematics defaults). The classic Dijkstra
//   (routing::ClassicDijkstra::fastest, Boost.Graph, same graph, same queries)
//   is timed in the same run; the counter `ratio` = planner time / classic
//   time per query is the figure (goal <= 1). `warm` keeps the goal tables
//   cached (a planner serving many requests), `cold` drops them before every
//   query (the table is built inside the timed query). The others are all
//   released at 0 (the worst case: the network is saturated and a new robot
//   waits minutes); `Stream` releases them one every 3.6 s over an hour and
//   the query robot at 30 min.
// * BM_Fleet: whole-fleet plans of 100, 500 and 1,000 robots on fab20k (load
//   port to load port, priorities 1-3) from scratch (new planner: cold goal tables): total time, per-robot time,
//   how many were planned.
// * BM_Mapf: MAPF mode, first k agents of -random-1.scen: warehouse 200 and
//   400, den520d 100 and 300: runtime, solved, soc, soc / Σ shortest, and the
//   validator's violation count of the result.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <tuple>

#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace {

using namespace rail_planner;
using Clock = std::chrono::steady_clock;

std::string sharedPath(const std::string& relative) {
  return std::string(SHARED_DATA_DIR) + "/" + relative;
}

/// Where robots start and park. On fab20k the load ports (the spur cells,
/// stations with one neighbour: fab/README.md), so that no robot stands or
/// parks on a single-lane aisle, as in a fab; on grid maps (den520d) any cell.
std::vector<common::StationIndex> endpoints(const track::TrackMap& map) {
  std::vector<common::StationIndex> ports;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.neighbours(s).size() == 1) ports.push_back(s);
  }
  if (ports.size() >= map.stationCount() / 10) return ports;
  std::vector<common::StationIndex> all(map.stationCount());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

/// A map with a fleet planned on it, shared by the benchmarks of one setting.
struct Scene {
  track::MovingAiMap grid;
  std::unique_ptr<planning::FleetPlan> fleet;
  std::vector<std::pair<common::StationIndex, common::StationIndex>> queries;
  std::size_t planned = 0;
  double release = 0.0;  // of the query robot
};

/// `spread_s`: the others are released one by one over that many seconds
/// (0: all at once, the worst case), and the query robot in the middle of it.
const Scene* scene(const std::string& map_file, std::size_t others, double spread_s) {
  static std::map<std::tuple<std::string, std::size_t, double>, std::unique_ptr<Scene>> scenes;
  const auto key = std::make_tuple(map_file, others, spread_s);
  auto& slot = scenes[key];
  if (slot) return slot.get();
  const std::string path = sharedPath(map_file);
  if (!std::filesystem::exists(path)) return nullptr;
  auto s = std::make_unique<Scene>();
  s->grid = track::loadMovingAiMap(path, 1.0);
  const auto& map = s->grid.track;
  std::mt19937 random(20240611);
  std::vector<common::StationIndex> stations = endpoints(map);
  std::shuffle(stations.begin(), stations.end(), random);
  // The others: distinct starts and goals from the front of the shuffle;
  // the queries: starts and goals from the rest (free of standing robots).
  std::vector<planning::Request> requests;
  for (std::size_t i = 0; i < others; ++i) {
    planning::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.start = stations[2 * i];
    r.goal = stations[2 * i + 1];
    r.release_time = others == 0 ? 0.0 : spread_s * static_cast<double>(i) / static_cast<double>(others);
    requests.push_back(r);
  }
  s->release = spread_s / 2.0;
  planning::FleetPlanner planner(planning::TimeWindowPlanner::Configuration(map, track::Kinematics{}));
  planning::FleetOptions options;
  options.time_limit_s = 600.0;
  s->fleet = std::make_unique<planning::FleetPlan>(planner.plan(requests, options));
  s->planned = s->fleet->succeeded;
  const auto& table = s->fleet->reservations;
  for (std::size_t i = 2 * others; s->queries.size() < 64 && i + 1 < stations.size(); i += 2) {
    const auto start = stations[i];
    const auto goal = stations[i + 1];
    // The query robot stands at its start: take starts nobody else uses (the
    // others were planned without it) and goals nobody parks on.
    if (!table.stationHolds(start).empty() || table.permanentHold(goal)) continue;
    s->queries.emplace_back(start, goal);
  }
  slot = std::move(s);
  return slot.get();
}

void singleRobot(benchmark::State& state, const std::string& map_file, bool warm,
                 double spread_s = 0.0,
                 planning::TimeWindowPlanner::Heuristic heuristic =
                     planning::TimeWindowPlanner::Heuristic::Stations) {
  const std::size_t others = static_cast<std::size_t>(state.range(0));
  const Scene* s = scene(map_file, others, spread_s);
  if (s == nullptr) {
    state.SkipWithError(("absent: ../shared/data/" + map_file).c_str());
    return;
  }
  const auto& map = s->grid.track;
  const auto kinematics = track::Kinematics{};
  planning::TimeWindowPlanner planner(
      planning::TimeWindowPlanner::Configuration(map, kinematics, {}, heuristic));
  const routing::ClassicDijkstra classic(map, kinematics);

  // The classic Dijkstra on the same queries, in this run.
  const auto classic_start = Clock::now();
  std::size_t classic_runs = 0;
  while (classic_runs < s->queries.size() * 2) {
    const auto& q = s->queries[classic_runs % s->queries.size()];
    benchmark::DoNotOptimize(classic.fastest(q.first, q.second));
    ++classic_runs;
  }
  const double classic_s =
      std::chrono::duration<double>(Clock::now() - classic_start).count() / classic_runs;

  if (warm) {
    for (const auto& q : s->queries) benchmark::DoNotOptimize(planner.lowerBound(q.first, q.second));
  }
  std::size_t index = 0;
  std::size_t expansions = 0;
  std::size_t succeeded = 0;
  std::size_t runs = 0;
  double planner_s = 0.0;
  for (auto _ : state) {
    const auto& q = s->queries[index++ % s->queries.size()];
    if (!warm) {
      state.PauseTiming();
      planner.clearGoalCache();
      state.ResumeTiming();
    }
    planning::Request request;
    request.robot = 100000;
    request.start = q.first;
    request.goal = q.second;
    request.release_time = s->release;
    const auto t0 = Clock::now();
    const auto result = planner.plan(request, s->fleet->reservations);
    planner_s += std::chrono::duration<double>(Clock::now() - t0).count();
    ++runs;
    expansions += result.expansions;
    succeeded += result ? 1 : 0;
    benchmark::DoNotOptimize(result.itinerary.arrival);
  }
  state.counters["classic_ms"] = classic_s * 1e3;
  state.counters["ratio"] = runs == 0 ? 0.0 : (planner_s / runs) / classic_s;
  state.counters["expansions"] = runs == 0 ? 0.0 : static_cast<double>(expansions) / runs;
  state.counters["success"] = runs == 0 ? 0.0 : static_cast<double>(succeeded) / runs;
  state.counters["others_planned"] = static_cast<double>(s->planned);
  state.counters["stations"] = static_cast<double>(map.stationCount());
}

void BM_SingleRobot_Fab20k_Warm(benchmark::State& state) { singleRobot(state, "fab/fab20k.map", true); }
void BM_SingleRobot_Fab20k_Cold(benchmark::State& state) { singleRobot(state, "fab/fab20k.map", false); }
void BM_SingleRobot_Den520d_Warm(benchmark::State& state) { singleRobot(state, "mapf/dev/den520d.map", true); }
void BM_SingleRobot_Den520d_Cold(benchmark::State& state) { singleRobot(state, "mapf/dev/den520d.map", false); }

// The turn-aware per-arc bound (TimeWindowPlanner::Heuristic::Arcs).
constexpr auto kArcs = planning::TimeWindowPlanner::Heuristic::Arcs;
void BM_SingleRobot_Fab20k_Arcs_Warm(benchmark::State& state) {
  singleRobot(state, "fab/fab20k.map", true, 0.0, kArcs);
}
void BM_SingleRobot_Fab20k_Arcs_Cold(benchmark::State& state) {
  singleRobot(state, "fab/fab20k.map", false, 0.0, kArcs);
}
void BM_SingleRobot_Den520d_Arcs_Warm(benchmark::State& state) {
  singleRobot(state, "mapf/dev/den520d.map", true, 0.0, kArcs);
}
void BM_SingleRobot_Den520d_Arcs_Cold(benchmark::State& state) {
  singleRobot(state, "mapf/dev/den520d.map", false, 0.0, kArcs);
}

// Lighter traffic: the others released one every 3.6 s over an hour, the
// query robot at 30 min (tasks arriving every few seconds).
void BM_SingleRobot_Fab20k_Stream_Warm(benchmark::State& state) {
  singleRobot(state, "fab/fab20k.map", true, 3600.0);
}
void BM_SingleRobot_Den520d_Stream_Warm(benchmark::State& state) {
  singleRobot(state, "mapf/dev/den520d.map", true, 3600.0);
}

BENCHMARK(BM_SingleRobot_Fab20k_Warm)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Fab20k_Cold)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Den520d_Warm)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Den520d_Cold)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Fab20k_Arcs_Warm)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Fab20k_Arcs_Cold)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Den520d_Arcs_Warm)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Den520d_Arcs_Cold)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Fab20k_Stream_Warm)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SingleRobot_Den520d_Stream_Warm)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_Fleet_Fab20k(benchmark::State& state) {
  const std::string path = sharedPath("fab/fab20k.map");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  static const track::MovingAiMap grid = track::loadMovingAiMap(path, 1.0);
  const auto& map = grid.track;
  const std::size_t robots = static_cast<std::size_t>(state.range(0));
  std::mt19937 random(7);
  std::vector<common::StationIndex> stations = endpoints(map);
  std::shuffle(stations.begin(), stations.end(), random);
  std::vector<planning::Request> requests;
  for (std::size_t i = 0; i < robots; ++i) {
    planning::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.priority = 1 + static_cast<int>(i % 3);
    r.start = stations[2 * i];
    r.goal = stations[2 * i + 1];
    requests.push_back(r);
  }
  const auto kinematics = track::Kinematics{};
  std::size_t succeeded = 0;
  std::size_t expansions = 0;
  double sum_of_arrivals = 0.0;
  std::size_t violations = 0;
  bool validated = false;
  double total_s = 0.0;
  std::size_t runs = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    planning::FleetPlanner planner(planning::TimeWindowPlanner::Configuration(map, kinematics));
    planning::FleetOptions options;
    options.time_limit_s = 600.0;
    const planning::FleetPlan plan = planner.plan(requests, options);
    total_s += std::chrono::duration<double>(Clock::now() - t0).count();
    ++runs;
    succeeded = plan.succeeded;
    expansions = plan.expansions;
    sum_of_arrivals = plan.sum_of_arrivals;
    if (!validated) {
      state.PauseTiming();
      violations = validation::validate(map, kinematics, plan.itineraries()).violations.size();
      validated = true;
      state.ResumeTiming();
    }
  }
  state.counters["robots"] = static_cast<double>(robots);
  state.counters["planned"] = static_cast<double>(succeeded);
  state.counters["per_robot_ms"] = runs == 0 ? 0.0 : total_s / runs / robots * 1e3;
  state.counters["expansions"] = static_cast<double>(expansions);
  state.counters["sum_of_arrivals_s"] = sum_of_arrivals;
  state.counters["violations"] = static_cast<double>(violations);
}

BENCHMARK(BM_Fleet_Fab20k)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(3);

void mapf(benchmark::State& state, const std::string& name) {
  const std::string map_path = sharedPath("mapf/dev/" + name + ".map");
  const std::string scen_path = sharedPath("mapf/dev/" + name + "-random-1.scen");
  if (!std::filesystem::exists(map_path) || !std::filesystem::exists(scen_path)) {
    state.SkipWithError(("absent: ../shared/data/mapf/dev/" + name).c_str());
    return;
  }
  const track::MovingAiMap grid = track::loadMovingAiMap(map_path, 1.0);
  const auto agents = track::loadMovingAiScenario(scen_path, static_cast<std::size_t>(state.range(0)));
  planning::MapfResult result;
  for (auto _ : state) {
    result = planning::solveMapf(grid, agents);
    benchmark::DoNotOptimize(result.soc);
  }
  const auto report = validation::validate(grid.track, planning::mapfKinematics(), result.itineraries,
                                           {}, validation::ValidatorOptions::mapf());
  state.counters["agents"] = static_cast<double>(agents.size());
  state.counters["solved"] = result.solved ? 1.0 : 0.0;
  state.counters["failures"] = static_cast<double>(result.failures);
  state.counters["soc"] = static_cast<double>(result.soc);
  state.counters["soc_ratio"] = result.socRatio();
  state.counters["makespan"] = static_cast<double>(result.makespan);
  state.counters["attempts"] = static_cast<double>(result.attempts);
  state.counters["violations"] = static_cast<double>(report.violations.size());
}

void BM_Mapf_Warehouse(benchmark::State& state) { mapf(state, "warehouse-10-20-10-2-1"); }
void BM_Mapf_Den520d(benchmark::State& state) { mapf(state, "den520d"); }

BENCHMARK(BM_Mapf_Warehouse)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Mapf_Den520d)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();

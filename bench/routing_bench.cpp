// The classic Dijkstra baseline (issue 2) on the Moving AI map den520d
// (../shared/data/mapf/dev/den520d.map, 28k stations) and the 20,000-station
// fab network (../shared/data/fab/fab20k.map), both with 1 m cells and the
// default kinematics (L_a 0.4 m, L_n 0.5 m, v_s 1, v_g 0.5, 30°).
//
// The query benchmarks cycle through the same 32 seeded station pairs, drawn
// from the largest connected component, one query per iteration: the Time
// (and CPU) column is the single-query time later issues compare against.
// Build times of the search structures are reported separately.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/routing/goal_distance_table.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

namespace {

using namespace rail_planner;
using common::StationIndex;
using routing::ClassicDijkstra;
using routing::Route;

constexpr int kPairs = 32;

struct BenchMap {
  track::MovingAiMap grid;
  std::vector<std::pair<StationIndex, StationIndex>> pairs;  // within the largest component
};

/// The stations of the largest connected component.
std::vector<StationIndex> largestComponent(const track::TrackMap& map) {
  std::vector<int> component(map.stationCount(), -1);
  std::vector<StationIndex> best;
  int next_id = 0;
  for (StationIndex seed = 0; seed < map.stationCount(); ++seed) {
    if (component[seed] >= 0) continue;
    std::vector<StationIndex> members{seed};
    component[seed] = next_id;
    for (std::size_t i = 0; i < members.size(); ++i) {
      for (const track::Adjacent& adjacent : map.neighbours(members[i])) {
        if (component[adjacent.station] < 0) {
          component[adjacent.station] = next_id;
          members.push_back(adjacent.station);
        }
      }
    }
    if (members.size() > best.size()) best = std::move(members);
    ++next_id;
  }
  return best;
}

/// Loads a map of ../shared/data once; nullptr when the file is absent.
const BenchMap* benchMap(const std::string& relative) {
  static std::map<std::string, std::unique_ptr<BenchMap>> cache;
  const auto found = cache.find(relative);
  if (found != cache.end()) return found->second.get();
  const std::string path = std::string(SHARED_DATA_DIR) + "/" + relative;
  std::unique_ptr<BenchMap> loaded;
  if (std::filesystem::exists(path)) {
    loaded = std::make_unique<BenchMap>();
    loaded->grid = track::loadMovingAiMap(path, 1.0);
    const std::vector<StationIndex> stations = largestComponent(loaded->grid.track);
    std::mt19937 rng(20240611);
    std::uniform_int_distribution<std::size_t> pick(0, stations.size() - 1);
    while (loaded->pairs.size() < static_cast<std::size_t>(kPairs)) {
      const StationIndex from = stations[pick(rng)];
      const StationIndex to = stations[pick(rng)];
      if (from != to) loaded->pairs.emplace_back(from, to);
    }
  }
  return (cache[relative] = std::move(loaded)).get();
}

const ClassicDijkstra* dijkstraFor(const std::string& relative, const BenchMap& map) {
  static std::map<std::string, std::unique_ptr<ClassicDijkstra>> cache;
  auto& slot = cache[relative];
  if (!slot) slot = std::make_unique<ClassicDijkstra>(map.grid.track, track::Kinematics{});
  return slot.get();
}

bool requireMap(benchmark::State& state, const BenchMap* map, const std::string& relative) {
  if (map != nullptr) return true;
  state.SkipWithError(("../shared/data/" + relative + " is absent").c_str());
  return false;
}

/// One query per iteration, cycling through the pairs (the iteration counts
/// below are multiples of kPairs, so every pair weighs the same): the Time
/// column is the time of one query.
template <class Query>
void runQueries(benchmark::State& state, const BenchMap& map, Query query) {
  std::size_t next = 0;
  double found = 0.0;
  double cost = 0.0;
  for (auto _ : state) {
    const auto& [from, to] = map.pairs[next];
    next = (next + 1) % map.pairs.size();
    const Route route = query(from, to);
    found += route.found ? 1.0 : 0.0;
    cost += route.cost;
    benchmark::DoNotOptimize(route);
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["stations"] = static_cast<double>(map.grid.track.stationCount());
  state.counters["found_fraction"] = found / iterations;
  state.counters["mean_cost"] = cost / iterations;
}

void BM_ClassicShortestByLength(benchmark::State& state, const std::string& relative) {
  const BenchMap* map = benchMap(relative);
  if (!requireMap(state, map, relative)) return;
  const ClassicDijkstra& dijkstra = *dijkstraFor(relative, *map);
  runQueries(state, *map, [&](StationIndex from, StationIndex to) {
    return dijkstra.shortestByLength(from, to);
  });
}

void BM_ClassicFastest(benchmark::State& state, const std::string& relative) {
  const BenchMap* map = benchMap(relative);
  if (!requireMap(state, map, relative)) return;
  const ClassicDijkstra& dijkstra = *dijkstraFor(relative, *map);
  runQueries(state, *map,
             [&](StationIndex from, StationIndex to) { return dijkstra.fastest(from, to); });
}

/// Building the graph views and the arc-state graph, once per map.
void BM_ClassicBuild(benchmark::State& state, const std::string& relative) {
  const BenchMap* map = benchMap(relative);
  if (!requireMap(state, map, relative)) return;
  for (auto _ : state) {
    ClassicDijkstra dijkstra(map->grid.track, track::Kinematics{});
    benchmark::DoNotOptimize(dijkstra);
  }
  state.counters["stations"] = static_cast<double>(map->grid.track.stationCount());
}

/// One goal distance table (a full reverse Dijkstra) per iteration, the
/// table and heap reused as the planner's cache does; goals cycle through the
/// pairs' goals.
void BM_GoalDistanceTableBuild(benchmark::State& state, const std::string& relative) {
  const BenchMap* map = benchMap(relative);
  if (!requireMap(state, map, relative)) return;
  routing::GoalDistanceBuilder builder(map->grid.track, track::Kinematics{});
  routing::GoalDistanceTable table;
  std::size_t next = 0;
  for (auto _ : state) {
    builder.build(map->pairs[next].second, table);
    next = (next + 1) % map->pairs.size();
    benchmark::DoNotOptimize(table);
  }
  double reachable = 0.0;
  for (const double h : table.values()) reachable += h != common::kInfiniteTime ? 1.0 : 0.0;
  state.counters["stations"] = static_cast<double>(map->grid.track.stationCount());
  state.counters["reachable"] = reachable;
}

const std::string kDen520d = "mapf/dev/den520d.map";
const std::string kFab20k = "fab/fab20k.map";

BENCHMARK_CAPTURE(BM_ClassicShortestByLength, den520d, kDen520d)
    ->Iterations(20 * kPairs)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClassicShortestByLength, fab20k, kFab20k)
    ->Iterations(20 * kPairs)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClassicFastest, den520d, kDen520d)
    ->Iterations(8 * kPairs)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClassicFastest, fab20k, kFab20k)
    ->Iterations(20 * kPairs)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClassicBuild, den520d, kDen520d)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClassicBuild, fab20k, kFab20k)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GoalDistanceTableBuild, den520d, kDen520d)
    ->Iterations(20 * kPairs)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GoalDistanceTableBuild, fab20k, kFab20k)
    ->Iterations(20 * kPairs)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

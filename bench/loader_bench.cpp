// Load times of the track loaders: the Moving AI maps den520d (28k stations)
// and fab20k (20k stations) from ../shared/data, and the shipped
// config/workshop_demo.yaml (288 stations, raster form). Files are read from
// disk every iteration, as a caller would.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace {

using namespace rail_planner;

void loadMap(benchmark::State& state, const std::string& relative) {
  const std::string path = std::string(SHARED_DATA_DIR) + "/" + relative;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("absent: ../shared/data/" + relative).c_str());
    return;
  }
  std::size_t stations = 0;
  for (auto _ : state) {
    const track::MovingAiMap map = track::loadMovingAiMap(path);
    stations = map.track.stationCount();
    benchmark::DoNotOptimize(stations);
  }
  state.counters["stations"] = static_cast<double>(stations);
}

void BM_LoadDen520d(benchmark::State& state) { loadMap(state, "mapf/dev/den520d.map"); }
void BM_LoadFab20k(benchmark::State& state) { loadMap(state, "fab/fab20k.map"); }

void BM_LoadWorkshopDemo(benchmark::State& state) {
  const std::string path = std::string(TEST_DATA_DIR) + "/workshop_demo.yaml";
  std::size_t stations = 0;
  for (auto _ : state) {
    const track::WorkshopConfig config = track::loadWorkshopConfig(path);
    stations = config.track.stationCount();
    benchmark::DoNotOptimize(stations);
  }
  state.counters["stations"] = static_cast<double>(stations);
}

void BM_LoadDen520dScenario(benchmark::State& state) {
  const std::string path = std::string(SHARED_DATA_DIR) + "/mapf/dev/den520d-random-1.scen";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("absent: ../shared/data/mapf/dev/den520d-random-1.scen");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(track::loadMovingAiScenario(path, static_cast<std::size_t>(state.range(0))));
  }
}

BENCHMARK(BM_LoadDen520d)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadFab20k)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadWorkshopDemo)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LoadDen520dScenario)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

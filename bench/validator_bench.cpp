// validation::validate() at fleet scale on the 20,000-station fab network
// (../shared/data/fab/fab20k.map, 1 m cells): N robots × 200 visits each,
// random walks timed by timing::computeRouteTiming. "crowded": departures
// within one hour, robots park at their goals (many violations to find);
// "spread": one robot every 1000 s, none parks (conflict-free, all sweeps run).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <random>

#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace {

using namespace rail_planner;

const track::MovingAiMap* fab() {
  static const std::unique_ptr<track::MovingAiMap> map = [] {
    const std::string path = std::string(SHARED_DATA_DIR) + "/fab/fab20k.map";
    if (!std::filesystem::exists(path)) return std::unique_ptr<track::MovingAiMap>();
    return std::make_unique<track::MovingAiMap>(track::loadMovingAiMap(path, 1.0));
  }();
  return map.get();
}

std::vector<timing::Itinerary> fleet(const track::TrackMap& map, const track::Kinematics& k,
                                     int robots, int visits, bool crowded) {
  std::mt19937 rng(42);
  const timing::WindowModel model(k);
  std::uniform_real_distribution<double> depart(0.0, 3600.0);
  std::vector<timing::Itinerary> out;
  for (int r = 0; r < robots; ++r) {
    std::vector<common::StationIndex> route{static_cast<common::StationIndex>(rng() % map.stationCount())};
    while (static_cast<int>(route.size()) < visits) {
      const auto& next = map.neighbours(route.back());
      std::vector<common::StationIndex> options;
      for (const auto& a : next) {
        if (route.size() < 2 || a.station != route[route.size() - 2]) options.push_back(a.station);
      }
      if (options.empty()) options.push_back(next.front().station);  // dead end: reverse
      route.push_back(options[rng() % options.size()]);
    }
    const double departure = crowded ? depart(rng) : 1000.0 * r;
    const auto timing = timing::computeRouteTiming(map, model, route, departure, {}, crowded);
    timing::Itinerary it;
    it.robot = r;
    for (const auto& w : timing.stations) it.visits.push_back({w.station, w.t_in, w.t_out});
    out.push_back(std::move(it));
  }
  return out;
}

void BM_Validate(benchmark::State& state, bool crowded) {
  const track::MovingAiMap* map = fab();
  if (map == nullptr) {
    state.SkipWithError("../shared/data/fab/fab20k.map is absent");
    return;
  }
  const track::Kinematics kinematics;  // L_a 0.4, L_n 0.5: fits 1 m cells
  const auto plan = fleet(map->track, kinematics, static_cast<int>(state.range(0)), 200, crowded);
  std::size_t violations = 0;
  std::size_t visits = 0;
  for (auto _ : state) {
    const auto report = validation::validate(map->track, kinematics, plan);
    violations = report.violations.size();
    visits = report.visits_checked;
    benchmark::DoNotOptimize(report);
  }
  state.counters["robots"] = static_cast<double>(plan.size());
  state.counters["visits"] = static_cast<double>(visits);
  state.counters["violations"] = static_cast<double>(violations);
  state.counters["visits_per_s"] =
      benchmark::Counter(static_cast<double>(visits), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK_CAPTURE(BM_Validate, spread, false)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Validate, crowded, true)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

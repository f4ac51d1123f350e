// sim::Simulator: deliveries per hour against fleet size, with the dispatcher
// (regret insertion + local search) and with the greedy nearest-idle
// baseline, the same seeds side by side; simulated hours per wall-clock
// second; the dispatcher's time per call (each notification, fault and
// repair is a reassignment of everything not started).
//  * demo: config/workshop_demo.yaml with the depots, materials and dwell of
//    config/tasks/demo_tasks.yaml; its 6 robots, then robots parked on free
//    junctions (sim::withFleet); 10, 50 and 200 robots.
//  * fab:  ../shared/data/fab/fab20k.map (20,424 stations, 1 m cells,
//    track::Kinematics defaults; skipped when absent): 16 depots on junction
//    cells (3 or more neighbours), 4 materials, each depot stocking 2; 600
//    load ports (spur ends) receive the notifications; robots parked on free
//    cells of two neighbours; 10, 50, 200 and 1,000 robots.
// Work: Poisson notifications at 8 per robot and hour (more than a fleet
// serves on the demo: the fleet is the bottleneck), 1 to 3 units; breakdowns
// with MTBF 2 h and MTTR 120 s. Fleets of 200 and more plan on a rolling
// horizon of 60 s. Simulated time (kept short for the large fleets so that
// the whole program runs in minutes): 1 h for 10 robots, 0.5 h for 50,
// 0.25 h for 200, 0.1 h (6 min) for 1,000. The first minutes fill the
// pipeline, so short runs understate the steady throughput; compare the two
// dispatchers within a row, not rows of different lengths.
// Each run is one iteration (the simulation is deterministic for its seed).
// RAIL_PLANNER_BENCH_SIM_TRACE=DIR writes each run's trace (JSON lines) to
// DIR/<layout>_<robots>_<dispatcher>.jsonl, to trace one row (pick it with
// --benchmark_filter) without the whole program.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "rail_planner/sim/simulator.hpp"
#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace {

using namespace rail_planner;

/// 0: demo, 1: fab; nullptr when the fab map is absent.
const sim::SimScenario* base(int which) {
  static std::map<int, std::unique_ptr<sim::SimScenario>> scenarios;
  auto& slot = scenarios[which];
  if (slot) return slot.get();
  auto s = std::make_unique<sim::SimScenario>();
  if (which == 0) {
    s->workshop = track::loadWorkshopConfig(std::string(TEST_DATA_DIR) + "/workshop_demo.yaml");
    s->delivery = tasks::loadTaskConfig(std::string(TEST_DATA_DIR) + "/tasks/demo_tasks.yaml", s->workshop).setup;
  } else {
    const std::string path = std::string(SHARED_DATA_DIR) + "/fab/fab20k.map";
    if (!std::filesystem::exists(path)) return nullptr;
    s->workshop.name = "fab20k";
    s->workshop.track = track::loadMovingAiMap(path, 1.0).track;
    const track::TrackMap& map = s->workshop.track;
    std::vector<common::StationIndex> junctions, ports;
    for (common::StationIndex i = 0; i < map.stationCount(); ++i) {
      const std::size_t degree = map.neighbours(i).size();
      if (degree >= 3) junctions.push_back(i);
      if (degree == 1) ports.push_back(i);
    }
    const std::vector<std::string> materials = {"m0", "m1", "m2", "m3"};
    for (const auto& m : materials) s->delivery.materials.push_back({m, 6.0});
    for (std::size_t d = 0; d < 16 && !junctions.empty(); ++d) {
      s->delivery.depots.push_back({junctions[d * junctions.size() / 16], {materials[d % 4], materials[(d + 1) % 4]}});
    }
    std::mt19937_64 rng(7);
    for (std::size_t i = ports.size(); i > 1; --i) std::swap(ports[i - 1], ports[rng() % i]);
    ports.resize(std::min<std::size_t>(600, ports.size()));
    s->workstations = ports;
    s->delivery.dwell = {20.0, 15.0};
    track::RobotSpec payload;
    payload.payload_kg = 40.0;
    s->workshop.fleet = {payload};  // withFleet takes the payload from here
  }
  slot = std::move(s);
  return slot.get();
}

double hoursFor(std::size_t robots) {
  if (robots <= 10) return 1.0;
  if (robots <= 50) return 0.5;
  if (robots <= 200) return 0.25;
  return 0.1;
}

void BM_Simulate(benchmark::State& state) {
  const sim::SimScenario* b = base(static_cast<int>(state.range(0)));
  if (b == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  const auto robots = static_cast<std::size_t>(state.range(1));
  sim::SimScenario scenario = *b;
  try {
    scenario.delivery = sim::withFleet(scenario.workshop, scenario.delivery, robots);
  } catch (const std::invalid_argument& e) {
    state.SkipWithError(e.what());
    return;
  }
  scenario.workshop.fleet.clear();  // the session's robots are the setup's
  scenario.rate_per_hour = 8.0 * static_cast<double>(robots);
  sim::SimulatorOptions o;
  o.hours = hoursFor(robots);
  o.seed = 42;
  o.dispatcher = state.range(2) == 0 ? tasks::Algorithm::RegretLocalSearch : tasks::Algorithm::Greedy;
  o.faults.mtbf_s = 7200.0;
  o.faults.mttr_s = 120.0;
  o.dispatch_max_evaluations = 20000;
  o.dispatch_max_rounds = 5;
  if (robots >= 200) o.horizon_s = 60.0;
  std::ofstream trace;
  if (const char* dir = std::getenv("RAIL_PLANNER_BENCH_SIM_TRACE")) {
    const std::string path = std::string(dir) + "/" + (state.range(0) == 0 ? "demo" : "fab") + "_" +
                             std::to_string(robots) + "_" + (state.range(2) == 0 ? "dispatcher" : "greedy") + ".jsonl";
    trace.open(path);
    if (!trace) {
      state.SkipWithError(("cannot write " + path).c_str());
      return;
    }
    o.trace = &trace;
  }
  sim::SimResult r;
  for (auto _ : state) r = sim::Simulator(scenario, o).run();
  const sim::SimMetrics& m = r.metrics;
  state.counters["sim_h"] = m.hours;
  state.counters["throughput_h"] = m.throughput_per_hour;
  state.counters["done"] = static_cast<double>(m.deliveries_done);
  state.counters["released"] = static_cast<double>(m.deliveries_released);
  state.counters["deliv_mean_s"] = m.delivery_time_mean_s;
  state.counters["deliv_p95_s"] = m.delivery_time_p95_s;
  state.counters["sim_h_per_s"] = m.sim_hours_per_wall_s;
  state.counters["disp_calls"] = static_cast<double>(m.dispatcher_calls);
  state.counters["disp_med_ms"] = m.dispatcher_median_ms;
  state.counters["disp_mean_ms"] = m.dispatcher_mean_ms;
  state.counters["plan_med_ms"] = m.planning_median_ms;
  state.counters["plan_p99_ms"] = m.planning_p99_ms;
  state.counters["faults"] = static_cast<double>(m.faults);
  state.counters["violations"] = static_cast<double>(m.safety_violations);
  state.counters["lost"] = static_cast<double>(m.deliveries_lost);
  state.SetLabel(std::string(state.range(0) == 0 ? "demo" : "fab") + " " +
                 (state.range(2) == 0 ? "dispatcher" : "greedy"));
}

void args(benchmark::internal::Benchmark* b) {
  for (const int robots : {10, 50, 200}) {
    for (const int algorithm : {0, 1}) b->Args({0, robots, algorithm});
  }
  for (const int robots : {10, 50, 200, 1000}) {
    for (const int algorithm : {0, 1}) b->Args({1, robots, algorithm});
  }
}

BENCHMARK(BM_Simulate)->Apply(args)->Iterations(1)->Unit(benchmark::kSecond)->ArgNames({"layout", "robots", "greedy"});

}  // namespace

BENCHMARK_MAIN();

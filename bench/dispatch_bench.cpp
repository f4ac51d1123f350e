// tasks::Dispatcher: the time of one assignment and of one reassignment, and
// the objective against the greedy nearest-idle baseline, on two layouts:
//  * demo: config/workshop_demo.yaml (288 stations; its 3 material stations
//    are the depots, its 36 workstations the destinations);
//  * fab:  ../shared/data/fab/fab20k.map (20,424 stations, 1 m cells, the
//    track::Kinematics defaults; skipped when absent): 16 depots spread over
//    the junction cells (3 or more neighbours), 600 load ports (spur cells)
//    as workstations, 4 materials, each depot stocking 2.
// Fleets of 10, 50 and 200 robots standing on random distinct stations,
// payload 40 kg; 3 notifications per robot (1..6 units of 6 kg, split into
// trips when heavier than a payload), released uniformly over 600 s; seeded.
//  * BM_Assign: everything from scratch at 0 s (budget 1 s, 100 rounds); the
//    counters give the dispatcher's and the greedy baseline's sum of
//    completion times side by side (gain_pct: how much lower the dispatcher's is).
//  * BM_AssignGreedy: the baseline's own time.
//  * BM_Reassign: on the assigned fleet, at 120 s (deliveries set off by then
//    are started), one new notification arrives; budget 50 ms, 20 rounds.
//    insert_median_ms: the part before the improvement (fix the started
//    deliveries, insert the new ones): a valid assignment is there by then.
//  * BM_FaultReassign: at 120 s the robot with the most deliveries breaks down.
//  * the *Greedy variants: the baseline (appends; a fault's deliveries only move).
// Each reassignment iteration works on a fresh copy of the assigned
// dispatcher (the copy is not timed: manual time covers the call only).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <tuple>

#include "rail_planner/tasks/dispatcher.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace {

using namespace rail_planner;
using Clock = std::chrono::steady_clock;

struct Layout {
  track::TrackMap map;
  track::Kinematics kinematics;
  std::vector<common::StationIndex> depots;
  std::vector<common::StationIndex> workstations;
};

/// 0: demo, 1: fab; nullptr when the fab map is absent.
const Layout* layout(int which) {
  static std::map<int, std::unique_ptr<Layout>> layouts;
  auto& slot = layouts[which];
  if (slot) return slot.get();
  auto l = std::make_unique<Layout>();
  if (which == 0) {
    const track::WorkshopConfig w =
        track::loadWorkshopConfig(std::string(TEST_DATA_DIR) + "/workshop_demo.yaml");
    l->map = w.track;
    l->kinematics = w.kinematics;
    for (common::StationIndex s = 0; s < l->map.stationCount(); ++s) {
      const auto kind = l->map.station(s).kind;
      if (kind == track::StationKind::MaterialStation) l->depots.push_back(s);
      if (kind == track::StationKind::Workstation) l->workstations.push_back(s);
    }
  } else {
    const std::string path = std::string(SHARED_DATA_DIR) + "/fab/fab20k.map";
    if (!std::filesystem::exists(path)) return nullptr;
    l->map = track::loadMovingAiMap(path, 1.0).track;
    std::vector<common::StationIndex> junctions, ports;
    for (common::StationIndex s = 0; s < l->map.stationCount(); ++s) {
      const std::size_t degree = l->map.neighbours(s).size();
      if (degree >= 3) junctions.push_back(s);
      if (degree == 1) ports.push_back(s);
    }
    for (std::size_t i = 0; i < 16 && !junctions.empty(); ++i) {
      l->depots.push_back(junctions[i * junctions.size() / 16]);
    }
    std::mt19937_64 rng(7);
    for (std::size_t i = ports.size(); i > 1; --i) std::swap(ports[i - 1], ports[rng() % i]);
    ports.resize(std::min<std::size_t>(600, ports.size()));
    l->workstations = ports;
  }
  slot = std::move(l);
  return slot.get();
}

struct Instance {
  tasks::DeliverySetup setup;
  std::vector<tasks::Notification> notifications;
};

Instance instance(const Layout& l, std::size_t robots, std::uint64_t seed) {
  Instance in;
  const std::vector<std::string> materials = {"m0", "m1", "m2", "m3"};
  for (const auto& m : materials) in.setup.materials.push_back({m, 6.0});
  for (std::size_t d = 0; d < l.depots.size(); ++d) {
    // With 3 depots (demo) each stocks all; with 16 (fab) each stocks two.
    if (l.depots.size() < 4) {
      in.setup.depots.push_back({l.depots[d], materials});
    } else {
      in.setup.depots.push_back({l.depots[d], {materials[d % 4], materials[(d + 1) % 4]}});
    }
  }
  std::mt19937_64 rng(seed);
  std::vector<common::StationIndex> stations(l.map.stationCount());
  for (common::StationIndex s = 0; s < stations.size(); ++s) stations[s] = s;
  for (std::size_t i = stations.size(); i > 1; --i) std::swap(stations[i - 1], stations[rng() % i]);
  for (std::size_t r = 0; r < robots; ++r) {
    const common::StationIndex s = stations[r % stations.size()];
    in.setup.robots.push_back({static_cast<common::RobotId>(r + 1), static_cast<int>(r % 10) + 1, s, s,
                               40.0, "r" + std::to_string(r + 1)});
  }
  in.setup.dwell = {20.0, 15.0};
  for (std::size_t n = 0; n < 3 * robots; ++n) {
    tasks::Notification note;
    note.id = static_cast<std::int64_t>(n + 1);
    note.workstation = l.workstations[rng() % l.workstations.size()];
    note.material = materials[rng() % materials.size()];
    note.quantity = 1 + static_cast<int>(rng() % 6);
    note.release_s = static_cast<double>(rng() % 600000) / 1000.0;
    in.notifications.push_back(note);
  }
  return in;
}

tasks::DispatchOptions assignOptions() {
  tasks::DispatchOptions o;
  o.time_budget_s = 1.0;
  o.max_rounds = 100;
  return o;
}

void BM_Assign(benchmark::State& state) {
  const Layout* l = layout(static_cast<int>(state.range(0)));
  if (l == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  const Instance in = instance(*l, static_cast<std::size_t>(state.range(1)), 42);
  tasks::DispatchOptions greedy_options = assignOptions();
  greedy_options.algorithm = tasks::Algorithm::Greedy;
  tasks::Dispatcher greedy(l->map, l->kinematics, in.setup, greedy_options);
  const tasks::Assignment g = greedy.addNotifications(in.notifications, 0.0);
  tasks::Assignment a;
  for (auto _ : state) {
    state.PauseTiming();
    tasks::Dispatcher d(l->map, l->kinematics, in.setup, assignOptions());  // travel tables: not timed
    state.ResumeTiming();
    a = d.addNotifications(in.notifications, 0.0);
    benchmark::DoNotOptimize(a);
  }
  state.counters["deliveries"] = static_cast<double>(a.deliveries);
  state.counters["sum_s"] = a.sum_of_completions;
  state.counters["greedy_sum_s"] = g.sum_of_completions;
  state.counters["gain_pct"] = 100.0 * (g.sum_of_completions - a.sum_of_completions) / g.sum_of_completions;
  state.counters["makespan_s"] = a.makespan;
  state.counters["greedy_makespan_s"] = g.makespan;
  state.counters["construction_ms"] = 1e3 * a.stats.construction_s;
  state.counters["construction_gain_pct"] =
      100.0 * (g.sum_of_completions - a.stats.construction_objective) / g.sum_of_completions;
  state.counters["evaluations"] = static_cast<double>(a.stats.evaluations);
  state.counters["rounds"] = static_cast<double>(a.stats.rounds);
  state.counters["budget_hit"] = a.stats.stop == tasks::StopReason::TimeBudget ? 1.0 : 0.0;
}

void BM_AssignGreedy(benchmark::State& state) {
  const Layout* l = layout(static_cast<int>(state.range(0)));
  if (l == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  const Instance in = instance(*l, static_cast<std::size_t>(state.range(1)), 42);
  tasks::DispatchOptions options;
  options.algorithm = tasks::Algorithm::Greedy;
  tasks::Assignment a;
  for (auto _ : state) {
    state.PauseTiming();
    tasks::Dispatcher d(l->map, l->kinematics, in.setup, options);
    state.ResumeTiming();
    a = d.addNotifications(in.notifications, 0.0);
    benchmark::DoNotOptimize(a);
  }
  state.counters["sum_s"] = a.sum_of_completions;
}

enum class Event { Notification, Fault };

void reassign(benchmark::State& state, Event event, tasks::Algorithm algorithm) {
  const Layout* l = layout(static_cast<int>(state.range(0)));
  if (l == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  const std::size_t robots = static_cast<std::size_t>(state.range(1));
  const Instance in = instance(*l, robots, 42);
  tasks::DispatchOptions options = assignOptions();
  options.algorithm = algorithm;
  tasks::Dispatcher assigned(l->map, l->kinematics, in.setup, options);
  assigned.addNotifications(in.notifications, 0.0);
  options.time_budget_s = 0.05;
  options.max_rounds = 20;
  assigned.setOptions(options);
  common::RobotId busiest = 1;
  std::size_t most = 0;
  for (const auto& r : assigned.assignment().robots) {
    if (r.deliveries.size() > most) {
      most = r.deliveries.size();
      busiest = r.robot;
    }
  }
  std::mt19937_64 rng(99);
  std::vector<double> ms, insert_ms;
  double moved = 0.0, sum = 0.0;
  std::int64_t id = 1000000;
  for (auto _ : state) {
    tasks::Dispatcher copy = assigned;  // not timed (manual time)
    tasks::Notification note{++id, l->workstations[rng() % l->workstations.size()], "m1", 2, 120.0,
                             std::nullopt};
    const auto t0 = Clock::now();
    const tasks::Assignment& a =
        event == Event::Fault ? copy.robotFaulted(busiest, 120.0) : copy.addNotifications({note}, 120.0);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(seconds);
    ms.push_back(1e3 * seconds);
    insert_ms.push_back(1e3 * a.stats.construction_s);
    moved += static_cast<double>(a.stats.reassigned);
    sum = a.sum_of_completions;
  }
  std::sort(ms.begin(), ms.end());
  std::sort(insert_ms.begin(), insert_ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["insert_median_ms"] = insert_ms[insert_ms.size() / 2];
  state.counters["max_ms"] = ms.back();
  state.counters["reassigned"] = moved / static_cast<double>(ms.size());
  state.counters["sum_s"] = sum;
}

void BM_Reassign(benchmark::State& s) { reassign(s, Event::Notification, tasks::Algorithm::RegretLocalSearch); }
void BM_ReassignGreedy(benchmark::State& s) { reassign(s, Event::Notification, tasks::Algorithm::Greedy); }
void BM_FaultReassign(benchmark::State& s) { reassign(s, Event::Fault, tasks::Algorithm::RegretLocalSearch); }
void BM_FaultReassignGreedy(benchmark::State& s) { reassign(s, Event::Fault, tasks::Algorithm::Greedy); }

// Args: layout (0 demo, 1 fab), robots.
#define RAIL_PLANNER_DISPATCH_ARGS \
  ArgNames({"fab", "robots"})->Args({0, 10})->Args({0, 50})->Args({0, 200})->Args({1, 10})->Args({1, 50})->Args({1, 200})
BENCHMARK(BM_Assign)->RAIL_PLANNER_DISPATCH_ARGS->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AssignGreedy)->RAIL_PLANNER_DISPATCH_ARGS->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reassign)->RAIL_PLANNER_DISPATCH_ARGS->Iterations(20)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReassignGreedy)->RAIL_PLANNER_DISPATCH_ARGS->Iterations(20)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FaultReassign)->RAIL_PLANNER_DISPATCH_ARGS->Iterations(20)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FaultReassignGreedy)->RAIL_PLANNER_DISPATCH_ARGS->Iterations(20)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

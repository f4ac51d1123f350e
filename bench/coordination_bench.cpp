// Re-coordination time after one event in a coordinated fleet on the
// 20,000-station fab network (../shared/data/fab/fab20k.map, 1 m cells,
// L_a 0.4 m, L_n 0.5 m, v_s 1 m/s, v_g 0.5 m/s: the track::Kinematics defaults):
//  * BM_Late:  a robot underway is late by 20 s at the next station ahead;
//  * BM_Fault: a robot underway breaks down where it is (its station or
//    segment closed), everyone crossing it re-coordinated.
// Fleets of 100 and 1,000 robots between load ports (the spur cells),
// coordinated once (not timed), in two traffic patterns: "stream", one task
// released per second (DESIGN.md: tasks arriving every second), and "burst",
// every robot released at 0 s (a jam: the worst case). Each iteration applies
// one event to a fresh copy of the coordinated state (the copy is not timed:
// manual time covers the event call only), at half way through the event
// robot's trip; the event's robot changes from one iteration to the next.
// Counters: the median, 99th percentile and maximum of the event times over
// the iterations (ms) and the mean number of robots the event re-coordinated.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <random>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

namespace {

using namespace rail_planner;
using Clock = std::chrono::steady_clock;

struct Fleet {
  track::MovingAiMap grid;
  std::unique_ptr<coordination::Coordinator> coordinator;
  std::vector<std::pair<common::RobotId, common::Time>> events;  // robot, half way through its trip
  double coordinate_s = 0.0;
  std::size_t decisions = 0;
};

const Fleet* fleet(std::size_t robots, double spacing_s) {
  static std::map<std::pair<std::size_t, double>, std::unique_ptr<Fleet>> fleets;
  auto& slot = fleets[{robots, spacing_s}];
  if (slot) return slot.get();
  const std::string path = std::string(SHARED_DATA_DIR) + "/fab/fab20k.map";
  if (!std::filesystem::exists(path)) return nullptr;
  auto f = std::make_unique<Fleet>();
  f->grid = track::loadMovingAiMap(path, 1.0);
  const auto& map = f->grid.track;
  std::vector<common::StationIndex> ports;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.neighbours(s).size() == 1) ports.push_back(s);
  }
  std::mt19937 random(20240611);
  std::shuffle(ports.begin(), ports.end(), random);
  std::vector<coordination::Request> requests;
  for (std::size_t i = 0; i < robots && 2 * i + 1 < ports.size(); ++i) {
    coordination::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.priority = static_cast<int>(i % 10) + 1;
    r.start = ports[2 * i];
    r.goal = ports[2 * i + 1];
    r.release = spacing_s * static_cast<double>(i);
    requests.push_back(r);
  }
  f->coordinator = std::make_unique<coordination::Coordinator>(map, track::Kinematics{});
  const auto t0 = Clock::now();
  const auto report = f->coordinator->coordinate(requests);
  f->coordinate_s = std::chrono::duration<double>(Clock::now() - t0).count();
  f->decisions = report.decisions.size();
  for (const auto id : f->coordinator->robots()) {
    const auto& it = f->coordinator->itinerary(id);
    if (f->coordinator->status(id) != coordination::RobotStatus::Planned || it.visits.size() < 4) continue;
    f->events.emplace_back(id, 0.5 * (it.visits.front().t_out + it.arrival));
  }
  std::shuffle(f->events.begin(), f->events.end(), random);
  slot = std::move(f);
  return slot.get();
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(rank);
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (rank - static_cast<double>(lo));
}

enum class Event { Late, Fault };

void recoordinate(benchmark::State& state, Event event) {
  const Fleet* f = fleet(static_cast<std::size_t>(state.range(0)),
                        static_cast<double>(state.range(1)) / 1000.0);
  if (f == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  if (f->events.empty()) {
    state.SkipWithError("no robot underway");
    return;
  }
  std::vector<double> times_ms;
  std::size_t replanned = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    coordination::Coordinator copy = *f->coordinator;  // not timed (manual time)
    const auto [robot, when] = f->events[k++ % f->events.size()];
    common::StationIndex where = common::kNoStation;
    if (event == Event::Late) {
      for (const auto& visit : copy.itinerary(robot).visits) {
        if (visit.t_in >= when) {
          where = visit.station;
          break;
        }
      }
    }
    const auto t0 = Clock::now();
    const auto result = event == Event::Late ? copy.robotLate(robot, where, 20.0)
                                             : copy.robotFault(robot, when);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(seconds);
    times_ms.push_back(1e3 * seconds);
    replanned += result.replanned().size();
    benchmark::DoNotOptimize(result);
  }
  state.counters["median_ms"] = percentile(times_ms, 0.5);
  state.counters["per_replan_ms"] =
      replanned == 0 ? 0.0 : std::accumulate(times_ms.begin(), times_ms.end(), 0.0) / static_cast<double>(replanned);
  state.counters["p99_ms"] = percentile(times_ms, 0.99);
  state.counters["max_ms"] = percentile(times_ms, 1.0);
  state.counters["replanned_per_event"] =
      times_ms.empty() ? 0.0 : static_cast<double>(replanned) / static_cast<double>(times_ms.size());
  state.counters["robots"] = static_cast<double>(f->coordinator->robots().size());
  state.counters["coordinate_s"] = f->coordinate_s;
}

void BM_Late(benchmark::State& state) { recoordinate(state, Event::Late); }
void BM_Fault(benchmark::State& state) { recoordinate(state, Event::Fault); }

// Args: robots, release spacing in ms (1000: stream, 0: burst). 100 events
// per 100-robot setting, 20 per 1,000-robot one (an event there can
// re-coordinate hundreds of robots for tens of seconds; with 20 events the
// p99 is close to the worst).
#define RAIL_PLANNER_EVENT_BENCH(name)                                                        \
  BENCHMARK(name)->ArgNames({"robots", "spacing_ms"})->Args({100, 1000})->Args({100, 0})      \
      ->Iterations(100)->UseManualTime()->Unit(benchmark::kMillisecond);                     \
  BENCHMARK(name)->ArgNames({"robots", "spacing_ms"})->Args({1000, 1000})                    \
      ->Iterations(20)->UseManualTime()->Unit(benchmark::kMillisecond)
RAIL_PLANNER_EVENT_BENCH(BM_Late);
RAIL_PLANNER_EVENT_BENCH(BM_Fault);

}  // namespace

BENCHMARK_MAIN();

// Re-coordination time after one event in a coordinated fleet on the
// 20,000-station fab network (../shared/data/fab/fab20k.map, 1 m cells,
// L_a 0.4 m, L_n 0.5 m, v_s 1 m/s, v_g 0.5 m/s: the track::Kinematics defaults):
//  * BM_Late:  a robot underway is late by 20 s at the next station ahead;
//  * BM_Fault: a robot underway breaks down where it is (its station or
//    segment closed), everyone crossing it re-coordinated.
// Fleets of 100 and 1,000 robots between load ports (the spur cells), in two
// traffic patterns: "stream", one task released per second (DESIGN.md: tasks
// arriving every second), and "burst", every robot released at 0 s (a jam:
// the worst case). Two ways of coordinating:
//  * whole plans (horizon_s 0): coordinated once, conflict-free to the end;
//    the event comes half way through the event robot's trip;
//  * rolling horizon (horizon_s > 0, CoordinatorOptions::horizon_s): the
//    fleet is run the way a dispatcher runs it, advanceHorizon() every
//    horizon_s / 2 from 0 s to the event time T (half the release period for
//    a stream, 120 s for a burst), and the event comes at T to a robot
//    underway then. The rolls are not timed per event but reported
//    (roll_mean_ms, roll_max_ms: what the periodic tick costs).
// Each iteration applies one event to a fresh copy of the coordinated state
// (the copy is not timed: manual time covers the event call only); the
// event's robot changes from one iteration to the next. Counters: the median,
// 99th percentile and maximum of the event times over the iterations (ms) and
// the mean number of robots the event re-coordinated; held_at_event (robots
// standing without a plan when the events come) and, rolling,
// rolls_left_conflicts (what the rolls reported left: trapped stands).
//  * BM_LateChoice (issue 15 item 4): BM_Late at 300 and 1,000 robots. Built
//    where robotLate() compares "follow the pass order" with the rule
//    (timing/order_retiming.hpp exists), it also counts how often each
//    candidate was taken (follow_order, rule) and how often the order was
//    feasible (order_feasible); built at an earlier commit (the rule alone)
//    the same source times the rule, for a before / after in one run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <tuple>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

#if __has_include("rail_planner/timing/order_retiming.hpp")
#define RAIL_PLANNER_LATE_CHOICE 1
#else
#define RAIL_PLANNER_LATE_CHOICE 0
#endif

namespace {

using namespace rail_planner;
using Clock = std::chrono::steady_clock;

struct Fleet {
  track::MovingAiMap grid;
  std::unique_ptr<coordination::Coordinator> coordinator;
  std::vector<std::pair<common::RobotId, common::Time>> events;  // robot, when
  double coordinate_s = 0.0;
  std::size_t decisions = 0;
  std::vector<double> rolls_ms;  // rolling horizon: each advanceHorizon() up to the event time
  std::size_t rolls_left = 0;    // conflicts the rolls reported left (trapped stands)
  std::size_t held = 0;          // robots standing without a plan at the event time
};

const Fleet* fleet(std::size_t robots, double spacing_s, double horizon_s) {
  static std::map<std::tuple<std::size_t, double, double>, std::unique_ptr<Fleet>> fleets;
  auto& slot = fleets[{robots, spacing_s, horizon_s}];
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
    r.release_time = spacing_s * static_cast<double>(i);
    requests.push_back(r);
  }
  coordination::CoordinatorOptions options;
  const bool rolling = horizon_s > 0.0;
  if (rolling) options.horizon_s = horizon_s;
  f->coordinator = std::make_unique<coordination::Coordinator>(map, track::Kinematics{}, options);
  const auto t0 = Clock::now();
  const auto report = f->coordinator->coordinate(requests);
  f->coordinate_s = std::chrono::duration<double>(Clock::now() - t0).count();
  f->decisions = report.decisions.size();
  // Rolling horizon: run the dispatcher's tick up to the event time.
  const double event_time = spacing_s > 0.0 ? 0.5 * spacing_s * static_cast<double>(robots) : 120.0;
  if (rolling) {
    for (double t = 0.0; t <= event_time; t += 0.5 * horizon_s) {
      const auto r0 = Clock::now();
      const auto roll = f->coordinator->advanceHorizon(t);
      f->rolls_ms.push_back(1e3 * std::chrono::duration<double>(Clock::now() - r0).count());
      f->rolls_left += roll.conflicts_after.size();
    }
  }
  for (const auto id : f->coordinator->robots()) {
    if (f->coordinator->status(id) == coordination::RobotStatus::Held) ++f->held;
  }
  for (const auto id : f->coordinator->robots()) {
    const auto& it = f->coordinator->itinerary(id);
    if (f->coordinator->status(id) != coordination::RobotStatus::Planned || it.visits.size() < 4) continue;
    if (!rolling) {
      f->events.emplace_back(id, 0.5 * (it.visits.front().t_out + it.arrival));
    } else if (it.visits.front().t_out < event_time && it.visits[it.visits.size() - 2].t_in >= event_time) {
      f->events.emplace_back(id, event_time);
    }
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
                        static_cast<double>(state.range(1)) / 1000.0,
                        static_cast<double>(state.range(2)));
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
  std::size_t changed = 0;  // robots whose plan the event changed
#if RAIL_PLANNER_LATE_CHOICE
  coordination::LateFigures choices;
#endif
  for (auto _ : state) {
    coordination::Coordinator copy = *f->coordinator;  // not timed (manual time)
    const auto [robot, when] = f->events[k++ % f->events.size()];
    common::StationIndex where = common::kNoStation;
    if (event == Event::Late) {
      // The first station ahead, before the goal.
      const auto& visits = copy.itinerary(robot).visits;
      for (std::size_t i = 0; i + 1 < visits.size(); ++i) {
        if (visits[i].t_in >= when) {
          where = visits[i].station;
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
    changed += result.changes.size();
#if RAIL_PLANNER_LATE_CHOICE
    if (event == Event::Late) choices += result.late;
#endif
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
  if (!f->rolls_ms.empty()) {
    state.counters["roll_mean_ms"] =
        std::accumulate(f->rolls_ms.begin(), f->rolls_ms.end(), 0.0) / static_cast<double>(f->rolls_ms.size());
    state.counters["roll_max_ms"] = percentile(f->rolls_ms, 1.0);
    state.counters["rolls_left_conflicts"] = static_cast<double>(f->rolls_left);
  }
  state.counters["held_at_event"] = static_cast<double>(f->held);
  state.counters["changed_per_event"] =
      times_ms.empty() ? 0.0 : static_cast<double>(changed) / static_cast<double>(times_ms.size());
#if RAIL_PLANNER_LATE_CHOICE
  if (event == Event::Late) {
    state.counters["follow_order"] = static_cast<double>(choices.followed_order);
    state.counters["rule"] = static_cast<double>(choices.rule);
    state.counters["order_feasible"] = static_cast<double>(choices.order_feasible);
  }
#endif
}

void BM_Late(benchmark::State& state) { recoordinate(state, Event::Late); }
void BM_Fault(benchmark::State& state) { recoordinate(state, Event::Fault); }
void BM_LateChoice(benchmark::State& state) { recoordinate(state, Event::Late); }

// Args: robots, release spacing in ms (1000: stream, 0: burst), horizon in s
// (0: whole plans). 100 events per 100-robot setting and per rolling-horizon
// setting; 20 per 1,000-robot whole-plan one (an event there can re-coordinate
// hundreds of robots for tens of seconds; with 20 events the p99 is close to
// the worst).
#define RAIL_PLANNER_EVENT_BENCH(name)                                                         \
  BENCHMARK(name)->ArgNames({"robots", "spacing_ms", "horizon_s"})->Args({100, 1000, 0})      \
      ->Args({100, 0, 0})->Iterations(100)->UseManualTime()->Unit(benchmark::kMillisecond);   \
  BENCHMARK(name)->ArgNames({"robots", "spacing_ms", "horizon_s"})->Args({1000, 1000, 0})     \
      ->Iterations(20)->UseManualTime()->Unit(benchmark::kMillisecond);                       \
  BENCHMARK(name)->ArgNames({"robots", "spacing_ms", "horizon_s"})->Args({100, 1000, 60})     \
      ->Args({1000, 1000, 60})->Args({1000, 0, 60})->Iterations(100)->UseManualTime()         \
      ->Unit(benchmark::kMillisecond)
RAIL_PLANNER_EVENT_BENCH(BM_Late);
RAIL_PLANNER_EVENT_BENCH(BM_Fault);
// Args as above: 300 robots with whole plans and both at the rolling 60 s
// horizon, a stream (one release a second); 50 events each.
BENCHMARK(BM_LateChoice)->ArgNames({"robots", "spacing_ms", "horizon_s"})->Args({300, 1000, 0})
    ->Args({300, 1000, 60})->Args({1000, 1000, 60})->Iterations(50)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

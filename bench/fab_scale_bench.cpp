// Speed at 1,000 robots (issue 14, item 4) on two layouts of about 20,000
// stations: fab20k (../shared/data/fab/fab20k.map, 1 m cells, every segment
// two-way; endpoints: the load ports, the spur cells) and a generated one-way
// OHT fab (track::generateOhtLayout, 64 bays x 102 tool ports, seed 1:
// 20,360 stations; endpoints: the tool ports). Kinematics: the
// track::Kinematics defaults. Args: layout (0 fab20k, 1 oht).
//
//  * BM_OnePlan/layout/horizon_s: one timed plan against 1,000 robots'
//    reservations, as a ratio to one classic Dijkstra (fastest) on the same
//    graph and queries in the same run (warm goal tables). horizon_s 0: the
//    1,000 planned whole by the FleetPlanner, all released at 0 (the worst
//    case, as planning_bench); horizon_s 60: the table of the rolling fleet
//    below at 500 s (plans cut at the window), the query released then.
//    The ratio compares unlike work on purpose, as the issue states it: the
//    planner searches (station, arrival arc, pass class, safe interval)
//    states over time against the 1,000 robots' reservations, with its goal
//    table already built (warm: its build, about one breadth-first sweep of
//    the map per goal, is not timed); classic Dijkstra (Boost) searches arc
//    states on the empty track, with no heuristic, and stops at the goal. Counters:
//    expansions and generated (labels) per plan, and the mean arrival, which
//    a change that keeps the plans keeps.
//  * BM_FleetPlan/layout: a whole-fleet plan of 1,000 robots (FleetPlanner,
//    load port to load port, priorities 1-3), from scratch. Counters also:
//    the planner's expansions over the fleet and the sum of arrivals.
//  * BM_RollingFault/layout: the rolling fleet (1,000 robots, one released a
//    second, 60 s window rolled every 30 s from 0 s to 500 s, the validator on
//    the window after every roll); then a fault at 500 s to a robot underway,
//    on a fresh copy each iteration: median / p99 / max (ms). Counters also:
//    the rolls' mean / max (ms), conflict entries the rolls reported left
//    (conflicts_after), the validator's violations over all windows, robots
//    held at 500 s, and robots home / total after rolling on to 2,500 s
//    with 10 robots underway faulted at 500 s and cleared at 560 s
//    (RAIL_PLANNER_BENCH_HOME_S=500 skips that part); the knots the
//    coordinator found and untied (fallbackTotals()) over all of it, per
//    1,000 events (coordinate(), rolls, faults, clears).
//
// Every time here is the calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID),
// not wall time: the figures were taken on a shared, oversubscribed machine
// where wall time measures the other processes (all of this is one thread).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <random>

#include <time.h>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/oht_layout.hpp"
#include "rail_planner/validation/validator.hpp"

namespace {

using namespace rail_planner;
/// The calling thread's CPU clock, as a std::chrono clock.
struct Clock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<Clock>;
  static constexpr bool is_steady = true;
  static time_point now() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return time_point(duration(static_cast<rep>(t.tv_sec) * 1000000000 + t.tv_nsec));
  }
};
using common::StationIndex;

constexpr std::size_t kRobots = 1000;
constexpr double kHorizon = 60.0;
constexpr double kEventTime = 500.0;
/// Rolled on to this for robots home: 2,500 s, or RAIL_PLANNER_BENCH_HOME_S
/// (e.g. 500: no rolling on, for a quicker run of the rest).
double homeTime() {
  const char* text = std::getenv("RAIL_PLANNER_BENCH_HOME_S");
  return text != nullptr ? std::atof(text) : 2500.0;
}
const double kHomeTime = homeTime();
/// Robots underway at kEventTime that fault then (cleared at kEventTime +
/// kHorizon) in the run to kHomeTime.
constexpr std::size_t kHomeFaults = 10;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(rank);
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (rank - static_cast<double>(lo));
}

struct Layout {
  track::TrackMap map;
  std::vector<StationIndex> endpoints;  // shuffled with a fixed seed
};

/// 0: fab20k; 1: the generated OHT fab. nullptr when fab20k is absent.
const Layout* layout(int which) {
  static std::map<int, std::unique_ptr<Layout>> layouts;
  auto& slot = layouts[which];
  if (slot) return slot.get();
  auto l = std::make_unique<Layout>();
  if (which == 0) {
    const std::string path = std::string(SHARED_DATA_DIR) + "/fab/fab20k.map";
    if (!std::filesystem::exists(path)) return nullptr;
    l->map = track::loadMovingAiMap(path, 1.0).track;
    for (StationIndex s = 0; s < l->map.stationCount(); ++s) {
      if (l->map.neighbours(s).size() == 1) l->endpoints.push_back(s);
    }
  } else {
    l->map = track::generateOhtLayout({64, 102, 1, 0}).track;
    for (StationIndex s = 0; s < l->map.stationCount(); ++s) {
      if (l->map.station(s).kind == track::StationKind::Workstation) l->endpoints.push_back(s);
    }
  }
  std::mt19937 random(20240611);
  std::shuffle(l->endpoints.begin(), l->endpoints.end(), random);
  slot = std::move(l);
  return slot.get();
}

/// The plans as far as the coordinator vouches for them (visits entered by
/// `end`; a held robot's stand cut there, at least 3 s long).
std::vector<timing::Itinerary> cutAt(const coordination::Coordinator& c, common::Time end) {
  std::vector<timing::Itinerary> out;
  for (timing::Itinerary it : c.itineraries()) {
    std::size_t keep = 0;
    while (keep < it.visits.size() && it.visits[keep].t_in <= end) ++keep;
    it.visits.resize(keep);
    if (!it.visits.empty() && it.visits.back().t_out == common::kInfiniteTime &&
        c.status(it.robot) == coordination::RobotStatus::Held) {
      it.visits.back().t_out = std::max(end, it.visits.back().t_in + 3.0);
    }
    if (!it.visits.empty()) out.push_back(it);
  }
  return out;
}

/// The rolling fleet of one layout, rolled to kEventTime.
struct Rolling {
  std::vector<coordination::Request> requests;
  std::unique_ptr<coordination::Coordinator> coordinator;
  double coordinate_s = 0.0;
  std::vector<double> rolls_ms;
  std::size_t rolls_left = 0;     // conflicts_after entries of the rolls
  std::size_t violations = 0;     // the validator on the window after every roll
  std::size_t held = 0;
  std::vector<common::RobotId> underway;  // at kEventTime
  std::size_t home = 0;           // at kHomeTime (a copy rolled on)
  std::size_t rolls_left_to_home = 0;
  std::size_t violations_to_home = 0;
  std::size_t events = 0;        // coordinate(), rolls, faults and clears, to kHomeTime
  std::size_t knots_found = 0;   // Coordinator::fallbackTotals() at kHomeTime
  std::size_t knots_untied = 0;
};

void roll(coordination::Coordinator& c, double t, std::vector<double>* ms, std::size_t& left,
          std::size_t& violations) {
  const auto t0 = Clock::now();
  const auto result = c.advanceHorizon(t);
  if (ms != nullptr) ms->push_back(1e3 * secondsSince(t0));
  left += result.conflicts_after.size();
  violations += validation::validate(c.map(), c.kinematics(), cutAt(c, c.horizonEnd()), c.closures())
                    .violations.size();
}

const Rolling* rolling(int which) {
  static std::map<int, std::unique_ptr<Rolling>> fleets;
  auto& slot = fleets[which];
  if (slot) return slot.get();
  const Layout* l = layout(which);
  if (l == nullptr) return nullptr;
  auto f = std::make_unique<Rolling>();
  for (std::size_t i = 0; i < kRobots; ++i) {
    coordination::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.priority = static_cast<int>(i % 10) + 1;
    r.start = l->endpoints[2 * i];
    r.goal = l->endpoints[2 * i + 1];
    r.release_time = static_cast<double>(i);
    f->requests.push_back(r);
  }
  coordination::CoordinatorOptions options;
  options.horizon_s = kHorizon;
  f->coordinator = std::make_unique<coordination::Coordinator>(l->map, track::Kinematics{}, options);
  auto& c = *f->coordinator;
  const auto t0 = Clock::now();
  c.coordinate(f->requests);
  f->coordinate_s = secondsSince(t0);
  for (double t = 0.0; t <= kEventTime; t += kHorizon / 2.0) roll(c, t, &f->rolls_ms, f->rolls_left, f->violations);
  for (const auto id : c.robots()) {
    if (c.status(id) == coordination::RobotStatus::Held) ++f->held;
    const auto& it = c.itinerary(id);
    if (c.status(id) == coordination::RobotStatus::Planned && it.visits.size() >= 4 &&
        it.visits.front().t_out < kEventTime && it.visits[it.visits.size() - 2].t_in >= kEventTime) {
      f->underway.push_back(id);
    }
  }
  std::mt19937 random(5);
  std::shuffle(f->underway.begin(), f->underway.end(), random);
  f->events = 1 + f->rolls_ms.size();  // coordinate() and the rolls so far
  // Robots home: a copy in which kHomeFaults robots underway fault at
  // kEventTime and are cleared a window later, rolled on to kHomeTime.
  coordination::Coordinator on = c;
  const std::size_t faults = std::min(kHomeFaults, f->underway.size());
  for (std::size_t i = 0; i < faults && kHomeTime > kEventTime; ++i) {
    on.robotFault(f->underway[i], kEventTime);
    ++f->events;
  }
  for (double t = kEventTime + kHorizon / 2.0; t <= kHomeTime; t += kHorizon / 2.0) {
    roll(on, t, nullptr, f->rolls_left_to_home, f->violations_to_home);
    ++f->events;
    if (t == kEventTime + kHorizon) {
      for (std::size_t i = 0; i < faults; ++i) {
        on.faultCleared(f->underway[i], t);
        ++f->events;
      }
    }
  }
  f->knots_found = on.fallbackTotals().knots_found;
  f->knots_untied = on.fallbackTotals().knots_untied;
  for (const auto& r : f->requests) {
    const auto& it = on.itinerary(r.robot);
    if (on.status(r.robot) == coordination::RobotStatus::Planned && it.goal() == r.goal &&
        it.visits.back().t_in <= on.horizonEnd()) {
      ++f->home;
    }
  }
  slot = std::move(f);
  return slot.get();
}

/// Queries: start free of everyone's holds, goal no one parks on.
std::vector<std::pair<StationIndex, StationIndex>> queries(const Layout& l, const reservation::ReservationTable& table) {
  std::vector<std::pair<StationIndex, StationIndex>> out;
  for (std::size_t i = 2 * kRobots; out.size() < 64 && i + 1 < l.endpoints.size(); i += 2) {
    const StationIndex start = l.endpoints[i];
    const StationIndex goal = l.endpoints[i + 1];
    if (!table.stationHolds(start).empty() || table.permanentHold(goal)) continue;
    out.emplace_back(start, goal);
  }
  return out;
}

const planning::FleetPlan* wholeFleet(int which) {
  static std::map<int, std::unique_ptr<planning::FleetPlan>> plans;
  auto& slot = plans[which];
  if (slot) return slot.get();
  const Layout* l = layout(which);
  if (l == nullptr) return nullptr;
  std::vector<planning::Request> requests;
  for (std::size_t i = 0; i < kRobots; ++i) {
    planning::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.start = l->endpoints[2 * i];
    r.goal = l->endpoints[2 * i + 1];
    requests.push_back(r);
  }
  planning::FleetPlanner planner(planning::TimeWindowPlanner::Configuration(l->map, track::Kinematics{}));
  planning::FleetOptions options;
  options.time_limit_s = 600.0;
  slot = std::make_unique<planning::FleetPlan>(planner.plan(requests, options));
  return slot.get();
}

void BM_OnePlan(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const bool windowed = state.range(1) > 0;
  const Layout* l = layout(which);
  if (l == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  const reservation::ReservationTable& table =
      windowed ? rolling(which)->coordinator->table() : wholeFleet(which)->reservations;
  const double release = windowed ? kEventTime : 0.0;
  const auto qs = queries(*l, table);
  const auto kinematics = track::Kinematics{};
  planning::TimeWindowPlanner planner(planning::TimeWindowPlanner::Configuration(l->map, kinematics));
  const routing::ClassicDijkstra classic(l->map, kinematics);
  const auto c0 = Clock::now();
  std::size_t classic_runs = 0;
  for (; classic_runs < qs.size() * 2; ++classic_runs) {
    const auto& q = qs[classic_runs % qs.size()];
    benchmark::DoNotOptimize(classic.fastest(q.first, q.second));
  }
  const double classic_s = secondsSince(c0) / static_cast<double>(classic_runs);
  for (const auto& q : qs) benchmark::DoNotOptimize(planner.lowerBound(q.first, q.second));
  std::size_t index = 0, runs = 0, succeeded = 0, expansions = 0, generated = 0;
  double planner_s = 0.0, arrivals = 0.0;
  for (auto _ : state) {
    const auto& q = qs[index++ % qs.size()];
    planning::Request request;
    request.robot = 100000;
    request.start = q.first;
    request.goal = q.second;
    request.release_time = release;
    const auto t0 = Clock::now();
    const auto result = planner.plan(request, table);
    planner_s += secondsSince(t0);
    ++runs;
    succeeded += result ? 1 : 0;
    expansions += result.expansions;
    generated += result.generated;
    if (result) arrivals += result.itinerary.arrival;
    benchmark::DoNotOptimize(result.itinerary.arrival);
  }
  state.counters["classic_ms"] = classic_s * 1e3;
  state.counters["plan_ms"] = runs == 0 ? 0.0 : planner_s / static_cast<double>(runs) * 1e3;
  state.counters["ratio"] = runs == 0 ? 0.0 : (planner_s / static_cast<double>(runs)) / classic_s;
  state.counters["success"] = runs == 0 ? 0.0 : static_cast<double>(succeeded) / static_cast<double>(runs);
  state.counters["expansions"] = runs == 0 ? 0.0 : static_cast<double>(expansions) / static_cast<double>(runs);
  state.counters["generated"] = runs == 0 ? 0.0 : static_cast<double>(generated) / static_cast<double>(runs);
  // The mean arrival (s) of the plans: a plan that changes changes it.
  state.counters["arrival_s"] = succeeded == 0 ? 0.0 : arrivals / static_cast<double>(succeeded);
  state.counters["stations"] = static_cast<double>(l->map.stationCount());
}

void BM_FleetPlan(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const Layout* l = layout(which);
  if (l == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  std::vector<planning::Request> requests;
  for (std::size_t i = 0; i < kRobots; ++i) {
    planning::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.priority = 1 + static_cast<int>(i % 3);
    r.start = l->endpoints[2 * i];
    r.goal = l->endpoints[2 * i + 1];
    requests.push_back(r);
  }
  const auto kinematics = track::Kinematics{};
  std::size_t planned = 0, violations = 0, expansions = 0;
  double sum_of_arrivals = 0.0;
  bool validated = false;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    planning::FleetPlanner planner(planning::TimeWindowPlanner::Configuration(l->map, kinematics));
    planning::FleetOptions options;
    options.time_limit_s = 600.0;
    const planning::FleetPlan plan = planner.plan(requests, options);
    state.SetIterationTime(secondsSince(t0));
    planned = plan.succeeded;
    expansions = plan.expansions;
    sum_of_arrivals = plan.sum_of_arrivals;
    if (!validated) {
      state.PauseTiming();
      violations = validation::validate(l->map, kinematics, plan.itineraries()).violations.size();
      validated = true;
      state.ResumeTiming();
    }
  }
  state.counters["robots"] = static_cast<double>(kRobots);
  state.counters["planned"] = static_cast<double>(planned);
  state.counters["violations"] = static_cast<double>(violations);
  // Same plans, same work: these two do not move with a speed-up that keeps the plans.
  state.counters["expansions"] = static_cast<double>(expansions);
  state.counters["sum_arrivals_s"] = sum_of_arrivals;
}

void BM_RollingFault(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const Rolling* f = rolling(which);
  if (f == nullptr) {
    state.SkipWithError("absent: ../shared/data/fab/fab20k.map");
    return;
  }
  if (f->underway.empty()) {
    state.SkipWithError("no robot underway");
    return;
  }
  std::vector<double> times_ms;
  std::size_t k = 0, replanned = 0;
  for (auto _ : state) {
    coordination::Coordinator copy = *f->coordinator;  // not timed (manual time)
    const auto robot = f->underway[k++ % f->underway.size()];
    const auto t0 = Clock::now();
    const auto result = copy.robotFault(robot, kEventTime);
    const double seconds = secondsSince(t0);
    state.SetIterationTime(seconds);
    times_ms.push_back(1e3 * seconds);
    replanned += result.replanned().size();
  }
  state.counters["median_ms"] = percentile(times_ms, 0.5);
  state.counters["p99_ms"] = percentile(times_ms, 0.99);
  state.counters["max_ms"] = percentile(times_ms, 1.0);
  state.counters["replanned_per_event"] =
      times_ms.empty() ? 0.0 : static_cast<double>(replanned) / static_cast<double>(times_ms.size());
  state.counters["coordinate_s"] = f->coordinate_s;
  state.counters["roll_mean_ms"] =
      std::accumulate(f->rolls_ms.begin(), f->rolls_ms.end(), 0.0) / static_cast<double>(f->rolls_ms.size());
  state.counters["roll_max_ms"] = percentile(f->rolls_ms, 1.0);
  state.counters["rolls_left_conflicts"] = static_cast<double>(f->rolls_left);
  state.counters["window_violations"] = static_cast<double>(f->violations);
  state.counters["held_at_event"] = static_cast<double>(f->held);
  state.counters["home"] = static_cast<double>(f->home);
  state.counters["robots"] = static_cast<double>(kRobots);
  state.counters["left_to_home"] = static_cast<double>(f->rolls_left_to_home);
  state.counters["violations_to_home"] = static_cast<double>(f->violations_to_home);
  state.counters["events"] = static_cast<double>(f->events);
  state.counters["knots_found"] = static_cast<double>(f->knots_found);
  state.counters["knots_untied"] = static_cast<double>(f->knots_untied);
  state.counters["knots_untied_per_1000_events"] =
      f->events == 0 ? 0.0 : 1000.0 * static_cast<double>(f->knots_untied) / static_cast<double>(f->events);
}

BENCHMARK(BM_OnePlan)->ArgNames({"oht", "horizon_s"})->Args({0, 0})->Args({0, 60})->Args({1, 0})->Args({1, 60})
    ->Iterations(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FleetPlan)->ArgName("oht")->Arg(0)->Arg(1)->Iterations(1)->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RollingFault)->ArgName("oht")->Arg(0)->Arg(1)->Iterations(100)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

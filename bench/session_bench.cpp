// What a front end pays per message through the fleet session, on the
// 20,000-station fab network (../shared/data/fab/fab20k.map, the
// track::Kinematics defaults) with fleets of 100 and 1,000 robots released
// one a second between load ports (as coordination_bench), whole plans:
//  * BM_ReportPosition: each robot reports where its plan has it `hz` times a
//    second of plan time, round robin (on plan, so nothing changes): the
//    execution monitor's cost per report, the ROS node's or LCM bridge's
//    per-message work;
//  * BM_ReportFix: the same positions as UWB fixes (5 cm noise) through the
//    robots' rail localizers, then the monitor (late events the filter's lag
//    makes are counted in `changed`);
//  * BM_RejectedEvent: a late event for an unknown robot (the bad-input
//    path: a status, nothing changes).
// Counters: visits per itinerary (mean), per report the median and p99 (us),
// reports that re-coordinated (changed) and that were not Ok (not_ok).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <tuple>

#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

namespace {

using namespace rail_planner;
using Clock = std::chrono::steady_clock;

struct Fleet {
  std::unique_ptr<session::FleetSession> session;
  std::vector<common::RobotId> robots;  // Planned, with a route of a few stations
  double mean_visits = 0.0;
};

Fleet* fleet(std::size_t robots) {
  static std::map<std::size_t, std::unique_ptr<Fleet>> fleets;
  auto& slot = fleets[robots];
  if (slot) return slot.get();
  const std::string path = std::string(SHARED_DATA_DIR) + "/fab/fab20k.map";
  if (!std::filesystem::exists(path)) return nullptr;
  auto f = std::make_unique<Fleet>();
  track::WorkshopConfig config;
  config.name = "fab20k";
  config.track = track::loadMovingAiMap(path, 1.0).track;
  const auto& map = config.track;
  std::vector<common::StationIndex> ports;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.neighbours(s).size() == 1) ports.push_back(s);
  }
  std::mt19937 random(20240611);
  std::shuffle(ports.begin(), ports.end(), random);
  std::vector<planning::Request> requests;
  for (std::size_t i = 0; i < robots && 2 * i + 1 < ports.size(); ++i) {
    planning::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.priority = static_cast<int>(i % 10) + 1;
    r.start = ports[2 * i];
    r.goal = ports[2 * i + 1];
    r.release_time = static_cast<double>(i);
    requests.push_back(r);
  }
  f->session = std::make_unique<session::FleetSession>(std::move(config));
  f->session->start(requests);
  double visits = 0.0;
  for (const auto id : f->session->coordinator().robots()) {
    const auto& it = f->session->coordinator().itinerary(id);
    if (f->session->coordinator().status(id) != coordination::RobotStatus::Planned || it.visits.size() < 4) continue;
    f->robots.push_back(id);
    visits += static_cast<double>(it.visits.size());
  }
  f->mean_visits = f->robots.empty() ? 0.0 : visits / static_cast<double>(f->robots.size());
  slot = std::move(f);
  return slot.get();
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
}

enum class Kind { Position, Fix };

void report(benchmark::State& state, Kind kind) {
  Fleet* f = fleet(static_cast<std::size_t>(state.range(0)));
  if (f == nullptr) {
    state.SkipWithError("../shared/data/fab/fab20k.map is absent");
    return;
  }
  auto& s = *f->session;
  std::mt19937 random(7 + static_cast<int>(kind));
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 0.0025;
  std::vector<double> us;
  std::size_t k = 0;
  std::size_t changed = 0;
  std::size_t not_ok = 0;
  // Round robin in plan time, as a live fleet reports: every robot `hz` times
  // a second (10: a UWB tag's rate), the clock never going back (each
  // benchmark run goes on from where the last one stopped).
  const double rate_hz = static_cast<double>(state.range(1));
  static std::map<std::tuple<std::size_t, int, double>, double> clocks;
  double& t = clocks[{f->robots.size(), static_cast<int>(kind), rate_hz}];
  const double step = 1.0 / (rate_hz * static_cast<double>(f->robots.size()));
  for (auto _ : state) {
    const common::RobotId id = f->robots[k++ % f->robots.size()];
    t += step;
    const auto route = *s.plannedRoute(id);
    const double arc = route.expectedArcLength(t);
    const auto& leg = route.legAt(arc);
    const double along = std::clamp(arc - leg.s_begin_m, 0.0, leg.s_end_m - leg.s_begin_m);
    const common::Point2 p = route.pointAt(arc) + common::Point2(noise(random), noise(random));
    const auto t0 = Clock::now();
    const auto r =
        kind == Kind::Position
            ? s.reportPosition(id, session::RailPosition::onSegmentFrom(s.map(), leg.segment, leg.from, along), t)
            : s.reportFix(id, t, p, covariance);
    us.push_back(1e6 * std::chrono::duration<double>(Clock::now() - t0).count());
    benchmark::DoNotOptimize(r);
    if (r.coordinated) ++changed;
    if (r.status != session::SessionStatus::Ok) ++not_ok;
  }
  state.counters["not_ok"] = static_cast<double>(not_ok);
  state.counters["visits_mean"] = f->mean_visits;
  state.counters["median_us"] = percentile(us, 0.5);
  state.counters["p99_us"] = percentile(us, 0.99);
  state.counters["changed"] = static_cast<double>(changed);
}

void BM_ReportPosition(benchmark::State& state) { report(state, Kind::Position); }
void BM_ReportFix(benchmark::State& state) { report(state, Kind::Fix); }

void BM_RejectedEvent(benchmark::State& state) {
  Fleet* f = fleet(static_cast<std::size_t>(state.range(0)));
  if (f == nullptr) {
    state.SkipWithError("../shared/data/fab/fab20k.map is absent");
    return;
  }
  for (auto _ : state) {
    const auto r = f->session->robotLate(999999, 0, 5.0, 1e6);
    benchmark::DoNotOptimize(r);
  }
}

BENCHMARK(BM_ReportPosition)
    ->ArgNames({"robots", "hz"})
    ->Args({100, 10})
    ->Args({1000, 10})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReportFix)
    ->ArgNames({"robots", "hz"})
    ->Args({100, 10})
    ->Args({1000, 10})
    ->Args({100, 1})  // one fix a second: the filter lags out of spurs (see `changed`)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RejectedEvent)->ArgName("robots")->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

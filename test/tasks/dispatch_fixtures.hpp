#pragma once

// Instances and an independent evaluation for the dispatcher tests: the
// brute force below re-derives completion times from the TravelTimes and the
// setup alone (none of the dispatcher's solver code).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "rail_planner/tasks/dispatcher.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::tasks::test {

inline const track::WorkshopConfig& demoWorkshop() {
  static const track::WorkshopConfig config =
      track::loadWorkshopConfig(std::string(TEST_DATA_DIR) + "/workshop_demo.yaml");
  return config;
}

inline common::StationIndex at(common::StationId id) { return *demoWorkshop().track.findStation(id); }

inline std::vector<common::StationIndex> demoWorkstations() {
  std::vector<common::StationIndex> out;
  const auto& map = demoWorkshop().track;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.station(s).kind == track::StationKind::Workstation) out.push_back(s);
  }
  return out;
}

/// Two materials in three depots (M1: a; M2: a, b; M3: b), two robots of
/// different payloads (robot 2 cannot carry 3 units of b).
inline DeliverySetup twoRobotSetup() {
  DeliverySetup setup;
  setup.materials = {{"a", 5.0}, {"b", 10.0}};
  setup.depots = {{at(339), {"a"}}, {at(579), {"a", "b"}}, {at(819), {"b"}}};
  setup.robots = {{1, 1, at(339), at(339), 30.0, "r1"}, {2, 2, at(819), at(819), 20.0, "r2"}};
  setup.dwell = {10.0, 5.0};
  return setup;
}

/// n random notifications (seeded) whose loads fit the largest robot.
inline std::vector<Notification> randomNotifications(std::uint64_t seed, int n, double release_span,
                                                     std::int64_t first_id = 1) {
  std::mt19937_64 rng(seed);
  const auto ws = demoWorkstations();
  std::vector<Notification> out;
  for (int i = 0; i < n; ++i) {
    Notification note;
    note.id = first_id + i;
    note.workstation = ws[rng() % ws.size()];
    note.material = rng() % 2 == 0 ? "a" : "b";
    note.quantity = note.material == "a" ? 1 + static_cast<int>(rng() % 6) : 1 + static_cast<int>(rng() % 3);
    note.release_s = static_cast<double>(rng() % 1000) / 1000.0 * release_span;
    out.push_back(note);
  }
  return out;
}

/// A robot's state for the brute force: free at `ready` at `position`.
struct RobotState {
  common::StationIndex position;
  common::Time ready;
  double payload_kg;
  bool active = true;
};

/// A delivery for the brute force.
struct Job {
  common::StationIndex workstation;
  std::string material;
  double load_kg;
  common::Time release;
};

struct Cost {
  double sum = 0.0;
  double makespan = 0.0;
};

/// Σ completion and last completion of one robot serving `order`, from
/// first principles: set off at max(free, release), go via the depot that
/// makes station → depot → workstation shortest, load, drive, unload.
inline Cost evaluate(const DeliverySetup& setup, const TravelTimes& times, const RobotState& robot,
                     const std::vector<Job>& jobs, const std::vector<int>& order, common::Time now) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Cost c;
  double t = std::max(robot.ready, now);
  common::StationIndex pos = robot.position;
  for (const int j : order) {
    const Job& job = jobs[static_cast<std::size_t>(j)];
    if (!robot.active || job.load_kg > robot.payload_kg + 1e-9) return {inf, inf};
    double best = inf;
    for (std::size_t slot = 0; slot < setup.depots.size(); ++slot) {
      const auto& stocks = setup.depots[slot].stocks;
      if (std::find(stocks.begin(), stocks.end(), job.material) == stocks.end()) continue;
      best = std::min(best, times.time(slot, pos) + times.time(slot, job.workstation));
    }
    t = std::max(t, job.release) + best + setup.dwell.load_s + setup.dwell.unload_s;
    c.sum += t;
    c.makespan = t;
    pos = job.workstation;
  }
  return c;
}

/// The optimum over every assignment of the jobs to two robots and every order.
inline Cost bruteForce(const DeliverySetup& setup, const TravelTimes& times,
                       const std::vector<RobotState>& robots, const std::vector<Job>& jobs,
                       common::Time now, Objective objective) {
  const int n = static_cast<int>(jobs.size());
  Cost best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  const auto key = [&](const Cost& c) {
    return objective == Objective::Makespan ? std::pair{c.makespan, c.sum} : std::pair{c.sum, c.makespan};
  };
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    std::vector<int> a, b;
    for (int j = 0; j < n; ++j) ((mask >> j) & 1u ? b : a).push_back(j);
    if (robots.size() < 2 && !b.empty()) continue;
    // Each robot's best order is independent of the other's for the sum;
    // for the makespan, too (it is the max of the two). Enumerate both.
    std::vector<Cost> as, bs;
    std::sort(a.begin(), a.end());
    do as.push_back(evaluate(setup, times, robots[0], jobs, a, now)); while (std::next_permutation(a.begin(), a.end()));
    if (robots.size() > 1) {
      std::sort(b.begin(), b.end());
      do bs.push_back(evaluate(setup, times, robots[1], jobs, b, now)); while (std::next_permutation(b.begin(), b.end()));
    } else {
      bs.push_back({0, 0});
    }
    for (const Cost& ca : as) {
      for (const Cost& cb : bs) {
        const Cost c{ca.sum + cb.sum, std::max(ca.makespan, cb.makespan)};
        if (key(c) < key(best)) best = c;
      }
    }
  }
  return best;
}

}  // namespace rail_planner::tasks::test

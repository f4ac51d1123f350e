// Constructions of the dispatcher's solver: regret-k insertion and the greedy
// nearest-idle-robot baseline.
#include "tasks/internal/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rail_planner::tasks::internal {

namespace {
/// What a missing k-th choice adds to a regret: more than any real difference.
constexpr double kMissingChoice = 1e12;
}  // namespace

bool lessKey(double a1, double a2, double b1, double b2) {
  if (a1 < b1 - kEps) return true;
  if (a1 > b1 + kEps) return false;
  return a2 < b2 - kEps;
}

Insertion bestInsertion(const Solution& solution, std::size_t vehicle, int job,
                        std::vector<int>& scratch) {
  Insertion best;
  const Instance& in = solution.instance();
  if (!in.fits(vehicle, static_cast<std::size_t>(job))) return best;
  const std::vector<int>& route = solution.routes()[vehicle];
  const RouteCost& current = solution.cost(vehicle);
  for (std::size_t pos = 0; pos <= route.size(); ++pos) {
    scratch.assign(route.begin(), route.end());
    scratch.insert(scratch.begin() + static_cast<std::ptrdiff_t>(pos), job);
    const RouteCost c = in.cost(vehicle, scratch);
    if (!std::isfinite(c.sum)) continue;
    const bool by_makespan = in.objective == Objective::Makespan;
    const double k1 = by_makespan ? c.makespan : c.sum - current.sum;
    const double k2 = by_makespan ? c.sum - current.sum : c.makespan;
    if (lessKey(k1, k2, best.key1, best.key2)) best = {k1, k2, pos};
  }
  return best;
}

void insertAt(Solution& solution, std::size_t vehicle, std::size_t pos, int job) {
  std::vector<int> route = solution.routes()[vehicle];
  route.insert(route.begin() + static_cast<std::ptrdiff_t>(pos), job);
  solution.setRoute(vehicle, std::move(route));
}

std::vector<int> regretInsert(Solution& solution, std::vector<int> jobs, int k) {
  const std::size_t vehicles = solution.routes().size();
  const std::size_t kk = static_cast<std::size_t>(std::max(2, k));
  std::vector<int> scratch;
  std::vector<std::vector<Insertion>> ins(jobs.size(), std::vector<Insertion>(vehicles));
  for (std::size_t u = 0; u < jobs.size(); ++u) {
    for (std::size_t v = 0; v < vehicles; ++v) ins[u][v] = bestInsertion(solution, v, jobs[u], scratch);
  }
  std::vector<bool> alive(jobs.size(), true);
  std::vector<int> left_out;
  std::size_t remaining = jobs.size();
  std::vector<std::pair<double, std::size_t>> smallest;
  while (remaining > 0) {
    std::size_t pick = jobs.size();
    std::size_t pick_vehicle = 0;
    double pick_regret = -kInf;
    double pick_key = kInf;
    for (std::size_t u = 0; u < jobs.size(); ++u) {
      if (!alive[u]) continue;
      smallest.clear();
      for (std::size_t v = 0; v < vehicles; ++v) {
        const Insertion& i = ins[u][v];
        if (!std::isfinite(i.key1)) continue;
        std::pair<double, std::size_t> entry{i.key1, v};
        if (smallest.size() < kk) {
          smallest.push_back(entry);
        } else if (entry.first < smallest.back().first - kEps) {
          smallest.back() = entry;
        } else {
          continue;
        }
        // Keep sorted by key, then vehicle (insertion sort of at most k entries).
        for (std::size_t s = smallest.size() - 1; s > 0; --s) {
          const auto& x = smallest[s];
          const auto& y = smallest[s - 1];
          if (x.first < y.first - kEps ||
              (std::abs(x.first - y.first) <= kEps && x.second < y.second)) {
            std::swap(smallest[s], smallest[s - 1]);
          } else {
            break;
          }
        }
      }
      if (smallest.empty()) {
        alive[u] = false;
        --remaining;
        left_out.push_back(jobs[u]);
        continue;
      }
      double regret = 0.0;
      for (std::size_t s = 1; s < kk; ++s) {
        regret += s < smallest.size() ? smallest[s].first - smallest[0].first : kMissingChoice;
      }
      const bool take = regret > pick_regret + kEps ||
                        (std::abs(regret - pick_regret) <= kEps &&
                         (smallest[0].first < pick_key - kEps ||
                          (std::abs(smallest[0].first - pick_key) <= kEps && jobs[u] < jobs[pick])));
      if (pick == jobs.size() || take) {
        pick = u;
        pick_vehicle = smallest[0].second;
        pick_regret = regret;
        pick_key = smallest[0].first;
      }
    }
    if (pick == jobs.size()) break;
    insertAt(solution, pick_vehicle, ins[pick][pick_vehicle].pos, jobs[pick]);
    alive[pick] = false;
    --remaining;
    for (std::size_t u = 0; u < jobs.size(); ++u) {
      if (alive[u]) ins[u][pick_vehicle] = bestInsertion(solution, pick_vehicle, jobs[u], scratch);
    }
  }
  return left_out;
}

std::vector<int> greedyAppend(Solution& solution, std::vector<int> jobs) {
  const Instance& in = solution.instance();
  std::stable_sort(jobs.begin(), jobs.end(), [&](int a, int b) {
    const auto& ja = in.jobs[static_cast<std::size_t>(a)];
    const auto& jb = in.jobs[static_cast<std::size_t>(b)];
    return ja.release < jb.release || (ja.release == jb.release && a < b);
  });
  const std::size_t vehicles = solution.routes().size();
  std::vector<common::Time> free_at(vehicles);
  std::vector<common::StationIndex> at(vehicles);
  for (std::size_t v = 0; v < vehicles; ++v) {
    const auto& route = solution.routes()[v];
    free_at[v] = route.empty() ? std::max(in.vehicles[v].ready, in.now) : solution.cost(v).makespan;
    at[v] = route.empty() ? in.vehicles[v].position
                          : in.jobs[static_cast<std::size_t>(route.back())].workstation;
  }
  std::vector<int> left_out;
  for (const int j : jobs) {
    const Job& job = in.jobs[static_cast<std::size_t>(j)];
    std::size_t chosen = vehicles;
    bool chosen_idle = false;
    double chosen_approach = kInf;
    for (std::size_t v = 0; v < vehicles; ++v) {
      if (!in.fits(v, static_cast<std::size_t>(j))) continue;
      const double a = in.approach(at[v], job).time;
      if (!std::isfinite(a)) continue;
      const bool idle = free_at[v] <= job.release + kEps;
      bool take = chosen == vehicles;
      if (!take && idle != chosen_idle) {
        take = idle;
      } else if (!take && idle) {
        take = a < chosen_approach - kEps;  // idle robots: the nearest
      } else if (!take) {  // none idle: the one free first, then the nearest
        take = free_at[v] < free_at[chosen] - kEps ||
               (std::abs(free_at[v] - free_at[chosen]) <= kEps && a < chosen_approach - kEps);
      }
      if (take) {
        chosen = v;
        chosen_idle = idle;
        chosen_approach = a;
      }
    }
    if (chosen == vehicles) {
      left_out.push_back(j);
      continue;
    }
    std::vector<int> route = solution.routes()[chosen];
    route.push_back(j);
    solution.setRoute(chosen, std::move(route));
    free_at[chosen] = solution.cost(chosen).makespan;
    at[chosen] = job.workstation;
  }
  return left_out;
}

}  // namespace rail_planner::tasks::internal

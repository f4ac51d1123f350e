#include "tasks/internal/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rail_planner::tasks::internal {

namespace {

constexpr double kEps = 1e-7;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// What a missing k-th choice adds to a regret: more than any real difference.
constexpr double kMissingChoice = 1e12;

/// Fisher–Yates with the raw engine (std::shuffle's draws differ between libraries).
template <typename T>
void shuffle(std::vector<T>& items, std::mt19937_64& rng) {
  for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[rng() % i]);
}

}  // namespace

bool better(const Value& a, const Value& b) {
  if (a.primary < b.primary - kEps) return true;
  if (a.primary > b.primary + kEps) return false;
  return a.secondary < b.secondary - kEps;
}

Approach Instance::approach(common::StationIndex from, const Job& job) const {
  Approach best;
  for (const auto& [slot, to_workstation] : job.sources) {
    const common::Duration t = times->time(slot, from) + to_workstation;
    if (t < best.time) {
      best.time = t;
      best.depot = slot;
    }
  }
  return best;
}

bool Instance::fits(std::size_t vehicle, std::size_t job) const {
  return vehicles[vehicle].active && jobs[job].load_kg <= vehicles[vehicle].payload_kg + 1e-9;
}

RouteCost Instance::cost(std::size_t vehicle, const std::vector<int>& route) const {
  RouteCost out;
  const Vehicle& v = vehicles[vehicle];
  common::Time t = std::max(v.ready, now);
  common::StationIndex at = v.position;
  for (const int j : route) {
    const Job& job = jobs[static_cast<std::size_t>(j)];
    if (!fits(vehicle, static_cast<std::size_t>(j))) return {kInf, kInf};
    const Approach a = approach(at, job);
    if (!std::isfinite(a.time)) return {kInf, kInf};
    const common::Time complete = std::max(t, job.release) + a.time + dwell.load_s + dwell.unload_s;
    out.sum += complete;
    if (tardiness_weight > 0.0 && complete > job.due) out.sum += tardiness_weight * (complete - job.due);
    out.makespan = complete;
    t = complete;
    at = job.workstation;
  }
  return out;
}

std::vector<JobTimes> schedule(const Instance& instance, std::size_t vehicle,
                               const std::vector<int>& route) {
  std::vector<JobTimes> out;
  const Vehicle& v = instance.vehicles[vehicle];
  common::Time t = std::max(v.ready, instance.now);
  common::StationIndex at = v.position;
  for (const int j : route) {
    const Job& job = instance.jobs[static_cast<std::size_t>(j)];
    const Approach a = instance.approach(at, job);
    JobTimes times;
    times.from = at;
    times.depot = a.depot;
    times.depart = std::max(t, job.release);
    times.load_start = times.depart + instance.times->time(a.depot, at);
    times.arrive = times.load_start + instance.dwell.load_s + instance.times->time(a.depot, job.workstation);
    times.complete = times.arrive + instance.dwell.unload_s;
    out.push_back(times);
    t = times.complete;
    at = job.workstation;
  }
  return out;
}

// ----------------------------------------------------------------- Solution --

Solution::Solution(const Instance& instance, std::vector<std::vector<int>> routes)
    : instance_(&instance), routes_(std::move(routes)) {
  routes_.resize(instance.vehicles.size());
  costs_.resize(routes_.size());
  for (std::size_t v = 0; v < routes_.size(); ++v) costs_[v] = instance.cost(v, routes_[v]);
  refreshTop();
}

void Solution::refreshTop() {
  total_sum_ = 0.0;
  for (auto& t : top_) t = {0.0, std::numeric_limits<std::size_t>::max()};
  for (std::size_t v = 0; v < costs_.size(); ++v) {
    total_sum_ += costs_[v].sum;
    std::pair<double, std::size_t> entry{costs_[v].makespan, v};
    for (auto& t : top_) {
      if (entry.first > t.first) std::swap(entry, t);
    }
  }
}

void Solution::setRoute(std::size_t vehicle, std::vector<int> route) {
  routes_[vehicle] = std::move(route);
  costs_[vehicle] = instance_->cost(vehicle, routes_[vehicle]);
  refreshTop();
}

Value Solution::valueWith(std::size_t a, const RouteCost& ca, std::size_t b,
                          const RouteCost& cb) const {
  double sum = total_sum_ - costs_[a].sum + ca.sum;
  double makespan = ca.makespan;
  if (b != a) {
    sum += cb.sum - costs_[b].sum;
    makespan = std::max(makespan, cb.makespan);
  }
  for (const auto& t : top_) {
    if (t.second != a && t.second != b) {
      makespan = std::max(makespan, t.first);
      break;
    }
  }
  if (!std::isfinite(ca.sum) || !std::isfinite(cb.sum)) return {kInf, kInf};
  if (instance_->objective == Objective::Makespan) return {makespan, sum};
  return {sum, makespan};
}

Value Solution::value() const {
  if (routes_.empty()) return {0.0, 0.0};
  return valueWith(0, costs_[0], 0, costs_[0]);
}

// --------------------------------------------------------------- insertion --

namespace {

struct Insertion {
  double key1 = kInf;
  double key2 = kInf;
  std::size_t pos = 0;
};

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

}  // namespace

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

// ------------------------------------------------------------ local search --

namespace {

class Search {
 public:
  Search(const Budget& budget, std::uint64_t seed) : budget_(budget), rng_(seed) {}

  bool stopped() {
    if (stop_) return true;
    if (budget_.max_evaluations > 0 && stats.evaluations >= budget_.max_evaluations) {
      stop_ = StopReason::EvaluationLimit;
    } else if ((stats.evaluations & 63u) == 0) {
      if (budget_.interrupt != nullptr && budget_.interrupt->load(std::memory_order_relaxed)) {
        stop_ = StopReason::Interrupted;
      } else if (std::chrono::steady_clock::now() >= budget_.deadline) {
        stop_ = budget_.deadline_is_callers ? StopReason::Deadline : StopReason::TimeBudget;
      }
    }
    return stop_.has_value();
  }

  /// First-improvement local search until no move improves (or the budget ends).
  void localSearch(Solution& s) {
    while (!stopped()) {
      std::vector<int> order;
      for (const auto& route : s.routes()) order.insert(order.end(), route.begin(), route.end());
      shuffle(order, rng_);
      bool improved = false;
      for (const int j : order) {
        if (stopped()) return;
        if (tryMoves(s, j)) {
          improved = true;
          ++stats.improvements;
        }
      }
      if (!improved) return;
    }
  }

  /// Ruin (remove 2 .. n/2 random deliveries) and recreate (regret insertion,
  /// or best insertion in random order, alternately), then local search.
  /// Record-to-record acceptance: a round's result becomes the current
  /// solution when within 1 % of the best, so the search can leave a basin.
  void rounds(Solution& s, int regret_k) {
    std::vector<int> all;
    for (const auto& route : s.routes()) all.insert(all.end(), route.begin(), route.end());
    if (all.size() < 2) return;
    const std::size_t q_max = std::clamp<std::size_t>((all.size() + 1) / 2, 2, 30);
    Solution best = s;
    Solution current = s;
    while (stats.rounds < budget_.max_rounds && !stopped()) {
      ++stats.rounds;
      Solution work = current;
      shuffle(all, rng_);
      const std::size_t q = 2 + static_cast<std::size_t>(rng_() % (q_max - 1));
      std::vector<int> removed(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(q));
      for (std::size_t v = 0; v < work.routes().size(); ++v) {
        std::vector<int> route = work.routes()[v];
        const auto end = std::remove_if(route.begin(), route.end(), [&](int j) {
          return std::find(removed.begin(), removed.end(), j) != removed.end();
        });
        if (end == route.end()) continue;
        route.erase(end, route.end());
        work.setRoute(v, std::move(route));
      }
      const bool left_out = stats.rounds % 2 == 1 ? !regretInsert(work, removed, regret_k).empty()
                                                  : !bestInsert(work, removed);
      if (left_out) continue;
      localSearch(work);
      if (better(work.value(), best.value())) best = work;
      const double bar = best.value().primary * 1.01 + kEps;
      if (better(work.value(), current.value()) || work.value().primary <= bar) current = std::move(work);
    }
    s = best;
  }

  /// Inserts the jobs one by one (in the given order) where each costs least.
  bool bestInsert(Solution& s, const std::vector<int>& jobs) {
    std::vector<int> scratch;
    for (const int j : jobs) {
      Insertion best;
      std::size_t best_vehicle = s.routes().size();
      for (std::size_t v = 0; v < s.routes().size(); ++v) {
        const Insertion i = bestInsertion(s, v, j, scratch);
        if (std::isfinite(i.key1) && (best_vehicle == s.routes().size() ||
                                      lessKey(i.key1, i.key2, best.key1, best.key2))) {
          best = i;
          best_vehicle = v;
        }
      }
      if (best_vehicle == s.routes().size()) return false;
      insertAt(s, best_vehicle, best.pos, j);
    }
    return true;
  }

  ImproveStats stats;
  std::optional<StopReason> stop_;

 private:
  RouteCost eval(const Solution& s, std::size_t v, const std::vector<int>& route) {
    ++stats.evaluations;
    return s.instance().cost(v, route);
  }

  bool accept(Solution& s, std::size_t a, const std::vector<int>& ta, const RouteCost& ca,
              std::size_t b, const std::vector<int>& tb, const RouteCost& cb) {
    if (!better(s.valueWith(a, ca, b, cb), s.value())) return false;
    s.setRoute(a, ta);
    if (b != a) s.setRoute(b, tb);
    return true;
  }

  bool tryMoves(Solution& s, int j) {
    const auto& routes = s.routes();
    std::size_t a = 0, i = 0;
    for (; a < routes.size(); ++a) {
      const auto it = std::find(routes[a].begin(), routes[a].end(), j);
      if (it != routes[a].end()) {
        i = static_cast<std::size_t>(it - routes[a].begin());
        break;
      }
    }
    if (a == routes.size()) return false;
    const std::vector<int> route_a = routes[a];
    const std::size_t n_a = route_a.size();
    // Relocate.
    std::vector<int> without = route_a;
    without.erase(without.begin() + static_cast<std::ptrdiff_t>(i));
    const RouteCost c_without = eval(s, a, without);
    for (std::size_t b = 0; b < routes.size(); ++b) {
      if (!s.instance().fits(b, static_cast<std::size_t>(j))) continue;
      const std::vector<int>& base = b == a ? without : routes[b];
      for (std::size_t k = 0; k <= base.size(); ++k) {
        if (b == a && k == i) continue;
        if (stopped()) return false;
        tb_ = base;
        tb_.insert(tb_.begin() + static_cast<std::ptrdiff_t>(k), j);
        const RouteCost cb = eval(s, b, tb_);
        if (b == a ? accept(s, a, tb_, cb, a, tb_, cb) : accept(s, a, without, c_without, b, tb_, cb)) {
          return true;
        }
      }
    }
    // Swap.
    for (std::size_t b = 0; b < routes.size(); ++b) {
      for (std::size_t k = 0; k < routes[b].size(); ++k) {
        if (b == a && k <= i) continue;
        if (stopped()) return false;
        if (b == a) {
          ta_ = route_a;
          std::swap(ta_[i], ta_[k]);
          const RouteCost ca = eval(s, a, ta_);
          if (accept(s, a, ta_, ca, a, ta_, ca)) return true;
        } else {
          const int l = routes[b][k];
          if (!s.instance().fits(b, static_cast<std::size_t>(j)) ||
              !s.instance().fits(a, static_cast<std::size_t>(l))) {
            continue;
          }
          ta_ = route_a;
          ta_[i] = l;
          tb_ = routes[b];
          tb_[k] = j;
          const RouteCost ca = eval(s, a, ta_);
          const RouteCost cb = eval(s, b, tb_);
          if (accept(s, a, ta_, ca, b, tb_, cb)) return true;
        }
      }
    }
    // 2-opt: reverse route_a[i..k].
    for (std::size_t k = i + 1; k < n_a; ++k) {
      if (stopped()) return false;
      ta_ = route_a;
      std::reverse(ta_.begin() + static_cast<std::ptrdiff_t>(i),
                   ta_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      const RouteCost ca = eval(s, a, ta_);
      if (accept(s, a, ta_, ca, a, ta_, ca)) return true;
    }
    // 2-opt*: exchange the tails route_a[i..] and route_b[k..].
    for (std::size_t b = 0; b < routes.size(); ++b) {
      if (b == a || !s.instance().vehicles[b].active) continue;
      const std::vector<int>& route_b = routes[b];
      for (std::size_t k = 0; k <= route_b.size(); ++k) {
        if (stopped()) return false;
        ta_.assign(route_a.begin(), route_a.begin() + static_cast<std::ptrdiff_t>(i));
        ta_.insert(ta_.end(), route_b.begin() + static_cast<std::ptrdiff_t>(k), route_b.end());
        tb_.assign(route_b.begin(), route_b.begin() + static_cast<std::ptrdiff_t>(k));
        tb_.insert(tb_.end(), route_a.begin() + static_cast<std::ptrdiff_t>(i), route_a.end());
        const RouteCost ca = eval(s, a, ta_);
        const RouteCost cb = eval(s, b, tb_);
        if (accept(s, a, ta_, ca, b, tb_, cb)) return true;
      }
    }
    return false;
  }

  Budget budget_;
  std::mt19937_64 rng_;
  std::vector<int> ta_, tb_;
};

}  // namespace

ImproveStats improve(Solution& solution, const Budget& budget, int regret_k, std::uint64_t seed) {
  Search search(budget, seed);
  search.localSearch(solution);
  if (!search.stop_ && budget.max_rounds > 0) {
    search.rounds(solution, regret_k);
    if (!search.stop_ && search.stats.rounds > 0) search.stop_ = StopReason::RoundLimit;
  }
  search.stats.stop = search.stop_.value_or(StopReason::Converged);
  return search.stats;
}

}  // namespace rail_planner::tasks::internal

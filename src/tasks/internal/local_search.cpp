// Improvement of the dispatcher's solver: local search (relocate, swap,
// 2-opt, 2-opt*) and ruin-and-recreate rounds, within a budget.
#include "tasks/internal/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rail_planner::tasks::internal {

namespace {

/// Fisher–Yates with the raw engine (std::shuffle's draws differ between libraries).
template <typename T>
void shuffle(std::vector<T>& items, std::mt19937_64& rng) {
  for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[rng() % i]);
}

}  // namespace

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

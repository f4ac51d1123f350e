#include <algorithm>
#include <tuple>
#include <vector>

#include "rail_planner/planning/config_space_solver.hpp"

namespace rail_planner::planning {

using common::StationIndex;

std::size_t removeReturns(StepPlan& plan, std::size_t max_passes) {
  // (Each pass: O(steps × robots).)
  // A robot that leaves a station and comes back with nobody there between
  // may as well stay: it frees the track it drove, and changes nobody else's
  // moves (no one comes into that station meanwhile, so no clash, swap or
  // ring can appear). Repeated, since one such wait can make others possible.
  auto& qs = plan.configurations;
  if (qs.size() < 3) return 0;
  const std::size_t robots = qs.front().size();
  std::size_t removed = 0;
  struct Visit {
    std::size_t begin;  // first configuration at the station
    std::size_t end;    // last one
    std::size_t robot;
  };
  std::vector<std::pair<StationIndex, Visit>> visits;
  for (std::size_t pass = 0; pass < max_passes; ++pass) {
    visits.clear();
    for (std::size_t r = 0; r < robots; ++r) {
      for (std::size_t t = 0; t < qs.size(); ++t) {
        if (t > 0 && qs[t][r] == qs[t - 1][r]) {
          visits.back().second.end = t;
        } else {
          visits.push_back({qs[t][r], Visit{t, t, r}});
        }
      }
    }
    std::sort(visits.begin(), visits.end(), [](const auto& a, const auto& b) {
      return std::tie(a.first, a.second.begin) < std::tie(b.first, b.second.begin);
    });
    // Per robot, such gaps that do not overlap in time, the longest first.
    std::vector<std::vector<std::tuple<std::size_t, std::size_t, StationIndex>>> gaps(robots);
    for (std::size_t i = 1; i < visits.size(); ++i) {
      const auto& [s0, a] = visits[i - 1];
      const auto& [s1, b] = visits[i];
      if (s0 == s1 && a.robot == b.robot && b.begin > a.end + 1) gaps[a.robot].emplace_back(a.end, b.begin, s0);
    }
    std::size_t merged = 0;
    std::vector<std::pair<std::size_t, std::size_t>> taken;
    for (std::size_t r = 0; r < robots; ++r) {
      auto& mine = gaps[r];
      std::sort(mine.begin(), mine.end(), [](const auto& x, const auto& y) {
        return std::get<1>(x) - std::get<0>(x) > std::get<1>(y) - std::get<0>(y);
      });
      taken.clear();
      for (const auto& [from, to, station] : mine) {
        const bool overlaps = std::any_of(taken.begin(), taken.end(), [&](const auto& t) {
          return from < t.second && t.first < to;
        });
        if (overlaps) continue;
        taken.emplace_back(from, to);
        for (std::size_t t = from + 1; t < to; ++t) qs[t][r] = station;
        ++merged;
      }
    }
    removed += merged;
    if (merged == 0) break;
  }
  // Trailing configurations where nobody moves any more.
  while (qs.size() >= 2 && qs[qs.size() - 1] == qs[qs.size() - 2]) qs.pop_back();
  return removed;
}

}  // namespace rail_planner::planning

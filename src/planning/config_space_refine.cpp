#include <algorithm>
#include <tuple>
#include <vector>

#include "rail_planner/planning/config_space_solver.hpp"

namespace rail_planner::planning {

using common::StationIndex;

std::size_t removeReturns(StepPlan& plan, std::size_t max_passes) {
  // (Each pass: O(steps × robots), and a sort of each robot's own gaps.)
  // A robot that leaves a station and comes back with nobody there between
  // may as well stay: it frees the track it drove, and changes nobody else's
  // moves (no one comes into that station meanwhile, so no clash, swap or
  // ring can appear). Repeated, since one such wait can make others possible.
  auto& qs = plan.configurations;
  if (qs.size() < 3) return 0;
  const std::size_t robots = qs.front().size();
  std::size_t removed = 0;
  // The latest visit to each station so far, in time order: its robot and
  // the last configuration of the visit. A gap is a robot's visit to a
  // station whose previous visit, by anyone, was its own and ended more than
  // one step before. One sweep over the configurations in time order finds
  // them, with no sort of every visit (the coordinator's fallback refines
  // plans of many robots over many steps after every roll).
  struct LastVisit {
    std::size_t robot;
    std::size_t end;
  };
  constexpr std::size_t kNobody = static_cast<std::size_t>(-1);
  StationIndex stations = 0;
  for (const auto& q : qs) {
    for (const StationIndex s : q) stations = std::max<StationIndex>(stations, s + 1);
  }
  std::vector<LastVisit> last;
  using Gap = std::tuple<std::size_t, std::size_t, StationIndex>;  // (from, to, station)
  std::vector<std::vector<Gap>> gaps(robots);
  for (std::size_t pass = 0; pass < max_passes; ++pass) {
    last.assign(stations, LastVisit{kNobody, 0});
    for (auto& mine : gaps) mine.clear();
    for (std::size_t t = 0; t < qs.size(); ++t) {
      for (std::size_t r = 0; r < robots; ++r) {
        const StationIndex s = qs[t][r];
        LastVisit& previous = last[s];
        if (t > 0 && s == qs[t - 1][r]) {
          previous.end = t;  // still there (one robot a station, so this is its visit)
          continue;
        }
        if (previous.robot == r && t > previous.end + 1) gaps[r].emplace_back(previous.end, t, s);
        previous = LastVisit{r, t};
      }
    }
    // Each robot's gaps in the order of (station, time), as a sort of all
    // visits by station lists them, so that the longest-first sort below
    // sees the same sequence and breaks ties the same way.
    for (auto& mine : gaps) {
      std::sort(mine.begin(), mine.end(), [](const Gap& x, const Gap& y) {
        return std::tie(std::get<2>(x), std::get<1>(x)) < std::tie(std::get<2>(y), std::get<1>(y));
      });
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

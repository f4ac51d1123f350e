// Which stations reach which, driving one-way segments only their way.
#include "rail_planner/track/connectivity.hpp"

#include <utility>

namespace rail_planner::track {

using common::StationIndex;

std::vector<int> drivingComponents(const TrackMap& map) {
  const std::size_t n = map.stationCount();
  // Pass 1: stations in the order their forward depth-first search finishes.
  std::vector<StationIndex> finished;
  finished.reserve(n);
  std::vector<char> seen(n, 0);
  std::vector<std::pair<StationIndex, std::size_t>> stack;  // station, next neighbour to try
  for (StationIndex root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    stack.push_back({root, 0});
    while (!stack.empty()) {
      auto& [at, next] = stack.back();
      const auto& neighbours = map.neighbours(at);
      if (next == neighbours.size()) {
        finished.push_back(at);
        stack.pop_back();
        continue;
      }
      const Adjacent& a = neighbours[next++];
      if (a.drivable && !seen[a.station]) {
        seen[a.station] = 1;
        stack.push_back({a.station, 0});
      }
    }
  }
  // Pass 2: against the driving direction, latest finished first.
  std::vector<int> label(n, -1);
  int next_label = 0;
  std::vector<StationIndex> frontier;
  for (auto it = finished.rbegin(); it != finished.rend(); ++it) {
    if (label[*it] >= 0) continue;
    label[*it] = next_label;
    frontier.push_back(*it);
    while (!frontier.empty()) {
      const StationIndex at = frontier.back();
      frontier.pop_back();
      for (const Adjacent& a : map.neighbours(at)) {
        // a.station may drive to `at` when the segment allows the way a.station → at.
        if (label[a.station] >= 0 || !map.segment(a.segment).allowsFrom(a.station)) continue;
        label[a.station] = next_label;
        frontier.push_back(a.station);
      }
    }
    ++next_label;
  }
  return label;
}

bool reachableDriving(const TrackMap& map, const std::vector<int>& component, StationIndex from,
                      StationIndex to) {
  if (component[from] == component[to]) return true;
  if (map.oneWayCount() == 0) return false;  // two-way: the components are the whole answer
  std::vector<char> seen(map.stationCount(), 0);
  std::vector<StationIndex> stack{from};
  seen[from] = 1;
  while (!stack.empty()) {
    const StationIndex at = stack.back();
    stack.pop_back();
    for (const Adjacent& a : map.neighbours(at)) {
      if (!a.drivable || seen[a.station]) continue;
      if (a.station == to) return true;
      seen[a.station] = 1;
      stack.push_back(a.station);
    }
  }
  return false;
}

}  // namespace rail_planner::track

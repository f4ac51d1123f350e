#include "rail_planner/planning/priority_order.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace rail_planner::planning {

using common::kInfiniteTime;
using common::StationIndex;

const char* toString(OrderRule rule) {
  switch (rule) {
    case OrderRule::RobotId: return "robot_id";
    case OrderRule::LongestFirst: return "longest_first";
    case OrderRule::ShortestFirst: return "shortest_first";
    case OrderRule::Blocking: return "blocking";
  }
  return "unknown";
}

std::optional<OrderRule> parseOrderRule(const std::string& name) {
  for (const OrderRule rule : {OrderRule::RobotId, OrderRule::LongestFirst, OrderRule::ShortestFirst,
                               OrderRule::Blocking}) {
    if (name == toString(rule)) return rule;
  }
  return std::nullopt;
}

std::vector<StationIndex> freeRoute(TimeWindowPlanner& planner, StationIndex start, StationIndex goal) {
  const track::TrackMap& map = planner.configuration().map();
  std::vector<StationIndex> route{start};
  double here = planner.lowerBound(start, goal);
  if (here == kInfiniteTime) return route;
  // Each step strictly lowers the bound, so this ends within stationCount() steps.
  for (StationIndex station = start; station != goal && route.size() <= map.stationCount();) {
    StationIndex best = common::kNoStation;
    double best_bound = here;
    for (const track::Adjacent& next : map.neighbours(station)) {
      if (!next.drivable) continue;
      const double bound = planner.lowerBound(next.station, goal);
      if (bound < best_bound) {
        best_bound = bound;
        best = next.station;
      }
    }
    if (best == common::kNoStation) break;
    station = best;
    here = best_bound;
    route.push_back(station);
  }
  return route;
}

std::vector<std::size_t> priorityOrder(TimeWindowPlanner& planner, const std::vector<Request>& requests,
                                       OrderRule rule) {
  const std::size_t n = requests.size();
  std::vector<double> length(n, 0.0);
  std::vector<long> blocking(n, 0);
  if (rule != OrderRule::RobotId) {
    for (std::size_t i = 0; i < n; ++i) {
      const double bound = planner.lowerBound(requests[i].start, requests[i].goal);
      length[i] = bound == kInfiniteTime ? -1.0 : bound;  // unreachable: last, it will fail anyway
    }
  }
  if (rule == OrderRule::Blocking) {
    // How many others' routes pass each start and each goal.
    const std::size_t stations = planner.configuration().map().stationCount();
    std::vector<long> start_owner(stations, -1);
    std::vector<long> goal_owner(stations, -1);
    for (std::size_t i = 0; i < n; ++i) {
      start_owner[requests[i].start] = static_cast<long>(i);
      goal_owner[requests[i].goal] = static_cast<long>(i);
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (const StationIndex s : freeRoute(planner, requests[i].start, requests[i].goal)) {
        const long on_start = start_owner[s];
        const long on_goal = goal_owner[s];
        if (on_start >= 0 && static_cast<std::size_t>(on_start) != i) --blocking[static_cast<std::size_t>(on_start)];
        if (on_goal >= 0 && static_cast<std::size_t>(on_goal) != i) ++blocking[static_cast<std::size_t>(on_goal)];
      }
    }
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (requests[a].priority != requests[b].priority) return requests[a].priority < requests[b].priority;
    if (blocking[a] != blocking[b]) return blocking[a] < blocking[b];
    if (length[a] != length[b]) {
      return rule == OrderRule::LongestFirst ? length[a] > length[b] : length[a] < length[b];
    }
    return requests[a].robot < requests[b].robot;
  });
  return order;
}

}  // namespace rail_planner::planning

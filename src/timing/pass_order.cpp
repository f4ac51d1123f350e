#include "rail_planner/timing/pass_order.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::timing {

std::vector<std::vector<std::optional<StationPredecessor>>> stationPassOrder(
    const std::vector<Itinerary>& itineraries) {
  struct Pass {
    common::StationIndex station;
    common::Time t_in;
    common::Time t_out;
    std::size_t itinerary;
    std::size_t visit;
  };
  std::vector<Pass> passes;
  std::vector<std::vector<std::optional<StationPredecessor>>> order(itineraries.size());
  for (std::size_t i = 0; i < itineraries.size(); ++i) {
    const std::vector<Visit>& visits = itineraries[i].visits;
    order[i].assign(visits.size(), std::nullopt);
    for (std::size_t v = 0; v < visits.size(); ++v) {
      passes.push_back({visits[v].station, visits[v].t_in, visits[v].t_out, i, v});
    }
  }
  // One sort by station, then time, instead of a map of lists: a 1,000-robot
  // plan has ~10^5 visits and the contract is computed after every event.
  std::sort(passes.begin(), passes.end(), [](const Pass& a, const Pass& b) {
    return std::tie(a.station, a.t_in, a.t_out, a.itinerary, a.visit) <
           std::tie(b.station, b.t_in, b.t_out, b.itinerary, b.visit);
  });
  for (std::size_t k = 1; k < passes.size(); ++k) {
    if (passes[k].station != passes[k - 1].station) continue;
    order[passes[k].itinerary][passes[k].visit] = StationPredecessor{passes[k - 1].itinerary, passes[k - 1].visit};
  }
  return order;
}

std::vector<SegmentPasses> segmentPassOrder(const track::TrackMap& map, const WindowModel& model,
                                            const std::vector<Itinerary>& itineraries, common::Time until,
                                            common::Time from) {
  using common::Time;
  // (entry time, traversal) per segment, the segments in first-seen order.
  std::unordered_map<common::SegmentIndex, std::size_t> slot;
  std::vector<SegmentPasses> passes;
  std::vector<std::vector<std::pair<common::Time, SegmentTraversal>>> entries;
  for (std::size_t i = 0; i < itineraries.size(); ++i) {
    const auto& visits = itineraries[i].visits;
    if (visits.size() < 2) continue;
    const auto route = itineraries[i].route();
    for (std::size_t k = 0; k + 1 < visits.size(); ++k) {
      if (!(visits[k + 1].t_in <= until)) break;
      if (visits[k].t_out < from) continue;
      const auto segment = map.findSegment(route[k], route[k + 1]);
      if (!segment) {
        throw std::invalid_argument("[segmentPassOrder] itinerary " + std::to_string(i) +
                                    ": stations that are not joined");
      }
      const auto [it, added] = slot.emplace(*segment, passes.size());
      if (added) {
        passes.push_back({*segment, {}});
        entries.emplace_back();
      }
      const Time enter = visits[k].t_out - model.bodyLag(passKindAt(map, model.kinematics(), route, k));
      entries[it->second].push_back({enter, SegmentTraversal{i, k}});
    }
  }
  for (std::size_t n = 0; n < passes.size(); ++n) {
    auto& e = entries[n];
    std::stable_sort(e.begin(), e.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    passes[n].traversals.reserve(e.size());
    for (const auto& [t, traversal] : e) passes[n].traversals.push_back(traversal);
  }
  std::sort(passes.begin(), passes.end(),
            [](const SegmentPasses& a, const SegmentPasses& b) { return a.segment < b.segment; });
  return passes;
}

}  // namespace rail_planner::timing

#include "rail_planner/timing/pass_order.hpp"

#include <algorithm>
#include <tuple>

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

}  // namespace rail_planner::timing

#include "coordination/internal/itinerary_spans.hpp"

#include <stdexcept>
#include <string>

#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::coordination::internal {

std::vector<timing::PassKind> passKinds(const track::TrackMap& map,
                                        const timing::WindowModel& model,
                                        const std::vector<common::StationIndex>& route) {
  std::vector<timing::PassKind> kinds(route.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    kinds[i] = timing::passKindAt(map, model.kinematics(), route, i);
  }
  return kinds;
}

ItinerarySpans deriveSpans(const track::TrackMap& map, const timing::WindowModel& model,
                           const timing::Itinerary& itinerary) {
  ItinerarySpans spans;
  const auto& visits = itinerary.visits;
  if (visits.empty()) return spans;
  for (const timing::Visit& visit : visits) {
    if (visit.station >= map.stationCount()) {
      throw std::out_of_range("[coordination] robot " + std::to_string(itinerary.robot) +
                              ": station index " + std::to_string(visit.station) +
                              " is outside the map");
    }
  }
  const auto route = itinerary.route();
  const auto kinds = passKinds(map, model, route);
  spans.windows.reserve(visits.size());
  spans.passages.reserve(visits.size() - 1);
  for (std::size_t i = 0; i < visits.size(); ++i) {
    WindowSpan window;
    window.station = visits[i].station;
    window.t_in = visits[i].t_in;
    window.t_out = visits[i].t_out;
    window.visit = i;
    window.pass = kinds[i];
    window.holding = visits[i].t_out == common::kInfiniteTime ||
                     visits[i].t_out - visits[i].t_in > model.passDuration(kinds[i]) + kHoldingMargin;
    spans.windows.push_back(window);
    if (i + 1 == visits.size()) break;
    const auto segment = map.findSegment(visits[i].station, visits[i + 1].station);
    if (!segment) {
      throw std::invalid_argument("[coordination] robot " + std::to_string(itinerary.robot) +
                                  ": visits " + std::to_string(i) + " and " +
                                  std::to_string(i + 1) + " are not joined by a segment");
    }
    PassageSpan passage;
    passage.segment = *segment;
    passage.from = visits[i].station;
    passage.to = visits[i + 1].station;
    passage.enter = visits[i].t_out - model.bodyLag(kinds[i]);
    passage.exit = visits[i + 1].t_in + model.bodyLag(kinds[i + 1]);
    passage.visit = i;
    spans.passages.push_back(passage);
  }
  return spans;
}

}  // namespace rail_planner::coordination::internal

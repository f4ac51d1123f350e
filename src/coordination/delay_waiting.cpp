#include "rail_planner/coordination/delay_waiting.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coordination/internal/itinerary_spans.hpp"

namespace rail_planner::coordination {

using common::Duration;
using common::kInfiniteTime;
using common::StationIndex;
using common::Time;
using timing::PassKind;

namespace {

/// The best arrival found so far at one (route position, gap) state.
struct Label {
  std::size_t gap;
  Time t_in;
  int parent;             // index of the label at the previous position, -1 at the anchor
  Time parent_departure;  // when the robot leaves the previous station (its t_out there)
};

std::string stationName(const track::TrackMap& map, StationIndex s) {
  return std::to_string(map.station(s).id);
}

}  // namespace

void fillItineraryMetrics(const track::TrackMap& map, const timing::WindowModel& model,
                          timing::Itinerary& itinerary, Time release,
                          const routing::NodeOccupancy* occupancy) {
  const auto& visits = itinerary.visits;
  itinerary.departure = 0.0;
  itinerary.arrival = 0.0;
  itinerary.travel_time = 0.0;
  itinerary.waiting = 0.0;
  itinerary.distance_m = 0.0;
  itinerary.weighted_distance = 0.0;
  itinerary.turns = 0;
  if (visits.empty()) return;
  const auto route = itinerary.route();
  const auto kinds = internal::passKinds(map, model, route);
  itinerary.departure = visits.front().t_out;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    if (kinds[i] == PassKind::Turn) ++itinerary.turns;
    if (i + 1 < visits.size()) {
      // Standing at the start before the release is no waiting: it may not go.
      const Time since = i == 0 ? std::max(visits[i].t_in, release) : visits[i].t_in;
      itinerary.waiting += std::max(0.0, visits[i].t_out - since - model.passDuration(kinds[i]));
      const auto segment = map.findSegment(visits[i].station, visits[i + 1].station);
      if (!segment) {
        throw std::invalid_argument("[fillItineraryMetrics] visits " + std::to_string(i) +
                                    " and " + std::to_string(i + 1) + " are not joined");
      }
      const double length = map.segment(*segment).length_m;
      itinerary.distance_m += length;
      itinerary.weighted_distance +=
          occupancy != nullptr ? routing::occupancyEdgeWeight(*occupancy, visits[i + 1].station, length)
                               : length;
    }
  }
  itinerary.arrival = visits.back().t_in + model.passDuration(kinds.back());
  itinerary.travel_time = itinerary.arrival - release;
}

FixedRouteSchedule scheduleFixedRoute(const track::TrackMap& map, const timing::WindowModel& model,
                                      const reservation::ReservationTable& table,
                                      const Anchor& anchor, const std::vector<StationIndex>& route,
                                      common::RobotId robot, int priority,
                                      const routing::NodeOccupancy* occupancy) {
  if (route.empty() || route.front() != anchor.station) {
    throw std::invalid_argument("[scheduleFixedRoute] the route must start at the anchor station");
  }
  FixedRouteSchedule result;
  // The full route: the fixed past, then the route from the anchor. Pass kinds
  // depend on the neighbours, so they are taken on the whole.
  std::vector<StationIndex> full;
  full.reserve(anchor.prefix.size() + route.size());
  for (const timing::Visit& visit : anchor.prefix) full.push_back(visit.station);
  full.insert(full.end(), route.begin(), route.end());
  const std::size_t a = anchor.prefix.size();
  const std::size_t n = full.size() - 1;
  const auto kinds = internal::passKinds(map, model, full);

  std::vector<common::SegmentIndex> segments(n, common::kNoSegment);
  for (std::size_t i = a; i < n; ++i) {
    const auto segment = map.findSegment(full[i], full[i + 1]);
    if (!segment) {
      throw std::invalid_argument("[scheduleFixedRoute] stations " + stationName(map, full[i]) +
                                  " and " + stationName(map, full[i + 1]) + " are not joined");
    }
    segments[i] = *segment;
  }
  // Delay waiting only waits: a route that drives a one-way segment the wrong
  // way (from the anchor on) has no timing, whatever the table says.
  for (std::size_t i = a; i < n; ++i) {
    if (!map.segment(segments[i]).allowsFrom(full[i])) {
      result.reason = "segment " + stationName(map, full[i]) + " -> " + stationName(map, full[i + 1]) +
                      " is one-way the other way";
      return result;
    }
  }

  const auto first_gap = table.gapContaining(full[a], anchor.t_in);
  if (!first_gap) {
    result.reason = "station " + stationName(map, full[a]) + " is held by another robot when it is there";
    return result;
  }

  // labels[i - a]: the states reached at route position i.
  std::vector<std::vector<Label>> labels(n - a + 1);
  labels[0].push_back(Label{*first_gap, anchor.t_in, -1, 0.0});
  std::size_t furthest = a;
  for (std::size_t i = a; i < n; ++i) {
    const auto& here = labels[i - a];
    if (here.empty()) break;
    furthest = i;
    auto& there = labels[i + 1 - a];
    const StationIndex next = full[i + 1];
    const bool next_is_goal = i + 1 == n;
    const double length = map.segment(segments[i]).length_m;
    const Duration gap_time = model.segmentGap(length);
    const Duration lag_from = model.bodyLag(kinds[i]);
    const Duration lag_to = model.bodyLag(kinds[i + 1]);
    const Duration occupancy_time = lag_from + gap_time + lag_to;
    // How long the next window must at least last inside its gap.
    const Duration next_need = model.passDuration(kinds[i + 1]);
    for (std::size_t l = 0; l < here.size(); ++l) {
      const Label& label = here[l];
      const reservation::SafeInterval gap = table.gap(full[i], label.gap);
      Time lo = label.t_in + model.passDuration(kinds[i]);
      if (i == a) {
        lo = std::max(lo, anchor.earliest_departure);
        if (anchor.departure_pass) {
          lo = std::max(lo, anchor.earliest_departure +
                                std::max(0.0, model.passDuration(kinds[a]) - model.passDuration(*anchor.departure_pass)));
        }
        lo = std::max(lo, anchor.centred_at + model.exitFromCentre(kinds[a]));
      }
      const Time hi = gap.end;
      if (lo > hi) continue;
      const std::size_t gap_count = table.gapCount(next);
      for (std::size_t h = table.firstGapEndingAfter(next, lo + gap_time); h < gap_count; ++h) {
        const reservation::SafeInterval next_gap = table.gap(next, h);
        if (next_gap.start > next_gap.end) continue;  // overlapping holds leave no gap
        if (next_gap.start - gap_time > hi) break;
        // A parked robot holds its goal for ever: only the last gap will do.
        if (next_is_goal && next_gap.end != kInfiniteTime) continue;
        const Time d_lo = std::max(lo, next_gap.start - gap_time);
        const Time d_hi = next_is_goal ? hi : std::min(hi, next_gap.end - gap_time - next_need);
        if (d_lo > d_hi) continue;
        const auto enter = table.earliestSegmentEntry(segments[i], full[i], d_lo - lag_from,
                                                      d_hi - lag_from, occupancy_time);
        if (!enter) continue;
        const Time departure = *enter + lag_from;
        const Time arrival = departure + gap_time;
        auto found = std::find_if(there.begin(), there.end(),
                                  [&](const Label& x) { return x.gap == h; });
        if (found == there.end()) {
          there.push_back(Label{h, arrival, static_cast<int>(l), departure});
        } else if (arrival < found->t_in) {
          found->t_in = arrival;
          found->parent = static_cast<int>(l);
          found->parent_departure = departure;
        }
      }
    }
  }

  const auto& last = labels[n - a];
  const Label* best = nullptr;
  if (n == a) {
    // Already at the goal: it parks where it is.
    const reservation::SafeInterval gap = table.gap(full[a], *first_gap);
    if (gap.end == kInfiniteTime) best = &labels[0][0];
  } else {
    for (const Label& label : last) {
      if (best == nullptr || label.t_in < best->t_in) best = &label;
    }
  }
  if (best == nullptr) {
    if (n == a || furthest + 1 >= n) {
      result.reason = "the goal " + stationName(map, full[n]) +
                      " is held for ever by another robot (parked, standing or closed)";
    } else {
      result.reason = "no conflict-free timing on this route past station " +
                      stationName(map, full[furthest]);
    }
    return result;
  }

  // Walk back from the goal to the anchor.
  std::vector<Time> t_in(n - a + 1);
  std::vector<Time> t_out(n - a + 1, kInfiniteTime);
  {
    const Label* label = best;
    for (std::size_t i = n; ; --i) {
      t_in[i - a] = label->t_in;
      if (i == a) break;
      t_out[i - 1 - a] = label->parent_departure;
      label = &labels[i - 1 - a][static_cast<std::size_t>(label->parent)];
    }
  }
  timing::Itinerary& itinerary = result.itinerary;
  itinerary.robot = robot;
  itinerary.priority = priority;
  itinerary.visits = anchor.prefix;
  for (std::size_t i = a; i <= n; ++i) {
    timing::Visit visit;
    visit.station = full[i];
    visit.t_in = t_in[i - a];
    visit.t_out = t_out[i - a];
    itinerary.visits.push_back(visit);
  }
  fillItineraryMetrics(map, model, itinerary, anchor.release, occupancy);
  result.feasible = true;
  return result;
}

}  // namespace rail_planner::coordination

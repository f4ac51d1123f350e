#include "rail_planner/timing/route_timing.hpp"

#include <cmath>
#include <stdexcept>

namespace rail_planner::timing {

using common::Duration;
using common::StationIndex;
using common::Time;

PassKind passKindAt(const track::TrackMap& map, const track::Kinematics& kinematics,
                    const std::vector<StationIndex>& route, std::size_t i) {
  if (route.size() == 1) return PassKind::Only;
  if (i == 0) return PassKind::Start;
  if (i + 1 == route.size()) return PassKind::Goal;
  return map.isTurn(route[i - 1], route[i], route[i + 1], kinematics.turn_angle_deg)
             ? PassKind::Turn
             : PassKind::Straight;
}

RouteTiming computeRouteTiming(const track::TrackMap& map, const WindowModel& model,
                               const std::vector<StationIndex>& route, Time departure,
                               const std::vector<Duration>& waits, bool park_at_goal) {
  if (route.empty()) throw std::invalid_argument("[computeRouteTiming] empty route");
  if (!waits.empty() && waits.size() != route.size()) {
    throw std::invalid_argument("[computeRouteTiming] waits must be empty or one per station");
  }
  if (!std::isfinite(departure)) {
    throw std::invalid_argument("[computeRouteTiming] departure must be finite");
  }
  for (const Duration wait : waits) {
    if (!std::isfinite(wait) || wait < 0.0) {
      throw std::invalid_argument("[computeRouteTiming] waits must be finite and >= 0");
    }
  }
  const auto& kinematics = model.kinematics();
  RouteTiming timing;
  timing.departure = departure;
  timing.stations.reserve(route.size());
  timing.segments.reserve(route.size() - 1);

  Time t_in = departure;
  for (std::size_t i = 0; i < route.size(); ++i) {
    StationWindow window;
    window.station = route[i];
    window.pass = passKindAt(map, kinematics, route, i);
    window.t_in = t_in;
    const bool last = i + 1 == route.size();
    window.wait = (waits.empty() || last) ? 0.0 : waits[i];
    timing.waiting += window.wait;
    if (last) {
      timing.arrival = t_in + model.passDuration(window.pass);
      window.t_out = park_at_goal ? common::kInfiniteTime : timing.arrival;
      timing.stations.push_back(window);
      break;
    }
    window.t_out = t_in + window.wait + model.passDuration(window.pass);
    if (window.pass == PassKind::Turn) ++timing.turns;

    const auto segment_index = map.findSegment(route[i], route[i + 1]);
    if (!segment_index) {
      throw std::invalid_argument("[computeRouteTiming] stations " +
                                  std::to_string(map.station(route[i]).id) + " and " +
                                  std::to_string(map.station(route[i + 1]).id) +
                                  " are not joined by a segment");
    }
    const double length = map.segment(*segment_index).length_m;
    timing.distance_m += length;
    const Time next_t_in = window.t_out + model.segmentGap(length);
    const PassKind next_pass = passKindAt(map, kinematics, route, i + 1);
    SegmentOccupancy occupancy;
    occupancy.segment = *segment_index;
    occupancy.from = route[i];
    occupancy.to = route[i + 1];
    occupancy.t_enter = window.t_out - model.bodyLag(window.pass);
    occupancy.t_exit = next_t_in + model.bodyLag(next_pass);
    timing.segments.push_back(occupancy);
    timing.stations.push_back(window);
    t_in = next_t_in;
  }
  timing.travel_time = timing.arrival - departure;
  return timing;
}

}  // namespace rail_planner::timing

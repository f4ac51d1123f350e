#include "rail_planner/localization/planned_route.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rail_planner::localization {

using common::Time;

PlannedRoute::PlannedRoute(const track::TrackMap& map, std::vector<RouteWaypoint> waypoints)
    : map_(&map), waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("[PlannedRoute::PlannedRoute] no waypoints");
  double s = 0.0;
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    const RouteWaypoint& w = waypoints_[i];
    map.station(w.station);  // throws std::out_of_range on a bad index
    if (!std::isfinite(w.time)) throw std::invalid_argument("[PlannedRoute::PlannedRoute] non-finite time");
    if (i == 0) {
      knots_.emplace_back(w.time, 0.0);
      continue;
    }
    const RouteWaypoint& previous = waypoints_[i - 1];
    if (w.time < previous.time) {
      throw std::invalid_argument("[PlannedRoute::PlannedRoute] waypoint " + std::to_string(i) +
                                  " is earlier than the one before");
    }
    if (w.station != previous.station) {
      const auto segment = map.findSegment(previous.station, w.station);
      if (!segment) {
        throw std::invalid_argument("[PlannedRoute::PlannedRoute] stations " +
                                    std::to_string(map.station(previous.station).id) + " and " +
                                    std::to_string(map.station(w.station).id) + " are not joined");
      }
      if (!(w.time > previous.time)) {
        throw std::invalid_argument("[PlannedRoute::PlannedRoute] leg " + std::to_string(i) + " takes no time");
      }
      const double length = map.segment(*segment).length_m;
      legs_.push_back({*segment, previous.station, w.station, s, s + length, previous.time, w.time});
      s += length;
    }
    knots_.emplace_back(w.time, s);
  }
}

PlannedRoute PlannedRoute::fromStations(const track::TrackMap& map,
                                        const std::vector<common::StationIndex>& stations,
                                        const std::vector<Time>& times) {
  if (stations.size() != times.size()) {
    throw std::invalid_argument("[PlannedRoute::fromStations] " + std::to_string(stations.size()) +
                                " stations but " + std::to_string(times.size()) + " times");
  }
  std::vector<RouteWaypoint> waypoints;
  for (std::size_t i = 0; i < stations.size(); ++i) waypoints.push_back({times[i], stations[i]});
  return PlannedRoute(map, std::move(waypoints));
}

double PlannedRoute::expectedArcLength(Time t) const {
  if (t <= knots_.front().first) return knots_.front().second;
  if (t >= knots_.back().first) return knots_.back().second;
  const auto upper = std::upper_bound(knots_.begin(), knots_.end(), t,
                                      [](Time value, const auto& knot) { return value < knot.first; });
  const auto lower = upper - 1;
  const double span = upper->first - lower->first;
  if (span <= 0.0) return upper->second;
  return lower->second + (t - lower->first) / span * (upper->second - lower->second);
}

double PlannedRoute::expectedSpeed(Time t) const {
  if (t < knots_.front().first || t >= knots_.back().first) return 0.0;
  const auto upper = std::upper_bound(knots_.begin(), knots_.end(), t,
                                      [](Time value, const auto& knot) { return value < knot.first; });
  const auto lower = upper - 1;
  const double span = upper->first - lower->first;
  return span > 0.0 ? (upper->second - lower->second) / span : 0.0;
}

std::pair<Time, Time> PlannedRoute::plannedTimesAt(double s_m) const {
  const double s = std::clamp(s_m, 0.0, length_m());
  Time earliest = knots_.front().first;
  Time latest = knots_.back().first;
  // Earliest: the first knot at or beyond s.
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    if (knots_[k].second >= s) {
      if (k == 0 || knots_[k].second == s) {
        earliest = knots_[k].first;
      } else {
        const auto& a = knots_[k - 1];
        const auto& b = knots_[k];
        earliest = a.first + (s - a.second) / (b.second - a.second) * (b.first - a.first);
      }
      break;
    }
  }
  // Latest: the last knot at or before s.
  for (std::size_t k = knots_.size(); k-- > 0;) {
    if (knots_[k].second <= s) {
      if (k + 1 == knots_.size() || knots_[k].second == s) {
        latest = knots_[k].first;
      } else {
        const auto& a = knots_[k];
        const auto& b = knots_[k + 1];
        latest = a.first + (s - a.second) / (b.second - a.second) * (b.first - a.first);
      }
      break;
    }
  }
  // A robot stands at its start until it leaves and at its goal after it arrives (ERRATA 9).
  if (s <= 0.0) earliest = -std::numeric_limits<double>::infinity();
  if (s >= length_m()) latest = std::numeric_limits<double>::infinity();
  return {earliest, latest};
}

common::Duration PlannedRoute::delay(Time t, double s_m) const {
  const auto [earliest, latest] = plannedTimesAt(s_m);
  if (t > latest) return t - latest;
  if (t < earliest) return t - earliest;
  return 0.0;
}

std::optional<double> PlannedRoute::arcLengthOn(common::SegmentIndex segment, double fraction,
                                                double near_s_m) const {
  std::optional<double> best;
  const track::Segment& track_segment = map_->segment(segment);
  for (const Leg& leg : legs_) {
    if (leg.segment != segment) continue;
    const double along = leg.from == track_segment.a ? fraction : 1.0 - fraction;
    const double s = leg.s_begin_m + along * (leg.s_end_m - leg.s_begin_m);
    if (!best || std::abs(s - near_s_m) < std::abs(*best - near_s_m)) best = s;
  }
  return best;
}

const PlannedRoute::Leg& PlannedRoute::legAt(double s_m) const {
  if (legs_.empty()) throw std::logic_error("[PlannedRoute::legAt] the route has no legs");
  const auto it = std::lower_bound(legs_.begin(), legs_.end(), s_m,
                                   [](const Leg& leg, double value) { return leg.s_end_m < value; });
  return it == legs_.end() ? legs_.back() : *it;
}

common::Point2 PlannedRoute::pointAt(double s_m) const {
  if (legs_.empty()) return map_->station(waypoints_.front().station).position_m;
  const Leg& leg = legAt(s_m);
  const double along = std::clamp((s_m - leg.s_begin_m) / (leg.s_end_m - leg.s_begin_m), 0.0, 1.0);
  const common::Point2& from = map_->station(leg.from).position_m;
  const common::Point2& to = map_->station(leg.to).position_m;
  return from + along * (to - from);
}

std::vector<common::SegmentIndex> PlannedRoute::segmentsNear(double s_m, double radius_m) const {
  std::vector<common::SegmentIndex> segments;
  for (const Leg& leg : legs_) {
    if (leg.s_end_m >= s_m - radius_m && leg.s_begin_m <= s_m + radius_m &&
        std::find(segments.begin(), segments.end(), leg.segment) == segments.end()) {
      segments.push_back(leg.segment);
    }
  }
  return segments;
}

}  // namespace rail_planner::localization

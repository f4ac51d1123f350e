// The motion model: a robot driving its reservation with the Table 1 kinematics.
#include "rail_planner/sim/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rail_planner/timing/window_model.hpp"

namespace rail_planner::sim {
namespace {

using common::Time;

/// Arc lengths this close are the same point (rounding of the leg sums).
constexpr double kSamePoint_m = 1e-9;

/// Arc length of each visit's station along the route (empty when two are not joined).
std::vector<double> visitArcLengths(const track::TrackMap& map, const timing::Itinerary& itinerary) {
  std::vector<double> s(itinerary.visits.size(), 0.0);
  for (std::size_t i = 1; i < itinerary.visits.size(); ++i) {
    const auto segment = map.findSegment(itinerary.visits[i - 1].station, itinerary.visits[i].station);
    if (!segment) return {};
    s[i] = s[i - 1] + map.segment(*segment).length_m;
  }
  return s;
}

/// The index of the leg that s lies on, [s_begin, s_end) (the last leg for its end).
std::size_t legIndexAt(const std::vector<localization::PlannedRoute::Leg>& legs, double s) {
  std::size_t k = 0;
  while (k + 1 < legs.size() && s >= legs[k].s_end_m) ++k;
  return k;
}

}  // namespace

const char* toString(MotionMode mode) {
  switch (mode) {
    case MotionMode::Idle: return "idle";
    case MotionMode::Driving: return "driving";
    case MotionMode::Waiting: return "waiting";
    case MotionMode::Delayed: return "delayed";
    case MotionMode::Faulted: return "faulted";
  }
  return "?";
}

session::RailPosition MotionState::railPosition(const track::TrackMap& map) const {
  if (station != common::kNoStation) return session::RailPosition::atStation(station);
  return session::RailPosition::onSegmentFrom(map, segment, from, offset_m);
}

MotionModel::MotionModel(const track::TrackMap& map, const track::Kinematics& kinematics,
                         common::StationIndex start, Time t0, const MotionOptions& options)
    : map_(&map),
      kinematics_(kinematics),
      options_(options),
      monitor_(map, kinematics, options.late_tolerance_s, options.late_tolerance_s),
      rng_(options.seed),
      start_(start),
      time_(t0) {
  if (!std::isfinite(t0)) throw std::invalid_argument("[MotionModel] the start time must be finite");
  if (!(std::isfinite(options.speed_noise) && options.speed_noise >= 0.0 && options.speed_noise <= 0.5)) {
    throw std::invalid_argument("[MotionModel] speed_noise must be within [0, 0.5], got " +
                                std::to_string(options.speed_noise));
  }
  map.station(start);  // std::out_of_range on a bad index
}

void MotionModel::checkTime(Time t, const char* where) const {
  if (!std::isfinite(t) || t < time_) {
    throw std::invalid_argument(std::string("[MotionModel::") + where + "] time " + std::to_string(t) +
                                " is not finite or before the model's time " + std::to_string(time_));
  }
}

std::optional<common::StationIndex> MotionModel::exactStation() const {
  if (!route_) return start_;
  const auto& legs = route_->legs();
  if (legs.empty()) return route_->waypoints().front().station;
  const auto& leg = legs[legIndexAt(legs, s_)];
  if (s_ - leg.s_begin_m <= kSamePoint_m) return leg.from;
  if (leg.s_end_m - s_ <= kSamePoint_m) return leg.to;
  return std::nullopt;
}

std::optional<std::string> MotionModel::setReservation(const timing::Itinerary& itinerary, Time t) {
  checkTime(t, "setReservation");
  advanceTo(t);
  if (itinerary.empty()) return std::string("the reservation has no visits");
  std::optional<localization::PlannedRoute> route;
  try {
    route.emplace(session::plannedRoute(*map_, timing::WindowModel(kinematics_), itinerary));
  } catch (const std::exception& error) {
    return std::string("the reservation is not a drivable route: ") + error.what();
  }
  const double expected = route->expectedArcLength(t);
  const auto along = visitArcLengths(*map_, itinerary);
  // The arc length of station `station` on the new route nearest to where the plan has the robot.
  const auto atStation = [&](common::StationIndex station) -> std::optional<double> {
    std::optional<double> best;
    for (std::size_t i = 0; i < itinerary.visits.size(); ++i) {
      if (itinerary.visits[i].station != station) continue;
      if (!best || std::abs(along[i] - expected) < std::abs(*best - expected)) best = along[i];
    }
    return best;
  };

  std::optional<double> s;
  if (const auto station = exactStation()) {
    s = atStation(*station);
  } else {
    const auto& leg = route_->legs()[legIndexAt(route_->legs(), s_)];
    const track::Segment& segment = map_->segment(leg.segment);
    const double past = s_ - leg.s_begin_m;
    const double length = leg.s_end_m - leg.s_begin_m;
    const double from_a = leg.from == segment.a ? past : length - past;
    s = route->arcLengthOn(leg.segment, std::clamp(from_a / length, 0.0, 1.0), expected);
    const double snap = 0.5 * (kinematics_.station_zone_m + kinematics_.robot_length_m);
    if (!s && past <= snap) s = atStation(leg.from);
    if (!s && length - past <= snap) s = atStation(leg.to);
  }
  if (!s) {
    const MotionState here = state();
    const auto name = [&](common::StationIndex i) { return std::to_string(map_->station(i).id); };
    return "the reservation's route does not pass where the robot is (" +
           (here.station != common::kNoStation ? "at station " + name(here.station)
                                               : "between stations " + name(here.from) + " and " + name(here.to)) +
           ")";
  }
  itinerary_ = itinerary;
  route_ = std::move(route);
  s_ = *s;
  return std::nullopt;
}

void MotionModel::advanceTo(Time t) {
  checkTime(t, "advanceTo");
  const double dt = t - time_;
  if (dt == 0.0) return;
  const double s_before = s_;
  const Time drive_from = std::max(time_, delayed_until_);
  if (route_ && !faulted_ && t > drive_from && !route_->legs().empty()) {
    double factor = 1.0;
    if (options_.speed_noise > 0.0) {
      factor = std::clamp(1.0 + options_.speed_noise * noise_(rng_), 0.5, 1.5);
    }
    // Free driving at the planned speed of each leg (times the noise)...
    const auto& legs = route_->legs();
    double s = s_;
    double remaining = t - drive_from;
    while (remaining > 0.0 && s < route_->length_m()) {
      const auto& leg = legs[legIndexAt(legs, s)];
      const double speed = factor * (leg.s_end_m - leg.s_begin_m) / (leg.t_end - leg.t_begin);
      const double to_end = (leg.s_end_m - s) / speed;
      if (to_end <= remaining) {
        s = leg.s_end_m;
        remaining -= to_end;
      } else {
        s += speed * remaining;
        remaining = 0.0;
      }
    }
    // ...but never ahead of the plan (it enters no zone before its window).
    const double planned = route_->expectedArcLength(t);
    if (s_ < planned) s_ = std::min(s, planned);
  }
  speed_ = (s_ - s_before) / dt;
  time_ = t;
}

void MotionModel::delay(Time t, common::Duration duration) {
  checkTime(t, "delay");
  if (!(std::isfinite(duration) && duration > 0.0)) {
    throw std::invalid_argument("[MotionModel::delay] duration must be finite and > 0, got " +
                                std::to_string(duration));
  }
  advanceTo(t);
  delayed_until_ = std::max(delayed_until_, t) + duration;
}

void MotionModel::fault(Time t) {
  checkTime(t, "fault");
  advanceTo(t);
  faulted_ = true;
  speed_ = 0.0;
}

void MotionModel::repair(Time t) {
  checkTime(t, "repair");
  advanceTo(t);
  faulted_ = false;
}

MotionState MotionModel::state() const {
  MotionState state;
  state.time = time_;
  state.arc_length_m = s_;
  state.speed_mps = faulted_ ? 0.0 : speed_;
  if (faulted_) {
    state.mode = MotionMode::Faulted;
  } else if (time_ < delayed_until_) {
    state.mode = MotionMode::Delayed;
  } else if (!route_) {
    state.mode = MotionMode::Idle;
  } else {
    state.mode = state.speed_mps > 0.0 ? MotionMode::Driving : MotionMode::Waiting;
  }
  if (!route_ || route_->legs().empty()) {
    state.station = *exactStation();
    state.point_m = map_->station(state.station).position_m;
    state.arrived = route_.has_value();
  } else {
    const auto& legs = route_->legs();
    const auto& leg = legs[legIndexAt(legs, s_)];
    const double past = std::clamp(s_ - leg.s_begin_m, 0.0, leg.s_end_m - leg.s_begin_m);
    const double length = leg.s_end_m - leg.s_begin_m;
    const double half_zone = 0.5 * kinematics_.station_zone_m;
    if (past <= half_zone) {
      state.station = leg.from;
    } else if (length - past <= half_zone) {
      state.station = leg.to;
    } else {
      state.segment = leg.segment;
      state.from = leg.from;
      state.to = leg.to;
      state.offset_m = past;  // a leg is as long as its segment
    }
    state.point_m = route_->pointAt(s_);
    state.arrived = s_ >= route_->length_m() - kSamePoint_m;
  }
  if (itinerary_) {
    const auto check = monitor_.checkArcLength(*itinerary_, s_, time_);
    state.delay_s = check.delay_s;
    state.late = check.progress == session::Progress::Late;
  }
  return state;
}

}  // namespace rail_planner::sim

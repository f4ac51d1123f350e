// The motion model: a robot driving its reservation with the Table 1 kinematics.
#include "rail_planner/sim/motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/timing/window_model.hpp"

namespace rail_planner::sim {
namespace {

using common::Time;

/// Arc lengths this close are the same point (rounding of the leg sums).
constexpr double kSamePoint_m = 1e-9;

/// A free-driving speed for a piece of the plan that takes no time (rounding).
constexpr double kInstantSpeed_mps = 1e9;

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

double MotionModel::Trajectory::at(Time t) const {
  if (t <= knots.front().first) return knots.front().second;
  if (t >= knots.back().first) return knots.back().second;
  const auto upper = std::upper_bound(knots.begin(), knots.end(), t,
                                      [](Time value, const auto& knot) { return value < knot.first; });
  const auto lower = upper - 1;
  const double span = upper->first - lower->first;
  if (span <= 0.0) return upper->second;
  return lower->second + (t - lower->first) / span * (upper->second - lower->second);
}

Time MotionModel::Trajectory::lastAtOrBefore(double s_m) const {
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const auto& [t0, a0] = knots[k];
    const auto& [t1, a1] = knots[k + 1];
    if (a1 <= s_m + kSamePoint_m) continue;
    if (a0 >= s_m) return t0;
    return t0 + (s_m - a0) / (a1 - a0) * (t1 - t0);
  }
  return common::kInfiniteTime;
}

Time MotionModel::Trajectory::firstAtOrBeyond(double s_m) const {
  for (const auto& [t, a] : knots) {
    if (a >= s_m - kSamePoint_m) return t;
  }
  return common::kInfiniteTime;
}

common::Duration MotionModel::Trajectory::drivingTime(double from_m, double to_m) const {
  common::Duration total = 0.0;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const auto& [t0, a0] = knots[k];
    const auto& [t1, a1] = knots[k + 1];
    const double overlap = std::min(a1, to_m) - std::max(a0, from_m);
    if (a1 <= a0 || overlap <= 0.0) continue;  // a wait, or not between the two
    total += overlap / (a1 - a0) * (t1 - t0);
  }
  return total;
}

common::Duration MotionModel::lag(common::Duration stand_s) const {
  if (!(std::isfinite(stand_s) && stand_s >= 0.0)) {
    throw std::invalid_argument("[MotionModel::lag] stand_s must be finite and >= 0, got " + std::to_string(stand_s));
  }
  if (!route_ || route_->knots.empty() || s_ >= route_->length_m - kSamePoint_m) return 0.0;
  // The next instant the plan must have moved on: the rear leaving the zone
  // its body is in, else (between zones) the front entering the next, else
  // (in the goal's zone) the arrival. What the robot lost before (a wait of
  // the plan cut short) is no lag as long as it can still make that instant.
  const double h = zoneReach();
  double event = route_->length_m;
  for (const double s_i : route_->visit_s_m) {
    for (const double edge : {s_i - h, s_i + h}) {
      if (edge >= s_ - kSamePoint_m && edge < event) event = edge;
    }
  }
  Time planned = route_->lastAtOrBefore(event);
  if (planned == common::kInfiniteTime) planned = route_->firstAtOrBeyond(event);  // the arrival
  return std::max(0.0, time_ + stand_s + route_->drivingTime(s_, event) - planned);
}

double MotionModel::Trajectory::speedAt(double s_m) const {
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double ds = knots[k + 1].second - knots[k].second;
    if (ds <= 0.0 || s_m >= knots[k + 1].second) continue;
    if (s_m < knots[k].second) break;
    const double dt = knots[k + 1].first - knots[k].first;
    return dt > 0.0 ? ds / dt : kInstantSpeed_mps;
  }
  return 0.0;
}

std::optional<MotionModel::Trajectory> MotionModel::trajectoryOf(const timing::Itinerary& itinerary,
                                                                 std::string& why) const {
  const auto& visits = itinerary.visits;
  if (visits.empty()) {
    why = "the reservation has no visits";
    return std::nullopt;
  }
  const auto name = [&](common::StationIndex i) { return std::to_string(map_->station(i).id); };
  Trajectory trajectory;
  trajectory.visit_s_m.assign(visits.size(), 0.0);
  for (std::size_t i = 0; i < visits.size(); ++i) {
    if (visits[i].station >= map_->stationCount()) {
      why = "visit " + std::to_string(i) + " names no station of the track";
      return std::nullopt;
    }
    const bool last = i + 1 == visits.size();
    if (!std::isfinite(visits[i].t_in) || std::isnan(visits[i].t_out) || visits[i].t_out < visits[i].t_in ||
        (!last && !std::isfinite(visits[i].t_out)) || (i > 0 && visits[i].t_in < visits[i - 1].t_out)) {
      why = "the times of visit " + std::to_string(i) + " (station " + name(visits[i].station) + ") go back";
      return std::nullopt;
    }
    if (i == 0) continue;
    const auto segment = map_->findSegment(visits[i - 1].station, visits[i].station);
    if (!segment) {
      why = "stations " + name(visits[i - 1].station) + " and " + name(visits[i].station) + " are not joined";
      return std::nullopt;
    }
    const double s_begin = trajectory.visit_s_m[i - 1];
    trajectory.visit_s_m[i] = s_begin + map_->segment(*segment).length_m;
    trajectory.legs.push_back({*segment, visits[i - 1].station, visits[i].station, s_begin, trajectory.visit_s_m[i]});
  }
  trajectory.length_m = trajectory.visit_s_m.back();

  const timing::WindowModel model(kinematics_);
  const double h = zoneReach();
  auto& knots = trajectory.knots;
  const auto add = [&](Time t, double s) {
    // Neither goes back (a window shorter than its pass is rounding).
    if (!knots.empty()) {
      t = std::max(t, knots.back().first);
      s = std::clamp(s, knots.back().second, trajectory.length_m);
    }
    knots.emplace_back(t, s);
  };
  const auto route = itinerary.route();
  const std::size_t n = visits.size();
  for (std::size_t i = 0; i < n; ++i) {
    const timing::Visit& v = visits[i];
    const double s_i = trajectory.visit_s_m[i];
    if (n == 1) {
      add(v.t_in, s_i);
    } else if (i == 0) {
      add(v.t_in, s_i);
      add(std::max(v.t_in, v.t_out - model.startExit()), s_i);
      add(v.t_out, s_i + h);
    } else if (i + 1 == n) {
      add(v.t_in, s_i - h);
      add(v.t_in + model.goalEntry(), s_i);
    } else {
      const double half = 0.5 * model.passDuration(timing::passKindAt(*map_, kinematics_, route, i));
      add(v.t_in, s_i - h);
      if (v.t_out - half >= v.t_in + half) {
        add(v.t_in + half, s_i);
        add(v.t_out - half, s_i);
      } else {
        add(0.5 * (v.t_in + v.t_out), s_i);
      }
      add(v.t_out, s_i + h);
    }
  }
  return trajectory;
}

const MotionModel::Leg& MotionModel::legAt(double s_m) const {
  const auto& legs = route_->legs;
  std::size_t k = 0;
  while (k + 1 < legs.size() && s_m >= legs[k].s_end_m) ++k;
  return legs[k];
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
  if (route_->legs.empty()) return itinerary_->visits.front().station;
  const Leg& leg = legAt(s_);
  if (s_ - leg.s_begin_m <= kSamePoint_m) return leg.from;
  if (leg.s_end_m - s_ <= kSamePoint_m) return leg.to;
  return std::nullopt;
}

std::optional<std::string> MotionModel::setReservation(const timing::Itinerary& itinerary, Time t) {
  checkTime(t, "setReservation");
  advanceTo(t);
  std::string why;
  auto route = trajectoryOf(itinerary, why);
  if (!route) return "the reservation is not a drivable route: " + why;
  const double expected = route->at(t);
  // The arc length of `station` on the new route nearest to where the plan has the robot.
  const auto atStation = [&](common::StationIndex station) -> std::optional<double> {
    std::optional<double> best;
    for (std::size_t i = 0; i < itinerary.visits.size(); ++i) {
      if (itinerary.visits[i].station != station) continue;
      const double s = route->visit_s_m[i];
      if (!best || std::abs(s - expected) < std::abs(*best - expected)) best = s;
    }
    return best;
  };
  // The arc length of a point `from_a` metres from station a of `segment` on the new route.
  const auto onSegment = [&](common::SegmentIndex segment, double from_a) -> std::optional<double> {
    std::optional<double> best;
    const track::Segment& track_segment = map_->segment(segment);
    for (const Leg& leg : route->legs) {
      if (leg.segment != segment) continue;
      const double s = leg.s_begin_m + (leg.from == track_segment.a ? from_a : track_segment.length_m - from_a);
      if (!best || std::abs(s - expected) < std::abs(*best - expected)) best = s;
    }
    return best;
  };

  std::optional<double> s;
  if (const auto station = exactStation()) {
    s = atStation(*station);
  } else {
    const Leg& leg = legAt(s_);
    const track::Segment& segment = map_->segment(leg.segment);
    const double past = s_ - leg.s_begin_m;
    const double length = leg.s_end_m - leg.s_begin_m;
    s = onSegment(leg.segment, leg.from == segment.a ? past : length - past);
    const double snap = zoneReach();
    // Near a station, that station's visit where the plan has it now beats
    // a pass of this segment far from there (the route's history: a plan
    // that reverses at the station the robot has just left behind would
    // send it back over what it drove long ago).
    const auto nearStation = [&](common::StationIndex station) {
      const auto c = atStation(station);
      if (c && (!s || std::abs(*s - expected) > std::abs(*c - expected) + length)) s = c;
    };
    if (past <= snap) nearStation(leg.from);
    if (length - past <= snap) nearStation(leg.to);
    if (!s && itinerary.visits.front().station == leg.to) {
      // Planned from the station it is driving into (as the coordinator
      // positions a robot on a segment): the first window opens when its
      // front may enter that zone (the robot before it has left), so it
      // drives up at v_s to touch the zone at the first visit's t_in, is
      // centred t_e later, and leaves as from a start (its rear out at
      // t_out); a window shorter than t_e + t_0 is driven through evenly.
      const double to_go = length - past;
      const timing::Visit& first = itinerary.visits.front();
      const timing::WindowModel model(kinematics_);
      auto& knots = route->knots;
      std::size_t centred = 0;
      while (centred < knots.size() && knots[centred].second <= kSamePoint_m) ++centred;
      knots.erase(knots.begin(), knots.begin() + static_cast<std::ptrdiff_t>(centred));
      std::vector<std::pair<Time, double>> approach;
      if (to_go > snap) approach.emplace_back(first.t_in - (to_go - snap) / kinematics_.straight_speed_mps, -to_go);
      approach.emplace_back(first.t_in, -snap);
      if (itinerary.visits.size() == 1) {
        approach.emplace_back(first.t_in + model.goalEntry(), 0.0);
      } else if (first.t_out - first.t_in >= model.goalEntry() + model.startExit()) {
        approach.emplace_back(first.t_in + model.goalEntry(), 0.0);
        approach.emplace_back(first.t_out - model.startExit(), 0.0);
      } else {
        approach.emplace_back(0.5 * (first.t_in + first.t_out), 0.0);
      }
      knots.insert(knots.begin(), approach.begin(), approach.end());
      route->legs.insert(route->legs.begin(), Leg{leg.segment, leg.from, leg.to, -length, 0.0});
      s = -to_go;
    }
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
  hold_.reset();
  return std::nullopt;
}

std::optional<std::size_t> MotionModel::nextEntry() const {
  if (!route_) return std::nullopt;
  const double h = zoneReach();
  for (std::size_t i = 0; i < route_->visit_s_m.size(); ++i) {
    if (s_ <= route_->visit_s_m[i] - h + kSamePoint_m) return i;
  }
  return std::nullopt;
}

bool MotionModel::atStopLine() const {
  if (!hold_) return false;
  const double h = zoneReach();
  return std::abs(s_ - (route_->visit_s_m[*hold_] - h)) <= 1e-6;
}

void MotionModel::holdBefore(std::optional<std::size_t> visit) {
  if (visit && (!route_ || *visit >= route_->visit_s_m.size())) {
    throw std::out_of_range("[MotionModel::holdBefore] visit " + std::to_string(*visit) +
                            " is not a visit of the reservation");
  }
  hold_ = visit;
}

void MotionModel::advanceTo(Time t) {
  checkTime(t, "advanceTo");
  const double dt = t - time_;
  if (dt == 0.0) return;
  const double s_before = s_;
  const Time drive_from = std::max(time_, delayed_until_);
  if (route_ && !faulted_ && t > drive_from && !route_->legs.empty()) {
    double factor = 1.0;
    if (options_.speed_noise > 0.0) {
      factor = std::clamp(1.0 + options_.speed_noise * noise_(rng_), 0.5, 1.5);
    }
    // Free driving at the planned speed of each piece (times the noise)...
    double s = s_;
    double remaining = t - drive_from;
    while (remaining > 0.0 && s < route_->length_m) {
      const double speed = factor * route_->speedAt(s);
      if (speed <= 0.0) break;
      // The end of this piece: the next knot beyond s.
      double piece_end = route_->length_m;
      for (const auto& knot : route_->knots) {
        if (knot.second > s) {
          piece_end = knot.second;
          break;
        }
      }
      const double to_end = (piece_end - s) / speed;
      if (to_end <= remaining) {
        s = piece_end;
        remaining -= to_end;
      } else {
        s += speed * remaining;
        remaining = 0.0;
      }
    }
    // ...but never ahead of the plan (it enters no zone before its window),
    // nor past a stop line.
    double limit = route_->at(t);
    if (hold_) {
      const double h = zoneReach();
      const double line = route_->visit_s_m[*hold_] - h;
      if (s_ <= line + kSamePoint_m) limit = std::min(limit, line);  // not past it already
    }
    if (s_ < limit) s_ = std::min(s, limit);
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
  if (!route_ || route_->legs.empty()) {
    state.station = *exactStation();
    state.point_m = map_->station(state.station).position_m;
    state.arrived = route_.has_value();
  } else {
    const Leg& leg = legAt(s_);
    const double length = leg.s_end_m - leg.s_begin_m;
    const double past = std::clamp(s_ - leg.s_begin_m, 0.0, length);
    const double half_zone = 0.5 * kinematics_.station_zone_m;
    if (past <= half_zone) {
      state.station = leg.from;
    } else if (length - past <= half_zone) {
      state.station = leg.to;
    } else {
      state.segment = leg.segment;
      state.from = leg.from;
      state.to = leg.to;
      state.offset_m = past;
    }
    const common::Point2& a = map_->station(leg.from).position_m;
    const common::Point2& b = map_->station(leg.to).position_m;
    state.point_m = a + (past / length) * (b - a);
    state.arrived = s_ >= route_->length_m - kSamePoint_m;
    state.on_route = s_ >= -kSamePoint_m;
  }
  if (itinerary_) {
    const auto check = monitor_.checkArcLength(*itinerary_, s_, time_);
    state.delay_s = check.delay_s;
    state.late = check.progress == session::Progress::Late;
  }
  return state;
}

}  // namespace rail_planner::sim

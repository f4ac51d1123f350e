// The execution monitor: reported positions against a robot's windows.
#include "rail_planner/session/execution_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::session {
namespace {

using common::Time;

/// An offset this close outside a segment is on it (rounding of the reporter).
constexpr double kOffsetSlack_m = 1e-6;
/// As the coordinator positions robots: instants on a zone boundary count as inside.
constexpr common::Duration kBoundarySlack = 1e-6;

/// Arc length of each visit's station along the route.
std::vector<double> visitArcLengths(const track::TrackMap& map, const timing::Itinerary& itinerary) {
  std::vector<double> s(itinerary.visits.size(), 0.0);
  for (std::size_t i = 1; i < itinerary.visits.size(); ++i) {
    const auto segment = map.findSegment(itinerary.visits[i - 1].station, itinerary.visits[i].station);
    if (!segment) {
      throw std::invalid_argument("[ExecutionMonitor] stations " +
                                  std::to_string(map.station(itinerary.visits[i - 1].station).id) + " and " +
                                  std::to_string(map.station(itinerary.visits[i].station).id) +
                                  " of the itinerary are not joined");
    }
    s[i] = s[i - 1] + map.segment(*segment).length_m;
  }
  return s;
}

/// The instant the plan has the robot's front leave the zone of visit k
/// (the coordinator's boundary between "at k" and "driving into k + 1").
Time frontLeaves(const track::TrackMap& map, const timing::WindowModel& model,
                 const std::vector<common::StationIndex>& route, const timing::Itinerary& itinerary,
                 std::size_t k) {
  const auto kind = timing::passKindAt(map, model.kinematics(), route, k);
  return itinerary.visits[k].t_out - model.bodyLag(kind);
}

}  // namespace

RailPosition RailPosition::atStation(common::StationIndex station) {
  RailPosition p;
  p.station = station;
  return p;
}

RailPosition RailPosition::onSegment(common::SegmentIndex segment, double offset_m) {
  RailPosition p;
  p.segment = segment;
  p.offset_m = offset_m;
  return p;
}

RailPosition RailPosition::onSegmentFrom(const track::TrackMap& map, common::SegmentIndex segment,
                                         common::StationIndex from, double offset_past_from_m) {
  const track::Segment& s = map.segment(segment);
  if (from != s.a && from != s.b) {
    throw std::invalid_argument("[RailPosition::onSegmentFrom] station index " + std::to_string(from) +
                                " is not an end of segment " + std::to_string(segment));
  }
  RailPosition p = onSegment(segment, from == s.a ? offset_past_from_m : s.length_m - offset_past_from_m);
  p.toward = from == s.a ? s.b : s.a;
  return p;
}

RailPosition RailPosition::fromEstimate(const localization::RailEstimate& estimate, const track::TrackMap& map) {
  return onSegment(estimate.segment, estimate.segment_fraction * map.segment(estimate.segment).length_m);
}

const char* toString(Progress progress) {
  switch (progress) {
    case Progress::OnPlan: return "on_plan";
    case Progress::Late: return "late";
    case Progress::Ahead: return "ahead";
    case Progress::NotUnderway: return "not_underway";
  }
  return "?";
}

localization::PlannedRoute plannedRoute(const track::TrackMap& map, const timing::WindowModel& model,
                                        const timing::Itinerary& itinerary) {
  if (itinerary.empty()) throw std::invalid_argument("[plannedRoute] empty itinerary");
  const auto route = itinerary.route();
  std::vector<localization::RouteWaypoint> waypoints;
  const auto add = [&](Time t, common::StationIndex station) {
    // Times never go back (a window shorter than its pass is taken at its middle).
    if (!waypoints.empty()) t = std::max(t, waypoints.back().time);
    waypoints.push_back({t, station});
  };
  const std::size_t n = itinerary.visits.size();
  for (std::size_t i = 0; i < n; ++i) {
    const timing::Visit& v = itinerary.visits[i];
    if (n == 1) {
      add(v.t_in, v.station);
    } else if (i == 0) {
      add(v.t_in, v.station);
      add(std::max(v.t_in, v.t_out - model.startExit()), v.station);
    } else if (i + 1 == n) {
      add(v.t_in + model.goalEntry(), v.station);
    } else {
      const auto kind = timing::passKindAt(map, model.kinematics(), route, i);
      const double half = 0.5 * model.passDuration(kind);
      const Time arrive = v.t_in + half;
      const Time leave = v.t_out - half;
      if (leave >= arrive) {
        add(arrive, v.station);
        add(leave, v.station);
      } else {
        add(0.5 * (v.t_in + v.t_out), v.station);
      }
    }
  }
  return localization::PlannedRoute(map, std::move(waypoints));
}

ExecutionMonitor::ExecutionMonitor(const track::TrackMap& map, const track::Kinematics& kinematics,
                                   double late_tolerance_s, double ahead_tolerance_s)
    : map_(&map), model_(kinematics), late_tolerance_s_(late_tolerance_s), ahead_tolerance_s_(ahead_tolerance_s) {
  if (!(std::isfinite(late_tolerance_s) && late_tolerance_s > 0.0) ||
      !(std::isfinite(ahead_tolerance_s) && ahead_tolerance_s > 0.0)) {
    throw std::invalid_argument("[ExecutionMonitor] tolerances must be finite and > 0");
  }
}

ExecutionCheck ExecutionMonitor::classify(const timing::Itinerary& itinerary,
                                          const localization::PlannedRoute& route, double arc_length_m,
                                          Time t) const {
  ExecutionCheck check;
  check.arc_length_m = std::clamp(arc_length_m, 0.0, route.length_m());
  // Half a station zone of slack in space: a robot that is in the zone the
  // plan has it wait in is on plan, however long the wait (a few centimetres
  // short of the station's point would otherwise read as late by the time
  // it has waited so far).
  const double slack = 0.5 * model_.kinematics().station_zone_m;
  const Time earliest = route.plannedTimesAt(std::max(0.0, check.arc_length_m - slack)).first;
  const Time latest = route.plannedTimesAt(std::min(route.length_m(), check.arc_length_m + slack)).second;
  check.delay_s = t > latest ? t - latest : (t < earliest ? t - earliest : 0.0);
  if (check.delay_s > late_tolerance_s_) {
    check.progress = Progress::Late;
  } else if (check.delay_s < -ahead_tolerance_s_) {
    check.progress = Progress::Ahead;
  }
  // The visit its front is in or driving into.
  const auto& k = model_.kinematics();
  const double front = check.arc_length_m + 0.5 * k.robot_length_m;
  const auto s = visitArcLengths(*map_, itinerary);
  std::size_t w = 0;
  while (w + 1 < s.size() && front > s[w] + 0.5 * k.station_zone_m + kOffsetSlack_m) ++w;
  check.visit = w;
  check.station = itinerary.visits[w].station;
  return check;
}

std::optional<ExecutionCheck> ExecutionMonitor::check(const timing::Itinerary& itinerary,
                                                      const RailPosition& position, Time t) const {
  if (itinerary.empty()) throw std::invalid_argument("[ExecutionMonitor::check] empty itinerary");
  if (!std::isfinite(t)) throw std::invalid_argument("[ExecutionMonitor::check] time must be finite");
  const bool at_station = position.station != common::kNoStation;
  const bool on_segment = position.segment != common::kNoSegment;
  if (at_station == on_segment) {
    throw std::invalid_argument("[ExecutionMonitor::check] a position is a station or a segment, not " +
                                std::string(at_station ? "both" : "neither"));
  }
  const auto route = plannedRoute(*map_, model_, itinerary);
  const double expected = route.expectedArcLength(t);
  std::optional<double> s;
  if (at_station) {
    map_->station(position.station);  // std::out_of_range on a bad index
    const auto along = visitArcLengths(*map_, itinerary);
    for (std::size_t i = 0; i < itinerary.visits.size(); ++i) {
      if (itinerary.visits[i].station != position.station) continue;
      if (!s || std::abs(along[i] - expected) < std::abs(*s - expected)) s = along[i];
    }
  } else {
    const double length = map_->segment(position.segment).length_m;  // std::out_of_range
    if (!std::isfinite(position.offset_m) || position.offset_m < -kOffsetSlack_m ||
        position.offset_m > length + kOffsetSlack_m) {
      throw std::invalid_argument("[ExecutionMonitor::check] offset " + std::to_string(position.offset_m) +
                                  " m is outside the segment (0 to " + std::to_string(length) + " m)");
    }
    s = route.arcLengthOn(position.segment, std::clamp(position.offset_m / length, 0.0, 1.0), expected);
  }
  if (!s) return std::nullopt;
  return classify(itinerary, route, *s, t);
}

ExecutionCheck ExecutionMonitor::checkArcLength(const timing::Itinerary& itinerary, double arc_length_m,
                                                Time t) const {
  if (itinerary.empty()) throw std::invalid_argument("[ExecutionMonitor::checkArcLength] empty itinerary");
  if (!std::isfinite(t) || !std::isfinite(arc_length_m)) {
    throw std::invalid_argument("[ExecutionMonitor::checkArcLength] time and arc length must be finite");
  }
  return classify(itinerary, plannedRoute(*map_, model_, itinerary), arc_length_m, t);
}

std::optional<LateEvent> ExecutionMonitor::delayedAt(const timing::Itinerary& itinerary,
                                                     const std::vector<common::StationIndex>& route,
                                                     const ExecutionCheck& check, Time t, std::size_t k,
                                                     LateEvent event) const {
  // No more than the delay at k itself: the windows before k are fixed and
  // stay behind the robot, so once an event has moved k's window, the delay
  // measured against them says nothing about k (taken as it is, every report
  // would delay k once more: the re-planning loop of the live demo). At the
  // earliest its front leaves k's zone after driving there at v_s.
  const auto& kin = model_.kinematics();
  const double s_k = visitArcLengths(*map_, itinerary)[k];
  // In k's zone already, the delay there is the one measured.
  if (check.arc_length_m + 0.5 * kin.robot_length_m >= s_k - 0.5 * kin.station_zone_m) return event;
  const double to_front_out_m =
      std::max(0.0, s_k + 0.5 * kin.station_zone_m - 0.5 * kin.robot_length_m - check.arc_length_m);
  const double at_k = t + to_front_out_m / kin.straight_speed_mps - frontLeaves(*map_, model_, route, itinerary, k);
  event.delay = std::min(event.delay, at_k);
  if (!(event.delay > late_tolerance_s_)) return std::nullopt;  // k's window already waits for it
  return event;
}

std::optional<LateEvent> ExecutionMonitor::lateEvent(const timing::Itinerary& itinerary,
                                                     const ExecutionCheck& check, Time t,
                                                     Time last_event) const {
  const std::size_t n = itinerary.visits.size();
  if (check.visit + 1 >= n) return std::nullopt;  // on its way into the goal
  const auto route = itinerary.route();
  LateEvent event;
  event.delay = check.delay_s;
  event.where = check.station;
  event.now = std::min(t, frontLeaves(*map_, model_, route, itinerary, check.visit));
  if (event.now >= last_event) return delayedAt(itinerary, route, check, t, check.visit, event);
  // The plan had it past there at the last event: the coordinator's view of it then.
  event.exact = false;
  event.now = last_event;
  std::size_t k = 0;
  while (k + 1 < n && last_event > frontLeaves(*map_, model_, route, itinerary, k) + kBoundarySlack) ++k;
  if (k + 1 >= n) return std::nullopt;
  event.where = itinerary.visits[k].station;
  return delayedAt(itinerary, route, check, t, k, event);
}

}  // namespace rail_planner::session

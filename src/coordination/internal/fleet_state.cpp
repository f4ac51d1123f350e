#include "coordination/internal/fleet_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coordination/internal/itinerary_spans.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/routing/occupancy_weights.hpp"

namespace rail_planner::coordination::internal {

using common::Duration;
using common::kInfiniteTime;
using common::kNoStation;
using common::RobotId;
using common::StationIndex;
using common::Time;

namespace {

/// Slack of "has its front left the zone yet" (position()).
constexpr Duration kBoundarySlack = 1e-6;

}  // namespace

FleetState::FleetState(const track::TrackMap& m, const track::Kinematics& k, CoordinatorOptions o)
    : map(&m),
      kinematics(k),
      options(o),
      model(k),
      detector(m, k),
      text(m),
      horizon(o.horizon_s),
      table(m, k),
      empty_table(m, k),
      dijkstra(std::make_shared<routing::ClassicDijkstra>(m, k)) {}

std::vector<timing::Itinerary> FleetState::itineraries() const {
  std::vector<timing::Itinerary> out;
  for (const auto& [id, r] : robots) {
    out.insert(out.end(), r.pieces.begin(), r.pieces.end());
    out.push_back(r.itinerary);
  }
  return out;
}

RuleContext FleetState::ruleContext() const { return {*map, model, *planner, occupancy.get(), options, text}; }

void FleetState::park(const RobotRecord& r, Time t, bool initial) {
  table.release(r.request.robot);
  reserve(initial ? startWindow(r) : committed(r, t));
}

RobotRecord& FleetState::record(RobotId id, const char* method) {
  const auto it = robots.find(id);
  if (it == robots.end()) {
    throw std::invalid_argument(std::string("[Coordinator::") + method + "] unknown robot " +
                                std::to_string(id));
  }
  return it->second;
}

void FleetState::ensurePlanner(const std::vector<std::vector<StationIndex>>& routes) {
  occupancy = std::make_shared<routing::NodeOccupancy>(
      routing::NodeOccupancy::fromRoutes(map->stationCount(), routes));
  planning::PlannerWeights weights;
  weights.occupancy = occupancy->occupancies();
  planner = std::make_shared<planning::TimeWindowPlanner>(
      planning::TimeWindowPlanner::Configuration(*map, kinematics, std::move(weights)),
      options.goal_cache_capacity);
}

void FleetState::ensurePlanner() {
  if (!planner) ensurePlanner({});
}

void FleetState::fill(timing::Itinerary& itinerary, Time release) const {
  fillItineraryMetrics(*map, model, itinerary, release, occupancy.get());
}

bool FleetState::isHeld(RobotId id) const {
  const auto found = robots.find(id);
  return found != robots.end() && found->second.status == RobotStatus::Held;
}

timing::Itinerary FleetState::window(const timing::Itinerary& itinerary) const {
  return horizon.cut(itinerary, heldRobot());
}

void FleetState::reserve(const timing::Itinerary& itinerary) {
  horizon.apply(itinerary, heldRobot(), [&](const timing::Itinerary& part) { table.reserve(part); });
}

std::vector<Conflict> FleetState::conflictsWith(const timing::Itinerary& itinerary) const {
  return horizon.apply(itinerary, heldRobot(), [&](const timing::Itinerary& part) {
    return detector.conflictsWith(part, table);
  });
}

bool FleetState::plansMeet(const timing::Itinerary& a, const timing::Itinerary& b) const {
  return !detector.detect({window(a), window(b)}).empty();
}

std::vector<Conflict> FleetState::detectAll(std::vector<timing::Itinerary> itineraries) const {
  horizon.cutAll(itineraries, heldRobot());
  return detector.detect(itineraries, table.closures());
}

timing::Itinerary FleetState::unobstructed(const RobotRecord& r, const Anchor& anchor,
                               const std::vector<StationIndex>& route) const {
  const auto schedule = scheduleFixedRoute(*map, model, empty_table, anchor, route,
                                           r.request.robot, r.request.priority, occupancy.get());
  return schedule.itinerary;
}

Anchor FleetState::startAnchor(const RobotRecord& r) const {
  Anchor anchor;
  anchor.station = r.request.start;
  anchor.t_in = std::min(r.standing_since, r.request.release_time);
  anchor.earliest_departure = r.request.release_time;
  // Standing there since before its release changes nothing: it starts to
  // move at the release, its rear out of the zone t_0 later.
  if (anchor.t_in < r.request.release_time) anchor.earliest_departure += model.startExit();
  anchor.release = r.request.release_time;
  return anchor;
}

Position FleetState::position(const RobotRecord& r, Time t) const {
  Position p;
  const auto& visits = r.itinerary.visits;
  const auto route = r.itinerary.route();
  const auto kinds = internal::passKinds(*map, model, route);
  std::size_t k = 0;
  for (; k + 1 < visits.size(); ++k) {
    // Its front has not left the zone yet (1 us of slack: plans that follow
    // each other closely put such instants exactly on the boundary).
    if (t <= visits[k].t_out - model.bodyLag(kinds[k]) + kBoundarySlack) break;
  }
  p.index = k;
  p.at_goal = k + 1 == visits.size();
  p.anchor.prefix.assign(visits.begin(), visits.begin() + static_cast<std::ptrdiff_t>(k));
  p.anchor.station = visits[k].station;
  p.anchor.t_in = visits[k].t_in;
  p.anchor.earliest_departure = std::max(t, r.request.release_time);
  // Standing at its start since before its release: it leaves no sooner
  // than t_0 after it (as from a start at the release).
  if (k == 0 && visits[0].t_in < r.request.release_time) {
    p.anchor.earliest_departure = std::max(t, r.request.release_time + model.startExit());
  }
  if (r.late_station == visits[k].station) {
    p.anchor.earliest_departure = std::max(p.anchor.earliest_departure, r.late_until);
    p.anchor.departure_pass = r.late_pass;
  }
  p.anchor.release = r.request.release_time;
  // At t its plan has its centre in the zone, or already on its way out
  // since t_out minus the rest of the pass: it cannot leave before that
  // plus the rest of the new pass (not at t, when it stands there).
  p.anchor.centred_at = std::min(t, visits[k].t_out - model.exitFromCentre(kinds[k]));
  if (p.at_goal) {
    p.commit_until = kInfiniteTime;
  } else {
    const Duration least = k == 0 ? model.startExit()
                                  : std::min(model.straightPass(), model.turnPass());
    // At its start it moves from its release on, whenever it came there.
    const Time since = k == 0 ? std::max(visits[k].t_in, r.request.release_time) : visits[k].t_in;
    p.commit_until = std::max({t, since + least, r.request.release_time,
                               r.late_station == visits[k].station ? r.late_until : -kInfiniteTime});
    p.commit_until = std::min(p.commit_until, visits[k].t_out);
    p.commit_until = std::max(p.commit_until, visits[k].t_in);
  }
  return p;
}

timing::Itinerary FleetState::committed(const RobotRecord& r, Time t) const {
  // (A held robot on its way to where it waits commits like any other; one
  // standing there commits its open-ended hold: its last visit.)
  if (r.fixed() || r.itinerary.empty()) return r.itinerary;
  const Position p = position(r, t);
  if (p.at_goal) return r.itinerary;
  timing::Itinerary c = r.itinerary;
  c.visits.resize(p.index + 1);
  c.visits.back().t_out = p.commit_until;
  // Waiting in a dead end it can only leave the way anyone else would come
  // in: until its planned departure nobody may plan to drive in (it would
  // trap both).
  if (p.index > 0 && map->neighbours(c.visits.back().station).size() == 1) {
    c.visits.back().t_out = std::max(p.commit_until, r.itinerary.visits[p.index].t_out);
  }
  return c;
}

std::vector<StationIndex> FleetState::routeFrom(const RobotRecord& r, const Position& p) const {
  const std::vector<StationIndex>& full =
      r.intended_route.empty() ? r.itinerary.route() : r.intended_route;
  // The intended route shares the itinerary's stations up to the anchor.
  if (full.size() > p.index && full[p.index] == p.anchor.station) {
    return std::vector<StationIndex>(full.begin() + static_cast<std::ptrdiff_t>(p.index), full.end());
  }
  const auto route = r.itinerary.route();
  return std::vector<StationIndex>(route.begin() + static_cast<std::ptrdiff_t>(p.index), route.end());
}

timing::Itinerary FleetState::holdAt(const RobotRecord& r, const Anchor& anchor) const {
  timing::Itinerary hold;
  hold.robot = r.request.robot;
  hold.priority = r.request.priority;
  hold.visits = anchor.prefix;
  hold.visits.push_back({anchor.station, anchor.t_in, kInfiniteTime});
  timing::Itinerary filled = hold;
  fillItineraryMetrics(*map, model, filled, r.request.release_time, occupancy.get());
  return filled;
}

timing::Itinerary FleetState::startWindow(const RobotRecord& r) const {
  timing::Itinerary w;
  w.robot = r.request.robot;
  w.priority = r.request.priority;
  w.visits = {{r.request.start, std::min(r.standing_since, r.request.release_time),
               r.request.release_time + model.startExit()}};
  return w;
}

std::optional<Time> FleetState::firstFreeArrival(StationIndex station, Time earliest, bool park,
                                                 bool held_for_good) const {
  // held_for_good: a held robot standing there counts as standing for good
  // (the window shows its stand only up to its end, see HorizonPolicy::cut()).
  if (held_for_good && horizon.cutsHeldStands()) {
    for (const auto& hold : table.stationHolds(station)) {
      const auto found = robots.find(hold.robot);
      if (found == robots.end() || found->second.status != RobotStatus::Held) continue;
      const auto& visits = found->second.itinerary.visits;
      if (!visits.empty() && visits.back().station == station && visits.back().t_out == kInfiniteTime) {
        return std::nullopt;
      }
    }
  }
  for (std::size_t g = table.firstGapEndingAfter(station, earliest + model.startExit());
       g < table.gapCount(station); ++g) {
    const auto gap = table.gap(station, g);
    if (gap.start > gap.end || gap.start == kInfiniteTime) continue;
    if (park && gap.end != kInfiniteTime) continue;
    const Time candidate = std::max(earliest, gap.start);
    if (candidate + model.startExit() <= gap.end) return candidate;
  }
  return std::nullopt;
}

Time FleetState::closureStart(common::SegmentIndex segment, StationIndex from, Time my_enter, Time t,
                  RobotId robot) const {
  // A robot ahead whose next pass is not fixed yet may still turn there,
  // which keeps its rear on this segment L_a/v_g (not L_a/v_s) after t_in.
  const Duration extra = std::max(0.0, model.bodyLag(timing::PassKind::Turn) -
                                           model.bodyLag(timing::PassKind::Straight));
  Time start = t;
  for (const auto& passage : table.passages(segment, from)) {
    if (passage.robot == robot || passage.enter >= my_enter) continue;
    if (passage.exit + extra >= t) {
      start = std::max(start, passage.exit + extra + reservation::ReservationTable::kClearance);
    }
  }
  return start;
}

Stop FleetState::stopAt(RobotRecord& r, Time t) const {
  Stop stop;
  const auto& visits = r.itinerary.visits;
  const auto waiting_on = t < visits.front().t_in && !r.pieces.empty()
                              ? map->findSegment(r.pieces.back().visits.back().station, visits.front().station)
                              : std::nullopt;
  if (waiting_on) {
    // Still on the segment into its first station (it stopped there before
    // and drives in at visits[0].t_in, see resume()): it stays there, the
    // segment closed from when it first was.
    Time closed_from = t;
    for (const auto& c : table.closures()) {
      if (c.cause == r.request.robot && c.resource == timing::Closure::Resource::Segment &&
          c.index == *waiting_on) {
        closed_from = std::min(closed_from, c.from);
      }
    }
    timing::Closure c;
    c.resource = timing::Closure::Resource::Segment;
    c.index = *waiting_on;
    c.from = closed_from;
    c.cause = r.request.robot;
    stop.closures.push_back(c);
    stop.itinerary = r.pieces.back();
    r.pieces.pop_back();
    r.stopped_on_segment = true;
    r.stop_next = visits.front().station;
    r.stop_segment = *waiting_on;
    r.stop_remaining = visits.front().t_in - t;
    r.stop_time = t;
    r.stop_closure_from = closed_from;
    r.intended_route = r.itinerary.route();
    return stop;
  }
  const auto spans = internal::deriveSpans(*map, model, r.itinerary);
  std::size_t k = 0;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    if (visits[i].t_in <= t) k = i;
  }
  // Windows are half open: at t_out it has left (the next robot may come
  // in at that instant), so a stop then is on the segment beyond.
  const bool in_zone = t < visits[k].t_out || k + 1 == visits.size();
  const auto closeStation = [&](StationIndex s) {
    timing::Closure c;
    c.resource = timing::Closure::Resource::Station;
    c.index = s;
    // Before its release it is not there yet: closed from when it appears.
    c.from = std::max(t, visits[k].t_in);
    c.cause = r.request.robot;
    stop.closures.push_back(c);
  };
  const auto closeSegment = [&](const internal::PassageSpan& passage) {
    timing::Closure c;
    c.resource = timing::Closure::Resource::Segment;
    c.index = passage.segment;
    c.from = closureStart(passage.segment, passage.from, passage.enter, t, r.request.robot);
    c.cause = r.request.robot;
    stop.closures.push_back(c);
    return c.from;
  };
  stop.itinerary = r.itinerary;
  stop.itinerary.visits.resize(k + 1);
  const auto full_route = r.intended_route.empty() ? r.itinerary.route() : r.intended_route;
  if (in_zone) {
    stop.itinerary.visits.back().t_out = kInfiniteTime;
    closeStation(visits[k].station);
    // Its body may still reach onto the segment it came by or leaves by.
    for (const auto& passage : spans.passages) {
      if (passage.enter <= t && t <= passage.exit) closeSegment(passage);
    }
    r.stopped_on_segment = false;
    if (full_route.size() > k) {
      r.intended_route.assign(full_route.begin(), full_route.end());
    }
  } else {
    const auto& passage = spans.passages[k];
    r.stop_closure_from = closeSegment(passage);
    r.stopped_on_segment = true;
    r.stop_next = visits[k + 1].station;
    r.stop_segment = passage.segment;
    r.stop_remaining = visits[k + 1].t_in - t;
    r.stop_time = t;
    // It will restart from the station it was driving into.
    const auto route = r.itinerary.route();
    r.intended_route.assign(route.begin() + static_cast<std::ptrdiff_t>(k + 1), route.end());
  }
  fillItineraryMetrics(*map, model, stop.itinerary, r.request.release_time, occupancy.get());
  return stop;
}

void FleetState::placeStop(RobotRecord& r, Time t, const StopPlace& where, Stop& stop) const {
  const RobotId id = r.request.robot;
  const auto closeStation = [&](StationIndex s, Time from) {
    for (const auto& c : stop.closures) {
      if (c.resource == timing::Closure::Resource::Station && c.index == s) return;
    }
    timing::Closure c;
    c.resource = timing::Closure::Resource::Station;
    c.index = s;
    c.from = from;
    c.cause = id;
    stop.closures.push_back(c);
  };
  if (where.station != kNoStation) {
    // In a zone: that zone is closed as well as what the plan has it on.
    closeStation(where.station, t);
    if (r.stopped_on_segment && r.stop_next == where.station) r.stop_remaining = 0.0;
    return;
  }
  const track::Segment& segment = map->segment(where.segment);
  const StationIndex to = where.toward;
  const StationIndex from = segment.a == to ? segment.b : segment.a;
  const double half_zone = 0.5 * kinematics.station_zone_m;
  const double half_body = 0.5 * kinematics.robot_length_m;
  const double v = kinematics.straight_speed_mps;
  const double rear = where.offset_m - half_body;
  const double front = where.offset_m + half_body;
  // Its own plan ends with the last visit it has begun, never open-ended:
  // it is not standing in that zone (if its body still is, the closure below says so).
  auto& last = stop.itinerary.visits.back();
  if (last.t_out == kInfiniteTime) {
    const Duration least = stop.itinerary.visits.size() == 1 ? model.startExit() : model.goalEntry();
    last.t_out = std::max(t, last.t_in + least);
  }
  stop.closures.clear();
  // Robots ahead of it in its direction (front out of `from`'s zone before it) drive off first.
  const Time entered = t - std::max(0.0, front - half_zone) / v;
  timing::Closure c;
  c.resource = timing::Closure::Resource::Segment;
  c.index = where.segment;
  c.from = closureStart(where.segment, from, entered, t, id);
  c.cause = id;
  stop.closures.push_back(c);
  if (rear < half_zone) closeStation(from, t);
  if (front > segment.length_m - half_zone) closeStation(to, t);
  r.stopped_on_segment = true;
  r.stop_next = to;
  r.stop_segment = where.segment;
  r.stop_remaining = std::max(0.0, segment.length_m - half_zone - front) / v;
  r.stop_time = t;
  r.stop_closure_from = c.from;
  r.stop_behind = rear < half_zone ? from : kNoStation;
  r.stop_behind_clear = std::max(0.0, half_zone - rear) / v;
  // It carries on from the station ahead: along the route it meant to drive
  // when that drives this segment this way, else from there alone.
  const auto full = r.intended_route.empty() ? r.itinerary.route() : r.intended_route;
  std::vector<StationIndex> rest{to};
  if (!full.empty() && full.front() == to) rest = full;  // trimmed to the station ahead already (stopAt())
  for (std::size_t i = 0; i + 1 < full.size(); ++i) {
    if (full[i] == from && full[i + 1] == to) {
      rest.assign(full.begin() + static_cast<std::ptrdiff_t>(i + 1), full.end());
      break;
    }
  }
  r.intended_route = std::move(rest);
  fillItineraryMetrics(*map, model, stop.itinerary, r.request.release_time, occupancy.get());
}

std::vector<RobotId> FleetState::robotsMeeting(const timing::Closure& closure) const {
  std::vector<RobotId> out;
  const Duration tol = common::kTimeEpsilon;
  const auto meets = [&](Time start, Time end) {
    if (end - start > tol) return start < closure.until - tol && end > closure.from + tol;
    return start >= closure.from - tol && start < closure.until - tol;
  };
  if (closure.resource == timing::Closure::Resource::Station) {
    for (const auto& hold : table.stationHolds(closure.index)) {
      if (hold.kind == reservation::HoldKind::Closure || hold.robot == closure.cause) continue;
      if (meets(hold.t_in, hold.t_out)) out.push_back(hold.robot);
    }
  } else {
    const track::Segment& segment = map->segment(closure.index);
    for (const StationIndex from : {segment.a, segment.b}) {
      for (const auto& passage : table.passages(closure.index, from)) {
        if (passage.robot == closure.cause) continue;
        if (meets(passage.enter, passage.exit)) out.push_back(passage.robot);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void FleetState::checkTime(Time t, const char* method) const {
  if (!std::isfinite(t)) {
    throw std::invalid_argument(std::string("[Coordinator::") + method + "] time must be finite");
  }
  if (t < now) {
    throw std::invalid_argument(std::string("[Coordinator::") + method + "] time " + formatTime(t) +
                                " s is before the last event's " + formatTime(now) + " s");
  }
}

void FleetState::advance(Time t, const char* method) {
  checkTime(t, method);
  now = t;
}
}  // namespace rail_planner::coordination::internal

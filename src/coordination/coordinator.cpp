// The Coordinator facade: it checks each call's input, then hands the work
// to the parts in internal/ (fleet_state: records, positions, stops;
// coordination_rule: wait vs replan; cascade: who re-coordinates after an
// event; horizon_policy: whole plans or windowed; event_messages: the
// texts). See coordinator.hpp for the algorithm and its termination
// argument, docs/coordination_internals.md for how an event flows.
#include "rail_planner/coordination/coordinator.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <unordered_set>

#include "coordination/internal/cascade.hpp"
#include "coordination/internal/event_messages.hpp"
#include "coordination/internal/fleet_state.hpp"
#include "coordination/internal/follow_order.hpp"
#include "coordination/internal/itinerary_spans.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"

namespace rail_planner::coordination {

using common::Duration;
using common::kInfiniteTime;
using common::kNoStation;
using common::RobotId;
using common::StationIndex;
using common::Time;

using internal::Cascade;
using internal::EventContext;
using internal::formatTime;
using internal::RobotRecord;

// The coordinator's state is the fleet (internal::FleetState); the cascade
// (internal::Cascade) works on it for each call.
struct Coordinator::State : internal::FleetState {
  using FleetState::FleetState;
};

namespace {

/// A fault's place must be on the map: a station, or a segment with an end to drive toward and an offset on it.
void checkStopPlace(const track::TrackMap& map, const StopPlace& where) {
  const bool at_station = where.station != kNoStation;
  const bool on_segment = where.segment != common::kNoSegment;
  if (at_station == on_segment) {
    throw std::invalid_argument(std::string("[Coordinator::robotFault] a place is a station or a segment, not ") +
                                (at_station ? "both" : "neither"));
  }
  if (at_station) {
    map.station(where.station);  // std::out_of_range outside the map
    return;
  }
  const track::Segment& segment = map.segment(where.segment);  // std::out_of_range
  if (where.toward != segment.a && where.toward != segment.b) {
    throw std::invalid_argument("[Coordinator::robotFault] station index " + std::to_string(where.toward) +
                                " is not an end of segment " + std::to_string(where.segment));
  }
  if (!std::isfinite(where.offset_m) || where.offset_m < 0.0 || where.offset_m > segment.length_m) {
    throw std::invalid_argument("[Coordinator::robotFault] offset " + std::to_string(where.offset_m) +
                                " m is outside the segment (0 to " + std::to_string(segment.length_m) + " m)");
  }
}

/// An event call at `now` (after its input checks): the time moves on
/// (@throw std::invalid_argument when it goes back), its context is made.
EventContext startEvent(internal::FleetState& s, Time now, const char* method, std::string title) {
  s.advance(now, method);
  EventContext cx = EventContext::event(now);
  cx.result.event = std::move(title);
  cx.result.time = now;
  return cx;
}

/// Sums of arrivals closer than this are a tie (LateChoice).
constexpr Duration kArrivalTie = 1e-6;

/// robotLate() by the rule (the paper's): the late robot's plan shifted by
/// the delay from its visit `w` on; whoever it meets waits or replans.
EventResult lateByRule(internal::FleetState& s, RobotId robot, StationIndex where, std::size_t w, Duration delay,
                       Time t) {
  RobotRecord& x = s.robots.at(robot);
  EventContext cx = startEvent(s, t, "robotLate", s.text.lateEvent(robot, where, delay, t));
  EventResult& result = cx.result;
  // Tentative: the same plan, leaving `where` `delay` later.
  timing::Itinerary tentative = x.itinerary;
  tentative.visits[w].t_out += delay;
  for (std::size_t i = w + 1; i < tentative.visits.size(); ++i) {
    tentative.visits[i].t_in += delay;
    if (tentative.visits[i].t_out != kInfiniteTime) tentative.visits[i].t_out += delay;
  }
  s.fill(tentative, x.request.release_time);
  x.late_station = where;
  x.late_until = x.itinerary.visits[w].t_out + delay;
  // Late for this pass: a new route that passes `where` more slowly (a turn
  // where it went straight) leaves it later still (FleetState::position()).
  x.late_pass = internal::passKinds(*s.map, s.model, x.itinerary.route())[w];
  RobotChange change;
  change.robot = robot;
  change.what = RobotChange::What::Delayed;
  change.why = s.text.lateChange(where, delay);
  change.strategy = Strategy::Forced;
  change.arrival_before = x.itinerary.arrival;
  change.arrival_after = tentative.arrival;
  result.changes.push_back(change);
  x.strategy = Strategy::Forced;
  Cascade(s).applyTentative(x, tentative, cx, s.text.lateHappened(where));
  for (RobotChange& c : result.changes) {
    if (c.robot == robot) c.arrival_after = s.robots.at(robot).itinerary.arrival;
  }
  return std::move(cx.result);
}

}  // namespace

// ---------------------------------------------------------- Coordinator ----

Coordinator::Coordinator(const track::TrackMap& map, const track::Kinematics& kinematics,
                         CoordinatorOptions options)
    : state_(std::make_unique<State>(map, kinematics, options)) {
  if (!(options.horizon_s > 0.0)) {
    throw std::invalid_argument("[Coordinator] horizon_s must be > 0 (+inf for whole plans), got " +
                                std::to_string(options.horizon_s));
  }
}
Coordinator::~Coordinator() = default;
Coordinator::Coordinator(const Coordinator& other)
    : state_(std::make_unique<State>(*other.state_)) {}
Coordinator& Coordinator::operator=(const Coordinator& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
Coordinator::Coordinator(Coordinator&&) noexcept = default;
Coordinator& Coordinator::operator=(Coordinator&&) noexcept = default;

CoordinationReport Coordinator::coordinate(const std::vector<Request>& requests) {
  State& s = *state_;
  // Every request is checked before the old fleet goes: a rejected call keeps it.
  std::map<RobotId, RobotRecord> records;
  std::unordered_set<StationIndex> starts;
  for (const Request& q : requests) {
    if (q.start >= s.map->stationCount() || q.goal >= s.map->stationCount()) {
      throw std::out_of_range("[Coordinator::coordinate] robot " + std::to_string(q.robot) +
                              ": start or goal outside the map");
    }
    if (q.priority < 1) {
      throw std::invalid_argument("[Coordinator::coordinate] robot " + std::to_string(q.robot) +
                                  ": priority must be >= 1 (0 is for faults)");
    }
    if (!std::isfinite(q.release_time)) {
      throw std::invalid_argument("[Coordinator::coordinate] robot " + std::to_string(q.robot) +
                                  ": release must be finite");
    }
    if (records.count(q.robot)) {
      throw std::invalid_argument("[Coordinator::coordinate] duplicate robot id " + std::to_string(q.robot));
    }
    if (!starts.insert(q.start).second) {
      throw std::invalid_argument("[Coordinator::coordinate] two robots start at station " + s.sid(q.start));
    }
    RobotRecord r;
    r.request = q;
    r.priority = q.priority;
    records.emplace(q.robot, std::move(r));
  }
  // The plan starts at the earliest release (with a horizon: the first
  // window). Every robot stands at its start from then: one released later
  // is there all along, and nobody may drive through it.
  Time first = kInfiniteTime;
  for (const Request& q : requests) first = std::min(first, q.release_time);
  for (auto& [id, r] : records) r.standing_since = first;
  s.robots = std::move(records);
  s.table = reservation::ReservationTable(*s.map, s.kinematics);
  s.now = -kInfiniteTime;
  s.horizon.restartAt(first);

  CoordinationReport report;
  Cascade(s).coordinateFleet(report);
  return report;
}

void Coordinator::adopt(const std::vector<AdoptedRobot>& robots, Time now) {
  State& s = *state_;
  const auto fail = [](RobotId id, const std::string& what) {
    throw std::invalid_argument("[Coordinator::adopt] robot " + std::to_string(id) + ": " + what);
  };
  if (!std::isfinite(now)) throw std::invalid_argument("[Coordinator::adopt] now must be finite");
  std::map<RobotId, RobotRecord> records;
  std::vector<std::vector<StationIndex>> routes;
  std::vector<timing::Itinerary> plans;
  for (const AdoptedRobot& a : robots) {
    const Request& q = a.request;
    const timing::Itinerary& it = a.itinerary;
    if (q.start >= s.map->stationCount() || q.goal >= s.map->stationCount()) {
      throw std::out_of_range("[Coordinator::adopt] robot " + std::to_string(q.robot) +
                              ": start or goal outside the map");
    }
    for (const timing::Visit& v : it.visits) {
      if (v.station >= s.map->stationCount()) {
        throw std::out_of_range("[Coordinator::adopt] robot " + std::to_string(q.robot) +
                                ": a visit outside the map");
      }
    }
    if (q.priority < 1) fail(q.robot, "priority must be >= 1 (0 is for faults)");
    if (!std::isfinite(q.release_time)) fail(q.robot, "release must be finite");
    if (records.count(q.robot)) fail(q.robot, "duplicate robot id");
    if (it.empty()) fail(q.robot, "empty itinerary");
    if (it.start() != q.start) fail(q.robot, "the itinerary does not start at its start");
    if (it.visits.back().t_out != kInfiniteTime) fail(q.robot, "the itinerary does not end open-ended");
    if (a.status == RobotStatus::Planned) {
      if (it.goal() != q.goal) fail(q.robot, "a planned itinerary must end at its goal");
    } else if (a.status != RobotStatus::Held && a.status != RobotStatus::NoRoute) {
      fail(q.robot, std::string("cannot adopt a robot that is ") + toString(a.status));
    }
    RobotRecord r;
    r.request = q;
    r.priority = q.priority;
    r.status = a.status;
    r.strategy = a.status == RobotStatus::Planned ? Strategy::Initial : Strategy::Hold;
    r.itinerary = it;
    r.standing_since = it.visits.front().t_in;
    if (a.status == RobotStatus::Planned) r.intended_route = it.route();
    routes.push_back(it.route());
    plans.push_back(it);
    records.emplace(q.robot, std::move(r));
  }
  // Conflicts are looked for in the new state (its window, its held robots);
  // the old one comes back when there are any.
  reservation::ReservationTable table(*s.map, s.kinematics);
  internal::HorizonPolicy horizon = s.horizon;
  horizon.restartAt(now);
  std::swap(s.robots, records);
  std::swap(s.table, table);
  std::swap(s.horizon, horizon);
  const auto conflicts = s.detectAll(plans);
  if (!conflicts.empty()) {
    std::swap(s.robots, records);
    std::swap(s.table, table);
    std::swap(s.horizon, horizon);
    throw std::invalid_argument("[Coordinator::adopt] the plans conflict: " +
                                conflicts.front().describe(*s.map) +
                                (conflicts.size() > 1 ? " (and " + std::to_string(conflicts.size() - 1) +
                                                            " more)"
                                                      : ""));
  }
  s.now = now;
  s.ensurePlanner(routes);
  for (const auto& [id, r] : s.robots) s.reserve(r.itinerary);
}

EventResult Coordinator::robotLate(RobotId robot, StationIndex where, Duration delay,
                                   std::optional<Time> now) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "robotLate");
  if (x.status != RobotStatus::Planned) {
    throw std::invalid_argument("[Coordinator::robotLate] robot " + std::to_string(robot) + " is " +
                                toString(x.status) + ", not underway");
  }
  if (!(delay > 0.0) || !std::isfinite(delay)) {
    throw std::invalid_argument("[Coordinator::robotLate] delay must be finite and > 0");
  }
  const auto& visits = x.itinerary.visits;
  std::size_t w = visits.size();
  for (std::size_t i = 0; i + 1 < visits.size(); ++i) {
    // The first visit of `where` still ahead (a route may pass a station twice).
    if (visits[i].station == where && (now ? visits[i].t_out >= *now : visits[i].t_in >= s.now)) {
      w = i;
      break;
    }
  }
  if (w == visits.size()) {
    throw std::invalid_argument("[Coordinator::robotLate] station " +
                                (where < s.map->stationCount() ? s.sid(where) : std::to_string(where)) +
                                " is not on robot " + std::to_string(robot) +
                                "'s remaining route (before its goal)");
  }
  const Time t = now.value_or(visits[w].t_in);
  if (s.position(x, t).index != w) {
    throw std::invalid_argument("[Coordinator::robotLate] at " + formatTime(t) + " s robot " +
                                std::to_string(robot) + " is not at, nor driving into, station " +
                                s.sid(where));
  }
  if (!s.options.follow_pass_order_on_late) {
    EventResult result = lateByRule(s, robot, where, w, delay, t);
    s.late_totals += result.late;
    return result;
  }
  // Follow the order (issue 15 item 4), computed before anything changes;
  // the rule then runs on a copy, so the fleet can take either.
  const internal::OrderCandidate order = internal::followOrder(s, robot, w, delay, t);
  LateChoice choice;
  choice.compared = true;
  if (!order.feasible) {
    choice.order_reason = order.reason;
    EventResult result = lateByRule(s, robot, where, w, delay, t);
    result.late = choice;
    s.late_totals += choice;
    return result;
  }
  auto by_rule = std::make_unique<State>(s);
  EventResult rule = lateByRule(*by_rule, robot, where, w, delay, t);
  EventContext cx = startEvent(s, t, "robotLate", s.text.lateEvent(robot, where, delay, t));
  const auto keepRule = [&](std::string why) {
    choice.order_reason = std::move(why);
    rule.late = choice;
    state_ = std::move(by_rule);
    state_->late_totals += choice;
    return std::move(rule);
  };
  // The arrivals before the event (robots planned then), the candidates' after.
  std::map<RobotId, Time> before;
  for (const auto& [id, r] : s.robots) {
    if (r.status == RobotStatus::Planned) before.emplace(id, r.itinerary.arrival);
  }
  if (!internal::installOrder(s, order, robot, where, w, delay, cx)) {
    return keepRule("a retimed plan meets the reservations");
  }
  choice.order_feasible = true;
  choice.order_changed = order.robots.size();
  choice.rule_changed = rule.changes.size();
  std::set<RobotId> either(order.robots.begin(), order.robots.end());
  for (const RobotChange& c : rule.changes) either.insert(c.robot);
  const auto arrival = [](const State& in, RobotId id) {
    const auto found = in.robots.find(id);
    if (found == in.robots.end() || found->second.status != RobotStatus::Planned) return kInfiniteTime;
    return found->second.itinerary.arrival;
  };
  choice.order_arrivals = 0.0;
  choice.rule_arrivals = 0.0;
  for (const RobotId id : either) {
    if (!before.count(id)) continue;
    ++choice.robots;
    choice.order_arrivals += arrival(s, id);
    choice.rule_arrivals += arrival(*by_rule, id);
  }
  // Ties follow the order: it changes no route.
  if (choice.rule_arrivals < choice.order_arrivals - kArrivalTie) return keepRule("");
  choice.followed_order = true;
  cx.result.conflicts_before = rule.conflicts_before;
  Cascade cascade(s);
  cascade.retryHeld(cx);
  cascade.finish(cx);
  cx.result.late = choice;
  s.late_totals += choice;
  return std::move(cx.result);
}

EventResult Coordinator::robotFault(RobotId robot, Time now, const std::optional<StopPlace>& where) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "robotFault");
  if (x.status == RobotStatus::Faulted) {
    throw std::invalid_argument("[Coordinator::robotFault] robot " + std::to_string(robot) +
                                " is already faulted");
  }
  if (where) checkStopPlace(*s.map, *where);
  EventContext cx = startEvent(s, now, "robotFault", s.text.faultEvent(robot, now));
  Cascade(s).fault(x, cx, where);
  return std::move(cx.result);
}

EventResult Coordinator::faultCleared(RobotId robot, Time now) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "faultCleared");
  if (x.status != RobotStatus::Faulted) {
    throw std::invalid_argument("[Coordinator::faultCleared] robot " + std::to_string(robot) +
                                " is not faulted");
  }
  EventContext cx = startEvent(s, now, "faultCleared", s.text.faultClearedEvent(robot, now));
  Cascade cascade(s);
  s.table.removeClosures(robot);
  // The robot, then those stranded behind it, in the order they stand.
  std::vector<RobotId> resume{robot};
  for (auto& [id, r] : s.robots) {
    if (r.status == RobotStatus::Stranded && r.stranded_by == robot) resume.push_back(id);
  }
  std::sort(resume.begin() + 1, resume.end(), [&](RobotId a, RobotId b) {
    return s.robots.at(a).stop_remaining < s.robots.at(b).stop_remaining;
  });
  for (const RobotId id : resume) {
    if (id != robot) s.table.removeClosures(id);
    cascade.resume(s.robots.at(id), cx, id == robot ? s.text.faultCause() : s.text.faultOfOtherCleared(robot),
                   id == robot);
  }
  cascade.retryHeld(cx);
  cascade.finish(cx);
  return std::move(cx.result);
}

EventResult Coordinator::advanceHorizon(Time now) {
  State& s = *state_;
  s.advance(now, "advanceHorizon");
  EventContext cx = EventContext::event(now);
  cx.result.time = now;
  Cascade cascade(s);
  cascade.rollWindow(cx);
  cx.result.event = s.text.horizonEvent(s.horizon.windowed(), s.horizon.end(), now);
  cascade.finish(cx);
  return std::move(cx.result);
}

namespace {

/// The classic route of a new task. @throw std::invalid_argument when the track joins none
std::vector<StationIndex> taskRoute(const internal::FleetState& s, const Request& request) {
  const auto classic = s.dijkstra->fastest(request.start, request.goal);
  if (!classic) {
    throw std::invalid_argument("[Coordinator::addRequest] no route from station " + s.sid(request.start) +
                                " to " + s.sid(request.goal));
  }
  return classic.stations;
}

/// Whether a robot may set off again from the request's start at `release`:
/// parked there, and arrived by then. @throw std::invalid_argument as addRequest()
void checkSetOff(const internal::FleetState& s, const RobotRecord& r, const Request& request, Time release) {
  const auto& visits = r.itinerary.visits;
  if (r.status != RobotStatus::Planned || visits.empty() || visits.back().t_out != kInfiniteTime ||
      visits.back().station != request.start) {
    throw std::invalid_argument("[Coordinator::addRequest] robot " + std::to_string(request.robot) +
                                " is not parked at station " + s.sid(request.start));
  }
  if (r.itinerary.arrival > release) {
    throw std::invalid_argument("[Coordinator::addRequest] robot " + std::to_string(request.robot) +
                                " is still underway at " + formatTime(release) + " s");
  }
}

/// A robot parked at the request's start sets off again (checkSetOff()) on
/// `route`: the parked window becomes a pass, the itinerary goes on.
void setOffAgain(internal::FleetState& s, RobotRecord& r, const Request& request, Time release,
                 const std::vector<StationIndex>& route, EventContext& cx) {
  const auto& visits = r.itinerary.visits;
  RobotChange change;
  change.robot = request.robot;
  change.what = RobotChange::What::Added;
  change.strategy = Strategy::Initial;
  change.arrival_before = r.itinerary.arrival;
  change.why = s.text.newTaskChange(request.start);
  Request continued = request;
  continued.release_time = release;
  r.request = continued;
  r.priority = continued.priority;
  r.late_station = kNoStation;
  Anchor anchor;
  anchor.prefix.assign(visits.begin(), visits.end() - 1);
  anchor.station = request.start;
  anchor.t_in = visits.back().t_in;
  anchor.earliest_departure = release;
  anchor.release = release;
  const timing::Itinerary tentative = s.unobstructed(r, anchor, route);
  // The plan runs from its anchor; the earlier past stays in the prefix.
  r.strategy = Strategy::Initial;
  Cascade(s).applyTentative(r, tentative, cx, s.text.newTaskHappened());
  change.arrival_after = s.robots.at(request.robot).itinerary.arrival;
  cx.result.changes.insert(cx.result.changes.begin(), change);
}

/// Whether a new robot may appear at the request's start at `release`: no
/// robot stands there for good by then. @throw std::invalid_argument as addRequest()
void checkAppear(const internal::FleetState& s, const Request& request, Time release) {
  const auto permanent = s.table.permanentHold(request.start);
  if (permanent && permanent->t_in <= release) {
    throw std::invalid_argument("[Coordinator::addRequest] station " + s.sid(request.start) +
                                " is taken by robot " + std::to_string(permanent->robot));
  }
}

/// A new robot appears at the request's start (checkAppear()) for `route`.
void appear(internal::FleetState& s, const Request& request, Time release,
            const std::vector<StationIndex>& route, EventContext& cx) {
  RobotRecord r;
  r.request = request;
  r.request.release_time = release;
  r.standing_since = release;
  r.priority = request.priority;
  r.intended_route = route;
  auto& inserted = s.robots.emplace(request.robot, std::move(r)).first->second;
  const timing::Itinerary tentative = s.unobstructed(inserted, s.startAnchor(inserted), route);
  RobotChange change;
  change.robot = request.robot;
  change.what = RobotChange::What::Added;
  change.strategy = Strategy::Initial;
  change.why = s.text.appearsChange(request.start, release);
  change.arrival_before = kInfiniteTime;
  cx.result.changes.push_back(change);
  Cascade(s).applyTentative(inserted, tentative, cx, s.text.addedHappened());
  for (RobotChange& c : cx.result.changes) {
    if (c.robot == request.robot) c.arrival_after = inserted.itinerary.arrival;
  }
}

}  // namespace

EventResult Coordinator::addRequest(const Request& request, Time now) {
  State& s = *state_;
  if (request.start >= s.map->stationCount() || request.goal >= s.map->stationCount()) {
    throw std::out_of_range("[Coordinator::addRequest] start or goal outside the map");
  }
  if (request.priority < 1 || !std::isfinite(request.release_time)) {
    throw std::invalid_argument("[Coordinator::addRequest] priority must be >= 1, release finite");
  }
  // Every check before anything changes (the clock, the planner, a record):
  // a rejected request leaves the coordinator as it was.
  s.checkTime(now, "addRequest");
  const Time release = std::max(now, request.release_time);
  const auto existing = s.robots.find(request.robot);
  if (existing != s.robots.end()) checkSetOff(s, existing->second, request, release);
  const auto route = taskRoute(s, request);
  if (existing == s.robots.end()) checkAppear(s, request, release);
  EventContext cx =
      startEvent(s, now, "addRequest", s.text.requestEvent(request.robot, request.start, request.goal, now));
  s.ensurePlanner();
  if (existing != s.robots.end()) {
    setOffAgain(s, existing->second, request, release, route, cx);
  } else {
    appear(s, request, release, route, cx);
  }
  return std::move(cx.result);
}

EventResult Coordinator::removeRobot(RobotId robot, Time now) {
  State& s = *state_;
  RobotRecord& x = s.record(robot, "removeRobot");
  EventContext cx = startEvent(s, now, "removeRobot", s.text.removedEvent(robot, now));
  EventResult& result = cx.result;
  RobotChange change;
  change.robot = robot;
  change.what = RobotChange::What::Removed;
  change.why = s.text.removedChange();
  change.arrival_before = x.itinerary.arrival;
  s.table.release(robot);
  s.table.removeClosures(robot);
  s.robots.erase(robot);
  result.changes.push_back(change);
  Cascade cascade(s);
  cascade.retryHeld(cx);
  cascade.finish(cx);
  return std::move(cx.result);
}

std::vector<timing::Itinerary> Coordinator::itineraries() const { return state_->itineraries(); }

const timing::Itinerary& Coordinator::itinerary(RobotId robot) const {
  return state_->record(robot, "itinerary").itinerary;
}
const std::vector<timing::Closure>& Coordinator::closures() const { return state_->table.closures(); }
RobotStatus Coordinator::status(RobotId robot) const { return state_->record(robot, "status").status; }
int Coordinator::priority(RobotId robot) const { return state_->record(robot, "priority").priority; }
Strategy Coordinator::strategy(RobotId robot) const { return state_->record(robot, "strategy").strategy; }
const Request& Coordinator::request(RobotId robot) const {
  return state_->record(robot, "request").request;
}
std::vector<RobotId> Coordinator::robots() const {
  std::vector<RobotId> ids;
  for (const auto& [id, r] : state_->robots) ids.push_back(id);
  return ids;
}
const reservation::ReservationTable& Coordinator::table() const { return state_->table; }
common::Time Coordinator::now() const { return state_->now; }
common::Time Coordinator::horizonEnd() const { return state_->horizon.end(); }

const FallbackFigures& Coordinator::fallbackTotals() const { return state_->fallback_totals; }
const LateFigures& Coordinator::lateTotals() const { return state_->late_totals; }
const track::TrackMap& Coordinator::map() const { return *state_->map; }
const track::Kinematics& Coordinator::kinematics() const { return state_->kinematics; }

}  // namespace rail_planner::coordination

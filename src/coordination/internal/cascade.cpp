// The cascade: queue, hold, evade, brake, strand. See cascade.hpp and, for
// the algorithm and its termination argument, coordinator.hpp.
#include "coordination/internal/cascade.hpp"

#include <algorithm>

#include "coordination/internal/itinerary_spans.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"

namespace rail_planner::coordination::internal {

using common::Duration;
using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using common::Time;

namespace {

/// How often one robot may be made to stand, sending others around it, in
/// one wave (processQueue()).
constexpr int kHoldsPerWave = 3;

/// One entry per robot: a later change replaces an earlier one but keeps its
/// arrival before, and the event's own reason (delayed, added, resumed) in front.
void upsertChange(EventResult& result, const RobotChange& change) {
  for (RobotChange& existing : result.changes) {
    if (existing.robot == change.robot) {
      const Time before = existing.arrival_before;
      const auto what = existing.what;
      existing = change;
      existing.arrival_before = before;
      if (what == RobotChange::What::Delayed || what == RobotChange::What::Added ||
          what == RobotChange::What::Resumed) {
        existing.what = change.what == RobotChange::What::Held ? RobotChange::What::Held : what;
      }
      return;
    }
  }
  result.changes.push_back(change);
}

/// A change without a decision (stranded, stuck): it has no arrival now.
RobotChange stopChange(RobotId robot, RobotChange::What what, std::string why, Time arrival_before) {
  RobotChange change;
  change.robot = robot;
  change.what = what;
  change.why = std::move(why);
  change.strategy = Strategy::Forced;
  change.arrival_before = arrival_before;
  change.arrival_after = kInfiniteTime;
  return change;
}

Work triggered(std::string why, const Conflict& trigger) {
  Work w;
  w.why = std::move(why);
  w.trigger = trigger;
  w.has_trigger = true;
  return w;
}

Work because(std::string why) {
  Work w;
  w.why = std::move(why);
  return w;
}

}  // namespace

// ------------------------------------------------------------ context ----

void EventContext::record(const RobotChange& change) {
  if (!initial_) upsertChange(result, change);
}

void EventContext::recordDecision(const Decision& decision) {
  if (initial_) decisions.push_back(decision);
}

void EventContext::recordStrategy(RobotId robot, Strategy strategy) {
  if (initial_) strategies[robot] = strategy;
}

// --------------------------------------------------------------- rule ----

RuleOutcome Cascade::decide(const RobotRecord& r, const Anchor& anchor, const std::vector<StationIndex>& route,
                            const timing::Itinerary& initial, const Conflict& trigger, std::string why,
                            bool may_replan, const reservation::ReservationTable* against) {
  f_.ensurePlanner();
  RuleQuery query;
  query.robot = r.request.robot;
  query.priority = r.priority;
  query.request_priority = r.request.priority;
  query.goal = r.request.goal;
  query.anchor = anchor;
  query.route = route;
  query.initial = initial;
  query.trigger = trigger;
  query.why = std::move(why);
  query.may_replan = may_replan;
  return internal::decide(f_.ruleContext(), against != nullptr ? *against : f_.table, query);
}

// -------------------------------------------------------------- queue ----

std::optional<RobotId> Cascade::faultClosureMet(const std::vector<Conflict>& hits) const {
  for (const Conflict& c : hits) {
    if (c.kind != ConflictKind::Closure) continue;
    const RobotId cause = c.robots.size() > 1 ? c.robots[1] : -1;
    const auto found = f_.robots.find(cause);
    if (cause < 0 || found == f_.robots.end() || found->second.status == RobotStatus::Faulted ||
        found->second.status == RobotStatus::Stranded) {
      return cause;
    }
  }
  return std::nullopt;
}

void Cascade::queueParked(const RobotRecord& o, Work work, EventContext& cx) {
  f_.park(o, cx.time(), cx.isInitial());
  cx.enqueue(f_.rank(o), std::move(work));
}

void Cascade::parkQueued(EventContext& cx, std::optional<RobotId> except) {
  for (const auto& [key, work] : cx.queue) {
    if (except && key.second == *except) continue;
    f_.park(f_.robots.at(key.second), cx.time(), false);
  }
}

void Cascade::processQueue(EventContext& cx) {
  const Time t = cx.time();
  const bool initial = cx.isInitial();
  cx.holds.clear();
  cx.braked.clear();
  while (!cx.queue.empty()) {
    const auto it = cx.queue.begin();
    const RobotId id = it->first.second;
    Work work = it->second;
    cx.queue.erase(it);
    RobotRecord& r = f_.robots.at(id);
    f_.table.release(id);
    if (r.fixed() || r.itinerary.empty()) {
      f_.reserve(r.itinerary);
      continue;
    }
    const Position p = initial ? Position{0, f_.startAnchor(r), r.request.release_time, false} : f_.position(r, t);
    // Its fixed part meets something: on closed track (a fault) it stops
    // there too; otherwise (e.g. the station it drives into is held longer by
    // a late robot) it brakes and drives on as soon as it can.
    if (!initial) {
      const auto hits = f_.conflictsWith(f_.committed(r, t));
      if (!hits.empty()) {
        if (const auto cause = faultClosureMet(hits)) {
          strand(r, *cause, cx);
          continue;
        }
        if (cx.braked.insert(id).second) {
          brake(r, f_.text.brakes(id, hits.front()), cx);
          continue;
        }
      }
    }
    const auto conflicts = f_.conflictsWith(r.itinerary);
    if (conflicts.empty() && r.status != RobotStatus::Held) {
      f_.reserve(r.itinerary);
      continue;
    }
    const Conflict trigger = conflicts.empty() ? Conflict{} : conflicts.front();
    std::string why = work.why;
    if (why.empty() && !conflicts.empty()) why = f_.text.conflict(id, trigger);
    const Time arrival_before = r.itinerary.arrival;
    const bool was_held = r.status == RobotStatus::Held;
    const auto route = p.at_goal ? std::vector<StationIndex>{p.anchor.station} : f_.routeFrom(r, p);
    const RuleOutcome outcome =
        decide(r, p.anchor, route, r.itinerary, work.has_trigger ? work.trigger : trigger, why);
    if (outcome.decision.chosen != Strategy::Hold) {
      cx.recordStrategy(id, outcome.decision.chosen);
      adopt(r, outcome, was_held, arrival_before, why, cx);
      continue;
    }
    // No plan fits around everyone: the priority rule proper, the robot plans
    // against the robots above it (and what nobody can change any more), and
    // the lower robots in its way re-coordinate after it.
    if (!initial) {
      if (auto higher = decideAgainstHigher(r, p.anchor, route, work, why, cx)) {
        adopt(r, *higher, was_held, arrival_before, EventMessages::plannedBeforeLower(why), cx);
        continue;
      }
    }
    // Fallback: no feasible plan. It stands where it is (planned before the
    // robots that block it), and those are re-coordinated around it.
    cx.recordDecision(outcome.decision);
    cx.recordStrategy(id, Strategy::Hold);
    holdRobot(r, p.anchor, why, outcome.decision, arrival_before, cx);
  }
}

/// The robot takes the plan a decision chose: into its record and the
/// table, the decision and the change recorded.
void Cascade::adopt(RobotRecord& r, const RuleOutcome& outcome, bool was_held, Time arrival_before,
                    const std::string& why, EventContext& cx) {
  r.itinerary = outcome.plan;
  r.status = RobotStatus::Planned;
  r.strategy = outcome.decision.chosen;
  r.intended_route = outcome.plan.route();
  f_.reserve(r.itinerary);
  cx.recordDecision(outcome.decision);
  recordChange(cx, r, was_held ? RobotChange::What::Resumed : RobotChange::What::Replanned, why, outcome.decision,
               arrival_before);
}

/// Records that a decision gave the robot its current itinerary.
void Cascade::recordChange(EventContext& cx, const RobotRecord& r, RobotChange::What what, const std::string& why,
                           const Decision& decision, Time arrival_before) const {
  RobotChange change;
  change.robot = r.request.robot;
  change.what = what;
  change.why = why;
  change.strategy = decision.chosen;
  change.arrival_before = arrival_before;
  change.arrival_after = r.itinerary.arrival;
  change.decision = decision;
  cx.record(change);
}

/// The coordination rule against the robots ranked above `r` only: a copy of
/// the table without the lower robots' plans (their fixed parts stay). When
/// it finds a plan, the lower robots that conflict with it are queued (their
/// plans leave the table: only their fixed parts stay). Rare and dearer than
/// decide(): it touches every lower robot's reservations.
std::optional<RuleOutcome> Cascade::decideAgainstHigher(const RobotRecord& r, const Anchor& anchor,
                                                        const std::vector<StationIndex>& route, const Work& work,
                                                        const std::string& why, EventContext& cx) {
  const Time t = cx.time();
  reservation::ReservationTable higher = f_.table;
  const Rank mine = f_.rank(r);
  for (const auto& [id, o] : f_.robots) {
    if (id == r.request.robot || o.fixed() || o.status == RobotStatus::Held) continue;
    if (f_.rank(o) < mine || cx.queued(f_.rank(o))) continue;
    higher.release(id);
    higher.reserve(f_.window(f_.committed(o, t)));
  }
  RuleOutcome outcome =
      decide(r, anchor, route, r.itinerary, work.has_trigger ? work.trigger : Conflict{}, why, true, &higher);
  if (outcome.decision.chosen == Strategy::Hold) return std::nullopt;
  for (const Conflict& c : f_.conflictsWith(outcome.plan)) {
    for (std::size_t i = 1; i < c.robots.size(); ++i) {
      const auto found = f_.robots.find(c.robots[i]);
      if (found == f_.robots.end() || found->second.fixed() || found->first == r.request.robot) continue;
      if (found->second.status == RobotStatus::Held || cx.queued(f_.rank(found->second))) continue;
      queueParked(found->second, triggered(f_.text.yieldsToHigher(found->first, c, r.request.robot), c), cx);
    }
  }
  return outcome;
}

// -------------------------------------------------------------- holds ----

/// The fallback of processQueue(): the robot stands at its anchor for good;
/// the robots whose plans meet it are queued to plan around it (a few times
/// per robot and wave: what bounds the number of re-coordinations).
void Cascade::holdRobot(RobotRecord& r, const Anchor& anchor, const std::string& why, const Decision& decision,
                        Time arrival_before, EventContext& cx) {
  const RobotId id = r.request.robot;
  const Time t = cx.time();
  const bool initial = cx.isInitial();
  // A robot made to stand again in the same wave (its first hold met by a
  // later one) still sends the robots in its way around it, up to a few
  // times: what bounds the number of re-coordinations. Past that its stand
  // is reported in conflicts_after, never hidden.
  const bool first_hold = ++cx.holds[id] <= kHoldsPerWave;
  r.status = RobotStatus::Held;
  r.strategy = Strategy::Hold;
  if (r.intended_route.empty()) r.intended_route = r.itinerary.route();
  r.itinerary = f_.holdAt(r, anchor);
  // In the middle of the track a robot standing for good blocks the lane:
  // after an event it first clears the way to the nearest free spur (a dead
  // end, where it blocks no one) and waits there. Standing where it is must
  // not trap a robot that can no longer change (already driving in, faulted,
  // held) either: then it goes to the nearest station where it can stand.
  bool evaded = false;
  if (!initial && f_.map->neighbours(anchor.station).size() > 1) {
    if (auto away = evade(r, anchor, true)) {
      r.itinerary = *away;
      evaded = true;
    }
  }
  for (const Conflict& c : evaded ? std::vector<Conflict>{} : f_.conflictsWith(r.itinerary)) {
    bool unavoidable = c.kind == ConflictKind::Closure;
    for (std::size_t i = 1; i < c.robots.size() && !unavoidable; ++i) {
      const auto found = f_.robots.find(c.robots[i]);
      if (found == f_.robots.end()) continue;
      const RobotRecord& o = found->second;
      unavoidable = o.fixed() || (!initial && f_.plansMeet(r.itinerary, f_.committed(o, t)));
    }
    if (!unavoidable) continue;
    if (auto away = evade(r, anchor, false)) {
      r.itinerary = *away;
      evaded = true;
    }
    break;
  }
  RobotChange change;
  change.robot = id;
  change.what = RobotChange::What::Held;
  change.why = f_.text.held(why, decision.delay_waiting.reason, decision.replanning.reason, evaded,
                            evaded ? r.itinerary.goal() : anchor.station);
  change.strategy = Strategy::Hold;
  change.arrival_before = arrival_before;
  change.arrival_after = kInfiniteTime;
  change.decision = decision;
  cx.record(change);
  if (!first_hold) {
    f_.reserve(r.itinerary);
    return;
  }
  const auto blocked = f_.conflictsWith(r.itinerary);
  f_.reserve(r.itinerary);
  for (const Conflict& c : blocked) {
    for (std::size_t i = 1; i < c.robots.size(); ++i) {
      const RobotId other = c.robots[i];
      const auto found = f_.robots.find(other);
      if (found == f_.robots.end() || found->second.fixed() || other == id) continue;
      if (cx.queued(f_.rank(found->second))) continue;
      queueParked(found->second, triggered(f_.text.standsInTheWay(id, anchor.station, /*on_route=*/true), c), cx);
    }
  }
}

/// The nearest stations (by hops) where the robot can go from its anchor and
/// stand for good, without conflict: the way out for a robot that has no
/// plan to its goal but may not stay where it is.
std::optional<timing::Itinerary> Cascade::evade(const RobotRecord& r, const Anchor& anchor, bool spurs_only) {
  f_.ensurePlanner();
  const track::TrackMap& map = *f_.map;
  // Candidates by hops over track not shut for good; spurs_only: dead ends
  // (one neighbour) nobody holds for good, the first few found.
  const std::size_t wanted = spurs_only ? 4 : 12;
  const std::size_t scan_limit = spurs_only ? 4000 : wanted + 1;
  std::vector<StationIndex> order{anchor.station};
  std::vector<StationIndex> candidates;
  std::vector<char> seen(map.stationCount(), 0);
  seen[anchor.station] = 1;
  // Another robot's goal is no place to wait for good: taking it cuts that
  // robot off, which would then have to stand too (a cascade of holds).
  std::vector<char> claimed(map.stationCount(), 0);
  for (const auto& [id, o] : f_.robots) {
    if (id != r.request.robot && !o.fixed()) claimed[o.request.goal] = 1;
  }
  for (std::size_t head = 0; head < order.size() && order.size() < scan_limit && candidates.size() < wanted;
       ++head) {
    for (const auto& next : map.neighbours(order[head])) {
      if (seen[next.station]) continue;
      seen[next.station] = 1;
      if (f_.table.permanentHold(next.station)) continue;
      order.push_back(next.station);
      if (claimed[next.station]) continue;
      if (!spurs_only || map.neighbours(next.station).size() == 1) candidates.push_back(next.station);
    }
  }
  const auto limits = plannerLimits(f_.options);
  for (const StationIndex candidate : candidates) {
    const auto request = plannerRequest(f_.model, r.request.robot, r.request.priority, anchor, candidate);
    const auto planned = f_.planner->plan(request, f_.table, limits);
    if (!planned) continue;
    const auto timed = scheduleFixedRoute(map, f_.model, f_.table, anchor, planned.itinerary.route(),
                                          r.request.robot, r.request.priority, f_.occupancy.get());
    if (timed) return timed.itinerary;
  }
  return std::nullopt;
}

// -------------------------------------------------------------- stops ----

std::vector<RobotId> Cascade::closeTrackAndQueue(const timing::Closure& closure, const std::string& why,
                                                 EventContext& cx) {
  f_.table.addClosure(closure);
  std::vector<RobotId> queued;
  for (const RobotId other : f_.robotsMeeting(closure)) {
    const auto found = f_.robots.find(other);
    if (found == f_.robots.end() || found->second.fixed() || cx.queued(f_.rank(found->second))) continue;
    queueParked(found->second, because(why), cx);
    queued.push_back(other);
  }
  return queued;
}

/// A robot stopped on open track whose way ahead is held for good stays
/// there (Stranded, the segment closed behind and before it) until a later
/// event frees the way.
void Cascade::stuckOnSegment(RobotRecord& r, const timing::Itinerary& piece, common::SegmentIndex segment,
                             StationIndex next, Time stop_time, Time closed_from, Duration remaining,
                             const std::string& why, EventContext& cx) {
  const RobotId id = r.request.robot;
  const Time arrival_before = r.itinerary.arrival;
  timing::Closure closure;
  closure.resource = timing::Closure::Resource::Segment;
  closure.index = segment;
  closure.from = closed_from;
  closure.cause = id;
  f_.table.removeClosures(id);
  f_.table.addClosure(closure);
  r.itinerary = piece;
  r.status = RobotStatus::Stranded;
  r.strategy = Strategy::Forced;
  r.stranded_by = -1;
  r.stopped_on_segment = true;
  r.stop_next = next;
  r.stop_segment = segment;
  r.stop_remaining = remaining;
  r.stop_time = stop_time;
  r.stop_closure_from = closed_from;
  f_.reserve(r.itinerary);
  cx.record(stopChange(id, RobotChange::What::Stranded, f_.text.stuckOnSegment(why, next), arrival_before));
}

/// A robot whose fixed part meets another robot's (a late robot holding the
/// station it drives into, a new robot appearing there) stops where it is:
/// with its rear still in a zone it waits there on the same route; on open
/// track it stops (the segment is closed behind it until it is through) and
/// drives into the next station once that is free, then plans from there.
void Cascade::brake(RobotRecord& r, const std::string& why, EventContext& cx) {
  const RobotId id = r.request.robot;
  const Time t = cx.time();
  const Time arrival_before = r.itinerary.arrival;
  const auto& visits = r.itinerary.visits;
  const auto full = r.itinerary.route();
  std::size_t k = 0;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    if (visits[i].t_in <= t) k = i;
  }
  // Windows are half open: at t_out it has left (the next robot may come
  // in at that instant), so a stop then is on the segment beyond.
  const bool in_zone = t < visits[k].t_out || k + 1 == visits.size();
  Anchor anchor;
  anchor.release = r.request.release_time;
  std::vector<StationIndex> route;
  bool may_replan = true;
  if (in_zone) {
    anchor.prefix.assign(visits.begin(), visits.begin() + static_cast<std::ptrdiff_t>(k));
    anchor.station = visits[k].station;
    anchor.t_in = visits[k].t_in;
    anchor.earliest_departure = std::max(t, r.request.release_time);
    route.assign(full.begin() + static_cast<std::ptrdiff_t>(k), full.end());
    may_replan = false;
  } else {
    const StationIndex next = visits[k + 1].station;
    const auto segment = *f_.map->findSegment(visits[k].station, next);
    timing::Itinerary piece = r.itinerary;
    piece.visits.resize(k + 1);
    f_.fill(piece, r.request.release_time);
    const auto kinds = passKinds(*f_.map, f_.model, full);
    const Time my_enter = visits[k].t_out - f_.model.bodyLag(kinds[k]);
    const Time closed_from = f_.closureStart(segment, visits[k].station, my_enter, t, id);
    const auto free_at = f_.firstFreeArrival(next, visits[k + 1].t_in, next == r.request.goal);
    if (!free_at) {
      stuckOnSegment(r, piece, segment, next, t, closed_from, visits[k + 1].t_in - t, why, cx);
      return;
    }
    const Time arrive = *free_at;
    timing::Closure closure;
    closure.resource = timing::Closure::Resource::Segment;
    closure.index = segment;
    closure.from = closed_from;
    closure.until = arrive + f_.model.bodyLag(timing::PassKind::Straight);
    closure.cause = id;
    closeTrackAndQueue(closure, f_.text.stoppedOnSegment(id, visits[k].station, next), cx);
    r.pieces.push_back(piece);
    anchor.station = next;
    anchor.t_in = arrive;
    anchor.earliest_departure = arrive;
    route.assign(full.begin() + static_cast<std::ptrdiff_t>(k + 1), full.end());
    r.intended_route = route;
  }
  const RuleOutcome outcome = decide(r, anchor, route, r.itinerary, Conflict{}, why, may_replan);
  if (outcome.decision.chosen == Strategy::Hold) {
    holdRobot(r, anchor, why, outcome.decision, arrival_before, cx);
    return;
  }
  r.itinerary = outcome.plan;
  // A held robot braking keeps standing where its hold was: still no plan to its goal.
  r.status = outcome.plan.goal() == r.request.goal ? RobotStatus::Planned : RobotStatus::Held;
  r.strategy = r.status == RobotStatus::Held ? Strategy::Hold : outcome.decision.chosen;
  if (r.status == RobotStatus::Planned) r.intended_route = outcome.plan.route();
  f_.reserve(r.itinerary);
  recordChange(cx, r, r.status == RobotStatus::Held ? RobotChange::What::Held : RobotChange::What::Replanned, why,
               outcome.decision, arrival_before);
}

/// A robot whose fixed part meets closed track stops where it is, like a
/// fault of its own (it resumes when the cause is cleared).
void Cascade::strand(RobotRecord& r, RobotId cause, EventContext& cx) {
  const Time arrival_before = r.itinerary.arrival;
  const Stop stop = f_.stopAt(r, cx.time());
  f_.table.removeClosures(r.request.robot);  // a stop on a segment before: its closure is redone
  r.itinerary = stop.itinerary;
  r.status = RobotStatus::Stranded;
  r.strategy = Strategy::Forced;
  r.stranded_by = cause;
  f_.reserve(r.itinerary);
  for (const auto& closure : stop.closures) {
    closeTrackAndQueue(closure, f_.text.crossesStranded(closure, r.request.robot), cx);
  }
  cx.record(stopChange(r.request.robot, RobotChange::What::Stranded, f_.text.strandedBy(cause), arrival_before));
}

// --------------------------------------------------- first coordination ----

void Cascade::coordinateFleet(CoordinationReport& report) {
  // Before: each robot on its classic route, no regard to the others.
  std::vector<std::vector<StationIndex>> routes;
  for (auto& [id, r] : f_.robots) {
    const auto classic = f_.dijkstra->fastest(r.request.start, r.request.goal);
    if (!classic) {
      r.status = RobotStatus::NoRoute;
      r.strategy = Strategy::Hold;
      r.itinerary.robot = id;
      r.itinerary.priority = r.request.priority;
      r.itinerary.visits = {{r.request.start, r.request.release_time, kInfiniteTime}};
      continue;
    }
    r.intended_route = classic.stations;
    routes.push_back(classic.stations);
  }
  f_.ensurePlanner(routes);
  for (auto& [id, r] : f_.robots) {
    if (r.status != RobotStatus::NoRoute) {
      r.itinerary = f_.unobstructed(r, f_.startAnchor(r), r.intended_route);
    } else {
      f_.fill(r.itinerary, r.request.release_time);
    }
    report.before.push_back(r.itinerary);
    report.strategy[id] = r.status == RobotStatus::NoRoute ? Strategy::Hold : Strategy::Initial;
  }
  report.conflicts_before = f_.detector.detect(report.before);

  // Every robot stands at its start from its release: those windows are fixed.
  EventContext cx = EventContext::initial();
  for (auto& [id, r] : f_.robots) {
    if (r.status == RobotStatus::NoRoute) {
      f_.reserve(r.itinerary);
      continue;
    }
    f_.reserve(f_.startWindow(r));
    cx.enqueue(f_.rank(r), Work{});
  }
  processQueue(cx);
  report.decisions = std::move(cx.decisions);
  for (const auto& [id, strategy] : cx.strategies) report.strategy[id] = strategy;
  // Held robots get one more try, planned after everyone.
  for (auto& [id, r] : f_.robots) {
    if (r.status != RobotStatus::Held) continue;
    f_.table.release(id);
    const RuleOutcome outcome = decide(r, f_.startAnchor(r), r.intended_route, r.itinerary, Conflict{},
                                       EventMessages::retriedAfterBlocked());
    if (outcome.decision.chosen != Strategy::Hold) {
      r.itinerary = outcome.plan;
      r.status = RobotStatus::Planned;
      r.strategy = outcome.decision.chosen;
      r.intended_route = outcome.plan.route();
      report.strategy[id] = outcome.decision.chosen;
      report.decisions.push_back(outcome.decision);
    }
    f_.reserve(r.itinerary);
  }
  report.replans = report.decisions.size();
  report.after = f_.itineraries();
  report.conflicts_after = f_.detectAll(report.after);
}

// ------------------------------------------------------------- events ----

void Cascade::fault(RobotRecord& x, EventContext& cx) {
  const RobotId robot = x.request.robot;
  const Time now = cx.time();
  const Time arrival_before = x.itinerary.arrival;
  if (x.status == RobotStatus::Stranded) {
    // Already stopped: it is now a fault of its own (its closures stay).
    x.status = RobotStatus::Faulted;
    x.priority = 0;
    x.stranded_by = -1;
    return;
  }
  const Stop stop = f_.stopAt(x, now);
  f_.table.removeClosures(robot);  // a stop on a segment before: its closure is redone
  x.itinerary = stop.itinerary;
  x.status = RobotStatus::Faulted;
  x.priority = 0;
  x.strategy = Strategy::Forced;
  x.late_station = common::kNoStation;
  f_.table.release(robot);
  f_.reserve(x.itinerary);
  std::vector<timing::Itinerary> involved{x.itinerary};
  for (const auto& closure : stop.closures) {
    for (const RobotId other : closeTrackAndQueue(closure, f_.text.crossesFault(closure, robot), cx)) {
      involved.push_back(f_.robots.at(other).itinerary);
    }
  }
  // Anyone else meeting the stopped robot itself (its open-ended hold).
  for (const Conflict& c : f_.conflictsWith(x.itinerary)) {
    for (std::size_t i = 1; i < c.robots.size(); ++i) {
      const auto found = f_.robots.find(c.robots[i]);
      if (found == f_.robots.end() || found->second.fixed()) continue;
      if (cx.queued(f_.rank(found->second))) continue;
      involved.push_back(found->second.itinerary);
      queueParked(found->second, because(f_.text.drivesThroughStopped(robot, c)), cx);
    }
  }
  cx.result.conflicts_before = f_.detectAll(involved);
  RobotChange change = stopChange(robot, RobotChange::What::Faulted, f_.text.faultChange(stop.closures),
                                  arrival_before);
  cx.result.changes.push_back(change);
  processQueue(cx);
  retryHeld(cx);
  finish(cx);
}

void Cascade::retryHeld(EventContext& cx) {
  const Time t = cx.time();
  std::vector<RobotId> held;
  for (const auto& [id, r] : f_.robots) {
    if (r.status == RobotStatus::Held) held.push_back(id);
  }
  std::sort(held.begin(), held.end(), [&](RobotId a, RobotId b) { return f_.rank(a) < f_.rank(b); });
  for (const RobotId id : held) retry(f_.robots.at(id), cx);
  // Then the robots stopped on a segment before a station that was held for
  // good: once it is free (its holder moved on), they carry on.
  std::vector<RobotId> stuck;
  for (const auto& [id, r] : f_.robots) {
    if (r.status != RobotStatus::Stranded || r.stranded_by != -1 || !r.stopped_on_segment) continue;
    if (f_.firstFreeArrival(r.stop_next, t + r.stop_remaining, r.stop_next == r.request.goal, true)) {
      stuck.push_back(id);
    }
  }
  for (const RobotId id : stuck) {
    RobotRecord& r = f_.robots.at(id);
    f_.table.removeClosures(id);
    resume(r, cx, f_.text.aheadFreeAgain(r.stop_next), true);
  }
}

/// A held robot once more, planned after everyone; still infeasible, it stays held.
void Cascade::retry(RobotRecord& r, EventContext& cx) {
  f_.table.release(r.request.robot);
  const Position p = f_.position(r, cx.time());
  const auto& route = r.intended_route;
  std::vector<StationIndex> from_anchor{p.anchor.station};
  if (route.size() > p.index && route[p.index] == p.anchor.station) {
    from_anchor.assign(route.begin() + static_cast<std::ptrdiff_t>(p.index), route.end());
  }
  if (from_anchor.back() != r.request.goal) {
    const auto classic = f_.dijkstra->fastest(p.anchor.station, r.request.goal);
    if (classic) from_anchor = classic.stations;
  }
  const RuleOutcome outcome =
      decide(r, p.anchor, from_anchor, r.itinerary, Conflict{}, EventMessages::retriedHeld());
  if (outcome.decision.chosen == Strategy::Hold) {
    f_.reserve(r.itinerary);
    return;
  }
  adopt(r, outcome, /*was_held=*/true, r.itinerary.arrival, outcome.decision.why, cx);
}

void Cascade::finish(EventContext& cx) {
  EventResult& result = cx.result;
  if (f_.options.verify_whole_fleet) {
    result.conflicts_after = f_.detectAll(f_.itineraries());
    return;
  }
  for (const RobotChange& change : result.changes) {
    const auto found = f_.robots.find(change.robot);
    if (found == f_.robots.end()) continue;
    for (const Conflict& c : f_.conflictsWith(found->second.itinerary)) {
      result.conflicts_after.push_back(c);
    }
  }
}

/// Moves the window to t + horizon_s (never back): each plan's part that
/// comes into it enters the table, and every conflict found there is
/// resolved by the rule: the robot that yields (to a fixed or held robot,
/// to closed track, else the lower rank) re-coordinates, in rank order,
/// against everything else in the window. Held robots are tried again.
void Cascade::rollWindow(EventContext& cx) {
  const Time t = cx.time();
  if (!f_.horizon.rollTo(t)) return;
  for (const auto& [id, r] : f_.robots) {
    f_.table.release(id);
    for (const auto& piece : r.pieces) f_.reserve(piece);
    f_.reserve(r.itinerary);
  }
  // Who keeps its plan in a conflict of o and r: a robot that can no longer
  // change (fixed, or the conflict is with what it is committed to: it is
  // parked there, driving in), then a held robot, then the higher rank.
  const auto wins = [&](const RobotRecord& o, const RobotRecord& r) {
    if (o.fixed()) return true;
    if (f_.plansMeet(r.itinerary, f_.committed(o, t))) return true;
    if (f_.plansMeet(o.itinerary, f_.committed(r, t))) return false;
    const bool o_held = o.status == RobotStatus::Held;
    const bool r_held = r.status == RobotStatus::Held;
    if (o_held != r_held) return o_held;
    return f_.rank(o) < f_.rank(r);
  };
  for (const auto& [id, r] : f_.robots) {
    if (r.fixed()) continue;
    for (const Conflict& c : f_.conflictsWith(r.itinerary)) {
      bool yields = c.kind == ConflictKind::Closure;
      for (std::size_t i = 1; i < c.robots.size() && !yields; ++i) {
        const auto found = f_.robots.find(c.robots[i]);
        yields = found != f_.robots.end() && wins(found->second, r);
      }
      if (!yields) continue;
      cx.enqueue(f_.rank(r), triggered(f_.text.withinWindow(id, c), c));
      break;
    }
  }
  parkQueued(cx);
  processQueue(cx);
  retryHeld(cx);
}

/// A stopped robot (its fault cleared, or stranded behind one) carries on:
/// on open track it drives into the station ahead once that is free (still
/// stranded if it is held for good), then it is re-coordinated from there;
/// with no plan it stands and those it blocks go around it.
std::optional<Anchor> Cascade::resumeFrom(RobotRecord& r, std::vector<StationIndex>& route, const std::string& reason,
                                          EventContext& cx) {
  const Time now = cx.time();
  Anchor anchor;
  if (!r.stopped_on_segment) {
    const Position p = f_.position(r, now);
    anchor = p.anchor;
    anchor.earliest_departure = std::max(now, anchor.earliest_departure);
    const std::size_t k = anchor.prefix.size();
    if (route.size() > k && route[k] == anchor.station) {
      route.erase(route.begin(), route.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      route = {anchor.station};
    }
    return anchor;
  }
  // It drives on into the station it was heading for, once that is free;
  // until its rear is in that zone the segment stays closed for others.
  // A robot that has stood on the segment through a fault cannot wait
  // there for a held robot ahead to be retried at the next roll.
  const auto free_at = f_.firstFreeArrival(r.stop_next, now + r.stop_remaining, r.stop_next == r.request.goal,
                                           /*held_for_good=*/true);
  if (!free_at) {
    const timing::Itinerary piece = r.itinerary;
    stuckOnSegment(r, piece, r.stop_segment, r.stop_next, r.stop_time, r.stop_closure_from, r.stop_remaining,
                   reason, cx);
    return std::nullopt;
  }
  const Time arrive = *free_at;
  timing::Closure rest;
  rest.resource = timing::Closure::Resource::Segment;
  rest.index = r.stop_segment;
  rest.from = r.stop_closure_from;
  rest.until = arrive + f_.model.bodyLag(timing::PassKind::Straight);
  rest.cause = r.request.robot;
  f_.table.addClosure(rest);
  r.pieces.push_back(r.itinerary);
  anchor.station = r.stop_next;
  anchor.t_in = arrive;
  anchor.earliest_departure = arrive;
  anchor.release = r.request.release_time;
  r.itinerary = f_.holdAt(r, anchor);
  r.stopped_on_segment = false;
  return anchor;
}

void Cascade::resume(RobotRecord& r, EventContext& cx, const std::string& reason, bool own) {
  const RobotId id = r.request.robot;
  r.priority = r.request.priority;
  r.status = RobotStatus::Planned;
  r.stranded_by = -1;
  f_.table.release(id);
  const Time arrival_before = kInfiniteTime;  // stopped: no arrival while faulted
  std::vector<StationIndex> route = r.intended_route;
  const auto from = resumeFrom(r, route, reason, cx);
  if (!from) return;
  const Anchor anchor = *from;
  if (route.empty() || route.front() != anchor.station) route = {anchor.station};
  if (route.size() < 2 && anchor.station != r.request.goal) {
    const auto classic = f_.dijkstra->fastest(anchor.station, r.request.goal);
    if (classic) route = classic.stations;
  }
  const timing::Itinerary initial = f_.unobstructed(r, anchor, route);
  RobotChange change;
  change.robot = id;
  change.what = RobotChange::What::Resumed;
  change.why = f_.text.carriesOn(reason, own, anchor.station);
  change.arrival_before = arrival_before;
  if (anchor.station == r.request.goal) {
    // Stopped at its goal: it simply stays parked there.
    r.itinerary = f_.holdAt(r, anchor);
    r.strategy = Strategy::Forced;
    change.strategy = Strategy::Forced;
    f_.reserve(r.itinerary);
    change.arrival_after = r.itinerary.arrival;
    cx.result.changes.push_back(change);
    return;
  }
  const RuleOutcome outcome = decide(r, anchor, route, initial, Conflict{}, change.why);
  if (outcome.decision.chosen == Strategy::Hold) {
    r.status = RobotStatus::Held;
    r.strategy = Strategy::Hold;
    r.intended_route = route;
    r.itinerary = f_.holdAt(r, anchor);
    change.what = RobotChange::What::Held;
  } else {
    r.itinerary = outcome.plan;
    r.strategy = outcome.decision.chosen;
    r.intended_route = outcome.plan.route();
  }
  change.strategy = r.strategy;
  change.arrival_after = r.itinerary.arrival;
  change.decision = outcome.decision;
  cx.result.changes.push_back(change);
  if (r.status != RobotStatus::Held) {
    f_.reserve(r.itinerary);
    return;
  }
  // Its hold may block others: re-coordinate them around it. (The queue is
  // empty here: every wave before has run to its end.)
  for (const Conflict& c : f_.conflictsWith(r.itinerary)) {
    for (std::size_t i = 1; i < c.robots.size(); ++i) {
      const auto found = f_.robots.find(c.robots[i]);
      if (found == f_.robots.end() || found->second.fixed()) continue;
      cx.enqueue(f_.rank(found->second), because(f_.text.standsInTheWay(id, anchor.station, /*on_route=*/false)));
    }
  }
  f_.reserve(r.itinerary);
  parkQueued(cx);
  processQueue(cx);
}

void Cascade::applyTentative(RobotRecord& x, const timing::Itinerary& tentative, EventContext& cx,
                             const std::string& what_happened) {
  const RobotId id = x.request.robot;
  const Time t = cx.time();
  f_.table.release(id);
  x.itinerary = tentative;
  x.intended_route = tentative.route();
  const timing::Itinerary fixed_part = f_.committed(x, t);
  std::vector<timing::Itinerary> involved{tentative};
  std::set<RobotId> involved_ids{id};
  const auto involve = [&](RobotId other) {
    const auto found = f_.robots.find(other);
    if (found != f_.robots.end() && involved_ids.insert(other).second) {
      involved.push_back(found->second.itinerary);
    }
  };
  // 1. Whoever meets its fixed part must change, whatever the priority.
  for (const Conflict& c : f_.conflictsWith(fixed_part)) {
    for (std::size_t i = 1; i < c.robots.size(); ++i) {
      const auto found = f_.robots.find(c.robots[i]);
      if (found == f_.robots.end() || found->second.fixed()) continue;
      involve(c.robots[i]);
      if (cx.queued(f_.rank(found->second))) continue;
      cx.enqueue(f_.rank(found->second), triggered(f_.text.meetsEventRobot(found->first, c, id, what_happened), c));
    }
  }
  // 2. The rest of its plan: the priority rule.
  bool yields = false;
  Conflict yield_trigger;
  std::vector<std::pair<RobotId, Conflict>> lower;
  for (const Conflict& c : f_.conflictsWith(tentative)) {
    bool other_wins = c.kind == ConflictKind::Closure;
    for (std::size_t i = 1; i < c.robots.size(); ++i) {
      const auto found = f_.robots.find(c.robots[i]);
      if (found == f_.robots.end()) continue;
      const RobotRecord& o = found->second;
      involve(o.request.robot);
      if (cx.queued(f_.rank(o))) continue;  // it changes anyway
      if (o.fixed() || o.status == RobotStatus::Held || f_.rank(o) < f_.rank(x) ||
          f_.plansMeet(tentative, f_.committed(o, t))) {
        other_wins = true;
      } else {
        lower.emplace_back(o.request.robot, c);
      }
    }
    if (other_wins && !yields) {
      yields = true;
      yield_trigger = c;
    }
  }
  if (yields) {
    cx.enqueue(f_.rank(x), triggered(f_.text.conflict(id, yield_trigger), yield_trigger));
  } else {
    for (const auto& [other, c] : lower) {
      const RobotRecord& o = f_.robots.at(other);
      if (cx.queued(f_.rank(o))) continue;
      cx.enqueue(f_.rank(o), triggered(f_.text.yieldsToEventRobot(other, c, id, what_happened), c));
    }
  }
  cx.result.conflicts_before = f_.detectAll(involved);
  parkQueued(cx, id);
  f_.reserve(yields ? fixed_part : tentative);
  processQueue(cx);
  retryHeld(cx);
  finish(cx);
}

}  // namespace rail_planner::coordination::internal

// The cascade's flows, one per kind of call: the first coordination, a
// fault, a resumption, the retries of held robots, the horizon roll, and an
// event robot's tentative plan; each ends in processQueue() (cascade.cpp).
#include <algorithm>

#include "coordination/internal/cascade.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"

namespace rail_planner::coordination::internal {

using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using common::Time;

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
      r.itinerary.visits = {{r.request.start, r.standing_since, kInfiniteTime}};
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

  // Every robot stands at its start from the plan's start until it leaves
  // after its release: those windows are fixed.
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
  // Still held: the config-space solver, jointly with those in their way.
  jointFallback(cx);
  for (const auto& [id, strategy] : cx.strategies) {
    if (strategy == Strategy::Joint) report.strategy[id] = strategy;
  }
  report.fallback = cx.result.fallback;
  report.replans = report.decisions.size();
  report.after = f_.itineraries();
  report.conflicts_after = f_.detectAll(report.after);
}

// ------------------------------------------------------------- events ----

void Cascade::fault(RobotRecord& x, EventContext& cx, const std::optional<StopPlace>& where) {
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
  x.stop_behind = common::kNoStation;
  Stop stop = f_.stopAt(x, now);
  if (where) f_.placeStop(x, now, *where, stop);  // where it says it is, not where its plan has it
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
      queueParked(found->second, Work::because(f_.text.drivesThroughStopped(robot, c)), cx);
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
  std::vector<RobotId> held;
  for (const auto& [id, r] : f_.robots) {
    if (r.status == RobotStatus::Held) held.push_back(id);
  }
  std::sort(held.begin(), held.end(), [&](RobotId a, RobotId b) { return f_.rank(a) < f_.rank(b); });
  for (const RobotId id : held) retry(f_.robots.at(id), cx);
  resumeStuck(cx);
  // Still held: the config-space solver, jointly with those in their way;
  // what it moves may free the way of a robot stuck on a segment.
  for (int round = 0; round < 3; ++round) {
    const std::size_t moved = cx.result.fallback.robots_moved;
    const std::size_t cleared = clearWayForStuck(cx);
    if (cleared > 0) resumeStuck(cx);
    jointFallback(cx);
    if (cleared == 0 && (cx.result.fallback.robots_moved == moved || resumeStuck(cx) == 0)) break;
  }
}

std::size_t Cascade::clearWayForStuck(EventContext& cx) {
  if (!f_.options.joint_fallback) return 0;
  const Time t = cx.time();
  std::size_t cleared = 0;
  for (const auto& [id, s] : f_.robots) {
    if (s.status != RobotStatus::Stranded || s.stranded_by != -1 || !s.stopped_on_segment) continue;
    // Who stands for good on the station it waits for, and could move.
    for (auto& [other, b] : f_.robots) {
      if (other == id || b.fixed() || b.itinerary.empty()) continue;
      const auto& last = b.itinerary.visits.back();
      if (last.station != s.stop_next || last.t_out != kInfiniteTime) continue;
      const Position p = f_.position(b, t);
      if (!p.at_goal) continue;
      f_.table.release(other);
      const auto away = evade(b, p.anchor, false);
      if (!away) {
        for (const auto& piece : b.pieces) f_.reserve(piece);
        f_.reserve(b.itinerary);
        continue;
      }
      const Time arrival_before = b.itinerary.arrival;
      if (b.intended_route.empty()) b.intended_route = b.itinerary.route();
      b.itinerary = *away;
      b.status = RobotStatus::Held;
      b.strategy = Strategy::Hold;
      for (const auto& piece : b.pieces) f_.reserve(piece);
      f_.reserve(b.itinerary);
      RobotChange change = stopChange(other, RobotChange::What::Held,
                                      f_.text.makesWayFor(id, s.stop_next), arrival_before);
      change.strategy = Strategy::Hold;
      cx.record(change);
      ++cleared;
    }
  }
  return cleared;
}

std::size_t Cascade::resumeStuck(EventContext& cx) {
  const Time t = cx.time();
  // The robots stopped on a segment before a station that was held for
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
  return stuck.size();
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
      cx.enqueue(f_.rank(r), Work::triggeredBy(f_.text.withinWindow(id, c), c));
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
std::optional<Anchor> Cascade::resumeFrom(RobotRecord& r, std::vector<StationIndex>& route,
                                          const std::string& reason, EventContext& cx) {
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
  if (r.stop_behind != common::kNoStation) {
    // Its rear is still in the zone behind it until it has driven on that far.
    timing::Closure behind;
    behind.resource = timing::Closure::Resource::Station;
    behind.index = r.stop_behind;
    behind.from = r.stop_closure_from;
    behind.until = arrive - r.stop_remaining + r.stop_behind_clear;
    behind.cause = r.request.robot;
    f_.table.addClosure(behind);
    r.stop_behind = common::kNoStation;
  }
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
      cx.enqueue(f_.rank(found->second),
                 Work::because(f_.text.standsInTheWay(id, anchor.station, /*on_route=*/false)));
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
      cx.enqueue(f_.rank(found->second),
                 Work::triggeredBy(f_.text.meetsEventRobot(found->first, c, id, what_happened), c));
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
    cx.enqueue(f_.rank(x), Work::triggeredBy(f_.text.conflict(id, yield_trigger), yield_trigger));
  } else {
    for (const auto& [other, c] : lower) {
      const RobotRecord& o = f_.robots.at(other);
      if (cx.queued(f_.rank(o))) continue;
      cx.enqueue(f_.rank(o), Work::triggeredBy(f_.text.yieldsToEventRobot(other, c, id, what_happened), c));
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

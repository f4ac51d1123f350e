// The cascade: queue, hold, evade, brake, strand. See cascade.hpp and, for
// the algorithm and its termination argument, coordinator.hpp.
#include "coordination/internal/cascade.hpp"

#include <algorithm>
#include <optional>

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

}  // namespace

// ------------------------------------------------------------ context ----

Work Work::because(std::string why) {
  Work w;
  w.why = std::move(why);
  return w;
}

Work Work::triggeredBy(std::string why, const Conflict& trigger) {
  Work w;
  w.why = std::move(why);
  w.trigger = trigger;
  w.has_trigger = true;
  return w;
}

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

RobotChange Cascade::stopChange(RobotId robot, RobotChange::What what, std::string why, Time arrival_before) {
  RobotChange change;
  change.robot = robot;
  change.what = what;
  change.why = std::move(why);
  change.strategy = Strategy::Forced;
  change.arrival_before = arrival_before;
  change.arrival_after = kInfiniteTime;
  return change;
}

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
    const Position p =
        initial ? Position{0, f_.startAnchor(r), r.request.release_time, false} : f_.position(r, t);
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
  recordChange(cx, r, was_held ? RobotChange::What::Resumed : RobotChange::What::Replanned, why,
               outcome.decision, arrival_before);
}

/// Records that a decision gave the robot its current itinerary.
void Cascade::recordChange(EventContext& cx, const RobotRecord& r, RobotChange::What what,
                           const std::string& why, const Decision& decision, Time arrival_before) const {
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
                                                        const std::vector<StationIndex>& route,
                                                        const Work& work, const std::string& why,
                                                        EventContext& cx) {
  const Time t = cx.time();
  // A scratch copy of the table, kept per thread between calls: assigning
  // over it reuses its per-station and per-segment vectors, where a fresh
  // copy allocated and freed tens of thousands of them each call (on fab20k
  // at 1,000 robots the copy and its allocations were about half a roll's
  // time, perf). The copy is complete every time: nothing carries over.
  thread_local std::optional<reservation::ReservationTable> scratch;
  if (scratch) {
    *scratch = f_.table;
  } else {
    scratch.emplace(f_.table);
  }
  reservation::ReservationTable& higher = *scratch;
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
      queueParked(found->second, Work::triggeredBy(f_.text.yieldsToHigher(found->first, c, r.request.robot), c),
                  cx);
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
      queueParked(found->second,
                  Work::triggeredBy(f_.text.standsInTheWay(id, anchor.station, /*on_route=*/true), c), cx);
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
    queueParked(found->second, Work::because(why), cx);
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
  if (r.stop_behind != common::kNoStation) {
    // Stopped at a reported place with its rear in the zone behind: that stays closed too.
    timing::Closure behind = closure;
    behind.resource = timing::Closure::Resource::Station;
    behind.index = r.stop_behind;
    f_.table.addClosure(behind);
  }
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
  const auto waiting_on = t < visits.front().t_in && !r.pieces.empty()
                              ? f_.map->findSegment(r.pieces.back().visits.back().station, visits.front().station)
                              : std::nullopt;
  if (waiting_on) {
    // Still on the segment into its first station (stopped there before, it
    // drives in at visits[0].t_in, see resumeFrom()): not in that zone yet,
    // so it stays on the segment until the station is free (for good: a
    // robot standing there now is not trusted to be gone by the next roll).
    const StationIndex next = visits.front().station;
    const auto free_at = f_.firstFreeArrival(next, visits.front().t_in, next == r.request.goal,
                                             /*held_for_good=*/true);
    std::vector<timing::Closure> mine;
    for (const auto& c : f_.table.closures()) {
      if (c.cause == id) mine.push_back(c);
    }
    Time closed_from = t;
    for (const auto& c : mine) {
      if (c.resource == timing::Closure::Resource::Segment && c.index == *waiting_on) {
        closed_from = std::min(closed_from, c.from);
      } else if (c.resource == timing::Closure::Resource::Station) {
        r.stop_behind = c.index;  // its rear still in the zone behind (resumeFrom())
      }
    }
    if (!free_at) {
      const timing::Itinerary piece = r.pieces.back();
      r.pieces.pop_back();
      stuckOnSegment(r, piece, *waiting_on, next, t, closed_from,
                     std::min(r.stop_remaining, visits.front().t_in - t), why, cx);
      return;
    }
    // It drives in later: what its body closes stays closed that much longer.
    const Time arrive = std::max(*free_at, visits.front().t_in);
    f_.table.removeClosures(id);
    r.stop_behind = common::kNoStation;
    for (timing::Closure c : mine) {
      if (c.resource == timing::Closure::Resource::Segment && c.index == *waiting_on) {
        c.until = arrive + f_.model.bodyLag(timing::PassKind::Straight);
      } else if (c.until != kInfiniteTime) {
        c.until += arrive - visits.front().t_in;
      }
      closeTrackAndQueue(c, f_.text.stoppedOnSegment(id, r.pieces.back().visits.back().station, next), cx);
    }
    anchor.station = next;
    anchor.t_in = arrive;
    anchor.earliest_departure = arrive;
    route = full;
  } else if (in_zone) {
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
  recordChange(cx, r, r.status == RobotStatus::Held ? RobotChange::What::Held : RobotChange::What::Replanned,
               why, outcome.decision, arrival_before);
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
  cx.record(
      stopChange(r.request.robot, RobotChange::What::Stranded, f_.text.strandedBy(cause), arrival_before));
}

}  // namespace rail_planner::coordination::internal

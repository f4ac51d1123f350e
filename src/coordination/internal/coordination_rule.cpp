#include "coordination/internal/coordination_rule.hpp"

#include <algorithm>
#include <cmath>

#include "coordination/internal/event_messages.hpp"

namespace rail_planner::coordination::internal {

using common::Duration;
using common::kInfiniteTime;
using common::StationIndex;
using common::Time;

namespace {

/// Arrivals closer than this are a tie (then the shorter distance decides).
constexpr Duration kTieTolerance = 1e-6;

}  // namespace

StrategyFigures figures(const timing::Itinerary& it) {
  StrategyFigures f;
  f.feasible = !it.empty();
  f.route = it.route();
  f.arrival = it.arrival;
  f.travel_time = it.travel_time;
  f.distance_m = it.distance_m;
  f.waiting = it.waiting;
  return f;
}

Strategy choose(const StrategyFigures& delay_waiting, const StrategyFigures& replanning) {
  const double a = delay_waiting.arrival;
  const double b = replanning.arrival;
  bool take_replan = b < a - kTieTolerance;
  if (std::abs(a - b) <= kTieTolerance) take_replan = replanning.distance_m < delay_waiting.distance_m - 1e-9;
  return take_replan ? Strategy::Replanning : Strategy::DelayWaiting;
}

bool reachableForGood(const track::TrackMap& map, const reservation::ReservationTable& t, StationIndex from,
                      StationIndex goal) {
  std::vector<char> shut_station;
  std::vector<char> shut_segment;
  bool any = false;
  for (const auto& c : t.closures()) {
    if (c.until != kInfiniteTime) continue;
    auto& list = c.resource == timing::Closure::Resource::Station ? shut_station : shut_segment;
    if (list.empty()) {
      list.assign(c.resource == timing::Closure::Resource::Station ? map.stationCount() : map.segmentCount(),
                  0);
    }
    list[c.index] = 1;
    any = true;
  }
  if (!any) return true;
  const auto blocked = [&](StationIndex s) {
    if (!shut_station.empty() && shut_station[s]) return true;
    const auto& holds = t.stationHolds(s);
    return !holds.empty() && holds.back().latest_out == kInfiniteTime && t.permanentHold(s).has_value();
  };
  if (from == goal) return !blocked(goal);
  std::vector<char> seen(map.stationCount(), 0);
  std::vector<StationIndex> stack{from};
  seen[from] = 1;
  while (!stack.empty()) {
    const StationIndex s = stack.back();
    stack.pop_back();
    for (const auto& next : map.neighbours(s)) {
      if (seen[next.station] || !next.drivable) continue;
      if (!shut_segment.empty() && shut_segment[next.segment]) continue;
      if (blocked(next.station)) continue;
      if (next.station == goal) return true;
      seen[next.station] = 1;
      stack.push_back(next.station);
    }
  }
  return false;
}

planning::Request plannerRequest(const timing::WindowModel& model, common::RobotId robot, int priority,
                                 const Anchor& anchor, StationIndex goal) {
  planning::Request request;
  request.robot = robot;
  request.priority = priority;
  request.start = anchor.station;
  request.goal = goal;
  request.standing_since = anchor.t_in;
  request.release_time = std::max(anchor.t_in, anchor.earliest_departure - model.startExit());
  if (!anchor.prefix.empty()) {
    request.release_time = std::max(request.release_time,
                                    anchor.t_in + std::max(model.straightPass(), model.turnPass()) -
                                        model.startExit());
  }
  return request;
}

planning::TimeWindowPlanner::Options plannerLimits(const CoordinatorOptions& options) {
  planning::TimeWindowPlanner::Options limits;
  limits.time_limit_s = options.planner_time_limit_s;
  limits.max_expansions = options.planner_max_expansions;
  limits.interrupt_flag = options.interrupt_flag;
  return limits;
}

namespace {

/// Replanning (ERRATA 12b): the planner from the anchor, its route re-timed
/// exactly. `waited`: delay waiting's plan when it is feasible (it bounds the
/// search). Fills `figures` (or the reason it is infeasible or not run).
/// @return the plan, empty when there is none
timing::Itinerary replan(const RuleContext& cx, const reservation::ReservationTable& table, const RuleQuery& q,
                         const timing::Itinerary* waited, StrategyFigures& out) {
  const timing::WindowModel& model = cx.model;
  const Anchor& anchor = q.anchor;
  if (!q.may_replan) {
    out.reason = EventMessages::onlyWait();
    return {};
  }
  if (waited != nullptr) {
    // No route can arrive before the planner's admissible bound: when delay
    // waiting already meets it, replanning cannot win (a route at the bound
    // is also a shortest one, so not even the tie-break), and is not run.
    const Duration bound = cx.planner.lowerBound(anchor.station, q.goal);
    const Time earliest = std::max(anchor.t_in + bound,
                                   anchor.earliest_departure + bound - model.turnPass() - model.straightPass());
    if (waited->arrival <= earliest + 1e-9) {
      out.reason = EventMessages::replanNotNeeded();
      return {};
    }
  }
  planning::Request request = plannerRequest(model, q.robot, q.request_priority, anchor, q.goal);
  // The planner's times at the anchor are the longest pass's (see
  // plannerRequest()); the exact re-timing below takes that slack back.
  Duration slack = 0.0;
  if (!anchor.prefix.empty()) {
    const Duration longest = std::max(model.straightPass(), model.turnPass());
    slack = longest - std::min(model.straightPass(), model.turnPass()) +
            std::max(model.bodyLag(timing::PassKind::Turn), model.bodyLag(timing::PassKind::Straight));
  }
  const bool bounded = waited != nullptr && cx.options.bound_replanning_by_delay_waiting;
  if (bounded) request.deadline = waited->arrival + kTieTolerance + slack;
  const auto planned = cx.planner.plan(request, table, plannerLimits(cx.options));
  if (planned) {
    // Exact times for the whole route (the fixed past decides the pass at
    // the anchor, which the planner sees as a start).
    const auto timed = scheduleFixedRoute(cx.map, model, table, anchor, planned.itinerary.route(), q.robot,
                                          q.request_priority, cx.occupancy);
    if (timed) {
      out = figures(timed.itinerary);
      return timed.itinerary;
    }
    out.reason = EventMessages::plannerRouteFailed(timed.reason);
  } else if (bounded && planned.status == planning::PlanStatus::WindowInfeasible) {
    out.reason = EventMessages::replanBoundedOut();
  } else {
    out.reason = EventMessages::plannerFailed(planned.toString(), planned.message);
  }
  return {};
}

}  // namespace

RuleOutcome decide(const RuleContext& cx, const reservation::ReservationTable& table, const RuleQuery& q) {
  const Anchor& anchor = q.anchor;
  RuleOutcome out;
  Decision& d = out.decision;
  d.robot = q.robot;
  d.priority = q.priority;
  d.trigger = q.trigger;
  d.why = q.why;
  d.initial = figures(q.initial);

  // A goal cut off for good (closed track with no end, robots parked for
  // good) makes both strategies infeasible: say so without searching the
  // whole time-expanded network to find out.
  if (!reachableForGood(cx.map, table, anchor.station, q.goal)) {
    d.delay_waiting.reason = d.replanning.reason = cx.text.goalCutOff(q.goal);
    d.delay_waiting.route = anchor.prefix.empty() ? q.route : q.initial.route();
    d.chosen = Strategy::Hold;
    return out;
  }
  timing::Itinerary waited;
  const auto dw = scheduleFixedRoute(cx.map, cx.model, table, anchor, q.route, q.robot, q.request_priority,
                                     cx.occupancy);
  if (dw) {
    waited = dw.itinerary;
    d.delay_waiting = figures(waited);
  } else {
    d.delay_waiting.reason = dw.reason;
    d.delay_waiting.route = anchor.prefix.empty() ? q.route : q.initial.route();
  }
  timing::Itinerary replanned = replan(cx, table, q, dw ? &waited : nullptr, d.replanning);

  if (d.delay_waiting.feasible && d.replanning.feasible) {
    d.chosen = choose(d.delay_waiting, d.replanning);
  } else if (d.delay_waiting.feasible) {
    d.chosen = Strategy::DelayWaiting;
  } else if (d.replanning.feasible) {
    d.chosen = Strategy::Replanning;
  } else {
    d.chosen = Strategy::Hold;
    return out;
  }
  out.plan = d.chosen == Strategy::Replanning ? std::move(replanned) : std::move(waited);
  return out;
}

}  // namespace rail_planner::coordination::internal

#include "coordination/internal/follow_order.hpp"

#include "coordination/internal/itinerary_spans.hpp"
#include "rail_planner/timing/order_retiming.hpp"

namespace rail_planner::coordination::internal {

using common::Duration;
using common::RobotId;
using common::StationIndex;
using common::Time;

OrderCandidate followOrder(const FleetState& f, RobotId robot, std::size_t visit, Duration delay, Time now) {
  OrderCandidate candidate;
  std::vector<timing::Itinerary> plans;
  std::vector<RobotId> ids;
  timing::RetimingLimits limits;
  limits.now = now;
  limits.order_until = f.horizon.end();
  std::size_t late = 0;
  plans.reserve(f.robots.size());
  for (const auto& [id, r] : f.robots) {
    if (r.itinerary.empty()) continue;
    if (id == robot) late = plans.size();
    plans.push_back(r.itinerary);
    ids.push_back(id);
    limits.fixed.push_back(r.fixed() || r.stopped_on_segment || (r.status != RobotStatus::Planned &&
                                                                 r.status != RobotStatus::Held));
  }
  timing::OrderRetiming retimed =
      timing::retimeAlongPassOrder(*f.map, f.model, plans, timing::LateVisit{late, visit, delay}, limits);
  if (!retimed) {
    candidate.reason = retimed.reason;
    return candidate;
  }
  for (std::size_t n = 0; n < retimed.changed.size(); ++n) {
    const RobotRecord& r = f.robots.at(ids[retimed.changed[n]]);
    candidate.robots.push_back(r.request.robot);
    timing::Itinerary plan = std::move(retimed.itineraries[n]);
    f.fill(plan, r.request.release_time);
    candidate.plans.push_back(std::move(plan));
  }
  candidate.feasible = true;
  return candidate;
}

bool installOrder(FleetState& f, const OrderCandidate& order, RobotId robot, StationIndex where, std::size_t visit,
                  Duration delay, EventContext& cx) {
  for (const RobotId id : order.robots) f.table.release(id);
  for (std::size_t n = 0; n < order.robots.size(); ++n) {
    if (!f.conflictsWith(order.plans[n]).empty()) return false;
    f.reserve(order.plans[n]);
  }
  for (std::size_t n = 0; n < order.robots.size(); ++n) {
    const RobotId id = order.robots[n];
    RobotRecord& r = f.robots.at(id);
    RobotChange change;
    change.robot = id;
    change.what = RobotChange::What::Delayed;
    change.arrival_before = r.itinerary.arrival;
    change.arrival_after = order.plans[n].arrival;
    if (id == robot) {
      r.late_station = where;
      r.late_until = r.itinerary.visits[visit].t_out + delay;
      // The same route, so the same pass; a later re-route that turns here
      // leaves later still (FleetState::position()).
      r.late_pass = internal::passKinds(*f.map, f.model, r.itinerary.route())[visit];
      change.why = f.text.lateChange(where, delay);
      change.strategy = Strategy::Forced;
    } else {
      change.why = f.text.behindInOrder(robot, where);
      change.strategy = Strategy::FollowOrder;
    }
    r.strategy = change.strategy;
    r.itinerary = order.plans[n];
    cx.record(change);
  }
  return true;
}

}  // namespace rail_planner::coordination::internal

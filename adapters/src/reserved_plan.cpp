#include "rail_planner_adapters/reserved_plan.hpp"

#include <cmath>
#include <string>

#include "internal/checks.hpp"
#include "rail_planner/timing/pass_order.hpp"

namespace rail_planner_adapters {

namespace {

using rail_planner::common::kInfiniteTime;
using rail_planner::coordination::RobotStatus;
using rail_planner::coordination::Strategy;

/// "reservation of robot 3: <the parts>".
template <typename... Parts>
ConversionError aboutPlan(rail_planner::common::RobotId robot, const Parts&... parts) {
  return conversionError("reservation of robot ", robot, ": ", parts...);
}

/// The time checks of one visit (k of n), given the previous visit's t_out.
std::optional<ConversionError> checkVisitTimes(const VisitFields& visit, std::size_t k, std::size_t n,
                                               double previous_t_out) {
  const std::string name = "visit " + std::to_string(k) + " (station " + std::to_string(visit.station) + ")";
  if (auto error = internal::checkPlanTime(name + ": t_in", visit.t_in)) return error;
  if (std::isnan(visit.t_out) || visit.t_out < visit.t_in) {
    return conversionError(name, ": t_out ", visit.t_out, " is before t_in ", visit.t_in);
  }
  if (visit.t_out == kInfiniteTime && k + 1 != n) {
    return conversionError(name, ": open-ended, but it is not the last visit");
  }
  if (visit.t_in < previous_t_out) {
    return conversionError(name, ": t_in ", visit.t_in, " is before the previous visit's t_out ", previous_t_out);
  }
  return std::nullopt;
}

}  // namespace

int statusCode(RobotStatus status) {
  switch (status) {
    case RobotStatus::Planned: return wire::kStatusPlanned;
    case RobotStatus::Held: return wire::kStatusHeld;
    case RobotStatus::Faulted: return wire::kStatusFaulted;
    case RobotStatus::Stranded: return wire::kStatusStranded;
    case RobotStatus::NoRoute: return wire::kStatusNoRoute;
  }
  return wire::kStatusPlanned;
}

int strategyCode(Strategy strategy) {
  switch (strategy) {
    case Strategy::Initial: return wire::kStrategyInitial;
    case Strategy::DelayWaiting: return wire::kStrategyDelayWaiting;
    case Strategy::Replanning: return wire::kStrategyReplanning;
    case Strategy::Forced: return wire::kStrategyForced;
    case Strategy::Hold: return wire::kStrategyHold;
    case Strategy::Joint: return wire::kStrategyJoint;
    case Strategy::FollowOrder: return wire::kStrategyFollowOrder;
  }
  return wire::kStrategyInitial;
}

std::optional<RobotStatus> statusFromCode(int code) {
  switch (code) {
    case wire::kStatusPlanned: return RobotStatus::Planned;
    case wire::kStatusHeld: return RobotStatus::Held;
    case wire::kStatusFaulted: return RobotStatus::Faulted;
    case wire::kStatusStranded: return RobotStatus::Stranded;
    case wire::kStatusNoRoute: return RobotStatus::NoRoute;
    default: return std::nullopt;
  }
}

std::optional<Strategy> strategyFromCode(int code) {
  switch (code) {
    case wire::kStrategyInitial: return Strategy::Initial;
    case wire::kStrategyDelayWaiting: return Strategy::DelayWaiting;
    case wire::kStrategyReplanning: return Strategy::Replanning;
    case wire::kStrategyForced: return Strategy::Forced;
    case wire::kStrategyHold: return Strategy::Hold;
    case wire::kStrategyJoint: return Strategy::Joint;
    case wire::kStrategyFollowOrder: return Strategy::FollowOrder;
    default: return std::nullopt;
  }
}

Expected<ReservedPlan> toReservedPlan(const ReservedPlanFields& fields, const rail_planner::track::TrackMap& map) {
  const auto status = statusFromCode(fields.status);
  if (!status) return aboutPlan(fields.robot, "status " + std::to_string(fields.status) + " is not a status code");
  const auto strategy = strategyFromCode(fields.strategy);
  if (!strategy) {
    return aboutPlan(fields.robot, "strategy " + std::to_string(fields.strategy) + " is not a strategy code");
  }
  if (fields.priority < 0) return aboutPlan(fields.robot, "priority " + std::to_string(fields.priority) + " < 0");
  if (fields.visits.empty()) return aboutPlan(fields.robot, "no visits");
  if (!internal::finiteNonNegative(fields.distance_m)) {
    return aboutPlan(fields.robot, "distance_m ", fields.distance_m, " is not finite and >= 0");
  }
  if (std::isnan(fields.arrival) || std::isnan(fields.valid_until)) {
    return aboutPlan(fields.robot, "arrival or valid_until is NaN");
  }

  ReservedPlan plan;
  plan.status = *status;
  plan.strategy = *strategy;
  plan.plan_id = fields.plan_id;
  plan.valid_until = fields.valid_until;
  auto& itinerary = plan.itinerary;
  itinerary.robot = fields.robot;
  itinerary.priority = fields.priority;
  itinerary.distance_m = fields.distance_m;
  itinerary.arrival = fields.arrival;
  bool any_pass_order = false;
  double previous_t_out = 0.0;
  for (std::size_t k = 0; k < fields.visits.size(); ++k) {
    const VisitFields& visit = fields.visits[k];
    const auto station = internal::stationIndex(map, visit.station, "visit " + std::to_string(k) + ": station");
    if (!station) return aboutPlan(fields.robot, station.error());
    if (k > 0) {
      const auto previous = itinerary.visits.back().station;
      if (previous == *station || !map.findSegment(previous, *station)) {
        return aboutPlan(fields.robot, "visits " + std::to_string(k - 1) + " and " + std::to_string(k) +
                                           ": no segment joins stations " + std::to_string(fields.visits[k - 1].station) +
                                           " and " + std::to_string(visit.station));
      }
    }
    if (auto error = checkVisitTimes(visit, k, fields.visits.size(), previous_t_out)) {
      return aboutPlan(fields.robot, error->message);
    }
    previous_t_out = visit.t_out;
    itinerary.visits.push_back({*station, visit.t_in, visit.t_out});
    any_pass_order = any_pass_order || !visit.after_robots.empty();
  }
  if (any_pass_order) {
    for (const VisitFields& visit : fields.visits) plan.pass_after.push_back(visit.after_robots);
  }
  itinerary.departure = itinerary.visits.front().t_out;
  return plan;
}

std::vector<std::vector<std::vector<rail_planner::common::RobotId>>> passAfter(
    const std::vector<rail_planner::timing::Itinerary>& itineraries) {
  const auto order = rail_planner::timing::stationPassOrder(itineraries);
  std::vector<std::vector<std::vector<rail_planner::common::RobotId>>> out(itineraries.size());
  for (std::size_t i = 0; i < itineraries.size(); ++i) {
    out[i].resize(order[i].size());
    for (std::size_t v = 0; v < order[i].size(); ++v) {
      if (!order[i][v]) continue;
      const auto before = itineraries[order[i][v]->itinerary].robot;
      if (before != itineraries[i].robot) out[i][v].push_back(before);
    }
  }
  return out;
}

void setPassOrder(std::vector<ReservedPlan>& plans) {
  std::vector<rail_planner::timing::Itinerary> itineraries;
  itineraries.reserve(plans.size());
  for (const ReservedPlan& plan : plans) itineraries.push_back(plan.itinerary);
  auto after = passAfter(itineraries);
  for (std::size_t i = 0; i < plans.size(); ++i) {
    // A plan whose visits name nobody carries none (as a message reads back).
    bool any = false;
    for (const auto& robots : after[i]) any = any || !robots.empty();
    plans[i].pass_after = any ? std::move(after[i]) : std::vector<std::vector<rail_planner::common::RobotId>>{};
  }
}

Expected<ReservedPlanFields> toFields(const ReservedPlan& plan, const rail_planner::track::TrackMap& map) {
  const auto& itinerary = plan.itinerary;
  if (!plan.pass_after.empty() && plan.pass_after.size() != itinerary.visits.size()) {
    return aboutPlan(itinerary.robot, "pass_after has " + std::to_string(plan.pass_after.size()) +
                                          " lists for " + std::to_string(itinerary.visits.size()) + " visits");
  }
  ReservedPlanFields fields;
  fields.robot = itinerary.robot;
  fields.priority = itinerary.priority;
  fields.plan_id = plan.plan_id;
  fields.status = statusCode(plan.status);
  fields.strategy = strategyCode(plan.strategy);
  fields.distance_m = itinerary.distance_m;
  fields.arrival = itinerary.arrival;
  fields.valid_until = plan.valid_until;
  for (std::size_t k = 0; k < itinerary.visits.size(); ++k) {
    const auto& visit = itinerary.visits[k];
    const auto id = internal::stationId(map, visit.station, "visit " + std::to_string(k));
    if (!id) return aboutPlan(itinerary.robot, id.error());
    VisitFields out{*id, visit.t_in, visit.t_out, {}};
    if (!plan.pass_after.empty()) out.after_robots = plan.pass_after[k];
    fields.visits.push_back(std::move(out));
  }
  // The message must be one the receiving side accepts: run its checks.
  if (auto checked = toReservedPlan(fields, map); !checked) return ConversionError{checked.error()};
  return fields;
}

}  // namespace rail_planner_adapters

// The one set of plan.json robot statuses and the mappings onto it.
#include "rail_planner/io/plan_status.hpp"

namespace rail_planner::io {

const char* toString(PlanRobotStatus status) {
  switch (status) {
    case PlanRobotStatus::Success: return "success";
    case PlanRobotStatus::Held: return "held";
    case PlanRobotStatus::NoRoute: return "no_route";
    case PlanRobotStatus::Faulted: return "faulted";
    case PlanRobotStatus::Stranded: return "stranded";
  }
  return "?";
}

PlanOutcome planStatus(planning::PlanStatus status) {
  switch (status) {
    case planning::PlanStatus::Success: return {PlanRobotStatus::Success, ""};
    case planning::PlanStatus::NoPath: return {PlanRobotStatus::NoRoute, ""};
    case planning::PlanStatus::GoalBlocked:
    case planning::PlanStatus::StartBlocked:
    case planning::PlanStatus::WindowInfeasible:
    case planning::PlanStatus::Timeout:
    case planning::PlanStatus::Interrupted:
      return {PlanRobotStatus::Held, planning::toString(status)};
  }
  return {PlanRobotStatus::Held, planning::toString(status)};
}

PlanOutcome planStatus(coordination::RobotStatus status) {
  switch (status) {
    case coordination::RobotStatus::Planned: return {PlanRobotStatus::Success, ""};
    case coordination::RobotStatus::Held: return {PlanRobotStatus::Held, ""};
    case coordination::RobotStatus::Faulted: return {PlanRobotStatus::Faulted, ""};
    case coordination::RobotStatus::Stranded: return {PlanRobotStatus::Stranded, ""};
    case coordination::RobotStatus::NoRoute: return {PlanRobotStatus::NoRoute, ""};
  }
  return {PlanRobotStatus::Held, ""};
}

std::optional<PlanOutcome> parsePlanStatus(std::string_view text) {
  for (const auto status : {PlanRobotStatus::Success, PlanRobotStatus::Held, PlanRobotStatus::NoRoute,
                            PlanRobotStatus::Faulted, PlanRobotStatus::Stranded}) {
    if (text == toString(status)) return PlanOutcome{status, ""};
  }
  // The planner's own words, as `fleet` and `mapf` wrote them before.
  for (const auto old : {planning::PlanStatus::NoPath, planning::PlanStatus::GoalBlocked,
                         planning::PlanStatus::StartBlocked, planning::PlanStatus::WindowInfeasible,
                         planning::PlanStatus::Timeout, planning::PlanStatus::Interrupted}) {
    if (text == planning::toString(old)) return planStatus(old);
  }
  return std::nullopt;
}

}  // namespace rail_planner::io

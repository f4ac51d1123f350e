#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/planning/time_window_planner.hpp"

namespace rail_planner::io {

/**
 * What a robot is doing in a plan file: the one set of `robots[].status`
 * values (docs/plan_schema.md). Every writer (`fleet`, `plan`, `mapf`, the
 * fleet session) maps its own outcome onto it with planStatus(), and
 * readPlanJson() accepts exactly these (plus the older spellings, see
 * parsePlanStatus()).
 */
enum class PlanRobotStatus {
  Success,   ///< "success": its visits end parked at its goal
  Held,      ///< "held": no feasible plan (yet); it stands open-ended where its visits end
  NoRoute,   ///< "no_route": the track joins no route from its start to its goal
  Faulted,   ///< "faulted": broke down where its visits end; its track is closed (closures[].cause)
  Stranded   ///< "stranded": stopped behind another robot's fault, resumes with it
};

/// "success", "held", "no_route", "faulted", "stranded".
const char* toString(PlanRobotStatus status);

/// A status as a writer records it: the value, and why when the planner
/// knows (the optional `robots[].reason`, e.g. "goal_blocked").
struct PlanOutcome {
  PlanRobotStatus status = PlanRobotStatus::Success;
  std::string reason;  ///< empty: none
};

/**
 * The file's status of a planner outcome (FleetPlanner, MAPF mode): Success →
 * success; NoPath → no_route; GoalBlocked, StartBlocked, WindowInfeasible,
 * Timeout, Interrupted → held (the robot stands at its start) with
 * planning::toString() of the outcome as the reason.
 * @param status the planner's outcome
 * @return the file's status and reason
 */
PlanOutcome planStatus(planning::PlanStatus status);

/**
 * The file's status of a coordinated robot: Planned → success, Held → held,
 * NoRoute → no_route, Faulted → faulted, Stranded → stranded (no reason).
 * @param status the coordinator's status
 * @return the file's status
 */
PlanOutcome planStatus(coordination::RobotStatus status);

/**
 * Reads a `robots[].status` value: the five of PlanRobotStatus, and the
 * planner's spellings that files written before the set was unified hold
 * ("no_path" → no_route; "goal_blocked", "start_blocked", "window_infeasible",
 * "timeout", "interrupted" → held, with that word as the reason).
 * @param text the value
 * @return the status and reason; nullopt for anything else
 */
std::optional<PlanOutcome> parsePlanStatus(std::string_view text);

}  // namespace rail_planner::io

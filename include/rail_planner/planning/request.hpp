#pragma once

#include <optional>
#include <string>

#include "rail_planner/common/types.hpp"

namespace rail_planner::planning {

/**
 * One robot's request: drive from `start` to `goal`, parked there at the end.
 *
 * The one request type of the library: TimeWindowPlanner plans one,
 * FleetPlanner and coordination::Coordinator plan many, and the loaders
 * (requests files, scenarios) and the session produce them.
 */
struct Request {
  common::RobotId robot = 0;
  int priority = 1;  ///< >= 1, smaller = higher (ERRATA 10); ties by robot id
  common::StationIndex start = common::kNoStation;
  common::StationIndex goal = common::kNoStation;
  /// Earliest time the robot may start to move (its rear leaves the start
  /// zone no earlier than release_time + t_0).
  common::Time release_time = 0.0;
  /// Since when it stands at the start (the first visit's t_in), for one
  /// TimeWindowPlanner search; defaults to release_time and must not be later.
  /// FleetPlanner and the Coordinator set it themselves (every robot stands at its start from
  /// the plan's start, the earliest release; FleetPlanner: or 0 if later) and ignore it here.
  std::optional<common::Time> standing_since;
  /// Latest acceptable arrival; later arrivals give PlanStatus::WindowInfeasible.
  common::Time deadline = common::kInfiniteTime;
  std::string name;  ///< optional label ("r1")
};

}  // namespace rail_planner::planning

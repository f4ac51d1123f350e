#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/planning/time_window_planner.hpp"

namespace rail_planner::planning {

/**
 * How prioritized planning orders robots of equal priority (the priority
 * itself always comes first; the last tie-break is the robot id).
 */
enum class OrderRule {
  /// By robot id: the order of the requests' ids (today's rule).
  RobotId,
  /// Longest free-track time to the goal first: the robots with the most to
  /// do get the straightest routes, the short trips fit in around them.
  LongestFirst,
  /// Shortest free-track time first: short trips are done (and parked) before
  /// long ones come by, the usual rule of thumb for a low sum of costs.
  ShortestFirst,
  /// A robot whose start lies on many others' shortest routes goes early
  /// (it leaves before they come through), one whose goal lies on many of
  /// them goes late (parked there, it would block them): ordered by
  /// (routes through its goal − routes through its start), then shortest first.
  Blocking
};

/// "robot_id", "longest_first", "shortest_first", "blocking".
const char* toString(OrderRule rule);

/// The rule of a name toString() gives; nullopt for anything else.
std::optional<OrderRule> parseOrderRule(const std::string& name);

/**
 * The order prioritized planning takes the requests in: ascending priority,
 * then the rule, then robot id.
 *
 * Blocking follows each robot's free-track shortest route (steepest descent
 * of the planner's lower bound); its cost is one descent per robot.
 *
 * @param planner gives the lower bounds (its goal tables are built as needed)
 * @param requests the fleet
 * @param rule the tie-break within a priority
 * @return request indices, each once
 * @throw std::out_of_range on a start or goal outside the planner's map
 */
std::vector<std::size_t> priorityOrder(TimeWindowPlanner& planner, const std::vector<Request>& requests,
                                       OrderRule rule);

/**
 * A robot's free-track shortest route by the planner's lower bound: from the
 * start, always to the neighbour closest to the goal (ties: the first).
 * @return the stations from start to goal; only the start when the goal is
 *         unreachable
 */
std::vector<common::StationIndex> freeRoute(TimeWindowPlanner& planner, common::StationIndex start,
                                            common::StationIndex goal);

}  // namespace rail_planner::planning

#pragma once

#include <cstdint>
#include <optional>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/track/workshop_config.hpp"
#include "rail_planner_adapters/expected.hpp"

namespace rail_planner_adapters {

/**
 * A delivery task on the core's side (DeliveryTask on ROS): pick up at one
 * station, deliver to another, by a given robot or by whichever the planner
 * picks.
 */
struct DeliveryOrder {
  std::uint64_t task_id = 0;
  rail_planner::common::StationIndex pickup = rail_planner::common::kNoStation;
  rail_planner::common::StationIndex dropoff = rail_planner::common::kNoStation;
  /// The robot that must drive it; nullopt: the planner assigns one.
  std::optional<rail_planner::common::RobotId> robot;
  /// >= 1; nullopt: the priority of the robot that drives it, from the fleet.
  std::optional<int> priority;
  /// Earliest start, plan time >= 0.
  rail_planner::common::Time release_time = 0.0;

  bool operator==(const DeliveryOrder& other) const;
};

/// A task as the message carries it (station ids, plan time; a release_time
/// of nullopt = as soon as possible, priority 0 = the robot's).
struct DeliveryOrderFields {
  std::uint64_t task_id = 0;
  rail_planner::common::StationId from_station = 0;
  rail_planner::common::StationId to_station = 0;
  bool has_robot = false;
  rail_planner::common::RobotId robot_id = 0;
  int priority = 0;
  std::optional<rail_planner::common::Time> release_time;
};

/**
 * Checks a message's task against the workshop (its track and fleet).
 * @param fields the message's content
 * @param workshop the track and the fleet
 * @param now the plan time an unset release_time stands for
 * @return the order, or why not: an unknown station, from == to, a robot that
 *         is not in the fleet, a robot_id without has_robot, a priority < 0,
 *         a release time that is not finite or before the plan epoch
 */
Expected<DeliveryOrder> toDeliveryOrder(const DeliveryOrderFields& fields,
                                        const rail_planner::track::WorkshopConfig& workshop,
                                        rail_planner::common::Time now);

/// The message form of an order (release_time always set).
/// @param order the order
/// @param map the track
/// @return the fields, or why not: a station index outside the map
Expected<DeliveryOrderFields> toFields(const DeliveryOrder& order, const rail_planner::track::TrackMap& map);

/**
 * The planning request for the loaded leg of an order (start = pickup, goal =
 * dropoff), driven by `robot`: its priority unless the order sets one. Getting
 * the robot to the pickup station first is the session's job.
 * @param order the order
 * @param robot the robot that drives it (the order's own, or the one assigned)
 * @return the request, named "task <id>"
 * @throw std::invalid_argument when the order names a different robot
 */
rail_planner::planning::Request toRequest(const DeliveryOrder& order, const rail_planner::track::RobotSpec& robot);

}  // namespace rail_planner_adapters

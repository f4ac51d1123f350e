#pragma once

#include <string>

#include "rail_planner/common/types.hpp"

/// LCM channel names and URLs (the LCM side of node_constants.hpp).
/// docs/ros_lcm.md has the table.
namespace rail_planner_lcm {

/// robot_state_t from every robot (the robot id is in the message).
inline constexpr const char* kRobotStateChannel = "RAIL_PLANNER_STATE";
/// tdoa_cycle_t from every robot.
inline constexpr const char* kTdoaChannel = "RAIL_PLANNER_TDOA";
/// reservation_t for one robot: this prefix + its id, so that each robot
/// decodes only its own (LCM drops other channels before decoding).
inline constexpr const char* kReservationChannelPrefix = "RAIL_PLANNER_RESERVATION_";
/// Subscribes to every robot's reservations (LCM channels are regular expressions).
inline constexpr const char* kReservationChannelPattern = "RAIL_PLANNER_RESERVATION_.*";

/// "RAIL_PLANNER_RESERVATION_<id>".
inline std::string reservationChannel(rail_planner::common::RobotId robot) {
  return kReservationChannelPrefix + std::to_string(robot);
}

/// The multicast URL robots and planner share, ttl=0: it never leaves the
/// host (raise the ttl on a robot network). Tests use it only inside a network
/// namespace they make (test/netns_run.sh), never on the host's interfaces.
inline constexpr const char* kDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";

}  // namespace rail_planner_lcm

#pragma once

#include <string>

#include "rail_planner/common/types.hpp"

/// The node's topic and service names (cartographer_ros node_constants.h),
/// relative to its namespace. docs/ros_lcm.md has the table.
namespace rail_planner_ros {

// In: what robots and users send.
inline constexpr const char* kTasksTopic = "tasks";                ///< rail_planner/DeliveryTask
inline constexpr const char* kTdoaTopic = "uwb/tdoa";              ///< rail_planner/TdoaCycle
inline constexpr const char* kRobotStatusTopic = "robots/status";  ///< rail_planner/RobotStatus

// Out: what the planner publishes.
inline constexpr const char* kReservedPathsTopic = "reserved_paths";  ///< rail_planner/ReservedPaths, latched
inline constexpr const char* kMarkersTopic = "markers";               ///< visualization_msgs/MarkerArray, latched

// Services.
inline constexpr const char* kAddTaskService = "add_task";          ///< rail_planner/AddTask
inline constexpr const char* kReportFaultService = "report_fault";  ///< rail_planner/ReportFault
inline constexpr const char* kClearFaultService = "clear_fault";    ///< rail_planner/ClearFault

/// "robots/<id>/reserved_path": rail_planner/ReservedPath, latched.
inline std::string reservedPathTopic(rail_planner::common::RobotId robot) {
  return "robots/" + std::to_string(robot) + "/reserved_path";
}

/// "robots/<id>/pose": geometry_msgs/PoseWithCovarianceStamped.
inline std::string poseTopic(rail_planner::common::RobotId robot) {
  return "robots/" + std::to_string(robot) + "/pose";
}

}  // namespace rail_planner_ros

#pragma once

#include <ros/time.h>

#include "rail_planner/common/types.hpp"
#include "rail_planner_adapters/expected.hpp"

namespace rail_planner_ros {

/**
 * The one place where ROS time meets plan time (STYLE.md section 5): plan
 * time t is the ROS time epoch + t, the epoch given in seconds since the Unix
 * epoch (the session will own it; for now the caller passes it). The messages
 * encode "open-ended" and "none" as the largest ROS time, ros::TIME_MAX, which
 * maps to and from common::kInfiniteTime.
 */

/// @param stamp a ROS time
/// @param epoch_unix_s the plan epoch
/// @return plan seconds of `stamp` (negative before the epoch; +inf for ros::TIME_MAX)
/// @throw std::invalid_argument when the epoch is not finite or outside ROS's time range
rail_planner::common::Time toPlanTime(const ros::Time& stamp, double epoch_unix_s);

/// @param t plan seconds
/// @param epoch_unix_s the plan epoch
/// @return the ROS time of plan time t (ros::TIME_MAX for +inf), or why not:
///         NaN, -inf, or a time outside ROS's range [0, 2^32) s
/// @throw std::invalid_argument when the epoch is not finite or outside ROS's time range
rail_planner_adapters::Expected<ros::Time> toRosTime(rail_planner::common::Time t, double epoch_unix_s);

}  // namespace rail_planner_ros

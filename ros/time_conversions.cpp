#include "time_conversions.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rail_planner_ros {

namespace {

/// The end of ROS's time range, in seconds (exclusive: TIME_MAX is the sentinel).
constexpr double kRosTimeEnd_s = 4294967295.0;

ros::Time epochTime(double epoch_unix_s, const char* caller) {
  if (!std::isfinite(epoch_unix_s) || epoch_unix_s < 0.0 || epoch_unix_s >= kRosTimeEnd_s) {
    throw std::invalid_argument(std::string("[") + caller + "] plan epoch " + std::to_string(epoch_unix_s) +
                                " s is not a ROS time");
  }
  return ros::Time(epoch_unix_s);
}

}  // namespace

rail_planner::common::Time toPlanTime(const ros::Time& stamp, double epoch_unix_s) {
  const ros::Time epoch = epochTime(epoch_unix_s, "toPlanTime");
  if (stamp == ros::TIME_MAX) return rail_planner::common::kInfiniteTime;
  return (stamp - epoch).toSec();
}

rail_planner_adapters::Expected<ros::Time> toRosTime(rail_planner::common::Time t, double epoch_unix_s) {
  const ros::Time epoch = epochTime(epoch_unix_s, "toRosTime");
  if (t == rail_planner::common::kInfiniteTime) return ros::TIME_MAX;
  if (!std::isfinite(t)) return rail_planner_adapters::conversionError("plan time ", t, " has no ROS time");
  const double unix_s = epoch_unix_s + t;
  if (unix_s < 0.0 || unix_s >= kRosTimeEnd_s) {
    return rail_planner_adapters::conversionError("plan time ", t, " s is outside ROS's time range (epoch ",
                                                  epoch_unix_s, " s)");
  }
  // Time + Duration keeps nanoseconds: epoch + t as one double would not.
  return epoch + ros::Duration(t);
}

}  // namespace rail_planner_ros

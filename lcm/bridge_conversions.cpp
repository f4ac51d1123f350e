// The bridge's translations: ROS and LCM messages through the adapters' structs.
#include "bridge_conversions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "conversions.hpp"
#include "lcm_conversions.hpp"

namespace rail_planner_lcm {
namespace {

/// A ROS time in microseconds since the Unix epoch.
std::int64_t microsOf(const ros::Time& stamp) {
  return static_cast<std::int64_t>(stamp.sec) * 1000000 + static_cast<std::int64_t>(stamp.nsec / 1000);
}

}  // namespace

double messageEpoch(double earliest_unix_s) {
  if (!std::isfinite(earliest_unix_s) || earliest_unix_s < 0.0) return 0.0;
  return std::floor(earliest_unix_s);
}

std::vector<Expected<reservation_t>> reservationsOf(const rail_planner::ReservedPaths& msg,
                                                    const rail_planner::track::TrackMap& map) {
  std::vector<Expected<reservation_t>> out;
  out.reserve(msg.paths.size());
  for (const auto& path : msg.paths) {
    double earliest = path.header.stamp.toSec();
    for (const auto& visit : path.visits) earliest = std::min(earliest, visit.t_in.toSec());
    const double epoch = messageEpoch(earliest);
    const auto plan = rail_planner_ros::fromRos(path, map, epoch);
    if (!plan) {
      out.emplace_back(rail_planner_adapters::ConversionError{plan.error()});
      continue;
    }
    out.push_back(toLcm(*plan, map, epoch, microsOf(path.header.stamp)));
  }
  return out;
}

Expected<rail_planner::RobotStatus> robotStatusOf(const robot_state_t& msg, const rail_planner::track::TrackMap& map) {
  const double epoch = messageEpoch(static_cast<double>(msg.utime) * 1e-6);
  const auto report = fromLcm(msg, map, epoch);
  if (!report) return rail_planner_adapters::ConversionError{report.error()};
  return rail_planner_ros::toRos(*report, map, epoch);
}

Expected<rail_planner::TdoaCycle> tdoaCycleOf(const tdoa_cycle_t& msg, const rail_planner::uwb::AnchorTable& anchors,
                                              const std::string& frame_id) {
  const double epoch = messageEpoch(static_cast<double>(msg.utime) * 1e-6);
  const auto cycle = fromLcm(msg, anchors, epoch);
  if (!cycle) return rail_planner_adapters::ConversionError{cycle.error()};
  return rail_planner_ros::toRos(*cycle, anchors, epoch, frame_id);
}

}  // namespace rail_planner_lcm

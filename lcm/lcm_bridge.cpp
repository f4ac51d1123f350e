// The LCM bridge: reservations out to the robots, states and TDOA cycles in.
#include "lcm_bridge.hpp"

#include <utility>

#include "bridge_conversions.hpp"
#include "lcm_channels.hpp"
#include "node_constants.hpp"
#include "rail_planner/RobotStatus.h"
#include "rail_planner/TdoaCycle.h"

namespace rail_planner_lcm {

LcmBridge::LcmBridge(const rail_planner::track::WorkshopConfig& workshop, rail_planner::uwb::AnchorTable anchors,
                     std::string frame_id, double republish_period_s, double heartbeat_rate_hz,
                     ros::NodeHandle& node, lcm::LCM& lcm)
    : workshop_(&workshop),
      anchors_(std::move(anchors)),
      frame_id_(std::move(frame_id)),
      republish_period_s_(republish_period_s),
      heartbeat_rate_hz_(heartbeat_rate_hz),
      lcm_(&lcm) {
  status_pub_ = node.advertise<rail_planner::RobotStatus>(rail_planner_ros::kRobotStatusTopic, 1000);
  tdoa_pub_ = node.advertise<rail_planner::TdoaCycle>(rail_planner_ros::kTdoaTopic, 1000);
  paths_sub_ = node.subscribe(rail_planner_ros::kReservedPathsTopic, 10, &LcmBridge::onReservedPaths, this,
                              ros::TransportHints().tcpNoDelay());  // no Nagle delay on the way to the robots
  lcm.subscribe(kRobotStateChannel, &LcmBridge::onRobotState, this);
  lcm.subscribe(kTdoaChannel, &LcmBridge::onTdoaCycle, this);
  next_republish_ = ros::WallTime::now() + ros::WallDuration(republish_period_s_);
}

BridgeCounts LcmBridge::counts() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

void LcmBridge::onReservedPaths(const rail_planner::ReservedPaths::ConstPtr& msg) {
  const auto converted = reservationsOf(*msg, workshop_->track);
  const std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < converted.size(); ++i) {
    if (!converted[i]) {
      ++counts_.reservations_dropped;
      ROS_WARN_STREAM("rail_planner_lcm_bridge: reserved_paths: path " << i << " (robot " << msg->paths[i].robot_id
                                                                       << ") dropped: " << converted[i].error());
      continue;
    }
    const reservation_t& reservation = *converted[i];
    const auto known = latest_.find(reservation.robot_id);
    if (known != latest_.end() && known->second.plan_id == reservation.plan_id &&
        known->second.valid_until_utime == reservation.valid_until_utime) {
      ++counts_.reservations_unchanged;  // the robot drives it already; the republish covers a lost one
      continue;
    }
    lcm_->publish(reservationChannel(reservation.robot_id), &reservation);
    latest_[reservation.robot_id] = reservation;
    ++counts_.reservations_sent;
  }
}

void LcmBridge::onRobotState(const lcm::ReceiveBuffer* /*buffer*/, const std::string& /*channel*/,
                             const robot_state_t* msg) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (heartbeat_rate_hz_ > 0.0 && msg->status == robot_state_t::OK) {
    const auto last = last_heartbeat_utime_.find(msg->robot_id);
    if (last != last_heartbeat_utime_.end() && msg->utime >= last->second &&
        static_cast<double>(msg->utime - last->second) < 1e6 / heartbeat_rate_hz_) {
      ++counts_.heartbeats_skipped;
      return;
    }
  }
  const auto status = robotStatusOf(*msg, workshop_->track);
  if (!status) {
    ++counts_.states_dropped;
    ROS_WARN_STREAM("rail_planner_lcm_bridge: " << kRobotStateChannel << " dropped: " << status.error());
    return;
  }
  status_pub_.publish(*status);
  ++counts_.states_sent;
  if (msg->status == robot_state_t::OK) last_heartbeat_utime_[msg->robot_id] = msg->utime;
}

void LcmBridge::onTdoaCycle(const lcm::ReceiveBuffer* /*buffer*/, const std::string& /*channel*/,
                            const tdoa_cycle_t* msg) {
  const auto cycle = tdoaCycleOf(*msg, anchors_, frame_id_);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!cycle) {
    ++counts_.cycles_dropped;
    ROS_WARN_STREAM("rail_planner_lcm_bridge: " << kTdoaChannel << " dropped: " << cycle.error());
    return;
  }
  tdoa_pub_.publish(*cycle);
  ++counts_.cycles_sent;
}

void LcmBridge::republishIfDue() {
  if (republish_period_s_ <= 0.0 || ros::WallTime::now() < next_republish_) return;
  next_republish_ = ros::WallTime::now() + ros::WallDuration(republish_period_s_);
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [robot, reservation] : latest_) {
    lcm_->publish(reservationChannel(robot), &reservation);
    ++counts_.reservations_sent;
  }
}

bool LcmBridge::spinOnce(int timeout_ms) {
  if (lcm_->handleTimeout(timeout_ms) < 0) return false;
  republishIfDue();
  return true;
}

}  // namespace rail_planner_lcm
